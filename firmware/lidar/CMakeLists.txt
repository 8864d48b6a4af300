# LiDAR decoders (pure: bytes in, frames out; unit-tested and fuzzed) and the drivers around them.
add_library(tg_ouster STATIC ouster/metadata.cpp ouster/packet.cpp ouster/xyz_lut.cpp ouster/frame_assembler.cpp)
target_include_directories(tg_ouster PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_ouster PUBLIC Eigen3::Eigen tg_lcm_types PRIVATE nlohmann_json::nlohmann_json tg_build_flags)

add_library(tg_pcap STATIC pcap/pcap_reader.cpp)
target_include_directories(tg_pcap PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_pcap PRIVATE tg_build_flags)
