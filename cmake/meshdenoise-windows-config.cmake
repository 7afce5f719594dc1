# meshdenoise for MSVC (and any Windows toolchain): the package of scripts/cross_windows.sh
# --package. One imported target, meshdenoise::meshdenoise: the DLL bin/meshdenoise.dll through
# the import library lib/meshdenoise.lib, the headers in include/ (MDN_API is dllimport there).
get_filename_component(_meshdenoise_prefix "${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)
if(NOT TARGET meshdenoise::meshdenoise)
  add_library(meshdenoise::meshdenoise SHARED IMPORTED)
  set_target_properties(meshdenoise::meshdenoise PROPERTIES
    IMPORTED_IMPLIB "${_meshdenoise_prefix}/lib/meshdenoise.lib"
    IMPORTED_LOCATION "${_meshdenoise_prefix}/bin/meshdenoise.dll"
    INTERFACE_INCLUDE_DIRECTORIES "${_meshdenoise_prefix}/include")
endif()
unset(_meshdenoise_prefix)
