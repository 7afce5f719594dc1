#!/usr/bin/env bash
# The ABI never changes silently (README, "Compatibility"). Builds the shared library with debug
# information (build-abi/; the optimised build has none, and abidw needs DWARF to see types),
# describes the ABI of its public header with abigail-tools' abidw and compares it with the
# committed baseline abi/meshdenoise.abi with abidiff:
#   - a removed or changed function, variable or type fails, with abidiff's report;
#   - an added one fails too, until the baseline is renewed and CHANGELOG.md lists it.
# First it proves the comparison can fail: a copy of the baseline without mdn_version_string
# must be reported as an incompatible change.
# Usage: scripts/check_abi.sh            compare with the baseline
#        scripts/check_abi.sh --update   write the baseline from the built library
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build-abi baseline=$root/abi/meshdenoise.abi
if ! command -v abidw >/dev/null || ! command -v abidiff >/dev/null; then
  if [ "$(id -u)" -eq 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends abigail-tools >/dev/null
  else
    echo "check_abi: needs abigail-tools (apt-get install abigail-tools)" >&2; exit 1
  fi
fi

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DMDN_BUILD_TOOLS=OFF \
      -DMDN_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target meshdenoise >/dev/null
library=$(readlink -f "$build/libmeshdenoise.so")
# The exported functions and the types they reach, declared in the public header (the handles
# stay opaque), without build paths: the same baseline from any checkout.
describe() {
  abidw --headers-dir "$root/include/meshdenoise" --drop-private-types --exported-interfaces-only \
        --no-show-locs --no-comp-dir-path --no-corpus-path "$library" | sed "s|$root/||g" >"$1"
}
describe "$build/meshdenoise.abi"

if [ "${1:-}" = "--update" ]; then
  mkdir -p "$(dirname "$baseline")"
  cp "$build/meshdenoise.abi" "$baseline"
  echo "check_abi: baseline $baseline written from $library; list the changes in CHANGELOG.md"
  exit 0
fi
[ -f "$baseline" ] || { echo "check_abi: no baseline $baseline (run with --update)" >&2; exit 1; }

# abidiff's exit status is a bit set: 1 error, 2 usage, 4 ABI change, 8 incompatible change.
compare() { abidiff --no-show-locs "$@" >"$build/abidiff.txt" 2>&1 && echo 0 || echo $?; }

sed -e "/<elf-symbol name='mdn_version_string'/d" \
    -e "/<function-decl name='mdn_version_string'/,/<\/function-decl>/d" "$baseline" >"$build/without-a-function.abi"
status=$(compare "$baseline" "$build/without-a-function.abi")
if [ $((status & 8)) -eq 0 ] || ! grep -q "mdn_version_string" "$build/abidiff.txt"; then
  cat "$build/abidiff.txt"
  echo "check_abi: FAIL: removing mdn_version_string from the baseline was not reported (status $status)" >&2
  exit 1
fi

status=$(compare "$baseline" "$build/meshdenoise.abi")
if [ "$status" -ne 0 ]; then
  cat "$build/abidiff.txt"
  if [ $((status & 3)) -ne 0 ]; then
    echo "check_abi: abidiff failed (status $status)" >&2
  elif [ $((status & 8)) -ne 0 ]; then
    echo "check_abi: FAIL: an incompatible ABI change (above); within a major version only" \
         "additions are allowed (README, Compatibility)" >&2
  else
    echo "check_abi: FAIL: the ABI changed (above). Only additions are allowed within a major" \
         "version; for those, renew the baseline with scripts/check_abi.sh --update and list" \
         "them in CHANGELOG.md" >&2
  fi
  exit 1
fi
echo "check_abi: $(grep -c "<elf-symbol name='mdn_" "$baseline") exported functions, ABI equal to $baseline"
