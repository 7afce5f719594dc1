#!/usr/bin/env bash
# Installs the build into a temporary prefix, then builds and runs (a) a C program with
# pkg-config and (b) a CMake project with find_package(meshdenoise), both on the installed copy.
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
