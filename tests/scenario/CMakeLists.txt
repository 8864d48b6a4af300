# Scenario tests: simulated tunnels through the real processes, scored against ground truth.
add_library(tg_scenario_runner STATIC runner.cpp)
target_include_directories(tg_scenario_runner PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_scenario_runner PUBLIC tg_test_support tg_sim nlohmann_json::nlohmann_json PRIVATE tg_build_flags)

tg_add_test(tg_scenario SOURCES scenario_test.cpp LIBS tg_scenario_runner NETNS LABELS scenario TIMEOUT 240)
add_dependencies(tg_scenario tg-head tg-host tg-arm-sim tg-sim-truth tg-eval)

# Issue 5's clean 1 km, in process (tg-risk-study, built in tests/bench/risk): no false alarm.
add_test(NAME tg_clean_1km COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/clean_1km.sh" "${CMAKE_BINARY_DIR}")
set_tests_properties(tg_clean_1km PROPERTIES LABELS "scenario" TIMEOUT 900)

# The long runs (the mixed 1 km scenario), outside ctest.
add_executable(tg-run-scenario run_scenario_main.cpp)
set_target_properties(tg-run-scenario PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/bin")
target_link_libraries(tg-run-scenario PRIVATE tg_scenario_runner CLI11::CLI11 tg_build_flags)
add_dependencies(tg-run-scenario tg-head tg-host tg-arm-sim tg-sim-truth tg-eval)
