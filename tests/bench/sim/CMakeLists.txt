# Simulator speed: points/s per core of the LiDAR model over the full rig's heads, camera render
# time, and the scan pattern's coverage over integration time. Not run by ctest.
add_executable(tg-bench-sim sim_bench.cpp)
target_link_libraries(tg-bench-sim PRIVATE tg_head_core tg_sim CLI11::CLI11 tg_build_flags)
target_compile_definitions(tg-bench-sim PRIVATE TG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
