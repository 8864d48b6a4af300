# Ego-motion and densification (issue 4). tg_ego_sim (simulated tunnel sequences with exact truth) is
# shared with the registration benchmark.
add_library(tg_ego_sim STATIC sim_tunnel.cpp)
target_include_directories(tg_ego_sim PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_ego_sim PUBLIC tg_sim tg_host_core PRIVATE tg_build_flags)

tg_add_test(tg_unit_ego
  SOURCES degeneracy_test.cpp registration_test.cpp dense_window_test.cpp ego_motion_test.cpp
  LIBS tg_ego_sim tg_host_core tg_cloud_io LABELS unit ego)
