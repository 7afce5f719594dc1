#!/usr/bin/env bash
# README stays the front door and stays true: at most 250 lines, its sections in order (install,
# quick starts, results, documentation), one results table of at most 10 rows, and every quick
# start at most 25 lines and working as written: the C and C++ programs compile and run against
# the built library, the Python example is bindings/python/example.py (which the Python tests
# run), the Rust example is the safe crate's documentation example (which cargo test compiles),
# and the command lines run in an empty directory with the built CLI first on PATH.
# Usage: check_readme.sh README CLI INCLUDE_DIR LIB_DIR [CXX]
set -euo pipefail
readme=$1 cli=$(realpath "$2") include=$3 libdir=$4 cxx=${5:-c++}
root=$(cd "$(dirname "$readme")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
block() { sed -n "/<!-- $1 -->/,/<!-- \/$1 -->/p" "$readme" | sed '1d;$d'; }
code() { block "$1" | sed '1d;$d'; } # the block less its ``` fences

lines=$(wc -l <"$readme")
[ "$lines" -le 250 ] || fail "README.md has $lines lines (at most 250)"
order=$(grep -E '^## ' "$readme" | tr '\n' '|')
[ "$order" = "## Install|## Quick starts|## Results|## Documentation|" ] ||
  fail "README's sections are '$order'"
rows=$(block results-table | grep -c '^| ' || true)
[ "$rows" -ge 3 ] && [ "$rows" -le 12 ] || fail "the results table has $((rows - 2)) rows (at most 10)"
for example in c-example cpp-example python-example rust-example cli-example; do
  n=$(code "$example" | wc -l)
  [ "$n" -gt 0 ] || fail "README has no $example block"
  [ "$n" -le 25 ] || fail "README's $example has $n lines (at most 25)"
done
echo "ok   README: $lines lines, sections in order, quick starts of at most 25 lines"

code c-example >"$work/example.c"
cc -std=c11 -Wall -Wextra -pedantic -Werror -I"$include" "$work/example.c" -o "$work/example" \
   -L"$libdir" -lmeshdenoise -Wl,-rpath,"$libdir"
"$work/example" | tee "$work/out"
grep -q "top vertex now at z = " "$work/out"
echo "ok   C example compiles and runs"

code cpp-example >"$work/example.cpp"
"$cxx" -std=c++17 -Wall -Wextra -pedantic -Werror -I"$include" "$work/example.cpp" \
       -o "$work/example-cpp" -L"$libdir" -lmeshdenoise -Wl,-rpath,"$libdir"
"$work/example-cpp" | tee "$work/out-cpp"
grep -q "top vertex now at z = " "$work/out-cpp"
echo "ok   C++ example compiles and runs"

code python-example >"$work/example.py"
diff -u "$root/bindings/python/example.py" "$work/example.py" ||
  fail "README's Python example differs from bindings/python/example.py (which the tests run)"
echo "ok   Python example is bindings/python/example.py"

# The Rust example is the safe crate's documentation example (compiled by cargo test), less
# rustdoc's hidden '# ' lines.
sed -n '/^\/\/! ```no_run/,/^\/\/! ```$/p' "$root/bindings/rust/meshdenoise/src/lib.rs" | sed '1d;$d' |
  sed -E 's|^//! ?||' | grep -vE '^#( |$)' >"$work/doc.rs"
code rust-example >"$work/readme.rs"
diff -u "$work/doc.rs" "$work/readme.rs" ||
  fail "README's Rust example differs from the crate documentation example"
echo "ok   Rust example is the crate's documentation example"

# The command lines, one after the other (a later line reads what an earlier one wrote).
[ "$(basename "$cli")" = meshdenoise ] || fail "the CLI is named $(basename "$cli"), not meshdenoise"
mkdir "$work/cli"
code cli-example >"$work/cli.sh"
(cd "$work/cli" && PATH="$(dirname "$cli"):$PATH" bash -euo pipefail "$work/cli.sh" >"$work/cli.log" 2>&1) ||
  { cat "$work/cli.log" >&2; fail "README's command lines failed"; }
echo "ok   command lines run ($(grep -c . "$work/cli.sh") lines)"
