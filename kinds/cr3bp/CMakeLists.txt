# Kind "cr3bp": the Earth-Moon circular restricted three-body problem with low thrust.
target_sources(perilune_kinds PRIVATE cr3bp_inputs.cpp cr3bp_kind.cpp cr3bp_flight.cpp periodic_orbits.cpp capture_escape.cpp
                                      cr3bp_coverage.cpp moon_frame.cpp cr3bp_key_docs.cpp)
