#!/usr/bin/env bash
# Installs the build into a prefix of its own (not the one test_install_consumers uses), builds
# denoise_off.c there with pkg-config as a user would, and runs it on generated OFF files
# (run_c_example.sh).
# Usage: check_c_example.sh CMAKE BUILD_DIR WORK_DIR SOURCE_FILE [CC]
set -euo pipefail
cmake=$1 build=$2 work=$3 source=$4 cc=${5:-cc}

rm -rf "$work"
mkdir -p "$work"
"$cmake" --install "$build" --prefix "$work/prefix" >/dev/null
export PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig:$work/prefix/lib/x86_64-linux-gnu/pkgconfig"
libdir=$(cd "$(pkg-config --variable=libdir meshdenoise)" && pwd)
# shellcheck disable=SC2046
"$cc" -std=c11 -Wall -Wextra -pedantic -Werror "$source" -o "$work/denoise_off" \
      $(pkg-config --cflags --libs meshdenoise) -Wl,-rpath,"$libdir"
loaded=$(ldd "$work/denoise_off") # not `ldd | grep -q`: SIGPIPE fails it under pipefail
grep -q "$libdir/libmeshdenoise.so.0" <<<"$loaded" ||
  { echo "FAIL: denoise_off does not load the installed library" >&2; exit 1; }

exec "$(dirname "$0")/run_c_example.sh" "$work" "$work/denoise_off"
