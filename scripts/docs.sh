#!/usr/bin/env bash
# Builds the API reference: Doxygen (Debian's doxygen) over include/meshdenoise/meshdenoise.h
# and meshdenoise.hpp into OUTPUT_DIR/html (default build/docs/html). The Doxyfile warns about
# every undocumented function, type, enum value and macro and fails on any warning, so a gap in
# the headers' documentation fails this script (CTest runs it as api_reference).
# Usage: scripts/docs.sh [OUTPUT_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=$(realpath -m "${1:-$root/build/docs}")
command -v doxygen >/dev/null ||
  { echo "docs: needs doxygen (apt-get install doxygen; scripts/install_deps.sh installs it)" >&2; exit 1; }
version=$("$root/scripts/header_version.sh")
rm -rf "$out/html"
mkdir -p "$out"
log=$out/doxygen-warnings.log
# Doxygen resolves INPUT against its working directory: the source root.
if ! (cd "$root" && MDN_DOCS_OUTPUT="$out" MDN_DOCS_VERSION="$version" doxygen Doxyfile) 2>"$log"; then
  cat "$log" >&2
  echo "docs: doxygen reported the warnings above (every public name needs a comment)" >&2
  exit 1
fi
if [ -s "$log" ]; then cat "$log" >&2; echo "docs: doxygen warned" >&2; exit 1; fi
[ -f "$out/html/index.html" ] || { echo "docs: $out/html/index.html was not written" >&2; exit 1; }
echo "API reference $version: $out/html/index.html"
