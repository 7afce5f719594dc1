find_package(cmocka REQUIRED CONFIG)
if(NOT TARGET cmocka::cmocka)
  add_library(cmocka::cmocka UNKNOWN IMPORTED)
  set_target_properties(cmocka::cmocka PROPERTIES IMPORTED_LOCATION "${CMOCKA_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${CMOCKA_INCLUDE_DIR}")
endif()

# Of the tools, the cmocka tests need the generated shapes, the noise and the metrics
# (src/tools/mesh_data.cpp, no OpenMesh): without the tools, that file alone.
if(TARGET mdn_tools)
  set(mdn_test_tools mdn_tools)
else()
  add_library(mdn_test_shapes STATIC ${PROJECT_SOURCE_DIR}/src/tools/mesh_data.cpp)
  target_include_directories(mdn_test_shapes PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(mdn_test_shapes PRIVATE ${MDN_WARNINGS})
  set(mdn_test_tools mdn_test_shapes)
endif()

# cmocka tests: one executable per concern.
function(mdn_add_cmocka_test name)
  cmake_parse_arguments(ARG "" "LIBRARY" "" ${ARGN})
  if(NOT ARG_LIBRARY)
    set(ARG_LIBRARY meshdenoise_static)
  endif()
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${MDN_WARNINGS})
  target_link_libraries(${name} PRIVATE ${mdn_test_tools} mdn_internal ${ARG_LIBRARY} cmocka::cmocka)
  # Real meshes (scripts/fetch_data.sh) make some tests stronger; absent, those tests skip.
  target_compile_definitions(${name} PRIVATE MDN_DATA_DIR="${PROJECT_SOURCE_DIR}/.cache/data/meshes")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

mdn_add_cmocka_test(test_api)
mdn_add_cmocka_test(test_smoothing)
mdn_add_cmocka_test(test_comparison_methods)
mdn_add_cmocka_test(test_robustness)
mdn_add_cmocka_test(test_components)
mdn_add_cmocka_test(test_tiles)
mdn_add_cmocka_test(test_fusion)
mdn_add_cmocka_test(test_failure_atomicity LIBRARY meshdenoise_faults)
mdn_add_cmocka_test(test_kernels)
if(TARGET mdn_tools) # these read mesh files
  mdn_add_cmocka_test(test_gradient_nlm)
  mdn_add_cmocka_test(test_controls)
endif()

# The fast suites once more on the kernels' other instruction-set variants (src/kernels): the
# runs above use the best the CPU has (AVX-512 where present), these the baseline and AVX2 (a
# variant the CPU lacks falls back to the best it has; test_kernels says so and skips).
if(MDN_KERNELS_X86_VARIANTS AND NOT CMAKE_CROSSCOMPILING)
  set(mdn_fast_suites test_kernels test_api test_smoothing test_comparison_methods
      test_components test_robustness test_tiles test_fusion)
  if(TARGET mdn_tools)
    list(APPEND mdn_fast_suites test_gradient_nlm)
  endif()
  foreach(isa baseline avx2)
    foreach(suite ${mdn_fast_suites})
      add_test(NAME ${suite}_${isa} COMMAND ${suite})
      set_tests_properties(${suite}_${isa} PROPERTIES ENVIRONMENT MDN_ISA=${isa})
    endforeach()
  endforeach()
endif()
add_test(NAME test_kernel_symbols
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_kernel_symbols.sh
                 $<TARGET_FILE:meshdenoise_static> ${CMAKE_NM})

