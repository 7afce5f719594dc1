#!/usr/bin/env bash
# The whole test suite (this is what .ci/run runs), each part once:
#  1. install the Debian packages it needs (as root), fetch CGAL's data meshes, build;
#  2. CTest: the cmocka suites (API, components, methods, robustness, failure atomicity), the
#     CLI, formatting, packaging consumers, README checks, the eval tool, the bench smoke test,
#     and the Python, Rust and C bindings (log: build/ctest.log);
#  3. the cmocka suites under AddressSanitizer + UndefinedBehaviorSanitizer, and valgrind
#     memcheck on the C API tests (scripts/sanitize.sh);
#  4. ThreadSanitizer over the concurrency tests (scripts/tsan.sh);
#  5. bounded libFuzzer runs: the C API 60 s, each file reader 15 s (scripts/fuzz.sh);
#  6. shipping: the Windows cross build (mingw-w64), its tests under wine and the MSVC package
#     with its consumer (scripts/cross_windows.sh --package); the Linux arm64 cross build, its
#     tests and its Debian packages' under qemu-user (scripts/cross_arm64.sh --package); the
#     WebAssembly build with its npm package's tests in Node.js and the demo page's in headless
#     Chromium (scripts/build_wasm.sh); the ABI against its baseline (scripts/check_abi.sh); the
#     Debian packages built, installed with apt-get and consumed from /usr, the machine left as
#     found (tests/packaging/test_install_leaves_machine.sh, scripts/build_deb.sh
#     --install-test; root);
# then prints CTest's summary last.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install_deps.sh" test
# Real meshes make some tests stronger; in CI (CI set) the tests that need them fail without.
"$root/scripts/fetch_data.sh" >/dev/null 2>&1 || echo "note: CGAL data not available; tests use generated meshes only"
"$root/scripts/build.sh"
status=0
(cd "$root/build" && ctest --output-on-failure -j"$(nproc)") 2>&1 | tee "$root/build/ctest.log" || status=$?
if [ "$status" -eq 0 ]; then
  "$root/scripts/sanitize.sh"
  "$root/scripts/tsan.sh"
  "$root/scripts/fuzz.sh"
  echo "sanitizers, valgrind and fuzzing: clean"
  "$root/scripts/cross_windows.sh" --package
  "$root/scripts/cross_arm64.sh" --package
  "$root/scripts/build_wasm.sh"
  "$root/scripts/check_abi.sh"
  if [ "$(id -u)" -eq 0 ]; then
    "$root/tests/packaging/test_install_leaves_machine.sh"
  else
    echo "note: not root: the Debian packages are built but not installed"
    "$root/scripts/build_deb.sh"
  fi
fi
echo "---- CTest summary (build/ctest.log) ----"
grep -E "tests passed|tests failed|The following tests FAILED|^\s+[0-9]+ - " "$root/build/ctest.log" || true
exit "$status"
