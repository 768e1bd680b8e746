# The command line: thin, parses arguments and calls the campaign library.
add_executable(perilune perilune.cpp summary_printer.cpp)
target_link_libraries(perilune PRIVATE perilune_campaigns CLI11::CLI11)
target_compile_options(perilune PRIVATE ${PERILUNE_WARNINGS})
target_compile_definitions(perilune PRIVATE PERILUNE_VERSION="${PROJECT_VERSION}")
