find_package(OpenMesh REQUIRED)

# Mesh files, shapes, noise and metrics: shared by the CLI, the tests and the benchmarks. The
# tools see the library as any caller does: the public header and the shared object only.
add_library(mdn_tools STATIC mesh_data.cpp mesh_formats.cpp mesh_io.cpp)
target_include_directories(mdn_tools PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_options(mdn_tools PRIVATE ${MDN_WARNINGS})
target_link_libraries(mdn_tools PUBLIC OpenMeshCore)
# GCC 12 reports a false maybe-uninitialized inside OpenMesh's property vectors.
set_source_files_properties(mesh_io.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

add_executable(meshdenoise_cli meshdenoise_cli.cpp)
set_target_properties(meshdenoise_cli PROPERTIES OUTPUT_NAME meshdenoise)
target_compile_options(meshdenoise_cli PRIVATE ${MDN_WARNINGS})
target_link_libraries(meshdenoise_cli PRIVATE mdn_tools meshdenoise)
install(TARGETS meshdenoise_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The evaluation tool: the CLI's metrics plus the point-to-surface distance through CGAL's AABB
# tree; it does not link the library at all. CGAL's AABB_tree package is GPL: it is linked into this executable only, never into
# libmeshdenoise. Without CGAL the project still builds, without meshdenoise-eval.
find_package(CGAL QUIET CONFIG)
if(CGAL_FOUND)
  add_executable(meshdenoise_eval meshdenoise_eval.cpp)
  set_target_properties(meshdenoise_eval PROPERTIES OUTPUT_NAME meshdenoise-eval)
  target_compile_options(meshdenoise_eval PRIVATE ${MDN_WARNINGS})
  target_link_libraries(meshdenoise_eval PRIVATE mdn_tools CGAL::CGAL)
  install(TARGETS meshdenoise_eval RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "CGAL not found: meshdenoise-eval is not built (apt-get install libcgal-dev)")
endif()
