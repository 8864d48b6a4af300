# CAN: candump log parsing and odometry decoding (pure), SocketCAN and log replay around them.
add_library(tg_can STATIC candump.cpp odometry_decoder.cpp arm_decoder.cpp)
target_include_directories(tg_can PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_can PUBLIC tg_lcm_types PRIVATE tg_build_flags)

add_library(tg_can_io STATIC can_bus.cpp)
target_include_directories(tg_can_io PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_can_io PUBLIC tg_can Threads::Threads PRIVATE tg_common tg_build_flags)
