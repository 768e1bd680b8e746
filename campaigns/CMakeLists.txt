# Campaign files -> samples -> results: parsing and validation, the shared models, one
# sample's run, and the parallel campaign runner.
add_library(perilune_campaigns
  campaign.cpp
  dispersion.cpp
  statistics.cpp
  tuning.cpp
  campaign_models.cpp
  sample_runner.cpp
  campaign_runner.cpp
)
target_include_directories(perilune_campaigns PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Pagmo REQUIRED)
target_link_libraries(perilune_campaigns PUBLIC perilune_io perilune_models tomlplusplus::tomlplusplus TBB::tbb PRIVATE Pagmo::pagmo)
target_compile_definitions(perilune_campaigns PRIVATE PERILUNE_VERSION="${PROJECT_VERSION}")
target_compile_options(perilune_campaigns PRIVATE ${PERILUNE_WARNINGS})
