mpc_core_test(test_model test_so3.cpp test_vehicle.cpp test_reference.cpp)
mpc_core_test(test_position_mpc test_position_mpc.cpp)
mpc_core_test(test_attitude_mpc test_attitude_mpc.cpp)
mpc_core_test(test_scenario_io test_scenario_io.cpp test_run_csv.cpp test_scenario_edit.cpp test_settings.cpp test_comparison_io.cpp)
mpc_core_test(test_paper test_paper.cpp test_run_batch.cpp)
mpc_core_test(test_hard_situations test_hard_situations.cpp)
mpc_core_test(test_flight test_flight.cpp)
mpc_core_test(test_uncertain_world test_uncertain_world.cpp)
mpc_core_test(test_apply_scenario test_apply_scenario.cpp)
mpc_core_test(test_fuzz_regressions test_fuzz_regressions.cpp)
mpc_core_test(test_mission test_mission.cpp)
target_link_libraries(test_mission PRIVATE PkgConfig::GeographicLib)
mpc_core_test(test_cli test_cli.cpp)
add_dependencies(test_cli mpc-sim)
target_compile_definitions(test_cli PRIVATE MPC_SIM_EXE="$<TARGET_FILE:mpc-sim>")

# The core again, built with Eigen's run-time allocation check (and assertions on), so that any
# heap allocation inside a solver callback aborts the test (core/nlopt_support.hpp).
get_target_property(core_sources mpc_core SOURCES)
list(TRANSFORM core_sources PREPEND ${PROJECT_SOURCE_DIR}/core/)
add_library(mpc_core_no_malloc STATIC ${core_sources})
target_include_directories(mpc_core_no_malloc PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(mpc_core_no_malloc PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(mpc_core_no_malloc PUBLIC -UNDEBUG)
target_link_libraries(mpc_core_no_malloc PUBLIC Eigen3::Eigen Qt6::Core PRIVATE NLopt::nlopt PkgConfig::GeographicLib mpc_warnings)
add_executable(test_no_allocation test_no_allocation.cpp)
target_link_libraries(test_no_allocation PRIVATE mpc_core_no_malloc GTest::gtest_main mpc_warnings)
gtest_discover_tests(test_no_allocation DISCOVERY_TIMEOUT 60)

# scripts/monte-carlo-parallel.sh, run locally on a windy scenario with GNU parallel.
add_test(NAME monte_carlo_parallel_script
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/scripts/test-monte-carlo-parallel.sh $<TARGET_FILE:mpc-sim>
                 ${PROJECT_SOURCE_DIR}/tests/core/fixtures/windy-paper.json)
