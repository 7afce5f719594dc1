#!/usr/bin/env bash
# Debian packages of meshdenoise, built with dpkg-deb from CMake's install components
# (docs/building.md):
#   libmeshdenoise0      the shared object (component runtime)
#   libmeshdenoise-dev   headers, archive, the .so link, pkg-config and CMake files, README and
#                        CHANGELOG (component development + documentation)
#   meshdenoise-tools    the CLI and its man page (component tools)
# meshdenoise-eval (component evaluation, linked with CGAL's GPL packages) is left out.
# Dependencies come from dpkg-shlibdeps. Builds build-deb/ (prefix /usr, Debian's multiarch
# library directory) and writes dist/*.deb.
# Usage: scripts/build_deb.sh                 build the packages
#        scripts/build_deb.sh --install-test  also apt-get install them, run the install-consumer
#                                             test against /usr, then remove them (root only)
#        scripts/build_deb.sh --arch arm64    the packages for Linux on arm64, cross-built with
#                                             gcc-aarch64-linux-gnu into build-deb-arm64/ (OpenMesh
#                                             from Debian's source package; the man page written
#                                             by the CLI under qemu-user); tested by
#                                             tests/packaging/test_arm64_debs.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dist=$root/dist
install_test=0 cross=""
while [ $# -gt 0 ]; do
  case $1 in
    --install-test) install_test=1 ;;
    --arch) cross=$2; shift ;;
    *) echo "usage: $0 [--install-test] [--arch arm64]" >&2; exit 2 ;;
  esac
  shift
done
for tool in dpkg-deb dpkg-shlibdeps fakeroot; do
  command -v "$tool" >/dev/null && continue
  [ "$(id -u)" -eq 0 ] || { echo "build_deb: needs dpkg-dev and fakeroot (apt-get install dpkg-dev fakeroot)" >&2; exit 1; }
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends dpkg-dev fakeroot >/dev/null
done
configure=() shlib_paths=() strip=strip
if [ -z "$cross" ] || [ "$cross" = "$(dpkg --print-architecture)" ]; then
  build=$root/build-deb
  arch=$(dpkg --print-architecture) multiarch=$(dpkg-architecture -qDEB_HOST_MULTIARCH)
elif [ "$cross" = arm64 ]; then
  [ "$install_test" -eq 0 ] || { echo "build_deb: --install-test installs on this machine: not for arm64" >&2; exit 2; }
  build=$root/build-deb-arm64
  arch=arm64 multiarch=aarch64-linux-gnu strip=aarch64-linux-gnu-strip
  "$root/scripts/install_deps.sh" arm64
  toolchain=$root/cmake/$multiarch.cmake
  openmesh=$build/openmesh
  "$root/scripts/cross_source.sh" openmesh "$toolchain" "$openmesh" -DBUILD_APPS=OFF
  configure=(-DCMAKE_TOOLCHAIN_FILE="$toolchain" -DOpenMesh_DIR="$openmesh/prefix/lib/cmake/OpenMesh"
             -DCMAKE_BUILD_RPATH="$openmesh/prefix/lib"
             "-DCMAKE_CROSSCOMPILING_EMULATOR=qemu-aarch64;-L;/usr/$multiarch")
  # The cross toolchain's libraries (their shlibs files name the arm64 packages) and OpenMesh's.
  shlib_paths=(-l"/usr/$multiarch/lib" -l"$openmesh/prefix/lib")
else
  echo "build_deb: --arch $cross: only arm64 can be cross-built" >&2; exit 2
fi
stage=$build/stage

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr \
      -DCMAKE_INSTALL_LIBDIR="lib/$multiarch" -DMDN_BUILD_TESTS=OFF "${configure[@]}" >/dev/null
targets=(meshdenoise meshdenoise_static meshdenoise_io meshdenoise_cli meshdenoise_man_page)
# The API reference (Doxygen) goes into the -dev package where doxygen is installed.
if grep -q '^MDN_DOXYGEN:FILEPATH=/' "$build/CMakeCache.txt"; then targets+=(api_docs); fi
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt")

