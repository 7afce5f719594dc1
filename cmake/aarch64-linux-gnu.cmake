# Cross-compiling for Linux on 64-bit ARM with Debian's gcc-aarch64-linux-gnu
# (scripts/cross_arm64.sh):
#   cmake -S . -B build-arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake -DMDN_BUILD_TOOLS=OFF
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(mdn_arm64_triplet aarch64-linux-gnu)
set(CMAKE_C_COMPILER ${mdn_arm64_triplet}-gcc)
set(CMAKE_CXX_COMPILER ${mdn_arm64_triplet}-g++)

set(mdn_cross_sysroot /usr/${mdn_arm64_triplet})
include(${CMAKE_CURRENT_LIST_DIR}/cross-sysroot.cmake)
