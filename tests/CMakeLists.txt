find_package(GTest REQUIRED)
find_package(GeographicLib REQUIRED)
find_package(Boost REQUIRED)

# Every test binary gets the repository root so it can find presets and the data path.
function(perilune_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE perilune_kinds GTest::gtest_main ${GeographicLib_LIBRARIES})
  target_include_directories(${name} PRIVATE ${GeographicLib_INCLUDE_DIRS} ${Boost_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE PERILUNE_SOURCE_ROOT="${PERILUNE_SOURCE_ROOT}"
    PERILUNE_BINARY="$<TARGET_FILE:perilune>")
  target_compile_options(${name} PRIVATE ${PERILUNE_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS unit)
endfunction()
include(GoogleTest)

perilune_test(gravity_test gravity_vs_geographiclib_test.cpp gravity_readers_test.cpp)
perilune_test(models_test time_frames_ephemeris_test.cpp third_body_shadow_test.cpp integrator_elements_test.cpp stormer_cowell_test.cpp split_stormer_test.cpp impulse_event_test.cpp)
perilune_test(campaign_test campaign_test.cpp dispersed_inputs_test.cpp events_test.cpp results_file_test.cpp control_test.cpp sample_row_codec_test.cpp row_journal_test.cpp
  reader_fuzz_findings_test.cpp)
perilune_test(campaign_engine_test campaign_engine_test.cpp streamed_statistics_test.cpp)
target_include_directories(campaign_engine_test PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(campaign_engine_test PRIVATE ${HDF5_C_LIBRARIES})
perilune_test(tuning_test tuning_test.cpp tuning_horizon_test.cpp)
perilune_test(mission_kind_test mission_kind_test.cpp)
perilune_test(cr3bp_test cr3bp_test.cpp)
perilune_test(frozen_orbits_test frozen_orbits_test.cpp)
target_include_directories(mission_kind_test PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(mission_kind_test PRIVATE ${HDF5_C_LIBRARIES})
perilune_test(surrogate_test surrogate_test.cpp)
# Its stated evaluation rounds every multiply and add on its own, as the library's does
# (models/CMakeLists.txt): a fused one would not be the sum it states.
set_source_files_properties(surrogate_test.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
perilune_test(force_model_test force_model_additions_test.cpp)
perilune_test(sensitivity_test sensitivity_test.cpp)
perilune_test(subset_simulation_test subset_simulation_test.cpp precision_stop_test.cpp)
perilune_test(coverage_test coverage_test.cpp)
perilune_test(coverage_campaign_test coverage_campaign_test.cpp)
perilune_test(key_reference_test key_reference_test.cpp)

# The results file as outside tools see it: h5py, pandas and xarray from Debian's
# /usr/bin/python3 (the first python3 on PATH may lack them).
find_program(PERILUNE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT PERILUNE_PYTHON)
  message(FATAL_ERROR "Debian's /usr/bin/python3 is required for the results-file tests; run scripts/install-deps")
endif()
# Every Python test runs under pytest (Debian python3-pytest), one ctest entry per file so that
# ctest -j spreads them; PERILUNE_BINARY names the executable they drive.
function(perilune_pytest name)
  set(files)
  foreach(f ${ARGN})
    list(APPEND files ${CMAKE_CURRENT_SOURCE_DIR}/python/${f})
  endforeach()
  add_test(NAME ${name} COMMAND ${PERILUNE_PYTHON} -m pytest -q -p no:cacheprovider ${files})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "PERILUNE_BINARY=$<TARGET_FILE:perilune>")
endfunction()
perilune_pytest(python_reads_results check_results.py)
perilune_pytest(python_reads_running_campaign live_read.py)
perilune_pytest(docs_column_list docs_columns.py)
perilune_pytest(docs_reference docs_reference.py)
# The documentation site (scripts/docs: mkdocs --strict) and headless Chromium on two of its pages;
# the screenshots stay in the build folder.
perilune_pytest(docs_site docs_site.py)
set_tests_properties(docs_site PROPERTIES ENVIRONMENT "PERILUNE_BINARY=$<TARGET_FILE:perilune>;PERILUNE_SCREENSHOT_DIR=${CMAKE_BINARY_DIR}/docs-site" TIMEOUT 300)
perilune_pytest(guide_commands guide_commands.py)
set_tests_properties(guide_commands PROPERTIES TIMEOUT 900)
perilune_pytest(presets_bit_identical presets_bit_identical.py)
add_test(NAME presets_without_warnings COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/presets_quiet.sh $<TARGET_FILE:perilune>)
# The Python API over the extension (python/CMakeLists.txt), under pytest.
if(PERILUNE_PYTHON_MODULE)
  perilune_pytest(python_api test_api.py test_docstrings.py)
  set_tests_properties(python_api PROPERTIES TIMEOUT 600)
  # docs/examples/*.ipynb executed by nbclient (stored without outputs).
  perilune_pytest(example_notebooks notebooks.py)
  set_tests_properties(example_notebooks PROPERTIES TIMEOUT 600)
endif()
perilune_pytest(precision_stop precision_stop.py)
perilune_pytest(rare_event rare_event.py)
perilune_pytest(dispersed_inputs dispersed_inputs.py)
# perilune validate's cost estimate against the measured core-seconds of every quick preset and
# of the trial campaigns (within a factor 2): alone on the machine, so the times are its own.
perilune_pytest(cost_estimate cost_estimate.py)
set_tests_properties(cost_estimate PROPERTIES RUN_SERIAL TRUE TIMEOUT 900)
perilune_pytest(results_package results_package.py)
# cmake --install into a temporary prefix and the .deb (cpack), each run from outside the checkout.
add_test(NAME install_and_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR} ${PERILUNE_SOURCE_ROOT})
add_test(NAME plots_from_quick_presets
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/plots_test.sh $<TARGET_FILE:perilune>)
perilune_pytest(bench_quick_json check_bench_json.py)
set_tests_properties(bench_quick_json PROPERTIES ENVIRONMENT "PERILUNE_BINARY=$<TARGET_FILE:perilune>;PERILUNE_CACHE=${CMAKE_BINARY_DIR}/surrogate-cache")
# The whole-study script on the quick companions, the maintained maps through the method
# override: the table and its total line (timings are printed, never checked).
add_test(NAME bench_whole_study_quick
  COMMAND bash ${PERILUNE_SOURCE_ROOT}/bench/study/whole_study.sh --bin $<TARGET_FILE:perilune> --quick
          --method stormer_thrust --step 15.0 --threads 2)
set_tests_properties(bench_whole_study_quick PROPERTIES PASS_REGULAR_EXPRESSION "total .*method stormer_thrust 15.0 s")
# The method-ratio bench (the fast method's acceptance measurement) on the maintained quick preset
# flown with stormer_thrust: the pair table, the ratio line and the agreement lines (timings are
# printed, never checked).
# stormer_thrust (what the maintained fast presets fly) bit-identical across thread counts and
# shards + merge, like RKF7(8).
add_test(NAME stormer_thrust_identical
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/stormer_thrust_identical.sh $<TARGET_FILE:perilune> ${PERILUNE_PYTHON})
add_test(NAME bench_method_ratio_quick
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/method_ratio_quick.sh $<TARGET_FILE:perilune>)
set_tests_properties(bench_method_ratio_quick PROPERTIES PASS_REGULAR_EXPRESSION
  "at step_s = 20.0 against.*ratio rkf78 / fast: median [0-9.]+ .*same status: 1 of 1.*microseconds per step: fast [0-9.]+")
# bench/study/build_ab.sh with the same build on both sides: the A/B table runs, and two runs of
# one build give identical results (what the script reports for a change meant to move time only).
add_test(NAME bench_build_ab_quick
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/../bench/study/build_ab.sh $<TARGET_FILE:perilune> $<TARGET_FILE:perilune>
          ${CMAKE_CURRENT_SOURCE_DIR}/../campaigns/presets/liu2022-maintained-quick.toml --pairs 2 --threads 1)
set_tests_properties(bench_build_ab_quick PROPERTIES PASS_REGULAR_EXPRESSION "A / B: median [0-9.]+ .*results: identical")

# bench/study/cell_runs.sh on one cell of a quick map (degree 8, 3 days): a row per integrator
# setting (the reference and the fixed-step method), so the cell extraction, the [integrator]
# replacement and the table are exercised in CI; a key the preset lacks is one error.
add_test(NAME bench_cell_runs_quick
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/../bench/study/cell_runs.sh --bin $<TARGET_FILE:perilune>
          ${CMAKE_CURRENT_SOURCE_DIR}/../campaigns/presets/liu2022-fig13-14-lifetime-maps-quick.toml i_deg=60.0 --
          "method = \"rkf78\"; tolerance = 1e-10" "method = \"stormer_thrust\"; step_s = 15.0")
set_tests_properties(bench_cell_runs_quick PROPERTIES PASS_REGULAR_EXPRESSION
  "method = .rkf78.; tolerance = 1e-10 +max_duration +3.0000 .*method = .stormer_thrust.; step_s = 15.0 +max_duration +3.0000")
add_test(NAME bench_cell_runs_bad_key
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/../bench/study/cell_runs.sh --bin $<TARGET_FILE:perilune>
          ${CMAKE_CURRENT_SOURCE_DIR}/../campaigns/presets/liu2022-fig13-14-lifetime-maps-quick.toml no_such_key=1 -- "method = \"rkf78\"")
set_tests_properties(bench_cell_runs_bad_key PROPERTIES PASS_REGULAR_EXPRESSION
  "error: .*quick.toml has no line 'no_such_key = [.][.][.]' to override")

# Write failures (disk full in a size-limited tmpfs, ulimit -f, a read-only cache): exit status
# 4, one message, and --resume gives the uninterrupted file; MPI through the same mpirun.
add_test(NAME write_failures COMMAND ${CMAKE_COMMAND} -E env MPIEXEC=${MPIEXEC_EXECUTABLE}
  bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability/write_failures.sh $<TARGET_FILE:perilune> ${PERILUNE_PYTHON})
# 120 damaged copies of a finished file: perilune summary refuses (2) or prints the same, never
# hangs or passes a changed file (crashes inside HDF5's global-heap reads tolerated up to 2 %:
# the script says why).
perilune_pytest(corrupted_files ../reliability/corrupted_files.py)
set_tests_properties(write_failures PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# MPI campaigns (built when MPI is found): equality with the threaded run, failing samples,
# SIGINT and kill -9 with resume, a dead worker; mpirun --oversubscribe -n 3 on any machine.
if(PERILUNE_MPI)
  add_test(NAME mpi_campaigns COMMAND ${CMAKE_COMMAND} -E env MPIEXEC=${MPIEXEC_EXECUTABLE}
    bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_test.sh $<TARGET_FILE:perilune> ${PERILUNE_PYTHON})
  set_tests_properties(mpi_campaigns PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()
