#!/usr/bin/env bash
# The meshdenoise command-line tool: help generated from the parameter table, every file format,
# parameter flags, and clear failures with a non-zero exit.
set -euo pipefail
cli=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0
check() { # description, then a command that must succeed
  local what=$1; shift
  if "$@" >"$work/out" 2>"$work/err"; then echo "ok   $what"; else echo "FAIL $what"; cat "$work/out" "$work/err"; fails=$((fails + 1)); fi
}
must_fail() { # description, expected message fragment (not empty), command
  local what=$1 message=$2; shift 2
  [ -n "$message" ] || { echo "FAIL $what: must_fail needs a message to look for"; fails=$((fails + 1)); return; }
  if "$@" >"$work/out" 2>"$work/err"; then echo "FAIL $what (exit 0)"; fails=$((fails + 1));
  elif ! grep -q -- "$message" "$work/err"; then echo "FAIL $what (message)"; cat "$work/err"; fails=$((fails + 1));
  else echo "ok   $what"; fi
}

"$cli" --help >"$work/help"
for flag in iterations lambda mu weights fix_boundary threads sigma_c sigma_s sigma_d patch_samples \
            search_radius h_scale normal_sigma reproject domain_smoothing reuse_domain barycenter_weight; do
  check "help lists --$flag" grep -q -- "--$flag" "$work/help"
done
for method in gradient-nlm bilateral vertex-nlm taubin laplacian; do
  check "help lists $method" grep -q "^  $method\$" "$work/help"
  check "$method runs" "$cli" --generate sphere --add-noise 0.2 --method "$method" -q
done
check "OMP_NUM_THREADS is not read: nothing printed for a bad value" bash -c "OMP_NUM_THREADS=abc '$cli' --generate sphere --add-noise 0.2 -q 2>'$work/omp' && [ ! -s '$work/omp' ]"
check "paper preset" "$cli" --generate box --add-noise 0.2 --method gradient-nlm --preset paper -q
check "help shows bounds" grep -q 'default 0.5, in \[1e-06, 1\]' "$work/help"

check "generate and write OFF" "$cli" --generate sphere --add-noise 0.2 --seed 3 --method taubin -o "$work/a.off" -q
for ext in obj ply stl off; do
  check "read OFF, write $ext" "$cli" "$work/a.off" --method laplacian --iterations 2 -o "$work/b.$ext"
  check "read $ext back" "$cli" "$work/b.$ext" --method taubin --iterations 1 -o "$work/c.off"
done
check "summary printed" bash -c "'$cli' '$work/a.off' --method taubin --weights cotangent --lambda 0.4 | grep -q 'volume ratio'"
check "noise summary against clean mesh" bash -c "'$cli' --generate box --add-noise 0.2 --method taubin | grep -q 'face normal error deg'"
check "seeded noise is reproducible" bash -c "'$cli' --generate torus --add-noise 0.3 --seed 5 --method taubin --noisy-output '$work/n1.off' -q >/dev/null && '$cli' --generate torus --add-noise 0.3 --seed 5 --method taubin --noisy-output '$work/n2.off' -q >/dev/null && cmp '$work/n1.off' '$work/n2.off'"

must_fail "unreadable file" "cannot read mesh file" "$cli" "$work/missing.off" --method taubin
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n' >"$work/bad.off"
must_fail "bad index in file" "has no faces" "$cli" "$work/bad.off" --method taubin
must_fail "unknown method" "unknown method 'gauss'" "$cli" "$work/a.off" --method gauss
must_fail "unknown parameter" "unknown option --sigma" "$cli" "$work/a.off" --method taubin --sigma 2
must_fail "out of bounds" "must lie in" "$cli" "$work/a.off" --method taubin --lambda 3
must_fail "not a number" "expects a number" "$cli" "$work/a.off" --method taubin --lambda abc
must_fail "bad choice" "valid options: uniform, cotangent" "$cli" "$work/a.off" --method taubin --weights fancy
must_fail "no preset" "has no preset" "$cli" "$work/a.off" --method taubin --preset paper
must_fail "no input" "give one input file" "$cli" --method taubin
must_fail "noise level not a number" "--add-noise expects a number, got 'abc'" "$cli" --generate box --add-noise abc
must_fail "integer with a suffix" "--iterations expects an integer, got '2x'" "$cli" --generate box --method taubin --iterations 2x
must_fail "negative seed" "--seed expects an integer in \[0," "$cli" --generate box --add-noise 0.1 --seed -1
must_fail "empty number" "--lambda expects a number, got ''" "$cli" --generate box --method taubin --lambda ''
check "choice by index" "$cli" --generate box --method taubin --weights 1 -q
check "help names the library's default method" grep -q "default: the library's, gradient-nlm" "$work/help"

echo "$fails failed"
[ "$fails" -eq 0 ]
