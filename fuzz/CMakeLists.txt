# libFuzzer targets (clang only; preset `fuzz`, run by scripts/run-sanitizers.sh). The core is
# compiled with -fsanitize=fuzzer-no-link,address,undefined by the preset; each target links the
# libFuzzer driver. Inputs that crashed once are kept in tests/core/fixtures/fuzz/ and replayed by
# tests/core/io/test_fuzz_regressions.cpp in every normal build.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MPC_BUILD_FUZZ needs clang (libFuzzer): use the `fuzz` preset")
endif()

function(mpc_fuzz_target name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE mpc_core mpc_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

mpc_fuzz_target(fuzz_parse_scenario fuzz_parse_scenario.cpp)
mpc_fuzz_target(fuzz_set_number fuzz_set_number.cpp)
mpc_fuzz_target(fuzz_parse_mission fuzz_parse_mission.cpp)
