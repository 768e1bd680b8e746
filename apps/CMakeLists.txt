# The command line: thin, parses arguments and calls the campaign library.
# GeographicLib is linked only for `perilune bench`, which times it beside Perilune's kernel.
find_package(GeographicLib REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # perilune bench --json
add_executable(perilune perilune.cpp command.cpp exit_status.cpp run_command.cpp validate_command.cpp tune_command.cpp
               merge_command.cpp summary_command.cpp columns_printer.cpp keys_command.cpp cr3bp_commands.cpp frozen_command.cpp bench_command.cpp
               fma_peak.cpp)
target_link_libraries(perilune PRIVATE perilune_kinds CLI11::CLI11 nlohmann_json::nlohmann_json ${GeographicLib_LIBRARIES})
target_include_directories(perilune PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_compile_options(perilune PRIVATE ${PERILUNE_WARNINGS})
target_compile_definitions(perilune PRIVATE PERILUNE_VERSION="${PROJECT_VERSION}")
