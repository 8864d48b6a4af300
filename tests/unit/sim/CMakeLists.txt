# Unit tests of the simulator (firmware/sim): geometry against analytic truth, the LiDAR model's
# footprint and noise, scenario validation and the generator, motion and odometry, the camera.
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
tg_add_test(tg_unit_sim
  SOURCES world_test.cpp lidar_model_test.cpp scenario_test.cpp motion_test.cpp camera_test.cpp
  LIBS tg_sim ${OpenCV_LIBS} LABELS unit)
target_include_directories(tg_unit_sim SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
tg_add_test(tg_unit_eval SOURCES eval_test.cpp LIBS tg_eval_core LABELS unit)
