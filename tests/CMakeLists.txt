# Tests: unit/ (per module, pure cores), integration/ (real processes over real LCM multicast and real
# Modbus-TCP, each run inside its own network namespace), scenario/ (simulated tunnels scored against
# ground truth), fuzz/ (bounded runs of the fuzz targets), bench/ (benchmarks; not run by ctest).
find_package(GTest REQUIRED)
include(GoogleTest)

# Real sensor data (../shared/data): tests that need it skip, naming the path, when it is absent.
set(TG_TEST_DEFINITIONS
  TG_SHARED_DATA="${TG_SHARED_DATA}"
  TG_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TG_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  TG_TYPES_JAR="${CMAKE_BINARY_DIR}/share/tg_types.jar")

add_library(tg_test_support STATIC support/child_process.cpp support/demo_heads.cpp support/test_env.cpp)
target_include_directories(tg_test_support PUBLIC "${CMAKE_SOURCE_DIR}")
target_compile_definitions(tg_test_support PUBLIC ${TG_TEST_DEFINITIONS})
target_link_libraries(tg_test_support PUBLIC GTest::gtest CLI11::CLI11 PRIVATE tg_build_flags)

# Exit code 77 means "skipped" (the netns wrapper uses it when it cannot create a namespace).
set(TG_SKIP_CODE 77)
set(TG_NETNS_WRAPPER "${CMAKE_CURRENT_SOURCE_DIR}/support/in_netns.sh")

# tg_add_test(<name> SOURCES ... LIBS ... [NETNS] [LABELS ...] [TIMEOUT s])
# One GoogleTest executable; each of its tests becomes a ctest test. NETNS runs it inside a fresh
# network namespace with multicast routed on loopback (integration tests).
function(tg_add_test name)
  cmake_parse_arguments(ARG "NETNS" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/bin")
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} tg_test_support GTest::gtest_main tg_build_flags)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  # gtest_discover_tests flattens PROPERTIES, so a second label would be read as a property name:
  # the first label goes to each test, the others to the directory (CMake gives a directory's labels
  # to every test in it).
  set(labels "")
  if(ARG_LABELS)
    set(extra_labels ${ARG_LABELS})
    list(POP_FRONT extra_labels labels)
    if(extra_labels)
      set_property(DIRECTORY APPEND PROPERTY LABELS ${extra_labels})
    endif()
  endif()
  if(ARG_NETNS)
    # Every discovered test runs through the namespace wrapper (gtest_discover_tests reads this).
    set_property(TARGET ${name} PROPERTY CROSSCOMPILING_EMULATOR "${TG_NETNS_WRAPPER}")
    gtest_discover_tests(${name}
      EXTRA_ARGS ""
      DISCOVERY_TIMEOUT 30
      PROPERTIES LABELS "${labels}" TIMEOUT ${ARG_TIMEOUT} SKIP_RETURN_CODE ${TG_SKIP_CODE}
                 RUN_SERIAL TRUE
      TEST_LIST ${name}_tests)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30
      PROPERTIES LABELS "${labels}" TIMEOUT ${ARG_TIMEOUT} SKIP_RETURN_CODE ${TG_SKIP_CODE})
  endif()
endfunction()

add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(scenario)
if(TG_BUILD_BENCH)
  add_subdirectory(bench/registration)
  add_subdirectory(bench/sim)
  add_subdirectory(bench/risk)
endif()
add_subdirectory(fuzz)
if(TG_BUILD_BENCH)
  add_subdirectory(bench/drivers)
endif()
