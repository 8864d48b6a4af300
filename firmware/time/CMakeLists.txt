# Time: device clocks mapped to PTP time (pure), and ptp4l's management socket (PTP state, offset).
add_library(tg_time STATIC clock_mapper.cpp)
target_include_directories(tg_time PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_time PRIVATE tg_build_flags)
target_sources(tg_time PRIVATE ptp_management.cpp)

add_library(tg_ptp STATIC ptp_monitor.cpp)
target_include_directories(tg_ptp PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_ptp PUBLIC tg_time PRIVATE tg_common tg_lcm_types tg_build_flags)
