#!/usr/bin/env bash
# Builds the library as WebAssembly with Debian's emscripten into the npm package
# (bindings/js: an ES module, the .wasm, TypeScript declarations), tests it with Node.js's test
# runner against the native CLI (MESHDENOISE_CLI, default build/src/tools/meshdenoise from
# scripts/build.sh), checks the declarations with tsc, runs the demo page's tests (web/: its
# mesh files, and the page in Debian's headless Chromium denoising the Fandisk, which needs
# scripts/fetch_data.sh), and packs the package offline into dist/meshdenoise-VERSION.tgz.
# Prints the sizes. As root it installs the Debian packages it
# needs; otherwise it prints the apt-get command. Exits non-zero on any failure.
# Usage: scripts/build_wasm.sh [--no-test]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build-wasm
package=$build/package
run_tests=1
[ "${1:-}" = "--no-test" ] && run_tests=0

"$root/scripts/install_deps.sh" wasm
# Debian's emscripten runs its JavaScript tools with node-acorn from /usr/share/nodejs, where a
# Node.js not from Debian does not look.
export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH}

emcmake cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release \
        -DEigen3_DIR=/usr/share/eigen3/cmake >/dev/null
cmake --build "$build" -j"$(nproc)"

# The package: the sources of bindings/js, the module built above, the licence.
version=$("$root/scripts/header_version.sh")
declared=$(node -p "require('$root/bindings/js/package.json').version")
if [ "$declared" != "$version" ]; then
  echo "bindings/js/package.json says version $declared, the header $version" >&2
  exit 1
fi
rm -rf "$package"
mkdir -p "$package"
cp -r "$root/bindings/js/package.json" "$root/bindings/js/README.md" "$root/bindings/js/index.d.ts" \
      "$root/bindings/js/example.mjs" "$root/bindings/js/src" "$root/bindings/js/test" "$package/"
cp "$root/LICENSE" "$package/"
mkdir -p "$package/src/wasm"
cp "$build/bindings/js/wasm/meshdenoise.mjs" "$build/bindings/js/wasm/meshdenoise.wasm" "$package/src/wasm/"

if [ "$run_tests" -eq 1 ]; then
  (cd "$package" && tsc --strict --noEmit --target es2022 --module es2022 --moduleResolution node \
                        --lib es2022,dom test/types/consumer.ts)
  echo "declarations: tsc --strict passed"
  export MESHDENOISE_CLI=${MESHDENOISE_CLI:-$root/build/src/tools/meshdenoise}
  if [ ! -x "$MESHDENOISE_CLI" ]; then
    echo "no native CLI at $MESHDENOISE_CLI (run scripts/build.sh, or set MESHDENOISE_CLI)" >&2
    exit 1
  fi
  (cd "$package" && npm test --silent)
  # The package README's example is example.mjs, which runs importing the package by its name
  # (a package may import itself).
  sed -n '/^<!-- js-example -->$/,/^<!-- \/js-example -->$/p' "$root/bindings/js/README.md" |
    sed '1,2d;$d' | sed '$d' | diff -u "$root/bindings/js/example.mjs" - ||
    { echo "bindings/js/README.md's example differs from bindings/js/example.mjs" >&2; exit 1; }
  (cd "$package" && node example.mjs)
  # The demo takes the package from build-wasm/package (a file: dependency, linked offline).
  (cd "$root/web" && npm install --offline --no-package-lock --no-audit --no-fund --silent && npm test --silent)
fi

mkdir -p "$root/dist"
tarball=$(cd "$package" && npm pack --offline --silent --pack-destination "$root/dist")
wasm=$package/src/wasm/meshdenoise.wasm
echo "packed dist/$tarball"
printf 'meshdenoise.wasm: %d bytes, %d gzipped (gzip -9)\n' "$(stat -c %s "$wasm")" \
       "$(gzip -9 -c "$wasm" | wc -c)"
