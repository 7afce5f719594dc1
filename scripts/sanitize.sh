#!/usr/bin/env bash
# Memory and undefined-behaviour checks, run by scripts/test.sh:
#  1. the library and the cmocka tests built by clang with AddressSanitizer +
#     UndefinedBehaviorSanitizer (build-asan/), every cmocka test run clean (leaks included);
#  2. valgrind memcheck on the C API tests of the normal build: zero errors, zero leaks.
set -euo pipefail
# On the kernels' baseline variant (src/kernels): the vector variants get the normal build's
# extra test runs (tests/CMakeLists.txt).
export MDN_ISA=baseline
root=$(cd "$(dirname "$0")/.." && pwd)
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# clang links its sanitizer runtime into executables only; the shared runtime (-shared-libsan)
# serves the executables and libmeshdenoise.so alike, so the library still links with
# --no-undefined.
runtime=$(dirname "$(clang -print-file-name=libclang_rt.asan-x86_64.so)")
link="-fsanitize=address,undefined -shared-libsan -Wl,-rpath,$runtime"
# clang, warnings as errors: this build is also the check that clang compiles the library and
# the tests without a warning (README, "Linking").
CC=clang CXX=clang++ cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DMDN_WARNINGS_AS_ERRORS=ON \
      -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
      -DCMAKE_EXE_LINKER_FLAGS="$link" -DCMAKE_SHARED_LINKER_FLAGS="$link" >/dev/null
tests=(test_api test_io test_header_c11 test_kernels test_components test_smoothing test_gradient_nlm test_comparison_methods test_robustness test_failure_atomicity test_tiles)
cmake --build "$root/build-asan" -j"$(nproc)" --target "${tests[@]}"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
pattern="^($(IFS='|'; echo "${tests[*]}"))\$"
ctest --test-dir "$root/build-asan" --output-on-failure -j"$(nproc)" -R "$pattern"

if [ -x "$root/build/tests/test_api" ]; then
  valgrind --quiet --error-exitcode=1 --leak-check=full \
      --errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect \
      "$root/build/tests/test_api"
  echo "valgrind memcheck: test_api clean"
fi
