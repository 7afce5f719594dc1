# libmeshdenoise-io (include/meshdenoise/meshdenoise_io.h): the CLI's mesh files as a C library
# for the Python binding, meshdenoise-batch and vendors. The formats' code is the CLI's own
# (mdn_formats, src/tools), linked in; no OpenMesh, no libmeshdenoise.
# The formats' code without OpenMesh, shared with the tools (src/tools: mdn_tools links it).
set(mdn_tools_dir ${PROJECT_SOURCE_DIR}/src/tools)
add_library(mdn_formats STATIC ${mdn_tools_dir}/mesh_data.cpp ${mdn_tools_dir}/mesh_formats.cpp
                               ${mdn_tools_dir}/mesh_files.cpp ${mdn_tools_dir}/mesh_stream.cpp)
set_target_properties(mdn_formats PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(mdn_formats PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_options(mdn_formats PRIVATE ${MDN_WARNINGS})

add_library(meshdenoise_io SHARED io_api.cpp)
add_library(meshdenoise::meshdenoise_io ALIAS meshdenoise_io)
set(mdn_io_targets meshdenoise_io)
if(NOT WIN32)
  # The copy for the Python wheel, the C++ runtime linked in (as meshdenoise_bundled).
  add_library(meshdenoise_io_bundled SHARED io_api.cpp)
  set_target_properties(meshdenoise_io_bundled PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bundled)
  target_link_options(meshdenoise_io_bundled PRIVATE -static-libstdc++ -static-libgcc)
  list(APPEND mdn_io_targets meshdenoise_io_bundled)
endif()
foreach(target ${mdn_io_targets})
  # Beside libmeshdenoise in the build tree, where the bindings' tests look for both.
  if(NOT target STREQUAL meshdenoise_io_bundled)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
                                               RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  endif()
  set_target_properties(${target} PROPERTIES OUTPUT_NAME meshdenoise-io
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_compile_definitions(${target} PRIVATE MDN_BUILDING_IO)
  target_compile_options(${target} PRIVATE ${MDN_WARNINGS})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:mdn_formats>)
  if(MDN_LINKER_VERSION_SCRIPT)
    set_target_properties(${target} PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
    target_link_options(${target} PRIVATE
      "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map")
  endif()
  if(MDN_LINKER_NO_UNDEFINED)
    target_link_options(${target} PRIVATE "LINKER:--no-undefined")
  endif()
endforeach()
install(TARGETS meshdenoise_io EXPORT meshdenoiseTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
                NAMELINK_COMPONENT development
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
# Its pkg-config file is written with libmeshdenoise's (CMakeLists.txt).
