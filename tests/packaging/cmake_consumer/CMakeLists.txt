# A downstream project that finds the installed library with find_package. The shared library
# serves a plain C target; the static archive brings the C++ runtime, hence CXX.
cmake_minimum_required(VERSION 3.18)
project(meshdenoise_consumer LANGUAGES C CXX)
# The version asked for; test_consumers.sh also asks for ones the package must refuse.
set(MDN_REQUIRED_VERSION 0.1 CACHE STRING "the meshdenoise version to ask find_package for")
find_package(meshdenoise ${MDN_REQUIRED_VERSION} REQUIRED)
add_executable(consumer ../consumer.c)
target_link_libraries(consumer PRIVATE meshdenoise::meshdenoise m)
add_executable(consumer_static ../consumer.c)
target_link_libraries(consumer_static PRIVATE meshdenoise::meshdenoise_static m)
set_target_properties(consumer_static PROPERTIES LINKER_LANGUAGE CXX)
