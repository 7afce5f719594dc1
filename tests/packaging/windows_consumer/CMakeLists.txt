# A downstream project as an MSVC user writes it against the Windows package
# (scripts/cross_windows.sh --package): find_package finds the package's own config, whose
# imported target links the import library meshdenoise.lib. Built here with mingw-w64 (which
# links MSVC import libraries too) and run under wine by cross_windows.sh.
cmake_minimum_required(VERSION 3.18)
project(meshdenoise_windows_consumer LANGUAGES C)
find_package(meshdenoise 0.2 REQUIRED CONFIG)
get_target_property(implib meshdenoise::meshdenoise IMPORTED_IMPLIB)
if(NOT implib MATCHES "meshdenoise\\.lib$")
  message(FATAL_ERROR "meshdenoise::meshdenoise links ${implib}, not the package's meshdenoise.lib")
endif()
add_executable(consumer ../consumer.c)
target_link_libraries(consumer PRIVATE meshdenoise::meshdenoise)
