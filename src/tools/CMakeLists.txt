find_package(OpenMesh REQUIRED)

# Mesh files, shapes, noise and metrics: shared by the CLI, the tests and the benchmarks. The
# tools see the library as any caller does: the public header and the shared object only.
# mdn_formats (src/io/CMakeLists.txt) is the part without OpenMesh, also linked into
# libmeshdenoise-io.
add_library(mdn_tools STATIC mesh_io.cpp)
target_compile_options(mdn_tools PRIVATE ${MDN_WARNINGS})
target_link_libraries(mdn_tools PUBLIC mdn_formats OpenMeshCore)
# GCC 12 reports a false maybe-uninitialized inside OpenMesh's property vectors (clang has no
# such warning, nor the option).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(mesh_io.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

add_executable(meshdenoise_cli meshdenoise_cli.cpp)
set_target_properties(meshdenoise_cli PROPERTIES OUTPUT_NAME meshdenoise)
target_compile_options(meshdenoise_cli PRIVATE ${MDN_WARNINGS})
target_link_libraries(meshdenoise_cli PRIVATE mdn_tools meshdenoise)
# Installed outside the loader's directories (a --prefix of one's own), the CLI finds the library
# relative to itself, so the prefix can move; a system prefix gets no rpath (Debian's policy).
if(NOT "${CMAKE_INSTALL_FULL_LIBDIR}" IN_LIST CMAKE_PLATFORM_IMPLICIT_LINK_DIRECTORIES)
  file(RELATIVE_PATH mdn_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
  set_target_properties(meshdenoise_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${mdn_bin_to_lib}")
endif()
install(TARGETS meshdenoise_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)

# The man page is the CLI's own --man-page: the options and the library's parameter table (in a
# cross build the CLI runs through the emulator, e.g. qemu-user for the arm64 packages).
set(mdn_run_cli $<TARGET_FILE:meshdenoise_cli>)
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  set(mdn_run_cli ${CMAKE_CROSSCOMPILING_EMULATOR} ${mdn_run_cli})
endif()
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/meshdenoise.1
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${mdn_run_cli};--man-page"
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/meshdenoise.1
          -P ${PROJECT_SOURCE_DIR}/cmake/write_command_output.cmake
  DEPENDS meshdenoise_cli ${PROJECT_SOURCE_DIR}/cmake/write_command_output.cmake
  COMMENT "Writing the man page meshdenoise.1" VERBATIM)
add_custom_target(meshdenoise_man_page ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/meshdenoise.1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/meshdenoise.1
        DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT tools)

# The evaluation tool: the CLI's metrics plus the point-to-surface distance through CGAL's AABB
# tree; it does not link the library at all. CGAL's AABB_tree package is GPL: it is linked into this executable only, never into
# libmeshdenoise. Without CGAL the project still builds, without meshdenoise-eval.
find_package(CGAL QUIET CONFIG)
if(CGAL_FOUND)
  add_executable(meshdenoise_eval meshdenoise_eval.cpp)
  set_target_properties(meshdenoise_eval PROPERTIES OUTPUT_NAME meshdenoise-eval)
  target_compile_options(meshdenoise_eval PRIVATE ${MDN_WARNINGS})
  target_link_libraries(meshdenoise_eval PRIVATE mdn_tools CGAL::CGAL)
  # Its own component: the Debian packages leave this GPL-linked binary out (scripts/build_deb.sh).
  install(TARGETS meshdenoise_eval RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT evaluation)
else()
  message(STATUS "CGAL not found: meshdenoise-eval is not built (apt-get install libcgal-dev)")
endif()

# The fusion model's training data (bench/train_fusion.py): the library's candidates and face
# features through its internal headers. Not installed.
add_executable(meshdenoise_fusion_data fusion_data.cpp)
set_target_properties(meshdenoise_fusion_data PROPERTIES OUTPUT_NAME meshdenoise-fusion-data)
target_compile_options(meshdenoise_fusion_data PRIVATE ${MDN_WARNINGS})
target_link_libraries(meshdenoise_fusion_data PRIVATE mdn_tools mdn_internal meshdenoise_static)

# Each hot kernel's time per instruction-set variant (bench/kernels.cpp, through the internal
# headers; bench/results/kernels.md). Not installed.
add_executable(meshdenoise_bench_kernels ${PROJECT_SOURCE_DIR}/bench/kernels.cpp)
set_target_properties(meshdenoise_bench_kernels PROPERTIES OUTPUT_NAME meshdenoise-bench-kernels)
target_compile_options(meshdenoise_bench_kernels PRIVATE ${MDN_WARNINGS})
target_compile_definitions(meshdenoise_bench_kernels
  PRIVATE MDN_DATA_DIR="${PROJECT_SOURCE_DIR}/.cache/data/meshes")
target_link_libraries(meshdenoise_bench_kernels PRIVATE mdn_tools mdn_internal meshdenoise_static)
