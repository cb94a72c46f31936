# GUI tests: QtTest executables driving the real MainWindow (OSG inside QOpenGLWidget) under
# Xvfb. The offscreen platform cannot host a QOpenGLWidget, hence xvfb-run and xcb.
find_package(Qt6 REQUIRED COMPONENTS Test)
find_program(XVFB_RUN xvfb-run REQUIRED)

add_library(mpc_ui_test_support STATIC ui_test_support.hpp ui_test_support.cpp)
target_link_libraries(mpc_ui_test_support PUBLIC mpc_ui Qt6::Test PRIVATE mpc_warnings)
target_compile_definitions(mpc_ui_test_support PUBLIC MPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# mpc_ui_test(<name> <source> [SCALE <factor>]): registers ui_<name> (and ui_<name>_hidpi when a
# scale factor is given, to check picking and viewport in device pixels).
function(mpc_ui_test name source)
  cmake_parse_arguments(ARG "" "SCALE" "" ${ARGN})
  add_executable(${name} ${source})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE mpc_ui_test_support mpc_warnings)
  add_test(NAME ui_${name} COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:${name}>)
  set_tests_properties(ui_${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb" LABELS gui TIMEOUT 240)
  if(ARG_SCALE)
    add_test(NAME ui_${name}_hidpi COMMAND ${XVFB_RUN} -a -s "-screen 0 3200x2000x24" $<TARGET_FILE:${name}>)
    set_tests_properties(ui_${name}_hidpi PROPERTIES
      ENVIRONMENT "QT_QPA_PLATFORM=xcb;QT_SCALE_FACTOR=${ARG_SCALE}" LABELS gui TIMEOUT 240)
  endif()
endfunction()

mpc_ui_test(test_main_window test_main_window.cpp)
mpc_ui_test(test_editing test_editing.cpp SCALE 2)
mpc_ui_test(test_sim_worker test_sim_worker.cpp)
mpc_ui_test(test_worker_stress test_worker_stress.cpp)
mpc_ui_test(test_files test_files.cpp)
mpc_ui_test(test_undo test_undo.cpp)
mpc_ui_test(test_plots test_plots.cpp)
mpc_ui_test(test_compare test_compare.cpp)
mpc_ui_test(test_replay test_replay.cpp)
mpc_ui_test(test_unsaved_work test_unsaved_work.cpp)
mpc_ui_test(test_refusals test_refusals.cpp)
mpc_ui_test(test_random_input test_random_input.cpp)
mpc_ui_test(test_missions test_missions.cpp)
mpc_ui_test(test_side_panel test_side_panel.cpp)
mpc_ui_test(test_operator test_operator.cpp)
mpc_ui_test(test_obstacle_layer test_obstacle_layer.cpp)
mpc_ui_test(test_motion test_motion.cpp)
mpc_ui_test(test_monte_carlo test_monte_carlo.cpp)
mpc_ui_test(test_mission_table test_mission_table.cpp)
mpc_ui_test(test_sweep test_sweep.cpp)

# Window-free tests: no GL, Qt's offscreen platform, no Xvfb.
function(mpc_ui_offscreen_test name source)
  add_executable(${name} ${source})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE mpc_ui Qt6::Test mpc_warnings)
  add_test(NAME ui_${name} COMMAND $<TARGET_FILE:${name}>)
  set_tests_properties(ui_${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" LABELS gui TIMEOUT 60)
endfunction()
mpc_ui_offscreen_test(test_document test_document.cpp)
mpc_ui_offscreen_test(test_status_text test_status_text.cpp)
mpc_ui_offscreen_test(test_worker_parts test_worker_parts.cpp)
# The frame rate is a measurement, not a pass/fail test (timings vary with the machine's load): it
# is built here and run by hand; figures in docs/measurements.md.
add_executable(measure_frame_rate test_frame_rate.cpp)
set_target_properties(measure_frame_rate PROPERTIES AUTOMOC ON)
target_link_libraries(measure_frame_rate PRIVATE mpc_ui_test_support mpc_warnings)
# The file life-cycle against outside changes, without GL (offscreen), with the shared helpers.
add_executable(test_file_lifecycle test_file_lifecycle.cpp)
set_target_properties(test_file_lifecycle PROPERTIES AUTOMOC ON)
target_link_libraries(test_file_lifecycle PRIVATE mpc_ui_test_support mpc_warnings)
add_test(NAME ui_test_file_lifecycle COMMAND $<TARGET_FILE:test_file_lifecycle>)
set_tests_properties(ui_test_file_lifecycle PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" LABELS gui TIMEOUT 240)
