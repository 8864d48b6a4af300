# Ground truth of simulated runs (tg-sim-truth) and the scorer (tg-eval).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(tg_eval_core STATIC truth.cpp truth_file.cpp scorer.cpp report.cpp run_log.cpp)
target_include_directories(tg_eval_core PUBLIC "${CMAKE_SOURCE_DIR}")
target_include_directories(tg_eval_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tg_eval_core PUBLIC tg_sim tg_host_core tg_common tg_lcm_types nlohmann_json::nlohmann_json
  PRIVATE ${OpenCV_LIBS} tg_build_flags)

add_executable(tg-sim-truth truth_main.cpp)
target_link_libraries(tg-sim-truth PRIVATE tg_eval_core CLI11::CLI11 tg_build_flags)

add_executable(tg-eval eval_main.cpp)
target_link_libraries(tg-eval PRIVATE tg_eval_core CLI11::CLI11 tg_build_flags)
