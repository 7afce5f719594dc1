# Cross-compiling for 64-bit Windows with Debian's mingw-w64 (scripts/cross_windows.sh):
#   cmake -S . -B build-windows -DCMAKE_TOOLCHAIN_FILE=cmake/mingw-w64.cmake -DMDN_BUILD_TOOLS=OFF
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
set(mdn_mingw_triplet x86_64-w64-mingw32)
# The posix-thread compilers: the library's std::thread needs them (the win32-thread ones have
# no std::thread in GCC 12).
set(CMAKE_C_COMPILER ${mdn_mingw_triplet}-gcc-posix)
set(CMAKE_CXX_COMPILER ${mdn_mingw_triplet}-g++-posix)
set(CMAKE_RC_COMPILER ${mdn_mingw_triplet}-windres)

set(mdn_cross_sysroot /usr/${mdn_mingw_triplet})
include(${CMAKE_CURRENT_LIST_DIR}/cross-sysroot.cmake)

# libstdc++, libgcc and winpthread linked in: the DLL and the programs need no DLL beyond
# Windows' own (KERNEL32, msvcrt).
set(CMAKE_EXE_LINKER_FLAGS_INIT -static)
set(CMAKE_SHARED_LINKER_FLAGS_INIT -static)
