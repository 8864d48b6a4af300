cmake_minimum_required(VERSION 3.25)
project(tunnelguard VERSION 0.1.0 LANGUAGES C CXX)

# Options ----------------------------------------------------------------------------------------
option(TG_BUILD_TESTS "Build unit, integration and scenario tests" ON)
option(TG_BUILD_BENCH "Build benchmarks" ON)
option(TG_BUILD_HOST "Build the host side (tg-host and tools); heads built alone leave it off" ON)
option(TG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(TG_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Real sensor data used by tests (see ../shared/data/PROVENANCE.md); tests skip when it is absent")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(TgWarnings)
include(TgDependencies)
include(TgLcm)

# Every runtime tool lands in one folder so that scripts and tests find them in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(firmware)
if(TG_BUILD_HOST)
  add_subdirectory(host)
endif()
if(TG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
