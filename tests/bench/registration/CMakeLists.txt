# Registration benchmark (issue 4): this project's ego-motion vs pcl::NormalDistributionsTransform in
# C++, small_gicp and KISS-ICP from their PyPI packages (peers.py). run.sh runs everything and prints
# the table; it is not part of ctest (a bounded smoke run is: tg_bench_registration_smoke).
find_package(PCL 1.10 QUIET COMPONENTS common registration)
if(NOT PCL_FOUND)
  message(STATUS "PCL not found: the registration benchmark is not built")
  return()
endif()

# PCL stays in this one translation unit.
add_library(tg_bench_pcl_ndt STATIC pcl_ndt.cpp)
target_include_directories(tg_bench_pcl_ndt PUBLIC "${CMAKE_SOURCE_DIR}" PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(tg_bench_pcl_ndt PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(tg_bench_pcl_ndt PUBLIC Eigen3::Eigen PRIVATE ${PCL_LIBRARIES})

add_executable(tg-bench-registration bench_registration.cpp)
target_compile_definitions(tg-bench-registration PRIVATE TG_SHARED_DATA="${TG_SHARED_DATA}")
target_link_libraries(tg-bench-registration PRIVATE tg_bench_pcl_ndt tg_ego_sim tg_host_core tg_cloud_io tg_ouster tg_pcap
  nlohmann_json::nlohmann_json CLI11::CLI11 tg_build_flags)

add_test(NAME tg_bench_registration_smoke COMMAND tg-bench-registration --smoke --out "${CMAKE_BINARY_DIR}/bench/registration-smoke")
set_tests_properties(tg_bench_registration_smoke PROPERTIES LABELS "bench;smoke" TIMEOUT 120)
