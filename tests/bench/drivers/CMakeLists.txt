# Benchmarks of the head's drivers (not run by ctest except a one-iteration smoke run):
#   build/<preset>/tests/bin/tg_bench_drivers
find_package(benchmark REQUIRED)
add_executable(tg_bench_drivers bench_drivers.cpp)
set_target_properties(tg_bench_drivers PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/bin")
target_compile_definitions(tg_bench_drivers PRIVATE TG_SHARED_DATA="${TG_SHARED_DATA}")
target_link_libraries(tg_bench_drivers PRIVATE tg_head_core tg_ouster tg_livox tg_pcap tg_camera benchmark::benchmark tg_build_flags)
add_test(NAME bench_drivers_smoke COMMAND tg_bench_drivers --benchmark_min_time=0.001 --benchmark_filter=Livox)
set_tests_properties(bench_drivers_smoke PROPERTIES LABELS "bench" TIMEOUT 120)
