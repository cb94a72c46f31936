# Tests mirror the core's rooms: plant/, control/, io/, sim/ and app/ (the mpc-sim executable).
mpc_core_test(test_plant unit 60 plant/test_so3.cpp plant/test_vehicle.cpp plant/test_obstacle.cpp plant/test_estimator.cpp plant/test_shapes.cpp)
mpc_core_test(test_reference unit 60 control/test_reference.cpp)
mpc_core_test(test_position_mpc unit 120 control/test_position_mpc.cpp)
mpc_core_test(test_attitude_mpc unit 120 control/test_attitude_mpc.cpp)
mpc_core_test(test_scenario_io unit 60 io/test_scenario_io.cpp io/test_scenario_edit.cpp io/test_settings.cpp io/test_comparison_io.cpp io/test_golden_files.cpp)
mpc_core_test(test_run_csv unit 60 sim/test_run_csv.cpp sim/test_study_stream.cpp)
mpc_core_test(test_output_file unit 60 io/test_output_file.cpp)
mpc_core_test(test_sweep_grid unit 60 sim/test_sweep.cpp)
mpc_core_test(test_geodesy unit 60 io/test_geodesy.cpp)
mpc_core_test(test_paper flight 240 sim/test_paper.cpp sim/test_run_batch.cpp)
mpc_core_test(test_hard_situations flight 240 sim/test_hard_situations.cpp)
mpc_core_test(test_random_settings flight 240 sim/test_random_settings.cpp)
mpc_core_test(test_flight flight 240 sim/test_flight.cpp sim/test_continuous_path.cpp)
mpc_core_test(test_world_shapes flight 240 sim/test_world_shapes.cpp)
mpc_core_test(test_uncertain_world flight 240 sim/test_uncertain_world.cpp)
mpc_core_test(test_apply_scenario flight 240 sim/test_apply_scenario.cpp)
mpc_core_test(test_estimation flight 120 sim/test_estimation.cpp)
mpc_core_test(test_estimation_targets flight 120 sim/test_estimation_targets.cpp)
mpc_core_test(test_fuzz_regressions unit 120 io/test_fuzz_regressions.cpp)
mpc_core_test(test_mission flight 240 io/test_mission.cpp)
mpc_core_test(test_map_obstacles flight 240 io/test_map_obstacles.cpp)
target_link_libraries(test_mission PRIVATE PkgConfig::GeographicLib)
mpc_core_test(test_cli cli 240 app/test_cli.cpp app/test_cli_faults.cpp)
add_dependencies(test_cli mpc-sim)
target_compile_definitions(test_cli PRIVATE MPC_SIM_EXE="$<TARGET_FILE:mpc-sim>")

# The core again, built with Eigen's run-time allocation check (and assertions on), so that any
# heap allocation inside a solver callback aborts the test (core/control/nlopt_support.hpp).
get_property(core_sources GLOBAL PROPERTY MPC_CORE_SOURCES)
add_library(mpc_core_no_malloc STATIC ${core_sources})
target_include_directories(mpc_core_no_malloc PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(mpc_core_no_malloc PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(mpc_core_no_malloc PUBLIC -UNDEBUG)
target_link_libraries(mpc_core_no_malloc PUBLIC Eigen3::Eigen Qt6::Core PRIVATE NLopt::nlopt PkgConfig::GeographicLib mpc_warnings)
add_executable(test_no_allocation control/test_no_allocation.cpp)
target_link_libraries(test_no_allocation PRIVATE mpc_core_no_malloc GTest::gtest_main mpc_warnings)
math(EXPR no_allocation_timeout "240 * ${MPC_TEST_TIMEOUT_SCALE}")
gtest_discover_tests(test_no_allocation DISCOVERY_TIMEOUT 60 PROPERTIES LABELS flight TIMEOUT ${no_allocation_timeout})

# scripts/monte-carlo-parallel.sh, run locally on a windy scenario with GNU parallel.
add_test(NAME monte_carlo_parallel_script
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/scripts/test-monte-carlo-parallel.sh $<TARGET_FILE:mpc-sim>
                 ${PROJECT_SOURCE_DIR}/tests/core/fixtures/windy-paper.json)
set_tests_properties(monte_carlo_parallel_script PROPERTIES LABELS cli TIMEOUT 240)

# bench/to_markdown.py writes its generated tables to their own file, never over bench/RESULTS.md.
add_test(NAME bench_markdown_script COMMAND bash ${PROJECT_SOURCE_DIR}/tests/scripts/test-bench-markdown.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_markdown_script PROPERTIES LABELS unit TIMEOUT 60)

# scripts/monte-carlo-slurm.sh on a real Slurm (docs/files-and-faults.md); skipped without one.
add_test(NAME monte_carlo_slurm_script
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/scripts/test-monte-carlo-slurm.sh $<TARGET_FILE:mpc-sim>
                 ${PROJECT_SOURCE_DIR}/tests/core/fixtures/windy-paper.json)
set_tests_properties(monte_carlo_slurm_script PROPERTIES LABELS cli TIMEOUT 600 SKIP_RETURN_CODE 77)
