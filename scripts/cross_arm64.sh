#!/usr/bin/env bash
# Cross-builds the library for Linux on 64-bit ARM (aarch64) with Debian's gcc-aarch64-linux-gnu
# into build-arm64/: libmeshdenoise.so, the static archive, the C example and the cmocka tests
# (no tools: they need OpenMesh), and runs that test suite under qemu-user (the exports, the C
# example, every cmocka suite). cmocka comes from Debian's source package
# (scripts/cross_source.sh), so dpkg needs no foreign architecture. As root it installs the
# Debian packages it needs; otherwise it prints the apt-get command. Exits non-zero on any
# failure.
# --package: also the Debian packages for arm64 (scripts/build_deb.sh --arch arm64, into dist/),
# checked by tests/packaging/test_arm64_debs.sh.
set -euo pipefail
package=0
case "${1:-}" in
  "") ;;
  --package) package=1 ;;
  *) echo "usage: $0 [--package]" >&2; exit 2 ;;
esac
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build-arm64
triplet=aarch64-linux-gnu

"$root/scripts/install_deps.sh" arm64

cmocka=$build/cmocka
"$root/scripts/cross_source.sh" cmocka "$root/cmake/$triplet.cmake" "$cmocka" -DWITH_EXAMPLES=OFF -DUNIT_TESTING=OFF

# qemu runs the target's programs with the cross toolchain's libraries (-L: its sysroot).
cmake -S "$root" -B "$build" -DCMAKE_TOOLCHAIN_FILE="$root/cmake/$triplet.cmake" \
      -DCMAKE_BUILD_TYPE=Release -DMDN_BUILD_TOOLS=OFF -DMDN_TESTS_TARGET_ONLY=ON \
      -Dcmocka_DIR="$cmocka/prefix/lib/cmake/cmocka" \
      -DCMAKE_BUILD_RPATH="$cmocka/prefix/lib" \
      "-DCMAKE_CROSSCOMPILING_EMULATOR=qemu-aarch64;-L;/usr/$triplet" >/dev/null
cmake --build "$build" -j"$(nproc)"
echo "built (bytes):"
for file in "$build"/libmeshdenoise.so.*.*.* "$build/libmeshdenoise.a"; do
  printf '  %9d  %s\n' "$(stat -c %s "$file")" "${file#"$root"/}"
done
echo "libmeshdenoise.so: $($triplet-readelf -h "$build/libmeshdenoise.so" | sed -n "s/^ *Machine: *//p")"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)"
[ "$package" -eq 0 ] || "$root/scripts/build_deb.sh" --arch arm64
