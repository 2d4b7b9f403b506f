# Google Benchmark programs (docs/benchmarks.md). Figures are meaningful only in a Release
# build; scripts/bench-controller.sh builds one in a private directory and runs it.
# Not a test: nothing here is registered with ctest.
find_package(benchmark REQUIRED)

add_executable(bench_controller bench_controller.cpp bench_effective.cpp)
target_link_libraries(bench_controller PRIVATE dfcov_controller benchmark::benchmark)
dfcov_warnings(bench_controller)

# The whole in-process simulator on one scenario (scripts/bench-baseline.sh runs it next to the
# numpy baseline, benchmarks/baseline/effective_numpy.py). Needs the host simulator.
if(TARGET dfcov_sim)
  add_executable(bench_in_process bench_in_process.cpp)
  target_link_libraries(bench_in_process PRIVATE dfcov_sim)
  dfcov_warnings(bench_in_process)
endif()

# Motor path on vcan: needs SocketCAN (scripts/bench-can-latency.sh runs it where it works).
if(TARGET dfcov_socketcan AND TARGET dfdrives)
  add_executable(bench_can_latency bench_can_latency.cpp)
  target_link_libraries(bench_can_latency PRIVATE dfcov_socketcan dfcov_runtime)
  target_include_directories(bench_can_latency PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  dfcov_warnings(bench_can_latency)
endif()
