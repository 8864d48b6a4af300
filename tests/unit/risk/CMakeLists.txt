# Risk detection (issue 5): envelope sweep, spatial filter, clustering, features, tracking, decision.
add_library(tg_risk_synthetic STATIC synthetic_tunnel.cpp)
target_include_directories(tg_risk_synthetic PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_risk_synthetic PUBLIC tg_host_core Eigen3::Eigen PRIVATE tg_build_flags)

tg_add_test(tg_unit_risk
  SOURCES envelope_sweep_test.cpp spatial_filter_test.cpp cluster_test.cpp features_test.cpp tracker_test.cpp
          decision_risk_test.cpp anchor_reach_test.cpp
  LIBS tg_risk_synthetic tg_host_core tg_eval_core nlohmann_json::nlohmann_json LABELS unit)
