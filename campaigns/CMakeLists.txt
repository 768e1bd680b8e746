# Campaign files -> samples -> results: the generic engine (parsing and validation,
# dispersions, statistics, the parallel runner, resume, shards and merge) and the mission
# kinds it hosts (kinds/<kind>/, registered in kinds/registry.cpp).
set(PERILUNE_KIND_SOURCES
  ${PROJECT_SOURCE_DIR}/kinds/registry.cpp
  ${PROJECT_SOURCE_DIR}/kinds/lunar/lunar_inputs.cpp
  ${PROJECT_SOURCE_DIR}/kinds/lunar/lunar_kind.cpp
  ${PROJECT_SOURCE_DIR}/kinds/lunar/lunar_columns.cpp
  ${PROJECT_SOURCE_DIR}/kinds/lunar/lunar_models.cpp
  ${PROJECT_SOURCE_DIR}/kinds/lunar/lunar_flight.cpp
  ${PROJECT_SOURCE_DIR}/kinds/lunar/lunar_coverage.cpp
  ${PROJECT_SOURCE_DIR}/kinds/lunar/tuning.cpp
  ${PROJECT_SOURCE_DIR}/kinds/lunar/tuning_horizon.cpp
  ${PROJECT_SOURCE_DIR}/kinds/lunar/frozen_averaging.cpp
  ${PROJECT_SOURCE_DIR}/kinds/common/frozen_seeding.cpp
  ${PROJECT_SOURCE_DIR}/kinds/common/coverage_section.cpp
  ${PROJECT_SOURCE_DIR}/kinds/hill/hill_kind.cpp
  ${PROJECT_SOURCE_DIR}/kinds/cr3bp/cr3bp_inputs.cpp
  ${PROJECT_SOURCE_DIR}/kinds/cr3bp/cr3bp_kind.cpp
  ${PROJECT_SOURCE_DIR}/kinds/cr3bp/cr3bp_flight.cpp
  ${PROJECT_SOURCE_DIR}/kinds/cr3bp/periodic_orbits.cpp
  ${PROJECT_SOURCE_DIR}/kinds/cr3bp/capture_escape.cpp
  ${PROJECT_SOURCE_DIR}/kinds/cr3bp/cr3bp_coverage.cpp
  ${PROJECT_SOURCE_DIR}/kinds/cr3bp/moon_frame.cpp
)
add_library(perilune_campaigns
  campaign.cpp
  dispersion.cpp
  statistics.cpp
  row_source.cpp
  sensitivity.cpp
  grid_refinement.cpp
  progress.cpp
  campaign_runner.cpp
  ${PERILUNE_KIND_SOURCES}
)
target_include_directories(perilune_campaigns PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Pagmo REQUIRED)
target_link_libraries(perilune_campaigns PUBLIC perilune_io perilune_models tomlplusplus::tomlplusplus TBB::tbb PRIVATE Pagmo::pagmo)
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
