# The Qt6 + OpenSceneGraph planner GUI, as a library so that the app and the GUI tests share it.
add_library(mpc_ui STATIC
  display_frame.hpp
  display_frame.cpp
  main_window.hpp
  main_window.cpp
  icons.hpp
  icons.cpp
  model/scenario_document.hpp
  model/scenario_document.cpp
  model/autosave.hpp
  model/autosave.cpp
  model/obstacle_limits.hpp
  files/file_dialogs.hpp
  files/file_dialogs.cpp
  model/document_files.hpp
  model/undo_key_filter.hpp
  model/undo_key_filter.cpp
  model/document_files.cpp
  export/exports.hpp
  export/exports.cpp
  replay/replay_controller.hpp
  replay/replay_controller.cpp
  status/status_text.hpp
  status/status_text.cpp
  status/status_labels.hpp
  status/status_labels.cpp
  sim/simulation_worker.hpp
  sim/simulation_worker.cpp
  sim/pacer.hpp
  sim/pacer.cpp
  sim/worker_run.hpp
  sim/worker_run.cpp
  sim/record_feed.hpp
  sim/record_feed.cpp
  view/scene_content.hpp
  view/scene_content.cpp
  view/scene_grid.cpp
  view/scene_style.hpp
  view/scene_style.cpp
  view/obstacle_layer.hpp
  view/obstacle_layer.cpp
  view/obstacle_chunk.hpp
  view/obstacle_chunk.cpp
  view/envelope_layer.hpp
  view/envelope_layer.cpp
  view/motion_layer.hpp
  view/motion_layer.cpp
  view/scene_view.hpp
  view/scene_view.cpp
  view/scene_view_picking.cpp
  view/edit_mode.hpp
  view/edit_mode.cpp
  view/reference_edit_mode.hpp
  view/reference_edit_mode.cpp
  view/place_obstacle_mode.hpp
  view/place_obstacle_mode.cpp
  view/select_move_mode.hpp
  view/select_move_mode.cpp
  view/placement_controls.hpp
  view/placement_controls.cpp
  panels/gust_editor.hpp
  panels/gust_editor.cpp
  panels/param_row.hpp
  panels/param_row.cpp
  panels/range_spin_box.hpp
  panels/range_spin_box.cpp
  panels/side_panel.hpp
  panels/side_panel.cpp
  panels/setting_field.hpp
  panels/setting_field.cpp
  panels/wheel_guard.hpp
  panels/wheel_guard.cpp
  plots/plots_panel.hpp
  plots/plots_panel.cpp
  compare/run_library.hpp
  compare/run_library.cpp
  compare/batch_runner.hpp
  compare/batch_runner.cpp
  compare/batch_controls.hpp
  compare/batch_controls.cpp
  compare/compare_panel.hpp
  compare/compare_panel.cpp
  compare/compare_controller.hpp
  compare/compare_controller.cpp
  compare/monte_carlo_dialog.hpp
  compare/monte_carlo_dialog.cpp
  compare/sweep_dialog.hpp
  compare/sweep_dialog.cpp
  mission/mission_actions.hpp
  mission/mission_actions.cpp
  mission/mission_controls.hpp
  mission/mission_controls.cpp
  view/timeline_bar.hpp
  view/timeline_bar.cpp
  status/mission_status.hpp
  status/mission_status.cpp
  help/about.hpp
  help/about.cpp
  table/mission_table_model.hpp
  table/mission_table_model.cpp
  table/mission_table.hpp
  table/mission_table.cpp
)
set_target_properties(mpc_ui PROPERTIES AUTOMOC ON)
# Help > About: the project's version and the manual's place.
set_source_files_properties(help/about.cpp PROPERTIES COMPILE_DEFINITIONS
  "MPC_VERSION=\"${PROJECT_VERSION}\";MPC_README_PATH=\"${PROJECT_SOURCE_DIR}/README.md\"")
target_include_directories(mpc_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# OSG's headers are not -Wshadow/-Wpedantic clean: SYSTEM keeps their warnings out of ours.
target_include_directories(mpc_ui SYSTEM PUBLIC ${OPENSCENEGRAPH_INCLUDE_DIRS})
find_package(Threads REQUIRED)
target_link_libraries(mpc_ui
  PUBLIC mpc_core Qt6::Widgets Qt6::OpenGLWidgets Qt6::OpenGL Qt6::Charts Qt6::Svg ${OPENSCENEGRAPH_LIBRARIES} Threads::Threads
  PRIVATE mpc_warnings)
