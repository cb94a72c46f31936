find_package(GTest REQUIRED)
include(GoogleTest)

# mpc_core_test(NAME LABEL TIMEOUT SOURCES...): LABEL is unit (fast, no closed loop), flight
# (closed-loop flights) or cli (the mpc-sim executable); TIMEOUT is each test's limit in seconds.
function(mpc_core_test name label timeout)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mpc_core GTest::gtest_main mpc_warnings)
  target_compile_definitions(${name} PRIVATE
    MPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MPC_TEST_FIXTURES="${PROJECT_SOURCE_DIR}/tests/core/fixtures")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label} TIMEOUT ${timeout})
endfunction()

add_subdirectory(core)
if(MPC_BUILD_GUI)
  add_subdirectory(ui)
endif()
