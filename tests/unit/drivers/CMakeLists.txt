# Unit tests of the sensor-head drivers: decoders, conversions, clock mapping, configuration.
tg_add_test(tg_unit_drivers
  SOURCES ouster_test.cpp pcap_test.cpp livox_test.cpp clock_mapper_test.cpp camera_test.cpp can_test.cpp driver_config_test.cpp
  LIBS tg_ouster tg_pcap tg_livox tg_camera tg_camera_drivers tg_can_io tg_head_core LABELS unit drivers)
