find_package(GTest REQUIRED)
include(GoogleTest)

# One executable for the unit and integration tests, mirroring ehs/.
add_executable(ehs_tests
  math/smooth_abs_test.cpp
  math/sincos_test.cpp
  math/small_lu_test.cpp
  model/valve_test.cpp
  model/actuator_test.cpp
  model/rig_physics_test.cpp
  model/parameter_bounds_test.cpp
  control/robust_nn_backstepping_test.cpp
  control/single_precision_test.cpp
  embedded/param_layout_test.cpp
  control/pid_test.cpp
  control/backstepping_test.cpp
  control/registry_test.cpp
  control/adrc_test.cpp
  control/arc_test.cpp
  control/cf_backstepping_test.cpp
  reference/sinusoid_test.cpp
  reference/trajectories_test.cpp
  sim/sensor_load_test.cpp
  sim/simulink_ode45_test.cpp
  sim/rk4_order_test.cpp
  sim/embedded_pairs_order_test.cpp
  sim/sim_config_test.cpp
  sim/run_invariants_test.cpp
  sim/floor_steps_test.cpp
  sim/closed_loop_test.cpp
  sim/sliding_system_test.cpp
  sim/integrator_choice_test.cpp
  sim/integrator_registry_test.cpp
  sim/independent_reference_test.cpp
  sim/uncertainty_test.cpp
  sim/weight_projection_test.cpp
  sim/sampled_period_test.cpp
  sim/plausibility_test.cpp
  sim/tableau_conditions_test.cpp
  analysis/metrics_test.cpp
  analysis/step_metrics_test.cpp
  analysis/chattering_test.cpp
  analysis/stability_test.cpp
  analysis/lumped_uncertainty_test.cpp
  analysis/linearize_test.cpp
)
target_link_libraries(ehs_tests PRIVATE ehs::core GTest::gtest_main)
ehs_set_warnings(ehs_tests)
gtest_discover_tests(ehs_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The structure from the includes: ehs/core one-way layered, and free of I/O.
add_test(NAME structure.layers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/structure/layers_test.sh)

# Replaces the global operator new to count heap allocations, so it lives alone.
add_executable(ehs_alloc_tests sim/allocation_test.cpp)
target_link_libraries(ehs_alloc_tests PRIVATE ehs::core GTest::gtest_main)
ehs_set_warnings(ehs_alloc_tests)
gtest_discover_tests(ehs_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

if(TARGET ehs::io)
  add_executable(ehs_io_tests io/atomic_file_test.cpp io/output_dir_test.cpp io/csv_writer_test.cpp io/summary_test.cpp
                              io/scenario_file_test.cpp io/montecarlo_test.cpp io/mat_file_test.cpp
                              io/streaming_stats_test.cpp io/checkpoint_test.cpp io/registries_test.cpp
                              io/table_test.cpp)
  target_compile_definitions(ehs_io_tests PRIVATE EHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(ehs_io_tests PRIVATE ehs::io ehs::core GTest::gtest_main)
  target_link_libraries(ehs_io_tests PRIVATE nlohmann_json::nlohmann_json PkgConfig::MATIO)
  ehs_set_warnings(ehs_io_tests)
  gtest_discover_tests(ehs_io_tests DISCOVERY_TIMEOUT 60)

  # The program as a user runs it: exit codes, files written, files not written.
  add_test(NAME cli.run_and_errors
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:ehsctl>)
  set_tests_properties(cli.run_and_errors PROPERTIES TIMEOUT 300)

  # Scenario files: the shipped ones are valid; every malformed one is refused cleanly.
  add_test(NAME cli.scenario_files
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/scenario_test.sh $<TARGET_FILE:ehsctl>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.scenario_files PROPERTIES TIMEOUT 600)

  # reproduce, sweep and bounds: files, figures, the paper's numbers within 20 %, bad input.
  add_test(NAME cli.reproduce
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/reproduce_test.sh $<TARGET_FILE:ehsctl>)
  set_tests_properties(cli.reproduce PROPERTIES TIMEOUT 900)

  # The main command's lean build, beside this one (release only: it builds with the release
  # flags, and the sanitizers' phase would only build it again).
  if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
    add_test(NAME cli.lean_build
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/lean_build_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:ehsctl>)
    set_tests_properties(cli.lean_build PROPERTIES TIMEOUT 900)
  endif()

  # montecarlo: deterministic whatever the threads, rows and statistics, bad input.
  add_test(NAME cli.montecarlo
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/montecarlo_test.sh $<TARGET_FILE:ehsctl>)
  set_tests_properties(cli.montecarlo PROPERTIES TIMEOUT 600)

  # controllers and compare: every controller's series, the tables, the figures, bad input.
  add_test(NAME cli.compare
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/compare_test.sh $<TARGET_FILE:ehsctl> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.compare PROPERTIES TIMEOUT 600)

  # The project's output-contract checker lives in shared/ beside the clone, not in the
  # repository; where it is absent this test reports "Skipped" (exit 77), not a pass.
  set(EHS_CONTRACT_CHECKER "${PROJECT_SOURCE_DIR}/../shared/tools/check-contract"
      CACHE FILEPATH "The output-contract checker (check-contract)")
  add_test(NAME cli.output_contract
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/contract_test.sh $<TARGET_FILE:ehsctl>
                   ${EHS_CONTRACT_CHECKER})
  set_tests_properties(cli.output_contract PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()

if(TARGET ehs::io)
  # Inputs that once gave a wrong answer with exit 0 (faults, ranges, signals, output sets).
  add_test(NAME cli.rig_physics
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/rig_test.sh $<TARGET_FILE:ehsctl> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.rig_physics PROPERTIES TIMEOUT 300)
  # export-c and replay: what they write, and what they refuse.
  add_test(NAME cli.export_c COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/export_c_test.sh $<TARGET_FILE:ehsctl>)
  # Every law cross-built for the Cortex-M7 and M4F and run under QEMU against the host's
  # (embedded/); once, in the build without sanitizers: the chip's code is not instrumented.
  if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
    add_test(NAME embedded.chips
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/embedded/chip_test.sh $<TARGET_FILE:ehsctl> ${PROJECT_SOURCE_DIR})
    set_tests_properties(embedded.chips PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
  endif()
  add_test(NAME cli.never_silently_wrong
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/never_wrong_test.sh $<TARGET_FILE:ehsctl>)
  set_tests_properties(cli.never_silently_wrong PROPERTIES TIMEOUT 600)
  # sweep as a user runs it: grids, ranges, any controller, rows equal to run, refusals.
  add_test(NAME cli.sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_test.sh $<TARGET_FILE:ehsctl>
                                  ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.sweep PROPERTIES TIMEOUT 300)
endif()

if(TARGET ehs_c)
  # The C API through libehs.so (tests/c) and the FMUs through an importer of our own (tests/fmi).
  add_executable(ehs_capi_tests c/capi_test.cpp c/capi_sequence_test.cpp)
  target_link_libraries(ehs_capi_tests PRIVATE ehs::c ehs::io ehs::core GTest::gtest_main)
  ehs_set_warnings(ehs_capi_tests)
  gtest_discover_tests(ehs_capi_tests DISCOVERY_TIMEOUT 60)

  add_executable(ehs_capi_alloc_tests c/capi_alloc_test.cpp)
  target_link_libraries(ehs_capi_alloc_tests PRIVATE ehs::c GTest::gtest_main)
  ehs_set_warnings(ehs_capi_alloc_tests)
  gtest_discover_tests(ehs_capi_alloc_tests DISCOVERY_TIMEOUT 60)

  # The header alone, as strict C99: building this object is the test.
  add_library(ehs_header_c99 OBJECT c/header_c99.c)
  target_include_directories(ehs_header_c99 PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(ehs_header_c99 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(ehs_header_c99 PRIVATE -Wall -Wextra -pedantic -Werror)

  add_executable(ehs_fmi_tests fmi/fmu_test.cpp fmi/call_sequence_test.cpp fmi/importer.cpp)
  target_link_libraries(ehs_fmi_tests PRIVATE ehs::fmi ehs::io ehs::core PkgConfig::LIBZIP ${CMAKE_DL_LIBS}
                                              GTest::gtest_main)
  target_compile_definitions(ehs_fmi_tests PRIVATE EHS_FMU_DIR="${CMAKE_BINARY_DIR}/fmu"
                                                   EHS_FMU_CONTROLLER_BINARY="$<TARGET_FILE:ehs_fmu_controller>"
                                                   EHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(ehs_fmi_tests PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(ehs_fmi_tests ehs_fmus)
  ehs_set_warnings(ehs_fmi_tests)
  gtest_discover_tests(ehs_fmi_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

  add_test(NAME c.exports
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/c/exports_test.sh $<TARGET_FILE:ehs_c>
                   $<TARGET_FILE:ehs_fmu_controller> $<TARGET_FILE:ehs_fmu_plant> $<TARGET_FILE:ehs_fmu_reference>
                   ${EHS_FMU_STATIC_RUNTIME})
  add_test(NAME c.closed_loop_example
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/c/closed_loop_test.sh $<TARGET_FILE:ehs_closed_loop_c>
                   $<TARGET_FILE:ehsctl>)
  set_tests_properties(c.closed_loop_example PROPERTIES TIMEOUT 300)
endif()

if(TARGET ehs_c)
  add_test(NAME fmi.docs_tables
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fmi/docs_tables_test.sh $<TARGET_FILE:ehsctl> ${PROJECT_SOURCE_DIR})
endif()

# The installed package from another project (release only: a sanitized library needs a
# sanitized consumer).
if(TARGET ehs_c AND EHS_FMU_STATIC_RUNTIME AND EHS_INSTALL)
  add_test(NAME c.install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/c/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(c.install PROPERTIES TIMEOUT 300)
endif()

if(TARGET ehs_c)
  add_test(NAME fmi.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fmi/fmu_cli_test.sh $<TARGET_FILE:ehsctl> ${PROJECT_SOURCE_DIR})
endif()

# Monte Carlo across MPI ranks, when built with MPI and mpirun is there.
find_program(EHS_MPIRUN mpirun)
if(TARGET ehs::io AND EHS_MPI AND EHS_MPIRUN)
  add_test(NAME cli.mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_test.sh $<TARGET_FILE:ehsctl>)
  set_tests_properties(cli.mpi PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()

if(TARGET ehs::tune)
  # Tuning (ehs/tune): expressions by hand, the gain space's maps and refusals, the search
  # against a brute-force grid, and its determinism across thread counts.
  add_executable(ehs_tune_tests tune/tune_test.cpp tune/metric_registry_test.cpp tune/benchmark_test.cpp)
  target_link_libraries(ehs_tune_tests PRIVATE ehs::tune ehs::freq ehs::core GTest::gtest_main)
  ehs_set_warnings(ehs_tune_tests)
  gtest_discover_tests(ehs_tune_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

  # tune as a user runs it: every malformed request refused with exit 2 and nothing written;
  # a small tuning end to end, the same on one and two threads, its tuned.toml run.
  add_test(NAME cli.tune COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/tune_test.sh $<TARGET_FILE:ehsctl>)
  set_tests_properties(cli.tune PROPERTIES TIMEOUT 600)
  # benchmark as a user runs it: refusals, a small suite read against montecarlo runs of its
  # tuned scenarios, one and two threads, a kill and a resume.
  add_test(NAME cli.benchmark
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/benchmark_test.sh $<TARGET_FILE:ehsctl> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.benchmark PROPERTIES TIMEOUT 600)
endif()

if(TARGET ehs::fit)
  # Identification (ehs/fit): recovery from synthetic logs, the Jacobian, the covariance,
  # and the log reader's refusals.
  add_executable(ehs_fit_tests fit/identify_test.cpp fit/measured_log_test.cpp fit/excitation_test.cpp
                              fit/parameter_tags_test.cpp fit/plant_component_jet_test.cpp
                              fit/identify_request_test.cpp fit/validation_test.cpp fit/rig_identify_test.cpp
                              fit/log_effects_test.cpp fit/model_selection_test.cpp)
  target_link_libraries(ehs_fit_tests PRIVATE ehs::fit ehs::core Ceres::ceres GTest::gtest_main)
  ehs_set_warnings(ehs_fit_tests)
  ehs_jet_sanitizer_options(ehs_fit_tests)
  # The Monte Carlo of fits takes some 3 s in release and two minutes under ASan + UBSan.
  gtest_discover_tests(ehs_fit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

  # identify and excite as a user runs them: every malformed log refused with its line and
  # column and nothing written; excite -> identify -> check end to end.
  add_test(NAME cli.identify
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/identify_test.sh $<TARGET_FILE:ehsctl>)
  set_tests_properties(cli.identify PROPERTIES TIMEOUT 600)
endif()

if(TARGET ehs::freq)
  # ehs::freq (Eigen, FFTW): poles and Bode of known models, Welch on an exact filter, and frf's
  # estimate of the small chirp against linearize's model.
  add_executable(ehs_freq_tests analysis/frequency_test.cpp analysis/margins_test.cpp)
  target_link_libraries(ehs_freq_tests PRIVATE ehs::freq ehs::io ehs::core GTest::gtest_main)
  target_compile_definitions(ehs_freq_tests PRIVATE EHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  ehs_set_warnings(ehs_freq_tests)
  gtest_discover_tests(ehs_freq_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

  # linearize and frf as a user runs them: files, numbers, refusals with exit 2 and nothing written.
  add_test(NAME cli.analysis COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/analysis_test.sh $<TARGET_FILE:ehsctl>
                                     ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.analysis PROPERTIES TIMEOUT 300)
endif()

if(TARGET ehs::fit AND TARGET ehs::freq)
  # The second round, on the commands that face a rig: excite, identify, frf, linearize,
  # figures and output directories; each case right or refused, a refusal writing nothing.
  add_test(NAME cli.never_silently_wrong_rig
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/never_wrong_rig_test.sh $<TARGET_FILE:ehsctl>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.never_silently_wrong_rig PROPERTIES TIMEOUT 600)
endif()

if(TARGET ehs::io)
  # Every ehsctl command that README.md and docs/*.md show, run as shown, each page in a
  # scratch directory (tests/docs/doc_commands_test.py). A sanitizer build reports it skipped
  # (exit 77): the pages run the paper's study, a tuning and Monte Carlo batches, some 2-3
  # minutes in release. A Debug build has it disabled for the same reason.
  add_test(NAME docs.commands COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/doc_commands_test.py $<TARGET_FILE:ehsctl> ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.commands PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  if(CMAKE_BUILD_TYPE STREQUAL "Debug")
    set_tests_properties(docs.commands PROPERTIES DISABLED TRUE)
  endif()
endif()
