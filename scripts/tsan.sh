#!/usr/bin/env bash
# ThreadSanitizer over the concurrency tests, run by scripts/test.sh. Reliable since the library
# runs its own std::thread team (core/parallel.hpp) instead of an uninstrumented OpenMP runtime.
# Builds only what test_robustness needs (build-tsan/) and runs its threaded tests: four handles
# denoising at once with a team each, and the thread cap (every method, threads = 1024).
set -euo pipefail
# On the kernels' baseline variant (src/kernels): the vector variants get the normal build's
# extra test runs (tests/CMakeLists.txt).
export MDN_ISA=baseline
root=$(cd "$(dirname "$0")/.." && pwd)
flags="-fsanitize=thread -fno-omit-frame-pointer -g -O1"
cmake -S "$root" -B "$root/build-tsan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" \
      -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=thread" >/dev/null
cmake --build "$root/build-tsan" -j"$(nproc)" --target test_robustness
for test in test_concurrent_handles test_threads_capped_at_processors; do
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" MDN_TEST_FILTER=$test \
      "$root/build-tsan/tests/test_robustness"
done
echo "ThreadSanitizer: concurrency tests clean"
