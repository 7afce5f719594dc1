# 3.18 is the oldest CMake this build was run with (Debian 11's); newer ones up to 3.25 get
# their own policies. Ubuntu 22.04 ships 3.22.
cmake_minimum_required(VERSION 3.18...3.25)
# One version, the header's (MDN_VERSION_MAJOR/MINOR/PATCH): the SONAME, the CMake package
# version file, pkg-config and the Debian packages follow it.
file(STRINGS include/meshdenoise/meshdenoise.h mdn_version_lines
     REGEX "^#define MDN_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(line ${mdn_version_lines})
  string(REGEX REPLACE "^#define MDN_VERSION_([A-Z]+) ([0-9]+)$" "\\1;\\2" part "${line}")
  list(GET part 0 key)
  list(GET part 1 mdn_version_${key})
endforeach()
project(meshdenoise VERSION ${mdn_version_MAJOR}.${mdn_version_MINOR}.${mdn_version_PATCH}
        LANGUAGES C CXX
        DESCRIPTION "Triangle-mesh denoising by diffusing the gradient field (Wu, Xu, Xia 2011)")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(MDN_BUILD_TOOLS "Build the meshdenoise command-line tools" ON)
option(MDN_BUILD_TESTS "Build the test suite" ON)
# A cross build runs its tests on the target (CMAKE_CROSSCOMPILING_EMULATOR, e.g. wine): the
# test programs and the C example, not the tests of the host's tools, interpreters and packaging.
if(CMAKE_CROSSCOMPILING)
  option(MDN_TESTS_TARGET_ONLY "Build only the tests that run on the target machine" ON)
else()
  option(MDN_TESTS_TARGET_ONLY "Build only the tests that run on the target machine" OFF)
endif()
option(MDN_WITH_CHOLMOD "Use SuiteSparse CHOLMOD for the factorisation (GPL parts: off by default)" OFF)
option(MDN_BUILD_FUZZER "Build the libFuzzer target (clang; scripts/fuzz.sh)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(EMSCRIPTEN)
  # WebAssembly's own exceptions (the library throws inside and catches at its C boundary):
  # emscripten's JavaScript-based ones route every call under a cleanup through JavaScript.
  add_compile_options(-fwasm-exceptions)
  add_link_options(-fwasm-exceptions)
  # WebAssembly (scripts/build_wasm.sh): one thread, no -pthread (that would need
  # SharedArrayBuffer and cross-origin isolation in every page); the library's loops run on the
  # calling thread (core/parallel.hpp: a thread that cannot start is not an error).
  add_library(Threads::Threads INTERFACE IMPORTED)
else()
  set(THREADS_PREFER_PTHREAD_FLAG ON)
  find_package(Threads REQUIRED)
endif()
if(MDN_WITH_CHOLMOD)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CHOLMOD REQUIRED IMPORTED_TARGET cholmod)
endif()

option(MDN_WARNINGS_AS_ERRORS "Fail the build on a compiler warning (the clang builds of the tests)" OFF)
set(MDN_WARNINGS -Wall -Wextra -Wpedantic -Wshadow $<$<BOOL:${MDN_WARNINGS_AS_ERRORS}>:-Werror>)

# ---- the library: one object library, packaged as shared and static --------------------------
file(GLOB_RECURSE MDN_CORE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/api/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/geometry/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/solve/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/methods/*.cpp)
# The hot kernels, one object per instruction set (src/kernels/kernels.hpp): baseline on every
# architecture, AVX2 and AVX-512 variants on x86-64, chosen at run time.
# Their reductions are `omp simd` loops (-fopenmp-simd: the pragmas only, no OpenMP runtime);
# clang warns where it cannot vectorise one (always under the sanitizers): not an error.
list(APPEND MDN_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/kernels/dispatch.cpp
                             ${CMAKE_CURRENT_SOURCE_DIR}/src/kernels/variant_baseline.cpp)
set(mdn_variant_flags_baseline -fopenmp-simd $<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/kernels/variant_baseline.cpp
  PROPERTIES COMPILE_OPTIONS "${mdn_variant_flags_baseline}")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(MDN_KERNELS_X86_VARIANTS 1)
  set(mdn_variant_flags_avx2 ${mdn_variant_flags_baseline} -march=x86-64-v3)
  set(mdn_variant_flags_avx512 ${mdn_variant_flags_baseline} -march=x86-64-v4
      -mprefer-vector-width=512)
  foreach(isa avx2 avx512)
    set(source ${CMAKE_CURRENT_SOURCE_DIR}/src/kernels/variant_${isa}.cpp)
    list(APPEND MDN_CORE_SOURCES ${source})
    set(flags ${mdn_variant_flags_${isa}})
    if(WIN32 AND NOT MSVC)
      # MinGW cannot align the stack beyond 16 bytes, so a spilled 32- or 64-byte vector must
      # be moved unaligned (binutils >= 2.38 rewrites the aligned moves).
      list(APPEND flags -Wa,-muse-unaligned-vector-move)
    endif()
    set_source_files_properties(${source} PROPERTIES COMPILE_OPTIONS "${flags}")
  endforeach()
else()
  set(MDN_KERNELS_X86_VARIANTS 0)
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/kernels/dispatch.cpp PROPERTIES
  COMPILE_DEFINITIONS MDN_KERNELS_X86_VARIANTS=${MDN_KERNELS_X86_VARIANTS})
add_library(mdn_objects OBJECT ${MDN_CORE_SOURCES})
target_include_directories(mdn_objects
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_compile_definitions(mdn_objects PRIVATE MDN_BUILDING_LIBRARY)
target_compile_options(mdn_objects PRIVATE ${MDN_WARNINGS})
target_link_libraries(mdn_objects PUBLIC Eigen3::Eigen)
target_link_libraries(mdn_objects PUBLIC Threads::Threads)
if(MDN_WITH_CHOLMOD)
  target_compile_definitions(mdn_objects PUBLIC MDN_WITH_CHOLMOD)
  target_link_libraries(mdn_objects PUBLIC PkgConfig::CHOLMOD)
endif()

# Both packagings (the archive, the shared object) take the objects; neither links mdn_objects
# itself (that would add the objects a second time).
set(MDN_PRIVATE_DEPS Threads::Threads $<$<BOOL:${MDN_WITH_CHOLMOD}>:PkgConfig::CHOLMOD>)
add_library(meshdenoise_static STATIC $<TARGET_OBJECTS:mdn_objects>)
add_library(meshdenoise::meshdenoise_static ALIAS meshdenoise_static)
# libmeshdenoise.a beside the shared library; MSVC's meshdenoise.lib is the DLL's import library.
if(NOT MSVC)
  set_target_properties(meshdenoise_static PROPERTIES OUTPUT_NAME meshdenoise)
endif()
# On Windows a caller of the archive must not declare the functions dllimport (the header).
target_compile_definitions(meshdenoise_static INTERFACE MDN_STATIC)
target_link_libraries(meshdenoise_static PUBLIC ${MDN_PRIVATE_DEPS})

if(EMSCRIPTEN)
  # WebAssembly: the archive linked into the npm package's module (bindings/js), nothing else
  # (no shared object, tools, tests or install rules: scripts/build_wasm.sh packs and tests it).
  target_include_directories(meshdenoise_static PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  add_subdirectory(bindings/js)
  return()
endif()

# The shared object (and its bundled copy), packaged from the same objects.
add_library(meshdenoise SHARED $<TARGET_OBJECTS:mdn_objects>)
add_library(meshdenoise::meshdenoise ALIAS meshdenoise)
set(mdn_shared_targets meshdenoise)
if(NOT WIN32)
  # The same shared object linked with the C++ runtime inside (-static-libstdc++ -static-libgcc),
  # so that it needs nothing but glibc: the copy scripts/build_wheel.sh puts into the Python
  # wheel (bundled/ in the build tree; not installed). Another link of the objects, not another
  # compile. (On Windows the DLL itself carries the runtime: cmake/mingw-w64.cmake.)
  add_library(meshdenoise_bundled SHARED $<TARGET_OBJECTS:mdn_objects>)
  set_target_properties(meshdenoise_bundled PROPERTIES OUTPUT_NAME meshdenoise
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bundled)
  target_link_options(meshdenoise_bundled PRIVATE -static-libstdc++ -static-libgcc)
  list(APPEND mdn_shared_targets meshdenoise_bundled)
  # Only mdn_* leaves the shared object (libstdc++ template instances would otherwise leak out),
  # where the linker takes a GNU version script (not Apple's ld: there visibility alone decides).
  include(CheckLinkerFlag)
  set(mdn_exports_map ${CMAKE_CURRENT_SOURCE_DIR}/src/api/exports.map)
  check_linker_flag(CXX "LINKER:--version-script=${mdn_exports_map}" MDN_LINKER_VERSION_SCRIPT)
  check_linker_flag(CXX "LINKER:--no-undefined" MDN_LINKER_NO_UNDEFINED)
endif()
foreach(target ${mdn_shared_targets})
  set_target_properties(${target} PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  if(WIN32)
    # meshdenoise.dll, as an MSVC build names it and ctypes.util.find_library looks for it; the
    # header's __declspec(dllexport) selects the exports (once a symbol is marked, the linker
    # exports no other), and a DLL cannot link with undefined symbols anyway.
    set_target_properties(${target} PROPERTIES PREFIX "")
  else()
    if(MDN_LINKER_VERSION_SCRIPT)
      set_target_properties(${target} PROPERTIES LINK_DEPENDS ${mdn_exports_map})
      target_link_options(${target} PRIVATE "LINKER:--version-script=${mdn_exports_map}")
    endif()
    if(MDN_LINKER_NO_UNDEFINED)
      target_link_options(${target} PRIVATE "LINKER:--no-undefined")
    endif()
  endif()
  target_link_libraries(${target} PRIVATE ${MDN_PRIVATE_DEPS})
endforeach()

foreach(target meshdenoise meshdenoise_static)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endforeach()

# In-tree tools and tests may use the internal C++ headers; they link one of the archives
# (meshdenoise_static, or meshdenoise_faults for the fault-injection tests) themselves.
add_library(mdn_internal INTERFACE)
target_include_directories(mdn_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src
                                                  ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mdn_internal INTERFACE Eigen3::Eigen)

# ---- tools --------------------------------------------------------------------------------------
# libmeshdenoise-io (the CLI's mesh files; POSIX file calls, so not in the Windows build).
if(NOT WIN32)
  add_subdirectory(src/io)
endif()
if(MDN_BUILD_TOOLS)
  add_subdirectory(src/tools)
endif()

# ---- install and packaging ---------------------------------------------------------------------
# Components, so that packagers can split the install (scripts/build_deb.sh): runtime (the shared
# object), development (headers, archive, the .so link, pkg-config and CMake files), tools,
# evaluation, documentation.
install(TARGETS meshdenoise meshdenoise_static EXPORT meshdenoiseTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
                NAMELINK_COMPONENT development
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(DIRECTORY include/meshdenoise DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT development)
install(EXPORT meshdenoiseTargets NAMESPACE meshdenoise::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/meshdenoise COMPONENT development)
install(FILES LICENSE THIRD-PARTY.md README.md CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
        COMPONENT documentation)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs COMPONENT documentation
        FILES_MATCHING PATTERN "*.md")
# The API reference (scripts/docs.sh: Doxygen over the public headers) when doxygen is found:
# built with the project into docs/html, installed as share/doc/meshdenoise/html.
find_program(MDN_DOXYGEN doxygen)
if(MDN_DOXYGEN)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/docs/html/index.html
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/docs.sh ${CMAKE_CURRENT_BINARY_DIR}/docs
    DEPENDS include/meshdenoise/meshdenoise.h include/meshdenoise/meshdenoise.hpp
            include/meshdenoise/meshdenoise_io.h Doxyfile
            scripts/docs.sh
    COMMENT "Writing the API reference (Doxygen) into docs/html" VERBATIM)
  add_custom_target(api_docs ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/docs/html/index.html)
  install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/docs/html DESTINATION ${CMAKE_INSTALL_DOCDIR}
          COMPONENT documentation OPTIONAL)
else()
  message(STATUS "doxygen not found: no API reference (apt-get install doxygen)")
endif()
configure_package_config_file(cmake/meshdenoiseConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/meshdenoiseConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/meshdenoise)
# docs/compatibility.md: within a major version (0 included) releases only add, so a request
# for 0.2 is met by any 0.y >= 0.2 and by no 1.x (whose SONAME differs).
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/meshdenoiseConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/meshdenoiseConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/meshdenoiseConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/meshdenoise COMPONENT development)
# Relocatable: the prefix is found relative to the .pc file, so installing with --prefix works.
file(RELATIVE_PATH MDN_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file(pkgconfig/meshdenoise.pc.in ${CMAKE_CURRENT_BINARY_DIR}/meshdenoise.pc @ONLY)
# pkg-config's convention for using a build tree: PKG_CONFIG_PATH=build finds this first.
configure_file(pkgconfig/meshdenoise-uninstalled.pc.in
               ${CMAKE_CURRENT_BINARY_DIR}/meshdenoise-uninstalled.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/meshdenoise.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT development)
if(TARGET meshdenoise_io)
  configure_file(pkgconfig/meshdenoise-io.pc.in ${CMAKE_CURRENT_BINARY_DIR}/meshdenoise-io.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/meshdenoise-io.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT development)
endif()

# ---- fuzzing (scripts/fuzz.sh configures clang and the sanitizer flags) ------------------------
if(MDN_BUILD_FUZZER)
  add_executable(fuzz_denoise tests/fuzz/fuzz_denoise.cpp)
  target_link_libraries(fuzz_denoise PRIVATE meshdenoise_static)
  target_link_options(fuzz_denoise PRIVATE -fsanitize=fuzzer,address,undefined)
  # One reader target per file format: the parsers alone (no OpenMesh, no library).
  foreach(format off obj ply stl)
    add_executable(fuzz_read_${format} tests/fuzz/fuzz_read.cpp src/tools/mesh_formats.cpp
                                       src/tools/mesh_data.cpp)
    target_include_directories(fuzz_read_${format} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_compile_definitions(fuzz_read_${format} PRIVATE MDN_FUZZ_FORMAT="${format}")
    target_link_options(fuzz_read_${format} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
  # The streamed reader against the whole-file one, for the formats it streams.
  foreach(format off ply)
    add_executable(fuzz_stream_${format} tests/fuzz/fuzz_stream.cpp src/tools/mesh_formats.cpp
                                         src/tools/mesh_data.cpp src/tools/mesh_stream.cpp
                                         src/tools/mesh_files.cpp)
    target_include_directories(fuzz_stream_${format} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_compile_definitions(fuzz_stream_${format} PRIVATE MDN_FUZZ_FORMAT="${format}")
    target_link_options(fuzz_stream_${format} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()

# ---- tests --------------------------------------------------------------------------------------
if(MDN_BUILD_TESTS)
  # The library again with its fault points armed-able (core/fault_injection.hpp), for tests only.
  add_library(meshdenoise_faults STATIC ${MDN_CORE_SOURCES})
  target_include_directories(meshdenoise_faults PUBLIC include src)
  target_compile_definitions(meshdenoise_faults PUBLIC MDN_FAULT_INJECTION MDN_STATIC
                                             PRIVATE MDN_BUILDING_LIBRARY)
  target_compile_options(meshdenoise_faults PRIVATE ${MDN_WARNINGS})
  target_link_libraries(meshdenoise_faults PUBLIC Eigen3::Eigen ${MDN_PRIVATE_DEPS})
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(bindings)
endif()