rm -rf "$stage" && mkdir -p "$stage" "$dist"
install_component() { # install_component PACKAGE COMPONENT...
  local package=$1
  shift
  for component in "$@"; do
    DESTDIR="$stage/$package" cmake --install "$build" --component "$component" >/dev/null
  done
}
install_component libmeshdenoise0 runtime
install_component libmeshdenoise-dev development documentation
install_component meshdenoise-tools tools
# Debian's places: documents under the package's own name, man pages compressed, no licence
# copy beside the copyright file (which carries LICENSE and THIRD-PARTY.md).
dev_doc=$stage/libmeshdenoise-dev/usr/share/doc
mv "$dev_doc/meshdenoise" "$dev_doc/libmeshdenoise-dev" && rm "$dev_doc/libmeshdenoise-dev/LICENSE"
gzip -9n "$stage/meshdenoise-tools/usr/share/man/man1/meshdenoise.1"
"$strip" --strip-unneeded "$stage/libmeshdenoise0/usr/lib/$multiarch/libmeshdenoise.so.$version" \
      "$stage/libmeshdenoise0/usr/lib/$multiarch/libmeshdenoise-io.so.$version" \
      "$stage/meshdenoise-tools/usr/bin/meshdenoise"

# Dependencies of the binaries: dpkg-shlibdeps reads a debian/control and, for our own
# library (not installed from a package), a shlibs.local line; a cross build also names the
# package of the OpenMesh built from source (Debian's libopenmesh1, as on the build machine) and
# runs dpkg-shlibdeps for the target (whose packages come back as NAME:arm64 or, from the cross
# toolchain's symbols files, NAME-arm64-cross: both are Debian's NAME on the target).
mkdir -p "$build/debian"
printf 'Source: meshdenoise\n\nPackage: meshdenoise-tools\nArchitecture: any\n' >"$build/debian/control"
printf 'libmeshdenoise 0 libmeshdenoise0 (>= %s)\n' "$version" >"$build/debian/shlibs.local"
shlib_environment=()
if [ "$arch" != "$(dpkg --print-architecture)" ]; then
  echo "libOpenMeshCore 9.0 libopenmesh1 (>= 9.0)" >>"$build/debian/shlibs.local"
  shlib_environment=(DEB_HOST_ARCH="$arch" DEB_HOST_MULTIARCH="$multiarch" DEB_HOST_GNU_TYPE="$multiarch")
fi
depends() { # depends BINARY... : the Depends line of those binaries
  (cd "$build" && env "${shlib_environment[@]}" dpkg-shlibdeps -O -l"$stage/libmeshdenoise0/usr/lib/$multiarch" \
     "${shlib_paths[@]}" "$@" 2>/dev/null) |
    sed -n "/^shlibs:Depends=/{s/^shlibs:Depends=//; s/:$arch\b//g; s/-$arch-cross\b//g; p}"
}

package() { # package NAME SECTION DEPENDS SUMMARY DESCRIPTION
  local name=$1 dir=$stage/$1
  mkdir -p "$dir/DEBIAN" "$dir/usr/share/doc/$name"
  # Machine-readable copyright: our licence, then THIRD-PARTY.md (the code compiled into the
  # binaries that is not ours, with its licence) as the header's comment, and the licences it
  # names that Debian keeps in /usr/share/common-licenses.
  {
    echo "Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/"
    echo "Upstream-Name: meshdenoise"
    echo "Comment:"
    sed 's/^$/./; s/^/ /' "$root/THIRD-PARTY.md"
    echo
    echo "Files: *"
    echo "Copyright: 2026, the meshdenoise authors"
    echo "License: BSD-3-Clause"
    sed 's/^$/./; s/^/ /' "$root/LICENSE"
    echo
    echo "License: MPL-2.0"
    echo " Eigen (compiled into the library). The full text is in"
    echo " /usr/share/common-licenses/MPL-2.0."
    echo
    echo "License: GPL-3+ with GCC-exception-3.1"
    echo " GCC's C++ runtime (libstdc++, libgcc), whose header templates are compiled in."
    echo " The GPL is in /usr/share/common-licenses/GPL-3; the GCC Runtime Library Exception"
    echo " lets code compiled with GCC be distributed under any licence."
    if [ "$name" = meshdenoise-tools ]; then
      echo
      echo "License: BSD-3-Clause-OpenMesh"
      echo " OpenMesh (header templates compiled into the CLI, which links libOpenMeshCore),"
      echo " BSD-3-Clause; see /usr/share/doc/libopenmesh-dev/copyright."
    fi
  } >"$dir/usr/share/doc/$name/copyright"
  cat >"$dir/DEBIAN/control" <<EOF
Package: $name
Version: $version
Architecture: $arch
Section: $2
Priority: optional
Maintainer: meshdenoise developers <meshdenoise@example.org>
Installed-Size: $(du -sk "$dir" | cut -f1)
Depends: $3
Description: $4
$(fold -s -w 78 <<<"$5" | sed 's/ *$//; s/^/ /')
EOF
  find "$dir" -type d -exec chmod 755 {} +
  fakeroot dpkg-deb --build -Zxz "$dir" "$dist/${name}_${version}_$arch.deb" >/dev/null
  echo "built $dist/${name}_${version}_$arch.deb ($(du -k "$dist/${name}_${version}_$arch.deb" | cut -f1) KiB)"
}
about="meshdenoise removes scanner noise from triangle meshes while keeping sharp features and \
volume: gradient-field non-local means (Wu, Xu and Xia 2011) with Poisson reconstruction, and \
the methods it is compared with (bilateral, vertex NLM, Taubin, Laplacian)."
# The shared library package runs ldconfig and tells dependents' dpkg-shlibdeps its name.
mkdir -p "$stage/libmeshdenoise0/DEBIAN"
echo "activate-noawait ldconfig" >"$stage/libmeshdenoise0/DEBIAN/triggers"
printf 'libmeshdenoise 0 libmeshdenoise0 (>= %s)\nlibmeshdenoise-io 0 libmeshdenoise0 (>= %s)\n' \
  "$version" "$version" >"$stage/libmeshdenoise0/DEBIAN/shlibs"
