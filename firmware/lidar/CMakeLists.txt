# LiDAR decoders (pure: bytes in, frames out; unit-tested and fuzzed) and the drivers around them.
add_library(tg_ouster STATIC ouster/metadata.cpp ouster/packet.cpp ouster/xyz_lut.cpp ouster/frame_assembler.cpp)
target_include_directories(tg_ouster PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_ouster PUBLIC Eigen3::Eigen tg_lcm_types PRIVATE nlohmann_json::nlohmann_json tg_build_flags)

add_library(tg_pcap STATIC pcap/pcap_reader.cpp)
target_include_directories(tg_pcap PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_pcap PRIVATE tg_build_flags)
target_sources(tg_ouster PRIVATE ouster/ouster_decoder.cpp)
target_link_libraries(tg_ouster PUBLIC tg_time)

# Transports around the decoders: live UDP and pcap replay.
add_library(tg_lidar_io STATIC udp_receiver.cpp udp_source.cpp pcap/pcap_replay_source.cpp)
target_include_directories(tg_lidar_io PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_lidar_io PUBLIC tg_pcap tg_common PRIVATE tg_build_flags)

add_library(tg_livox STATIC livox/protocol.cpp livox/point_packet.cpp livox/livox_decoder.cpp)
target_include_directories(tg_livox PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_livox PUBLIC tg_time tg_lcm_types PRIVATE tg_build_flags)
target_sources(tg_lidar_io PRIVATE livox/livox_source.cpp)
target_link_libraries(tg_lidar_io PUBLIC tg_livox PRIVATE spdlog::spdlog)
