# Shared by every process: the one config loader, clock, LCM wrapper, heartbeat and process start.
add_library(tg_common STATIC config.cpp process.cpp bus.cpp heartbeat.cpp)
target_include_directories(tg_common PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_common
  PUBLIC tg_proto tg_lcm_types PkgConfig::LCM spdlog::spdlog Threads::Threads
  PRIVATE yaml-cpp tg_build_flags)