package libmeshdenoise0 libs \
  "$(depends "$stage/libmeshdenoise0/usr/lib/$multiarch/libmeshdenoise.so.$version" \
             "$stage/libmeshdenoise0/usr/lib/$multiarch/libmeshdenoise-io.so.$version")" \
  "mesh denoising library (gradient-field NLM): shared libraries" \
  "$about This package holds the shared library (C ABI, SONAME libmeshdenoise.so.0) and libmeshdenoise-io, its mesh files (SONAME libmeshdenoise-io.so.0)."
package libmeshdenoise-dev libdevel "libmeshdenoise0 (= $version)" \
  "mesh denoising library (gradient-field NLM): development files" \
  "$about This package holds the C and C++ headers, the static archive, pkg-config and CMake files."
package meshdenoise-tools graphics "$(depends "$stage/meshdenoise-tools/usr/bin/meshdenoise")" \
  "mesh denoising library (gradient-field NLM): command-line tool" \
  "$about This package holds the meshdenoise command (OBJ, OFF, PLY, STL) and its manual."

if [ "$arch" = arm64 ]; then
  "$root/tests/packaging/test_arm64_debs.sh" "$version" "$dist" "$openmesh/prefix/lib" "$build/test"
fi
[ "$install_test" -eq 1 ] || exit 0
[ "$(id -u)" -eq 0 ] || { echo "build_deb: --install-test installs packages: run as root" >&2; exit 1; }
packages=(libmeshdenoise0 libmeshdenoise-dev meshdenoise-tools)
# The machine is left as found: packages of meshdenoise that are already installed (a user's
# own) are not replaced, the test is skipped; afterwards exactly the packages this test brought
# (its own and any dependency apt-get pulled in) are purged, nothing else.
installed_packages() {
  dpkg-query -W -f='${binary:Package} ${db:Status-Status}\n' 2>/dev/null | awk '$2 == "installed" {print $1}' | sort
}
present=$(dpkg-query -W -f='${binary:Package} ${Version} ${db:Status-Status}\n' "${packages[@]}" 2>/dev/null |
          awk '$3 == "installed" {print $1, $2}' || true)
if [ -n "$present" ]; then
  echo "build_deb: --install-test skipped: meshdenoise packages are installed already ($(tr '\n' ' ' <<<"$present")); it would replace them"
  exit 0
fi
before=$(installed_packages)
remove() {
  local brought
  brought=$(comm -13 <(echo "$before") <(installed_packages))
  [ -z "$brought" ] || DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq $brought >/dev/null 2>&1 || true
}
trap remove EXIT
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
  "$dist/libmeshdenoise0_${version}_$arch.deb" "$dist/libmeshdenoise-dev_${version}_$arch.deb" \
  "$dist/meshdenoise-tools_${version}_$arch.deb" >/dev/null
dpkg-query -W "${packages[@]}"
"$root/tests/packaging/test_consumers.sh" --system "$build/consumers" "$root/tests/packaging"
