# The command line: thin, parses arguments and calls the campaign library (and, for
# `perilune bench`, the machine bench library in bench/machine).
add_executable(perilune perilune.cpp command.cpp exit_status.cpp run_command.cpp validate_command.cpp tune_command.cpp
               merge_command.cpp summary_command.cpp columns_printer.cpp keys_command.cpp cr3bp_commands.cpp frozen_command.cpp bench_command.cpp)
target_link_libraries(perilune PRIVATE perilune_kinds perilune_machine_bench CLI11::CLI11)
target_compile_options(perilune PRIVATE ${PERILUNE_WARNINGS})
target_compile_definitions(perilune PRIVATE PERILUNE_VERSION="${PROJECT_VERSION}")
