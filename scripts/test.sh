#!/usr/bin/env bash
# The whole test suite (this is what .ci/run runs):
#  1. install dependencies (as root), build, run every test with CTest: the cmocka suites,
#     the CLI, packaging consumers, README checks and the Python, Rust and C bindings;
#  2. the cmocka suites again under AddressSanitizer + UndefinedBehaviorSanitizer, and
#     valgrind memcheck on the C API tests (scripts/sanitize.sh);
#  3. a bounded libFuzzer run, 60 s (scripts/fuzz.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install_deps.sh" test
"$root/scripts/build.sh"
# Real meshes make some tests stronger; they are used when present and never required.
"$root/scripts/fetch_data.sh" >/dev/null 2>&1 || echo "note: CGAL data not available; tests use generated meshes only"
(cd "$root/build" && ctest --output-on-failure -j"$(nproc)")
"$root/scripts/sanitize.sh"
"$root/scripts/fuzz.sh"
# The summary CI reads last: the main suite once more, quickly (everything is built).
(cd "$root/build" && ctest -j"$(nproc)" | tail -n 3)
