# The physics and control core: Eigen, NLopt, GeographicLib and Qt6::Core (JSON, atomic files) only.
add_library(mpc_core STATIC
  so3.cpp
  vehicle.cpp
  random.cpp
  dryden.cpp
  environment.cpp
  reference.cpp
  obstacle.cpp
  controller_params.cpp
  nlopt_support.cpp
  scenario.cpp
  settings.cpp
  json_messages.cpp
  scenario_io.cpp
  scenario_layout.cpp
  scenario_layout_world.cpp
  scenario_edit.cpp
  comparison_io.cpp
  run_csv.cpp
  output_file.cpp
  position_mpc.cpp
  position_mpc_model.cpp
  position_mpc_problem.cpp
  position_sqp.cpp
  attitude_mpc.cpp
  attitude_gauss_newton.cpp
  simulation.cpp
  run_summary.cpp
  run_batch.cpp
  monte_carlo.cpp
  sweep.cpp
  geodesy.cpp
  mission_parse.cpp
  mission_import.cpp
  mission_export.cpp
)
target_include_directories(mpc_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mpc_core PUBLIC Eigen3::Eigen Qt6::Core PRIVATE NLopt::nlopt PkgConfig::GeographicLib mpc_warnings)
