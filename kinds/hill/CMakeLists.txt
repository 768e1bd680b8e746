# Kind "hill": the frozen-orbit theory's non-averaged validation model (rotating Hill + zonal field).
target_sources(perilune_kinds PRIVATE hill_kind.cpp)
