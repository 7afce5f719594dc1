#!/usr/bin/env bash
# Installs the build into a temporary prefix, then builds and runs (a) a C program with
# pkg-config, (b) a C++17 program on the C++ header and (c) a CMake project with find_package(meshdenoise), both on the installed copy.
set -euo pipefail
build=$1 prefix=$2 here=$3
rm -rf "$prefix" "$prefix-consumer"
cmake --install "$build" --prefix "$prefix" >/dev/null
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig:$prefix/lib/x86_64-linux-gnu/pkgconfig:${PKG_CONFIG_PATH:-}"
libdir=$(pkg-config --variable=libdir meshdenoise)
test -f "$libdir/libmeshdenoise.so.0.1.0" && test -L "$libdir/libmeshdenoise.so.0"
test -f "$libdir/libmeshdenoise.a" && test -x "$prefix/bin/meshdenoise"

mkdir -p "$prefix-consumer"
# shellcheck disable=SC2046
cc -std=c11 -Wall -Wextra -pedantic -Werror "$here/consumer.c" -o "$prefix-consumer/pc" \
   $(pkg-config --cflags --libs meshdenoise) -lm -Wl,-rpath,"$libdir"
"$prefix-consumer/pc"
# The C++ header from the installed copy: a C++17 consumer through pkg-config.
cat >"$prefix-consumer/cpp.cpp" <<'CPP'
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
c++ -std=c++17 -Wall -Wextra -pedantic -Werror "$prefix-consumer/cpp.cpp" -o "$prefix-consumer/cpp" \
   $(pkg-config --cflags --libs meshdenoise) -Wl,-rpath,"$libdir"
"$prefix-consumer/cpp"

cmake -S "$here/cmake_consumer" -B "$prefix-consumer/cmake" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_BUILD_RPATH="$libdir" >/dev/null
cmake --build "$prefix-consumer/cmake" >/dev/null
"$prefix-consumer/cmake/consumer"
"$prefix-consumer/cmake/consumer_static"
# ldd's output through a variable: under pipefail, `ldd | grep -q` fails when grep exits first
# and ldd gets SIGPIPE.
loaded=$(ldd "$prefix-consumer/cmake/consumer")
grep -q "$libdir/libmeshdenoise.so.0" <<<"$loaded"
echo "install consumers ok"
