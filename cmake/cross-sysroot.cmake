# What both toolchain files (mingw-w64.cmake, aarch64-linux-gnu.cmake) set once they name their
# target's sysroot in mdn_cross_sysroot: libraries, headers and packages from it only, programs
# from the host; Eigen, header-only, from the host.
set(CMAKE_FIND_ROOT_PATH ${mdn_cross_sysroot})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3Config.cmake (the host's, header-only)")
