# Third-party dependencies. Debian's LCM, libmodbus and Aravis ship pkg-config files but no CMake
# packages, so they are found through pkg-config as imported targets (PkgConfig::<name>).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm>=1.3)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus>=3.1)
pkg_check_modules(ARAVIS IMPORTED_TARGET aravis-0.8)

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  # Debian's libcli11-dev installs the header without a CMake package on some releases.
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()
find_package(nlohmann_json 3 REQUIRED)
# Qhull (reentrant C library, libqhull-dev): the convex hull that limits the box fit to the points
# that can decide it. Debian ships no CMake package or pkg-config file for it.
find_path(QHULL_R_INCLUDE_DIR libqhull_r/libqhull_r.h REQUIRED)
find_library(QHULL_R_LIBRARY qhull_r REQUIRED)
add_library(Qhull::qhull_r UNKNOWN IMPORTED)
set_target_properties(Qhull::qhull_r PROPERTIES IMPORTED_LOCATION "${QHULL_R_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${QHULL_R_INCLUDE_DIR}")

# Java (for the lcm-spy types jar) is optional for a build, required for the lcm-spy test.
find_package(Java COMPONENTS Development)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
find_program(LCM_GEN lcm-gen REQUIRED)
