#!/usr/bin/env bash
# Builds and runs, against an installed copy of the library: (a) a C program with pkg-config,
# (b) a C++17 program on the C++ header, (c) a C program on libmeshdenoise-io (pkg-config
# meshdenoise-io), (d) a CMake project with find_package(meshdenoise 0.1),
# shared and static; checks that the package version file refuses what the compatibility policy
# says it must (README, "Compatibility"), and that the CLI, its man page and the documents are
# installed.
# Usage: test_consumers.sh BUILD PREFIX HERE   install the build tree into PREFIX (cmake --install)
#        test_consumers.sh --system WORK HERE  the copy under /usr (the Debian packages), which
#                                              pkg-config and CMake find with no hints
set -euo pipefail
if [ "$1" = "--system" ]; then
  prefix=/usr work=$2 here=$3
  rm -rf "$work"
  cmake_hints=()
  docdir=/usr/share/doc/libmeshdenoise-dev
else
  build=$1 prefix=$2 here=$3
  work=$prefix-consumer
  rm -rf "$prefix" "$work"
  cmake --install "$build" --prefix "$prefix" >/dev/null
  export PKG_CONFIG_PATH="$prefix/lib/pkgconfig:$prefix/lib/x86_64-linux-gnu/pkgconfig:${PKG_CONFIG_PATH:-}"
  cmake_hints=(-DCMAKE_PREFIX_PATH="$prefix")
  docdir=$prefix/share/doc/meshdenoise
fi
fail() { echo "FAIL: $*" >&2; exit 1; }
libdir=$(pkg-config --variable=libdir meshdenoise)
version=$(pkg-config --modversion meshdenoise)
test -f "$libdir/libmeshdenoise.so.$version" && test -L "$libdir/libmeshdenoise.so.0" ||
  fail "no libmeshdenoise.so.$version with its SONAME link in $libdir"
test -f "$libdir/libmeshdenoise.a" || fail "no libmeshdenoise.a in $libdir"
[ "$("$prefix/bin/meshdenoise" --version | head -1)" = "meshdenoise $version" ] ||
  fail "$prefix/bin/meshdenoise --version does not say $version"
man=$(find "$prefix/share/man/man1" -name 'meshdenoise.1*' | head -n 1)
[ -n "$man" ] || fail "no man page under $prefix/share/man/man1"
case "$man" in *.gz) page=$(gzip -dc "$man") ;; *) page=$(cat "$man") ;; esac
grep -q '^\.SH PARAMETERS' <<<"$page" && grep -q 'patch_similarity' <<<"$page" ||
  fail "the man page lacks the parameter table"
for doc in copyright README.md CHANGELOG.md THIRD-PARTY.md docs/parameters.md; do
  name=$doc
  [ "$doc" = copyright ] && [ "$prefix" != /usr ] && name=LICENSE
  test -f "$docdir/$name" || test -f "$docdir/$name.gz" || fail "no $docdir/$name"
done
# The API reference, wherever Doxygen could build it.
if command -v doxygen >/dev/null; then
  test -f "$docdir/html/index.html" || fail "no API reference $docdir/html/index.html"
fi
# The licence notices of the code in the binaries that is not ours (THIRD-PARTY.md).
if [ "$prefix" = /usr ]; then
  for package in libmeshdenoise0 libmeshdenoise-dev meshdenoise-tools; do
    grep -q 'MPL-2.0' "/usr/share/doc/$package/copyright" && grep -q 'Eigen' "/usr/share/doc/$package/copyright" ||
      fail "/usr/share/doc/$package/copyright does not name Eigen's MPL-2.0"
  done
fi

mkdir -p "$work"
rpath=()
[ "$prefix" != /usr ] && rpath=(-Wl,-rpath,"$libdir")
# shellcheck disable=SC2046
cc -std=c11 -Wall -Wextra -pedantic -Werror "$here/consumer.c" -o "$work/pc" \
   $(pkg-config --cflags --libs meshdenoise) -lm "${rpath[@]}"
"$work/pc"
# The C++ header from the installed copy: a C++17 consumer through pkg-config.
cat >"$work/cpp.cpp" <<'CPP'
#include <meshdenoise/meshdenoise.hpp>
#include <cstdio>
int main() {
    const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const std::uint32_t triangles[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    meshdenoise::Mesh mesh(xyz, 4, triangles, 4);
    mesh.denoise(meshdenoise::Params(meshdenoise::Method::Taubin).set("iterations", 2));
    std::printf("C++ consumer ok: library %s, %zu vertices\n", meshdenoise::version().c_str(),
                mesh.vertices().size() / 3);
}
CPP
# shellcheck disable=SC2046
c++ -std=c++17 -Wall -Wextra -pedantic -Werror "$work/cpp.cpp" -o "$work/cpp" \
   $(pkg-config --cflags --libs meshdenoise) "${rpath[@]}"
"$work/cpp"

# libmeshdenoise-io from the installed copy: a C consumer through pkg-config meshdenoise-io
# writes and reads back a PLY with a comment.
cat >"$work/io.c" <<'C'
#include <meshdenoise/meshdenoise_io.h>
#include <stdio.h>
int main(int argc, char **argv) {
    const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const uint32_t triangles[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    mdn_io_file *file = NULL;
    if (argc < 2 || mdn_io_create(xyz, 4, triangles, 4, &file) != MDN_OK ||
        mdn_io_write(file, argv[1], MDN_IO_ENCODING_BINARY) != MDN_OK)
        return 1;
    mdn_io_destroy(file);
    if (mdn_io_read(argv[1], &file) != MDN_OK || mdn_io_triangle_count(file) != 4) return 1;
    printf("io consumer ok: %zu vertices from %s (%s)\n", mdn_io_vertex_count(file), argv[1],
           mdn_io_is_binary(file) ? "binary" : "text");
    mdn_io_destroy(file);
    return 0;
}
C
test -f "$libdir/libmeshdenoise-io.so.$version" || fail "no libmeshdenoise-io.so.$version in $libdir"
# shellcheck disable=SC2046
cc -std=c11 -Wall -Wextra -pedantic -Werror "$work/io.c" -o "$work/io" \
   $(pkg-config --cflags --libs meshdenoise-io) "${rpath[@]}"
"$work/io" "$work/io.ply"

cmake -S "$here/cmake_consumer" -B "$work/cmake" "${cmake_hints[@]}" \
      -DCMAKE_BUILD_RPATH="$libdir" >/dev/null
cmake --build "$work/cmake" >/dev/null
"$work/cmake/consumer"
"$work/cmake/consumer_static"
# ldd's output through a variable: under pipefail, `ldd | grep -q` fails when grep exits first
# and ldd gets SIGPIPE.
loaded=$(ldd "$work/cmake/consumer")
grep -q "$libdir/libmeshdenoise.so.0" <<<"$loaded" || fail "the consumer does not load $libdir"

# The version file: SameMajorVersion. An older or equal request of the same major is met; a
# newer minor and another major are not.
IFS=. read -r major minor _ <<<"$version"
configure() { cmake -S "$here/cmake_consumer" -B "$work/version-$1" "${cmake_hints[@]}" \
                    -DMDN_REQUIRED_VERSION="$1" >"$work/version-$1.log" 2>&1; }
configure "$major.0" || fail "find_package(meshdenoise $major.0) refused $version"
for refused in "$major.$((minor + 1))" "$((major + 1)).0"; do
  if configure "$refused"; then fail "find_package(meshdenoise $refused) accepted $version"; fi
  grep -q "meshdenoise" "$work/version-$refused.log" || fail "no reason given for $refused"
done
echo "install consumers ok ($prefix, version $version)"
