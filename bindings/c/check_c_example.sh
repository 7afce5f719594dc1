#!/usr/bin/env bash
# Installs the build into a prefix of its own (not the one test_install_consumers uses), builds
# denoise_off.c there with pkg-config as a user would, and runs it on generated OFF files.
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

# A cube of quads (fanned), with comments, the counts on the OFF line and a face colour.
cat >"$work/cube.off" <<'EOF'
OFF 8 6 12
# unit cube
0 0 0
1 0 0
1 1 0
0 1 0
0 0 1
1 0 1
1 1 1
0 1 1
4 0 3 2 1
4 4 5 6 7
4 0 1 5 4
4 1 2 6 5
4 2 3 7 6
4 3 0 4 7 255 0 0
EOF
"$work/denoise_off" "$work/cube.off" "$work/out.off"
[ "$(head -n 2 "$work/out.off" | tr '\n' ' ')" = "OFF 8 12 0 " ] ||
  { echo "FAIL: bad output header" >&2; exit 1; }
awk 'NR >= 3 && NR <= 10 { if (NF != 3) bad = 1; for (i = 1; i <= NF; ++i) if ($i != $i + 0) bad = 1 }
     NR > 10 { if ($1 != 3) bad = 1 } END { exit bad || NR != 22 }' "$work/out.off" ||
  { echo "FAIL: malformed output" >&2; cat "$work/out.off" >&2; exit 1; }
cmp -s "$work/cube.off" "$work/out.off" && { echo "FAIL: nothing moved" >&2; exit 1; }

# Errors: a clear message from mdn_last_error and a failing exit status.
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n' >"$work/bad.off"
if "$work/denoise_off" "$work/bad.off" "$work/x.off" 2>"$work/err.txt"; then
  echo "FAIL: accepted a bad index" >&2; exit 1
fi
grep -q "invalid mesh: triangle 0 uses vertex 7" "$work/err.txt" ||
  { echo "FAIL: unclear message: $(cat "$work/err.txt")" >&2; exit 1; }
if "$work/denoise_off" "$work/missing.off" "$work/x.off" 2>/dev/null; then
  echo "FAIL: accepted a missing file" >&2; exit 1
fi
echo "c example ok"
