#!/usr/bin/env bash
# Memory and undefined-behaviour checks, run by scripts/test.sh:
#  1. the library and the cmocka tests built with AddressSanitizer + UndefinedBehaviorSanitizer
#     (build-asan/), every cmocka test run clean (leaks included);
#  2. valgrind memcheck on the C API tests of the normal build: zero errors, zero leaks.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
      -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
tests=(test_api test_header_c11 test_components test_smoothing test_gradient_nlm test_comparison_methods test_robustness test_failure_atomicity test_tiles)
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
