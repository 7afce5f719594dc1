#!/usr/bin/env bash
# The arm64 Debian packages (scripts/build_deb.sh --arch arm64), checked on the build machine
# without installing them (that would need arm64 in dpkg): each is for arm64, depends on
# Debian's own package names only, holds AArch64 binaries in the multiarch directory; unpacked
# into a folder, the CLI runs under qemu-user (--version, a denoise), the C consumer builds
# with the -dev package's pkg-config file and the cross compiler and runs, and the man page is
# the CLI's.
# Usage: test_arm64_debs.sh VERSION DIST_DIR OPENMESH_LIB_DIR WORK
set -euo pipefail
version=$1 dist=$2 openmesh=$3 work=$4
here=$(cd "$(dirname "$0")" && pwd)
triplet=aarch64-linux-gnu
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work/root"

for package in libmeshdenoise0 libmeshdenoise-dev meshdenoise-tools; do
  deb=$dist/${package}_${version}_arm64.deb
  [ -f "$deb" ] || fail "no $deb"
  [ "$(dpkg-deb -f "$deb" Architecture)" = arm64 ] || fail "$deb is not for arm64"
  depends=$(dpkg-deb -f "$deb" Depends)
  grep -qE ':arm64|-cross' <<<"$depends" && fail "$package depends on build-machine names: $depends"
  dpkg-deb -x "$deb" "$work/root"
  echo "ok   $package: arm64, Depends: $depends"
done
grep -q 'libopenmesh1' <<<"$(dpkg-deb -f "$dist/meshdenoise-tools_${version}_arm64.deb" Depends)" ||
  fail "meshdenoise-tools does not depend on libopenmesh1"

lib=$work/root/usr/lib/$triplet
for binary in "$lib/libmeshdenoise.so.$version" "$lib/libmeshdenoise-io.so.$version" "$work/root/usr/bin/meshdenoise"; do
  machine=$($triplet-readelf -h "$binary" | sed -n 's/^ *Machine: *//p')
  [ "$machine" = AArch64 ] || fail "$binary: machine $machine"
done
test -L "$lib/libmeshdenoise.so.0" && test -f "$lib/libmeshdenoise.a" || fail "no SONAME link or archive in $lib"
test -f "$lib/cmake/meshdenoise/meshdenoiseConfig.cmake" || fail "no CMake package file"
echo "ok   AArch64 binaries in usr/lib/$triplet, the SONAME link, the archive, the CMake files"

# Programs of the packages run under qemu-user with the target's loader and libraries, the
# unpacked packages' and OpenMesh's (built from Debian's source for the packages).
run() { qemu-aarch64 -L "/usr/$triplet" -E LD_LIBRARY_PATH="$lib:$openmesh" "$@"; }
run "$work/root/usr/bin/meshdenoise" --version | grep -q "^meshdenoise $version" || fail "the CLI's --version"
summary=$(run "$work/root/usr/bin/meshdenoise" --generate box --add-noise 0.2 -o "$work/box.off" --tsv -q)
grep -q 'vertices=' <<<"$summary" && [ -s "$work/box.off" ] || fail "the CLI did not denoise: $summary"
echo "ok   the packaged CLI denoises under qemu-user: $(cut -f1-4 <<<"$summary" | tr '\t' ' ')"
zcat "$work/root/usr/share/man/man1/meshdenoise.1.gz" | grep -q 'gradient-nlm' || fail "the man page lacks the methods"
echo "ok   the man page (written by the arm64 CLI under qemu-user)"

# pkg-config of the -dev package, its paths taken inside the unpacked folder (a sysroot).
flags=$(PKG_CONFIG_SYSROOT_DIR="$work/root" PKG_CONFIG_LIBDIR="$lib/pkgconfig" pkg-config --cflags --libs meshdenoise)
$triplet-gcc -std=c11 -Wall -Wextra -pedantic -Werror "$here/consumer.c" -o "$work/consumer" $flags -lm
run "$work/consumer" || fail "the C consumer failed under qemu-user"
echo "ok   the C consumer builds with the -dev package's pkg-config file and runs"
