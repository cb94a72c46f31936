# Google Benchmark suite of the two MPCs (not part of ctest): `cmake --preset bench &&
# cmake --build --preset bench`, then build-bench/bench/mpc-bench, or scripts/run-bench.sh.
find_package(benchmark REQUIRED)

add_executable(mpc-bench
  bench_main.cpp
  estimation.cpp
  recording.cpp
  world_shapes.cpp
)
target_compile_definitions(mpc-bench PRIVATE MPC_BENCH_SCENARIOS="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
target_link_libraries(mpc-bench PRIVATE mpc_core benchmark::benchmark mpc_warnings)
