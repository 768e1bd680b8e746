# Campaign files -> samples -> results: the generic engine (parsing and validation,
# dispersions, statistics, the parallel runner, resume, shards and merge). It names no mission
# kind: the kinds (kinds/, the library above this one) register themselves in a registry the
# caller hands the parser.
add_library(perilune_campaigns
  campaign.cpp
  dispersion.cpp
  dispersion_risk.cpp
  event_expression.cpp
  statistics.cpp
  row_source.cpp
  sensitivity.cpp
  grid_refinement.cpp
  progress.cpp
  campaign_runner.cpp
  kind_registry.cpp
  run_pipeline.cpp
  results_summary.cpp
  subset_simulation.cpp
  rare_event_settings.cpp
  rare_event_run.cpp
  precision_stop.cpp
  key_reference.cpp
)
target_include_directories(perilune_campaigns PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(perilune_campaigns PUBLIC perilune_io perilune_models tomlplusplus::tomlplusplus TBB::tbb)
target_compile_definitions(perilune_campaigns PRIVATE PERILUNE_VERSION="${PROJECT_VERSION}")
target_compile_options(perilune_campaigns PRIVATE ${PERILUNE_WARNINGS})

# MPI campaigns (campaigns/mpi_campaign.hpp): on when CMake finds MPI; the plain build keeps
# working without it.
find_package(MPI COMPONENTS C QUIET)
option(PERILUNE_MPI "Build MPI campaign support (mpirun -n N perilune run ...)" ${MPI_C_FOUND})
if(PERILUNE_MPI)
  if(NOT MPI_C_FOUND)
    message(FATAL_ERROR "PERILUNE_MPI is on but no MPI was found; install libopenmpi-dev (scripts/install-deps)")
  endif()
  target_sources(perilune_campaigns PRIVATE mpi_campaign.cpp)
  target_link_libraries(perilune_campaigns PUBLIC MPI::MPI_C)
  target_compile_definitions(perilune_campaigns PUBLIC PERILUNE_MPI=1)
  message(STATUS "Perilune: MPI campaigns on (${MPI_C_LIBRARIES})")
else()
  message(STATUS "Perilune: MPI campaigns off (no MPI found)")
endif()
