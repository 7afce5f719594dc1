#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, AddressSanitizer + UndefinedBehaviorSanitizer) in
# build-fuzz/ and runs each from its committed seed corpus: the C API (fuzz_denoise) for
# FUZZ_SECONDS (default 60), each file reader (fuzz_read_off/obj/ply/stl) and the streamed
# reader against the whole-file one (fuzz_stream_off/ply) for FUZZ_READER_SECONDS (default 15).
# A crash leaves its input in build-fuzz/crashes/; turn it into a regression test.
set -euo pipefail
# On the kernels' baseline variant (src/kernels): the vector variants get the normal build's
# extra test runs (tests/CMakeLists.txt).
export MDN_ISA=baseline
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${FUZZ_SECONDS:-60}
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g -O1"
CC=clang CXX=clang++ cmake -S "$root" -B "$root/build-fuzz" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DMDN_BUILD_TOOLS=OFF -DMDN_BUILD_TESTS=OFF -DMDN_BUILD_FUZZER=ON \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" >/dev/null
readers=(off obj ply stl)
streamed=(off ply)
cmake --build "$root/build-fuzz" -j"$(nproc)" --target fuzz_denoise "${readers[@]/#/fuzz_read_}" \
    "${streamed[@]/#/fuzz_stream_}"
run() { # target, corpus directory, seconds, max input length
  local work=$root/build-fuzz/corpus-$1
  mkdir -p "$work" "$root/build-fuzz/crashes"
  cp -n "$2"/* "$work/" 2>/dev/null || true
  local log=$root/build-fuzz/$1.log status=0
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 "$root/build-fuzz/$1" "$work" \
      -max_total_time="$3" -max_len="$4" -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$root/build-fuzz/crashes/$1-" >"$log" 2>&1 || status=$?
  if [ "$status" -ne 0 ]; then
    # The whole report (the stack is what a CI log must keep) and the input, in hex.
    grep -v -e '^#[0-9]' -e '^INFO:' "$log" | tail -n 150
    for input in "$root/build-fuzz/crashes/$1-"*; do [ -f "$input" ] && od -A x -t x1z "$input" | head -n 64; done
    echo "fuzzing $1: FAILED (exit $status)"
    return "$status"
  fi
  tail -n 3 "$log"
  echo "fuzzing $1: $3 s without a crash"
}
run fuzz_denoise "$root/tests/fuzz/corpus" "$seconds" 2048
for format in "${readers[@]}"; do
  run "fuzz_read_$format" "$root/tests/fuzz/corpus_$format" "${FUZZ_READER_SECONDS:-15}" 4096
done
for format in "${streamed[@]}"; do
  run "fuzz_stream_$format" "$root/tests/fuzz/corpus_$format" "${FUZZ_READER_SECONDS:-15}" 4096
done
