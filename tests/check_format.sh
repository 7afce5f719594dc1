#!/usr/bin/env bash
# Every C/C++ file of the project is formatted by the committed .clang-format.
# Usage: check_format.sh SOURCE_DIR
set -euo pipefail
cd "$1"
command -v clang-format >/dev/null || { echo "clang-format is not installed (scripts/install_deps.sh)"; exit 1; }
mapfile -t files < <(find include src tests bindings bench -type f \( -name '*.c' -o -name '*.cpp' -o -name '*.h' -o -name '*.hpp' -o -name '*.inl' \) -not -path '*/target/*' | sort)
[ "${#files[@]}" -gt 40 ] || { echo "found only ${#files[@]} files"; exit 1; }
if clang-format --dry-run --Werror "${files[@]}"; then
  echo "ok   ${#files[@]} files formatted"
else
  echo "run: clang-format -i \$(git ls-files '*.c' '*.cpp' '*.h' '*.hpp' '*.inl')"; exit 1
fi
