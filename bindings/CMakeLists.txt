# Tests of the language bindings: Python (ctypes), Rust (cargo workspace) and the C example,
# against the library in the build tree and against copies installed with cmake --install into
# prefixes of their own under this directory's binary dir (never the prefix that
# test_install_consumers uses). Included from the top level inside if(MDN_BUILD_TESTS).

if(MDN_TESTS_TARGET_ONLY)
  # The C example built here (the host's test builds it against an installed copy with
  # pkg-config) and run on the target through the emulator, with the host test's checks.
  add_executable(denoise_off c/denoise_off.c)
  set_target_properties(denoise_off PROPERTIES C_STANDARD 11 C_EXTENSIONS OFF)
  target_compile_options(denoise_off PRIVATE -Wall -Wextra -pedantic -Werror)
  target_link_libraries(denoise_off PRIVATE meshdenoise)
  add_test(NAME c_example
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/c/run_c_example.sh ${CMAKE_CURRENT_BINARY_DIR}/c-example
                   ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:denoise_off>)
  set_tests_properties(c_example PROPERTIES TIMEOUT 120 LABELS bindings)
  return()
endif()

set(mdn_library $<TARGET_FILE:meshdenoise>)
set(mdn_library_dir $<TARGET_FILE_DIR:meshdenoise>)

# ---- Python ------------------------------------------------------------------------------------
find_package(Python3 COMPONENTS Interpreter)

# The interpreter's real path (a pyenv shim resolves to the version it runs).
function(mdn_python_realpath python out)
  execute_process(COMMAND ${python} -c "import os, sys; print(os.path.realpath(sys.executable))"
                  OUTPUT_VARIABLE real OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE failed)
  if(failed)
    set(real "")
  endif()
  set(${out} "${real}" PARENT_SCOPE)
endfunction()

set(mdn_pythons)
if(Python3_Interpreter_FOUND)
  mdn_python_realpath(${Python3_EXECUTABLE} mdn_python)
  if(mdn_python)
    list(APPEND mdn_pythons ${mdn_python})
  endif()
endif()
# Debian's interpreter (it has numpy, pip, setuptools and wheel as Debian packages) if different.
if(EXISTS /usr/bin/python3)
  mdn_python_realpath(/usr/bin/python3 mdn_debian_python)
  if(mdn_debian_python AND NOT mdn_debian_python IN_LIST mdn_pythons)
    list(APPEND mdn_pythons ${mdn_debian_python})
    set(mdn_python_debian ${mdn_debian_python})
  endif()
endif()

set(mdn_python_env
    "MESHDENOISE_LIBRARY=${mdn_library}"
    "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}/python"
    "PYTHONDONTWRITEBYTECODE=1")  # keep __pycache__ out of the source tree
if(mdn_python)
  add_test(NAME python_binding
           COMMAND ${mdn_python} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/python/tests -v)
  set_tests_properties(python_binding PROPERTIES ENVIRONMENT "${mdn_python_env}" TIMEOUT 120
                       LABELS bindings)
endif()
if(mdn_python_debian)
  add_test(NAME python_binding_debian
           COMMAND ${mdn_python_debian} -m unittest discover
                   -s ${CMAKE_CURRENT_SOURCE_DIR}/python/tests -v)
  set_tests_properties(python_binding_debian PROPERTIES ENVIRONMENT "${mdn_python_env}"
                       TIMEOUT 120 LABELS bindings)
endif()
if(mdn_pythons)
  # pip install --target and --prefix (offline, from a copy of the sources), then the unit tests
  # on the installed package; uses the first interpreter that has pip + setuptools + wheel.
  add_test(NAME python_install
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/tests/check_install.sh
                   ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/python-install
                   ${CMAKE_CURRENT_SOURCE_DIR}/python ${mdn_library} ${mdn_pythons})
  set_tests_properties(python_install PROPERTIES TIMEOUT 180 LABELS bindings
                       ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
  # scripts/build_wheel.sh on this build tree (Debian's python3 packs it), then pip install
  # --no-index of the wheel into a fresh venv of each interpreter and the unit tests there.
  add_test(NAME python_wheel
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/tests/check_wheel.sh
                   ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/python-wheel
                   ${CMAKE_CURRENT_SOURCE_DIR}/python ${mdn_pythons})
  set_tests_properties(python_wheel PROPERTIES TIMEOUT 300 LABELS bindings)
endif()

# ---- Rust --------------------------------------------------------------------------------------
find_program(CARGO_EXECUTABLE cargo HINTS $ENV{HOME}/.cargo/bin)
if(CARGO_EXECUTABLE)
  add_test(NAME rust_binding
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rust/check_rust.sh
                   ${CARGO_EXECUTABLE} ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${mdn_library_dir}
                   ${CMAKE_CURRENT_BINARY_DIR}/rust ${CMAKE_CURRENT_SOURCE_DIR}/rust)
  set_tests_properties(rust_binding PROPERTIES TIMEOUT 600 LABELS bindings)
endif()

# ---- C example ---------------------------------------------------------------------------------
add_test(NAME c_example
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/c/check_c_example.sh
                 ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/c-example
                 ${CMAKE_CURRENT_SOURCE_DIR}/c/denoise_off.c ${CMAKE_C_COMPILER})
set_tests_properties(c_example PROPERTIES TIMEOUT 120 LABELS bindings)

# cmake --install on the build tree rewrites its install_manifest.txt, and python_wheel runs
# cmake --build on it (for meshdenoise_bundled, current unless the sources changed): one at a time.
foreach(test python_install python_wheel rust_binding c_example)
  if(TEST ${test})
    set_tests_properties(${test} PROPERTIES RESOURCE_LOCK build_tree_install)
  endif()
endforeach()
