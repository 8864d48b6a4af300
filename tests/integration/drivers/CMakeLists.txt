# Integration tests of the sensor-head drivers: real processes and real peers (tg-host, the Livox
# emulator, arv-fake-gv-camera-0.8, ptp4l) on loopback or in network namespaces.
tg_add_test(tg_integration_drivers
  SOURCES ouster_replay_test.cpp livox_emulator_test.cpp ouster_live_test.cpp
  LIBS tg_common tg_pcap tg_lidar_io tg_ouster tg_host_core nlohmann_json::nlohmann_json NETNS LABELS integration drivers TIMEOUT 120)
add_dependencies(tg_integration_drivers tg-head tg-host tg-livox-emu)

tg_add_test(tg_integration_camera SOURCES camera_test.cpp LIBS tg_common tg_camera_drivers NETNS
            LABELS integration drivers TIMEOUT 120)
add_dependencies(tg_integration_camera tg-head)
tg_add_test(tg_integration_ptp SOURCES ptp_test.cpp LIBS tg_common tg_ptp tg_lcm_types NETNS LABELS integration drivers TIMEOUT 120)
add_dependencies(tg_integration_ptp tg-head)
tg_add_test(tg_integration_can SOURCES can_test.cpp LIBS tg_common tg_can_io tg_lcm_types NETNS LABELS integration drivers TIMEOUT 120)
add_dependencies(tg_integration_can tg-head)
