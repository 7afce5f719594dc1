#!/usr/bin/env bash
# Builds the libFuzzer target (clang, AddressSanitizer + UndefinedBehaviorSanitizer) in
# build-fuzz/ and runs it for FUZZ_SECONDS (default 60) from the committed seed corpus.
# A crash leaves its input in build-fuzz/crashes/; turn it into a regression test.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${FUZZ_SECONDS:-60}
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g -O1"
CC=clang CXX=clang++ cmake -S "$root" -B "$root/build-fuzz" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DMDN_BUILD_TOOLS=OFF -DMDN_BUILD_TESTS=OFF -DMDN_BUILD_FUZZER=ON \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" >/dev/null
cmake --build "$root/build-fuzz" -j"$(nproc)" --target fuzz_denoise
work=$root/build-fuzz/corpus
mkdir -p "$work" "$root/build-fuzz/crashes"
cp -n "$root"/tests/fuzz/corpus/* "$work/" 2>/dev/null || true
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 "$root/build-fuzz/fuzz_denoise" "$work" \
    -max_total_time="$seconds" -max_len=2048 -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$root/build-fuzz/crashes/" 2>&1 | tail -n 25
echo "fuzzing: ${seconds}s without a crash"
