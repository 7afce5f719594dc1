#!/usr/bin/env bash
# The shared object exports only the C API (mdn_*), carries SONAME libmeshdenoise.so.0 and needs
# no OpenMP runtime (libgomp reads OMP_* variables and prints; the library does neither).
set -euo pipefail
lib=$1
symbols=$(nm -D --defined-only "$lib" | awk '{print $3}')
others=$(grep -v '^mdn_' <<<"$symbols" || true)
if [ -n "$others" ]; then
  echo "exported symbols outside mdn_*:"; echo "$others" | head -20; exit 1
fi
header=$(dirname "$0")/../include/meshdenoise/meshdenoise.h
declared=$(grep -oE 'MDN_API [^(]*\b(mdn_[a-z0-9_]+)\(' "$header" | grep -oE 'mdn_[a-z0-9_]+\($' | tr -d '(' | sort -u)
exported=$(sort -u <<<"$symbols")
if [ "$declared" != "$exported" ]; then
  echo "header declarations and exports differ:"; diff <(echo "$declared") <(echo "$exported"); exit 1
fi
soname=$(objdump -p "$lib" | awk '/SONAME/ {print $2}')
[ "$soname" = "libmeshdenoise.so.0" ] || { echo "SONAME is '$soname'"; exit 1; }
needed=$(objdump -p "$lib" | awk '/NEEDED/ {print $2}')
if grep -qE 'gomp|libomp|iomp' <<<"$needed"; then echo "links an OpenMP runtime:"; echo "$needed"; exit 1; fi
echo "exports ok: $(wc -l <<<"$exported") mdn_* functions, SONAME $soname"