# The C++ header as an application sees it: the public include directory and the shared library
# only, strict warnings.
add_executable(test_cpp_api test_cpp_api.cpp)
target_compile_options(test_cpp_api PRIVATE -Wall -Wextra -pedantic -Werror)
target_include_directories(test_cpp_api PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(test_cpp_api PRIVATE meshdenoise cmocka::cmocka)
add_test(NAME test_cpp_api COMMAND test_cpp_api)

# The header in strict C11, linked against the shared library as a C program would be.
add_executable(test_header_c11 test_header_c11.c)
set_target_properties(test_header_c11 PROPERTIES C_STANDARD 11 C_EXTENSIONS OFF)
target_compile_options(test_header_c11 PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(test_header_c11 PRIVATE meshdenoise)
add_test(NAME test_header_c11 COMMAND test_header_c11)

# The same header as C++17.
add_library(test_header_cxx17 OBJECT test_header_cxx17.cpp)
target_compile_options(test_header_cxx17 PRIVATE -Wall -Wextra -pedantic -Werror)
target_include_directories(test_header_cxx17 PRIVATE ${PROJECT_SOURCE_DIR}/include)

# libmeshdenoise-io as a C11 program links it: the public header and the shared library only.
if(TARGET meshdenoise_io)
  add_executable(test_io test_io.c)
  set_target_properties(test_io PROPERTIES C_STANDARD 11 C_EXTENSIONS OFF)
  target_compile_options(test_io PRIVATE -Wall -Wextra -pedantic -Werror)
  target_compile_definitions(test_io PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_libraries(test_io PRIVATE meshdenoise_io cmocka::cmocka m)
  add_test(NAME test_io COMMAND test_io)
endif()

# The shared library exports only mdn_* and carries the SONAME (a DLL: links no MinGW runtime).
add_test(NAME test_exports
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh $<TARGET_FILE:meshdenoise>
                 ${CMAKE_OBJDUMP})

if(MDN_TESTS_TARGET_ONLY)
  return()
endif()

# The command-line tool: help, formats, errors.
if(TARGET meshdenoise_cli)
  add_test(NAME test_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh
           $<TARGET_FILE:meshdenoise_cli>)
endif()

# Install into a temporary prefix; build a pkg-config C consumer and a find_package consumer.
add_test(NAME test_install_consumers
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/packaging/test_consumers.sh
                 ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install-prefix
                 ${CMAKE_CURRENT_SOURCE_DIR}/packaging)
# Every test that runs cmake --install on the build tree (it rewrites install_manifest.txt)
# holds this lock; bindings/CMakeLists.txt takes it too.
set_tests_properties(test_install_consumers PROPERTIES RESOURCE_LOCK build_tree_install)

# The documents stay true. test_readme: README's quick starts compile and run as written, and it
# stays within 250 lines; test_parameters_doc: docs/parameters.md is the CLI's
# --parameters-markdown (the library's table); test_doc_links: every relative link of README.md
# and docs/*.md names a tracked file (and an anchor there); test_no_history: no tracked file
# speaks of how the project was developed (a numbered work session).
if(TARGET meshdenoise_cli)
  add_test(NAME test_readme
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_readme.sh ${PROJECT_SOURCE_DIR}/README.md
                   $<TARGET_FILE:meshdenoise_cli> ${PROJECT_SOURCE_DIR}/include
                   $<TARGET_FILE_DIR:meshdenoise> ${CMAKE_CXX_COMPILER})
  add_test(NAME test_parameters_doc
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_parameters_doc.sh
                   $<TARGET_FILE:meshdenoise_cli> ${PROJECT_SOURCE_DIR}/docs/parameters.md)
endif()
add_test(NAME test_doc_links COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_links.sh ${PROJECT_SOURCE_DIR})
add_test(NAME test_no_history
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_no_history.sh ${PROJECT_SOURCE_DIR})

# The API reference (scripts/docs.sh): Doxygen over the public headers fails on any
# undocumented function, type, enum value or macro. scripts/install_deps.sh installs doxygen;
# without it this test fails and says so.
add_test(NAME api_reference
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/docs.sh ${CMAKE_CURRENT_BINARY_DIR}/api-reference)

# The committed .clang-format is applied to every C/C++ file.
add_test(NAME test_format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})

# The evaluation tool (built only when CGAL is found) on generated meshes.
if(TARGET meshdenoise_eval)
  add_test(NAME test_eval COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_eval.sh
           $<TARGET_FILE:meshdenoise_cli> $<TARGET_FILE:meshdenoise_eval>)
  # The benchmark runner on one generated mesh, once, so that it cannot rot (about 2 s).
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME test_bench_smoke
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/compare.py
                     --cli $<TARGET_FILE:meshdenoise_cli> --eval $<TARGET_FILE:meshdenoise_eval>
                     --only "" --generated box --no-volume --repeat 1
                     --out ${CMAKE_CURRENT_BINARY_DIR}/bench-smoke/table
                     --work ${CMAKE_CURRENT_BINARY_DIR}/bench-smoke/work)
  endif()
endif()
