# Camera path: pixel conversions and JPEG (pure), the chunker, and the drivers (aravis, v4l2).
find_package(JPEG REQUIRED)
add_library(tg_camera STATIC image.cpp camera_chunker.cpp)
target_include_directories(tg_camera PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_camera PUBLIC tg_lcm_types Eigen3::Eigen PRIVATE JPEG::JPEG tg_common tg_build_flags)

add_library(tg_camera_drivers STATIC v4l2_source.cpp)
target_include_directories(tg_camera_drivers PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_camera_drivers PUBLIC tg_camera tg_time PRIVATE tg_common spdlog::spdlog tg_build_flags)
if(ARAVIS_FOUND)
  target_sources(tg_camera_drivers PRIVATE aravis_source.cpp)
  target_link_libraries(tg_camera_drivers PRIVATE PkgConfig::ARAVIS)
  target_compile_definitions(tg_camera_drivers PUBLIC TG_HAVE_ARAVIS=1)
endif()
