#!/usr/bin/env bash
# Builds the crates' documentation (cargo doc: no warning, no undocumented public item), then
# runs the Rust workspace's tests and its OFF example, first against the build tree's library
# (MESHDENOISE_LIB_DIR; the tests also with the `static` feature), then against a copy installed
# with cmake --install: once more through MESHDENOISE_LIB_DIR, and once through pkg-config alone.
# Each binary carries an rpath (set by build.rs), so nothing needs LD_LIBRARY_PATH; ldd checks
# which library the example loads. Last, a throwaway dependent crate (a path dependency on
# meshdenoise) is run with cargo run, found through pkg-config at build time and nothing at run
# time: linked dynamically (it must map the installed library) and with its `static` feature
# (it must not depend on libmeshdenoise, whether started by cargo or by hand).
# Usage: check_rust.sh CARGO CMAKE BUILD_DIR BUILT_LIB_DIR WORK_DIR RUST_SOURCE_DIR
set -euo pipefail
cargo=$1 cmake=$2 build=$3 built_libdir=$4 work=$5 source=$6

mkdir -p "$work"
rm -rf "$work/prefix" "$work/off"
mkdir "$work/off"
export CARGO_TARGET_DIR="$work/target" CARGO_TERM_COLOR=never
unset LD_LIBRARY_PATH MESHDENOISE_LIB_DIR
cd "$source"

# A cube of 6 quads (fanned into 12 triangles), with a comment and a face colour.
cat >"$work/off/cube.off" <<'EOF'
OFF
# unit cube, quads
8 6 12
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

example() { # example LABEL EXPECTED_LIBDIR [cargo environment...]
  local label=$1 libdir=$2 out="$work/off/$1.off"
  shift 2
  env "$@" "$cargo" run --offline -q --example denoise -- "$work/off/cube.off" "$out"
  [ "$(head -n 2 "$out" | tr '\n' ' ')" = "OFF 8 12 0 " ] || { echo "FAIL: bad $out" >&2; exit 1; }
  [ "$(wc -l <"$out")" -eq 22 ] || { echo "FAIL: $out has $(wc -l <"$out") lines" >&2; exit 1; }
  # (ldd's output goes through a variable: `ldd | grep -q` can fail under pipefail by SIGPIPE)
  local loaded
  loaded=$(ldd "$CARGO_TARGET_DIR/debug/examples/denoise")
  grep -q "$libdir/libmeshdenoise.so.0" <<<"$loaded" ||
    { echo "FAIL: the $label example does not load $libdir/libmeshdenoise.so.0" >&2; exit 1; }
  if env "$@" "$cargo" run --offline -q --example denoise -- "$work/off/missing.off" "$out" 2>/dev/null
  then echo "FAIL: the example accepted a missing file" >&2; exit 1; fi
  echo "example ($label) ok"
}

echo "== documentation: cargo doc, every warning an error (both crates deny missing_docs)"
doc_log=$work/doc.log
if ! MESHDENOISE_LIB_DIR="$built_libdir" RUSTDOCFLAGS="-D warnings" \
     "$cargo" doc --offline --no-deps >"$doc_log" 2>&1 || grep -q '^warning' "$doc_log"; then
  cat "$doc_log" >&2
  echo "FAIL: cargo doc warned or failed" >&2
  exit 1
fi
echo "cargo doc ok"

echo "== against the build tree: $built_libdir"
MESHDENOISE_LIB_DIR="$built_libdir" "$cargo" test --offline
MESHDENOISE_LIB_DIR="$built_libdir" "$cargo" test --offline -q -p meshdenoise --features static
example build "$built_libdir" MESHDENOISE_LIB_DIR="$built_libdir"

echo "== against an installed copy"
"$cmake" --install "$build" --prefix "$work/prefix" >/dev/null
export PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig:$work/prefix/lib/x86_64-linux-gnu/pkgconfig"
libdir=$(pkg-config --variable=libdir meshdenoise)
libdir=$(cd "$libdir" && pwd) # pkg-config gives <prefix>/lib/pkgconfig/../../lib
MESHDENOISE_LIB_DIR="$libdir" "$cargo" test --offline
example installed "$libdir" MESHDENOISE_LIB_DIR="$libdir"

echo "== found through pkg-config only"
example pkg-config "$work/prefix/lib" PKG_CONFIG_PATH="$PKG_CONFIG_PATH"

echo "== a dependent crate, run by cargo run with no library path set"
dependent=$work/dependent
rm -rf "$dependent"
mkdir -p "$dependent/src"
cat >"$dependent/Cargo.toml" <<EOF
[package]
name = "meshdenoise-dependent"
version = "0.0.0"
edition = "2021"
publish = false

[features]
static = ["meshdenoise/static"]

[dependencies]
meshdenoise = { path = "$source/meshdenoise" }

[workspace]
EOF
# Denoises a tetrahedron, then prints the libmeshdenoise files mapped into the process.
cat >"$dependent/src/main.rs" <<'EOF'
use meshdenoise::Method;

fn main() {
    let vertices = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -1.0, -1.0]];
    let triangles = [[0, 1, 2], [0, 3, 1], [1, 3, 2], [0, 2, 3]];
    let smooth = meshdenoise::denoise(&vertices, &triangles, Method::Taubin).expect("denoise");
    assert!(smooth.len() == 4 && smooth != vertices);
    let maps = std::fs::read_to_string("/proc/self/maps").expect("/proc/self/maps");
    let mut mapped: Vec<&str> = maps
        .lines()
        .filter_map(|line| line.split_whitespace().nth(5))
        .filter(|path| path.contains("libmeshdenoise"))
        .collect();
    mapped.dedup();
    println!("denoised; mapped: [{}]", mapped.join(" "));
}
EOF
run_dependent() { # run_dependent [cargo run arguments...]: prints the dependent's output
  (cd "$dependent" && "$cargo" run --offline -q "$@")
}
installed=$(realpath "$libdir/libmeshdenoise.so.0")
out=$(run_dependent)
echo "dynamic: $out"
[ "$out" = "denoised; mapped: [$installed]" ] ||
  { echo "FAIL: the dynamic dependent did not run on $installed" >&2; exit 1; }
out=$(run_dependent --features static)
echo "static: $out"
[ "$out" = "denoised; mapped: []" ] ||
  { echo "FAIL: the static dependent mapped a shared libmeshdenoise" >&2; exit 1; }
binary=$CARGO_TARGET_DIR/debug/meshdenoise-dependent
needed=$(ldd "$binary")
if grep -q libmeshdenoise <<<"$needed"; then
  echo "FAIL: the static dependent depends on libmeshdenoise: $needed" >&2
  exit 1
fi
[ "$("$binary")" = "denoised; mapped: []" ] || { echo "FAIL: $binary alone" >&2; exit 1; }
echo "dependent crate ok (dynamic through cargo run; static standalone)"
echo "rust binding ok"
