#!/usr/bin/env bash
# README stays true: its parameter table is the library's table, and its C example compiles and
# runs verbatim against the built library. Usage: check_readme.sh README CLI INCLUDE_DIR LIB_DIR
set -euo pipefail
readme=$1 cli=$2 include=$3 libdir=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
block() { sed -n "/<!-- $1 -->/,/<!-- \/$1 -->/p" "$readme" | sed '1d;$d'; }

"$cli" --parameters-markdown | sed '/^$/d' >"$work/expected"
block parameters | sed '/^$/d' >"$work/actual"
if ! diff -u "$work/expected" "$work/actual"; then
  echo "README's parameter table differs from 'meshdenoise --parameters-markdown'"; exit 1
fi
echo "ok   parameter table matches the library"

block c-example | sed '1d;$d' >"$work/example.c" # drop the ``` fences
cc -std=c11 -Wall -Wextra -pedantic -Werror -I"$include" "$work/example.c" -o "$work/example" \
   -L"$libdir" -lmeshdenoise -Wl,-rpath,"$libdir"
"$work/example" | tee "$work/out"
grep -q "top vertex now at z = " "$work/out"
echo "ok   C example compiles and runs"

root=$(dirname "$readme")
block python-example | sed '1d;$d' >"$work/example.py"
diff -u "$root/bindings/python/example.py" "$work/example.py" ||
  { echo "README's Python example differs from bindings/python/example.py (which the tests run)"; exit 1; }
echo "ok   Python example is bindings/python/example.py"

# The Rust example is the safe crate's documentation example (compiled by cargo test), less
# rustdoc's hidden '# ' lines.
sed -n '/^\/\/! ```no_run/,/^\/\/! ```$/p' "$root/bindings/rust/meshdenoise/src/lib.rs" | sed '1d;$d' |
  sed -E 's|^//! ?||' | grep -vE '^#( |$)' >"$work/doc.rs"
block rust-example | sed '1d;$d' >"$work/readme.rs"
diff -u "$work/doc.rs" "$work/readme.rs" ||
  { echo "README's Rust example differs from the crate documentation example"; exit 1; }
echo "ok   Rust example is the crate's documentation example"
