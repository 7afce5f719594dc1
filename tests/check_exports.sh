#!/usr/bin/env bash
# The shared object exports only the C API (mdn_*), carries SONAME libmeshdenoise.so.0 and needs
# no OpenMP runtime (libgomp reads OMP_* variables and prints; the library does neither).
# A Windows DLL (cross builds; OBJDUMP the target's objdump): the same exports, and it imports
# no MinGW runtime DLL (libstdc++, libgcc, winpthread are linked in), so it runs alone.
# Usage: check_exports.sh LIBRARY [OBJDUMP]
set -euo pipefail
lib=$1 objdump=${2:-objdump}
if [[ $lib == *.dll ]]; then
  dump=$("$objdump" -p "$lib")
  # The names follow the line "[Ordinal/Name Pointer] Table", up to the next empty line.
  symbols=$(sed -n '/\[Ordinal\/Name Pointer\] Table/,/^$/p' <<<"$dump" | sed '1d' | awk 'NF {print $NF}')
else
  symbols=$(nm -D --defined-only "$lib" | awk '{print $3}')
fi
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
if [[ $lib == *.dll ]]; then
  imported=$(awk '/DLL Name:/ {print $3}' <<<"$dump")
  if grep -qiE '^lib' <<<"$imported"; then echo "imports a MinGW runtime DLL:"; echo "$imported"; exit 1; fi
  echo "exports ok: $(wc -l <<<"$exported") mdn_* functions; imports only $(tr "\n" " " <<<"$imported")"
  exit 0
fi
soname=$("$objdump" -p "$lib" | awk '/SONAME/ {print $2}')
[ "$soname" = "libmeshdenoise.so.0" ] || { echo "SONAME is '$soname'"; exit 1; }
needed=$("$objdump" -p "$lib" | awk '/NEEDED/ {print $2}')
if grep -qE 'gomp|libomp|iomp' <<<"$needed"; then echo "links an OpenMP runtime:"; echo "$needed"; exit 1; fi
echo "exports ok: $(wc -l <<<"$exported") mdn_* functions, SONAME $soname"
