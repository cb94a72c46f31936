find_package(GTest REQUIRED)
include(GoogleTest)

# mpc_core_test(NAME LABEL TIMEOUT SOURCES...): LABEL is unit (fast, no closed loop), flight
# (closed-loop flights) or cli (the mpc-sim executable); TIMEOUT is each test's limit in seconds.
# Sanitized builds run 5-10x slower: their presets scale every test's limit (MPC_TEST_TIMEOUT_SCALE).
set(MPC_TEST_TIMEOUT_SCALE 1 CACHE STRING "Factor on every core test's time limit (sanitizer presets raise it)")
function(mpc_core_test name label timeout)
  math(EXPR timeout "${timeout} * ${MPC_TEST_TIMEOUT_SCALE}")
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
