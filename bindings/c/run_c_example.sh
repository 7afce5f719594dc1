#!/usr/bin/env bash
# Runs the built C example on generated OFF files in WORK_DIR and checks what it writes and how
# it fails: check_c_example.sh on the host, and the cross builds' tests under an emulator
# (PROGRAM may be several words, e.g. `wine denoise_off.exe`).
# Usage: run_c_example.sh WORK_DIR PROGRAM...
set -euo pipefail
work=$1
shift
program=("$@")

mkdir -p "$work"
rm -f "$work/out.off" "$work/x.off"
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
"${program[@]}" "$work/cube.off" "$work/out.off"
# Windows writes text files with CRLF line ends.
tr -d '\r' <"$work/out.off" >"$work/out-lf.off"
[ "$(head -n 2 "$work/out-lf.off" | tr '\n' ' ')" = "OFF 8 12 0 " ] ||
  { echo "FAIL: bad output header" >&2; exit 1; }
awk 'NR >= 3 && NR <= 10 { if (NF != 3) bad = 1; for (i = 1; i <= NF; ++i) if ($i != $i + 0) bad = 1 }
     NR > 10 { if ($1 != 3) bad = 1 } END { exit bad || NR != 22 }' "$work/out-lf.off" ||
  { echo "FAIL: malformed output" >&2; cat "$work/out.off" >&2; exit 1; }
cmp -s "$work/cube.off" "$work/out-lf.off" && { echo "FAIL: nothing moved" >&2; exit 1; }

# Errors: a clear message from mdn_last_error and a failing exit status.
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n' >"$work/bad.off"
if "${program[@]}" "$work/bad.off" "$work/x.off" 2>"$work/err.txt"; then
  echo "FAIL: accepted a bad index" >&2; exit 1
fi
grep -q "invalid mesh: triangle 0 uses vertex 7" "$work/err.txt" ||
  { echo "FAIL: unclear message: $(cat "$work/err.txt")" >&2; exit 1; }
if "${program[@]}" "$work/missing.off" "$work/x.off" 2>/dev/null; then
  echo "FAIL: accepted a missing file" >&2; exit 1
fi
echo "c example ok"
