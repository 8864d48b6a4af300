# Sensor-head side: drivers (lidar/, camera/, can/, time/), the simulated world (sim/) and tg-head.
add_subdirectory(time)
add_subdirectory(lidar)
add_subdirectory(camera)
add_subdirectory(can)
add_subdirectory(tools)
add_library(tg_sim STATIC sim/tunnel_world.cpp sim/primitives.cpp sim/obstacle_builders.cpp sim/obstacle_generator.cpp
  sim/motion.cpp sim/odometry_model.cpp sim/scan_pattern.cpp sim/sim_lidar.cpp sim/sim_camera.cpp sim/scenario.cpp)
target_include_directories(tg_sim PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_sim PUBLIC Eigen3::Eigen tg_common PRIVATE tg_build_flags)

add_library(tg_head_core STATIC head/head_config.cpp head/lidar_chunker.cpp head/sources.cpp lidar/sim_source.cpp
  head/driver_config.cpp head/camera_publisher.cpp)
target_include_directories(tg_head_core PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_head_core PUBLIC tg_sim tg_common tg_lcm_types tg_ouster tg_lidar_io tg_camera_drivers tg_ptp tg_can_io PRIVATE tg_build_flags)

add_executable(tg-head head/main.cpp)
target_link_libraries(tg-head PRIVATE tg_head_core CLI11::CLI11 tg_build_flags)
