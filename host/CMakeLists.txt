# Host side: one library per pipeline stage (pure cores), the pipeline, the Modbus link, and the
# processes tg-host and tg-arm-sim around them.
add_library(tg_host_core STATIC
  ingest/frame_assembler.cpp
  ingest/instant_queue.cpp
  ingest/odometry_buffer.cpp
  roi/roi_filter.cpp
  ego_motion/gaussian_voxel_map.cpp
  ego_motion/downsample.cpp
  ego_motion/degeneracy.cpp
  ego_motion/registration.cpp
  ego_motion/local_map.cpp
  ego_motion/deskew.cpp
  ego_motion/ego_motion.cpp
  ego_motion/ego_motion_config.cpp
  ego_motion/ego_motion_message.cpp
  densify/dense_window.cpp
  envelope/contour.cpp
  envelope/arm_envelope.cpp
  envelope/sweep.cpp
  cluster/spatial_filter.cpp
  cluster/euclidean_cluster.cpp
  features/obb.cpp
  features/describe.cpp
  tracking/tracker.cpp
  decision/decision.cpp
  decision/decision_log.cpp
  pipeline/detect.cpp
  pipeline/pipeline.cpp
  safety/failsafe_monitor.cpp
  output/messages.cpp
  output/modbus_config.cpp
  app/host_config.cpp)
target_include_directories(tg_host_core PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_host_core PUBLIC tg_common tg_proto tg_lcm_types Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json Qhull::qhull_r tg_build_flags)

add_library(tg_modbus_link STATIC output/modbus_link.cpp)
target_link_libraries(tg_modbus_link PUBLIC tg_proto PRIVATE tg_common PkgConfig::MODBUS tg_build_flags)

add_executable(tg-host app/main.cpp)
target_link_libraries(tg-host PRIVATE tg_host_core tg_modbus_link CLI11::CLI11 nlohmann_json::nlohmann_json tg_build_flags)

add_library(tg_arm_sim_core STATIC tools/arm_sim/arm_model.cpp tools/arm_sim/register_access.cpp)
target_include_directories(tg_arm_sim_core PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_arm_sim_core PUBLIC tg_proto tg_lcm_types PRIVATE tg_build_flags)

add_executable(tg-arm-sim tools/arm_sim/main.cpp)
target_link_libraries(tg-arm-sim PRIVATE tg_arm_sim_core tg_common PkgConfig::MODBUS CLI11::CLI11
  nlohmann_json::nlohmann_json tg_build_flags)

add_executable(tg-lcm-echo tools/lcm_echo/main.cpp)
target_link_libraries(tg-lcm-echo PRIVATE tg_common CLI11::CLI11 nlohmann_json::nlohmann_json tg_build_flags)

# Readers of the real data files (binary PCD, KITTI .bin and poses) for tests and benchmarks.
add_library(tg_cloud_io STATIC tools/cloud_io/cloud_io.cpp)
target_include_directories(tg_cloud_io PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_cloud_io PUBLIC Eigen3::Eigen PRIVATE tg_build_flags)

# Ground truth of simulated runs and the scorer (tg-sim-truth, tg-eval).
add_subdirectory(tools/eval)
