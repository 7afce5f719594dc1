#!/usr/bin/env bash
# The whole test suite: installs dependencies (as root), builds, runs every test with CTest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install_deps.sh" test
"$root/scripts/build.sh"
# Real meshes make some tests stronger; they are used when present and never required.
"$root/scripts/fetch_data.sh" >/dev/null 2>&1 || echo "note: CGAL data not available; tests use generated meshes only"
cd "$root/build"
ctest --output-on-failure -j"$(nproc)"
