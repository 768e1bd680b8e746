# Physics: gravity fields, ephemerides, body orientation, third bodies, shadow, spacecraft,
# control laws, orbital elements, and their composition into lunar dynamics.
add_library(perilune_models
  spherical_harmonic_gravity.cpp
  gravity_surrogate.cpp
  lunar_orientation.cpp
  ephemeris.cpp
  lunar_environment.cpp
  environment_interpolant.cpp
  orbital_elements.cpp
  shadow.cpp
  solar_radiation_pressure.cpp
  control_liu2022.cpp
  liu2022_strategy.cpp
  deadband_strategy.cpp
  cr3bp/equilibria.cpp
  frozen/averaged_zonal_hill.cpp
  frozen/frozen_diagram.cpp
  analytic/limit_state_probability.cpp
  coverage/elevation.cpp
  coverage/visibility.cpp
  coverage/swath.cpp
  lunar_dynamics.cpp
)
target_include_directories(perilune_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(perilune_models PUBLIC perilune_engine)
target_compile_options(perilune_models PRIVATE ${PERILUNE_WARNINGS})
# The surrogate's AVX2 contraction states its fused multiply-adds as intrinsics and needs every
# other multiply and add to round twice, as the portable version's do (its longitude and radial
# sums are the same operations); GCC would otherwise fuse them inside AVX2 + FMA functions.
set_source_files_properties(gravity_surrogate.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
