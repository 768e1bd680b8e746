find_package(benchmark REQUIRED)
find_package(GeographicLib REQUIRED)

# Exact gravity kernel against GeographicLib's SphericalHarmonic at the same points.
add_executable(gravity_bench gravity_bench.cpp)
target_link_libraries(gravity_bench PRIVATE perilune_campaigns benchmark::benchmark ${GeographicLib_LIBRARIES})
target_include_directories(gravity_bench PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_compile_options(gravity_bench PRIVATE ${PERILUNE_WARNINGS})

if(PERILUNE_BUILD_TESTS)
  # Benches build and run in CI in a quick mode (no timing assertions).
  add_test(NAME bench_gravity_quick COMMAND gravity_bench --benchmark_min_time=0.01 --benchmark_filter=/20$)
endif()

# Integrator work-precision against Boost.Odeint (a report, not a Google Benchmark).
find_package(Boost REQUIRED)
add_executable(integrator_bench integrator_bench.cpp)
target_link_libraries(integrator_bench PRIVATE perilune_campaigns)
target_include_directories(integrator_bench PRIVATE ${Boost_INCLUDE_DIRS})
target_compile_options(integrator_bench PRIVATE ${PERILUNE_WARNINGS})
if(PERILUNE_BUILD_TESTS)
  add_test(NAME bench_integrator_quick COMMAND integrator_bench --quick)
endif()

# Gravity surrogate against the exact kernel: build cost, worst error in the shell, speed.
add_executable(surrogate_bench surrogate_bench.cpp)
target_link_libraries(surrogate_bench PRIVATE perilune_campaigns)
target_compile_options(surrogate_bench PRIVATE ${PERILUNE_WARNINGS})
if(PERILUNE_BUILD_TESTS)
  add_test(NAME bench_surrogate_quick COMMAND surrogate_bench --quick)
endif()
