# File formats: data-file readers (gravity models, ephemerides), the data-path lookup and
# the HDF5 results writer/reader. The only module that links HDF5.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(ZLIB REQUIRED)  # the row journal's CRC-32 and deflate
add_library(perilune_io
  data_path.cpp
  sha256.cpp
  surrogate_cache.cpp
  gravity_readers.cpp
  chebyshev_file.cpp
  result_schema.cpp
  sample_row_codec.cpp
  results_file_internal.cpp
  results_writer.cpp
  results_reader.cpp
  results_tables.cpp
  row_journal.cpp
  write_error.cpp
  crash_probe.cpp
)
target_include_directories(perilune_io PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(perilune_io PUBLIC perilune_models PRIVATE ${HDF5_C_LIBRARIES} ${HDF5_HL_LIBRARIES} OpenSSL::Crypto ZLIB::ZLIB)
target_compile_definitions(perilune_io PRIVATE PERILUNE_SOURCE_ROOT="${PERILUNE_SOURCE_ROOT}" ${HDF5_DEFINITIONS})
target_compile_options(perilune_io PRIVATE ${PERILUNE_WARNINGS})
