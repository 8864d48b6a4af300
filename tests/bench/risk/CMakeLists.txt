# Risk-detection benchmark (issue 5): envelope + filter + clustering + features vs PCL's
# EuclideanClusterExtraction + MomentOfInertiaEstimation. `tg-bench-risk` is the one command; it is not
# part of ctest (a bounded smoke run is: tg_bench_risk_smoke). `tg-risk-study` runs a scenario in
# process (sim LiDARs -> pipeline -> arm model) and scores it like tg-eval: tuning and the
# first-warning distance study.
add_executable(tg-risk-study risk_study.cpp)
target_compile_definitions(tg-risk-study PRIVATE TG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(tg-risk-study PRIVATE tg_eval_core tg_head_core tg_arm_sim_core tg_host_core
  tg_test_support nlohmann_json::nlohmann_json CLI11::CLI11 tg_build_flags)
# Two short tunnels from fixed seeds that no scenario file describes (unseen_sweep.sh: the sweep of
# any number of them): every intrusion warned, every required detection made, no false alarm, the
# margin kept but at anchor sections.
add_test(NAME tg_unseen_sweep_smoke COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/unseen_sweep.sh" "${CMAKE_BINARY_DIR}" 2 1 120)
set_tests_properties(tg_unseen_sweep_smoke PROPERTIES LABELS "bench;smoke" TIMEOUT 300)
# Drawn world 308 (197 m at 5 km/h, a catenary frame every 40 m, anchor sections): a frame 11 mm into
# the plain contour was hit (-78 mm) when the decision's memory took the frame's last, partial view
# 3 m ahead for all of it (host/decision/decision.cpp, remember()).
add_test(NAME tg_unseen_world_308 COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/unseen_sweep.sh" "${CMAKE_BINARY_DIR}" 1 308)
set_tests_properties(tg_unseen_world_308 PROPERTIES LABELS "bench;smoke" TIMEOUT 600)

find_package(PCL 1.10 QUIET COMPONENTS common search segmentation features)
if(NOT PCL_FOUND)
  message(STATUS "PCL not found: the risk benchmark is not built")
  return()
endif()

# PCL stays in this one translation unit.
add_library(tg_bench_pcl_cluster STATIC pcl_baseline.cpp)
target_include_directories(tg_bench_pcl_cluster PUBLIC "${CMAKE_SOURCE_DIR}" PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(tg_bench_pcl_cluster PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(tg_bench_pcl_cluster PUBLIC Eigen3::Eigen PRIVATE ${PCL_LIBRARIES})

add_executable(tg-bench-risk bench_risk.cpp)
target_link_libraries(tg-bench-risk PRIVATE tg_bench_pcl_cluster tg_risk_synthetic tg_host_core
  nlohmann_json::nlohmann_json CLI11::CLI11 tg_build_flags)

add_test(NAME tg_bench_risk_smoke COMMAND tg-bench-risk --smoke)
set_tests_properties(tg_bench_risk_smoke PROPERTIES LABELS "bench;smoke" TIMEOUT 120)
