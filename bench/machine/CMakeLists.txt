# The sections `perilune bench` runs (apps/bench_command.cpp is its options and one call).
# GeographicLib is linked here only to time it beside Perilune's kernel.
find_package(GeographicLib REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # perilune bench --json
add_library(perilune_machine_bench STATIC machine_bench.cpp gravity_section.cpp flight_sections.cpp
            executables_section.cpp measure.cpp fma_peak.cpp)
target_link_libraries(perilune_machine_bench PUBLIC perilune_kinds nlohmann_json::nlohmann_json
                      PRIVATE ${GeographicLib_LIBRARIES})
target_include_directories(perilune_machine_bench PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_compile_options(perilune_machine_bench PRIVATE ${PERILUNE_WARNINGS})
