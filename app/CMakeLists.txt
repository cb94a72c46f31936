add_executable(mpc-sim mpc_sim.cpp mpc_sim_study.cpp)
target_link_libraries(mpc-sim PRIVATE mpc_core Qt6::Core mpc_warnings)
if(MPC_BUILD_GUI)
  add_executable(mpc-planner mpc_planner.cpp)
  target_link_libraries(mpc-planner PRIVATE mpc_ui mpc_warnings)
  # The default scenario is read from the source tree when it is there (see mpc_planner.cpp).
  target_compile_definitions(mpc-planner PRIVATE MPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
