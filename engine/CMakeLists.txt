# Numerics and execution that know nothing about the Moon. Depends on Eigen, TBB and
# ERFA (for the time-scale chain only: UTC -> TAI -> TT -> TDB is not lunar).
add_library(perilune_engine
  time_scales.cpp
)
target_include_directories(perilune_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(perilune_engine PUBLIC Eigen3::Eigen TBB::tbb PkgConfig::ERFA)
target_compile_options(perilune_engine PRIVATE ${PERILUNE_WARNINGS})
