# Unit tests: the pure cores, one executable per area.
tg_add_test(tg_unit_common SOURCES common/config_test.cpp common/parallel_test.cpp common/select_test.cpp LIBS tg_common LABELS unit)
tg_add_test(tg_unit_proto SOURCES proto/modbus_map_test.cpp proto/message_size_test.cpp LIBS tg_proto tg_common LABELS unit)
tg_add_test(tg_unit_firmware
  SOURCES firmware/lidar_chunker_test.cpp firmware/sim_world_test.cpp firmware/head_config_test.cpp
  LIBS tg_head_core LABELS unit)
tg_add_test(tg_unit_host
  SOURCES host/frame_assembler_test.cpp host/contour_test.cpp host/decision_test.cpp
          host/failsafe_monitor_test.cpp host/odometry_buffer_test.cpp host/instant_queue_test.cpp host/host_config_test.cpp
          host/arm_sim_test.cpp host/age_histogram_test.cpp
  LIBS tg_host_core tg_arm_sim_core tg_head_core LABELS unit)
add_subdirectory(drivers)
add_subdirectory(ego)
add_subdirectory(risk)
add_subdirectory(sim)
