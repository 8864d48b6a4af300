# Time: device clocks mapped to PTP time (pure), and ptp4l's management socket (PTP state, offset).
add_library(tg_time STATIC clock_mapper.cpp)
target_include_directories(tg_time PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_time PRIVATE tg_build_flags)
