# The core, as rooms with walls (core/README.md): each room a static library that links only the
# rooms below it. plant and control are plain C++ (Eigen, NLopt); only io and sim see Qt, for files.
#   plant   <- control <- io <- sim
function(mpc_core_room name)
  cmake_parse_arguments(ROOM "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  list(TRANSFORM ROOM_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/${name}/)
  add_library(mpc_${name} STATIC ${ROOM_SOURCES})
  target_include_directories(mpc_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(mpc_${name} PUBLIC ${ROOM_PUBLIC} PRIVATE ${ROOM_PRIVATE} mpc_warnings)
  set_property(GLOBAL APPEND PROPERTY MPC_CORE_SOURCES ${ROOM_SOURCES})
endfunction()

mpc_core_room(plant
  SOURCES so3.cpp random.cpp vehicle.cpp dryden.cpp environment.cpp obstacle.cpp imu.cpp estimator.cpp shapes.cpp
  PUBLIC Eigen3::Eigen)
mpc_core_room(control
  SOURCES controller_params.cpp reference.cpp nlopt_support.cpp position_mpc.cpp position_mpc_model.cpp
          position_mpc_problem.cpp position_mpc_lag.cpp position_mpc_slew.cpp position_mpc_recovery.cpp position_mpc_world.cpp position_sqp.cpp attitude_mpc.cpp attitude_gauss_newton.cpp
          attitude_lag.cpp
  PUBLIC mpc_plant PRIVATE NLopt::nlopt)
mpc_core_room(io
  SOURCES scenario.cpp geodesy.cpp settings.cpp settings_estimation.cpp json_messages.cpp scenario_io.cpp scenario_layout.cpp
          scenario_layout_world.cpp scenario_settings.cpp scenario_edit.cpp output_file.cpp mission_parse.cpp mission_import.cpp
          mission_export.cpp comparison_io.cpp avoidance_check.cpp obstacles_geojson.cpp
  PUBLIC mpc_control Qt6::Core PRIVATE PkgConfig::GeographicLib)
mpc_core_room(sim
  SOURCES simulation.cpp run_summary.cpp run_batch.cpp monte_carlo.cpp sweep.cpp run_csv.cpp study_stream.cpp
          study_merge.cpp
  PUBLIC mpc_io PRIVATE Qt6::Core)

# Everything, for the executables and the tests.
add_library(mpc_core INTERFACE)
target_link_libraries(mpc_core INTERFACE mpc_sim)
