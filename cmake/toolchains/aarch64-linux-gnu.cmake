# Cross toolchain for the sensor-head computers (aarch64 Debian 12). Use with
#   cmake --preset head-aarch64   (or -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake)
# It needs gcc-aarch64-linux-gnu / g++-aarch64-linux-gnu and an arm64 sysroot holding the head's
# libraries (dpkg --add-architecture arm64; apt-get install liblcm-dev:arm64 ...), given as
# TG_SYSROOT (default: / with multiarch paths, as Debian's cross setup installs them).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(TG_CROSS_TRIPLE aarch64-linux-gnu)
set(CMAKE_C_COMPILER ${TG_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${TG_CROSS_TRIPLE}-g++)
if(DEFINED ENV{TG_SYSROOT})
  set(CMAKE_SYSROOT $ENV{TG_SYSROOT})
endif()
set(CMAKE_LIBRARY_ARCHITECTURE ${TG_CROSS_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# pkg-config must read the arm64 .pc files, not the build machine's.
set(ENV{PKG_CONFIG_LIBDIR} "${CMAKE_SYSROOT}/usr/lib/${TG_CROSS_TRIPLE}/pkgconfig:${CMAKE_SYSROOT}/usr/share/pkgconfig")
