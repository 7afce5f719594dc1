#!/usr/bin/env bash
# Prints the library's version, MAJOR.MINOR.PATCH, as include/meshdenoise/meshdenoise.h defines
# it: the one version the packages, the wheel, the npm package and the documents take.
set -euo pipefail
sed -n 's/^#define MDN_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]*\)$/\2/p' \
    "$(cd "$(dirname "$0")/.." && pwd)/include/meshdenoise/meshdenoise.h" | paste -sd.
