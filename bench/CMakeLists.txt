find_package(benchmark REQUIRED)
find_package(GeographicLib REQUIRED)

# Exact gravity kernel against GeographicLib's SphericalHarmonic at the same points.
add_executable(gravity_bench gravity_bench.cpp)
target_link_libraries(gravity_bench PRIVATE perilune_kinds benchmark::benchmark ${GeographicLib_LIBRARIES})
target_include_directories(gravity_bench PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_compile_options(gravity_bench PRIVATE ${PERILUNE_WARNINGS})

if(PERILUNE_BUILD_TESTS)
  # Benches build and run in CI in a quick mode (no timing assertions).
  add_test(NAME bench_gravity_quick COMMAND gravity_bench --benchmark_min_time=0.01 --benchmark_filter=/20$)
endif()

# Integrator work-precision against Boost.Odeint (a report, not a Google Benchmark).
find_package(Boost REQUIRED)
add_executable(integrator_bench integrator_bench.cpp)
target_link_libraries(integrator_bench PRIVATE perilune_kinds)
target_include_directories(integrator_bench PRIVATE ${Boost_INCLUDE_DIRS})
target_compile_options(integrator_bench PRIVATE ${PERILUNE_WARNINGS})
if(PERILUNE_BUILD_TESTS)
  add_test(NAME bench_integrator_quick COMMAND integrator_bench --quick)
endif()

# Gravity surrogate against the exact kernel: build cost, worst error in the shell, speed.
add_executable(surrogate_bench surrogate_bench.cpp)
target_link_libraries(surrogate_bench PRIVATE perilune_kinds)
target_compile_options(surrogate_bench PRIVATE ${PERILUNE_WARNINGS})
if(PERILUNE_BUILD_TESTS)
  add_test(NAME bench_surrogate_quick COMMAND surrogate_bench --quick)
  # Benches and tests keep their surrogate builds in the build tree, not the user's cache.
  set_tests_properties(bench_surrogate_quick PROPERTIES ENVIRONMENT "PERILUNE_CACHE=${CMAKE_BINARY_DIR}/surrogate-cache")
endif()

# The maintained scenario flown by GeographicLib + Odeint against Perilune (default, fastest).
add_executable(peer_pipeline_bench peer_pipeline_bench.cpp)
target_link_libraries(peer_pipeline_bench PRIVATE perilune_kinds ${GeographicLib_LIBRARIES})
target_include_directories(peer_pipeline_bench PRIVATE ${GeographicLib_INCLUDE_DIRS} ${Boost_INCLUDE_DIRS})
target_compile_definitions(peer_pipeline_bench PRIVATE PERILUNE_SOURCE_ROOT="${PERILUNE_SOURCE_ROOT}")
target_compile_options(peer_pipeline_bench PRIVATE ${PERILUNE_WARNINGS})
if(PERILUNE_BUILD_TESTS)
  add_test(NAME bench_peer_pipeline_quick COMMAND peer_pipeline_bench --quick)
  set_tests_properties(bench_peer_pipeline_quick PROPERTIES ENVIRONMENT "PERILUNE_CACHE=${CMAKE_BINARY_DIR}/surrogate-cache")
endif()

# The cr3bp kind's propagation against Boost.Odeint (dopri5, rkf78) at equal accuracy.
add_executable(cr3bp_bench cr3bp_bench.cpp)
target_link_libraries(cr3bp_bench PRIVATE perilune_kinds)
target_include_directories(cr3bp_bench PRIVATE ${Boost_INCLUDE_DIRS})
target_compile_options(cr3bp_bench PRIVATE ${PERILUNE_WARNINGS})
if(PERILUNE_BUILD_TESTS)
  add_test(NAME bench_cr3bp_quick COMMAND cr3bp_bench --quick)
endif()

# The time-only part of the force model: the Chebyshev table against its ERFA sources.
add_executable(environment_bench environment_bench.cpp)
target_link_libraries(environment_bench PRIVATE perilune_kinds benchmark::benchmark)
target_compile_options(environment_bench PRIVATE ${PERILUNE_WARNINGS})
if(PERILUNE_BUILD_TESTS)
  add_test(NAME bench_environment_quick COMMAND environment_bench --benchmark_min_time=0.01)
endif()
