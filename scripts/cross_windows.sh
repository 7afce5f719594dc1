#!/usr/bin/env bash
# Cross-builds the library for 64-bit Windows with Debian's mingw-w64 into build-windows/:
# meshdenoise.dll with its import library, the static archive, the C example and the cmocka
# tests (no tools: they need OpenMesh). Where wine is installed, runs the test suite of the cross
# build under it: the C example, the cmocka tests, the DLL's exports. Debian has no cmocka for
# MinGW: scripts/cross_source.sh builds it from Debian's source package. As root it installs
# the Debian packages it needs; otherwise it prints the apt-get command. Exits non-zero on any
# failure.
# --package: also the zip for MSVC users, dist/meshdenoise-VERSION-windows-x64.zip: the headers,
# the DLL, meshdenoise.def and the MSVC import library meshdenoise.lib made from it (dlltool),
# a CMake config, the licences; checked (the .lib names exactly the DLL's mdn_* exports) and, under
# wine, consumed by a CMake project that finds it (tests/packaging/windows_consumer).
set -euo pipefail
package=0
for arg in "$@"; do
  case $arg in
    --package) package=1 ;;
    *) echo "usage: $0 [--package]" >&2; exit 2 ;;
  esac
done
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build-windows
jobs=$(nproc)

# ---- Debian packages -----------------------------------------------------------------------------
# dpkg-dev: apt-get source unpacks with dpkg-source. wine: the wrapper that runs wine64's loader.
# zip, unzip: the --package zip and its consumer.
build_packages=(cmake make dpkg-dev libeigen3-dev g++-mingw-w64-x86-64-posix
                gcc-mingw-w64-x86-64-posix zip unzip)
wine_packages=(wine wine64)
missing_of() {
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}
mapfile -t missing < <(missing_of "${build_packages[@]}" "${wine_packages[@]}")
if [ ${#missing[@]} -gt 0 ] && [ "$(id -u)" -eq 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
elif [ ${#missing[@]} -gt 0 ]; then
  mapfile -t missing_build < <(missing_of "${build_packages[@]}")
  if [ ${#missing_build[@]} -gt 0 ]; then
    echo "missing Debian packages; run as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  echo "without wine the build is not tested; as root: apt-get install ${missing[*]}" >&2
fi

# ---- cmocka for MinGW, from Debian's source package ----------------------------------------------
cmocka=$build/cmocka
"$root/scripts/cross_source.sh" cmocka "$root/cmake/mingw-w64.cmake" "$cmocka" \
  -DWITH_EXAMPLES=OFF -DUNIT_TESTING=OFF
# cmocka 1.1.5's cmocka-config.cmake names the import library cmocka.dll.a; its build writes
# libcmocka.dll.a.
cp "$cmocka/prefix/lib/libcmocka.dll.a" "$cmocka/prefix/lib/cmocka.dll.a"

# ---- the library, the C example and the tests ----------------------------------------------------
wine=$(command -v wine || true)
# Every program and the DLLs in one directory: Windows finds a program's DLLs beside it.
cmake -S "$root" -B "$build" -DCMAKE_TOOLCHAIN_FILE="$root/cmake/mingw-w64.cmake" \
      -DCMAKE_BUILD_TYPE=Release -DMDN_BUILD_TOOLS=OFF -DMDN_TESTS_TARGET_ONLY=ON \
      -Dcmocka_DIR="$cmocka/prefix/lib/cmake/cmocka" \
      -DCMAKE_RUNTIME_OUTPUT_DIRECTORY="$build/bin" \
      ${wine:+-DCMAKE_CROSSCOMPILING_EMULATOR="$wine"} >/dev/null
cmake --build "$build" -j"$jobs"
cp "$cmocka/prefix/bin/cmocka.dll" "$build/bin/"
echo "built (bytes):"
for file in "$build/bin/meshdenoise.dll" "$build/libmeshdenoise.dll.a" "$build/libmeshdenoise.a" \
            "$build"/bin/*.exe; do
  printf '  %9d  %s\n' "$(stat -c %s "$file")" "${file#"$root"/}"
done
# The programs need only the DLLs beside them and Windows' own: the MinGW runtime DLLs
# (libstdc++-6, libgcc_s_seh-1, libwinpthread-1) are linked in, and only their names start "lib".
for program in "$build"/bin/*.exe; do
  imported=$(x86_64-w64-mingw32-objdump -p "$program" | awk '/DLL Name:/ {print $3}' | sort)
  runtime=$(grep -iE '^lib' <<<"$imported" || true)
  [ -z "$runtime" ] || { echo "FAIL: $(basename "$program") imports $runtime" >&2; exit 1; }
done
echo "denoise_off.exe imports: $(x86_64-w64-mingw32-objdump -p "$build/bin/denoise_off.exe" |
                                 awk '/DLL Name:/ {printf "%s ", $3}')"

# ---- the package for MSVC users (--package) -------------------------------------------------------
if [ "$package" -eq 1 ]; then
  version=$("$root/scripts/header_version.sh")
  name=meshdenoise-$version-windows-x64
  stage=$build/package/$name
  rm -rf "$build/package"
  mkdir -p "$stage/bin" "$stage/lib/cmake/meshdenoise" "$stage/include/meshdenoise"
  x86_64-w64-mingw32-strip -o "$stage/bin/meshdenoise.dll" "$build/bin/meshdenoise.dll"
  # (Not meshdenoise_io.h: libmeshdenoise-io is not built for Windows.)
  cp "$root/include/meshdenoise/meshdenoise.h" "$root/include/meshdenoise/meshdenoise.hpp" \
     "$stage/include/meshdenoise/"
  cp "$root/LICENSE" "$root/THIRD-PARTY.md" "$root/CHANGELOG.md" "$stage/"
  # The .def lists the DLL's exports as its export table has them; dlltool makes the import
  # library MSVC's link.exe reads from it.
  { echo "LIBRARY meshdenoise.dll"; echo "EXPORTS"
    x86_64-w64-mingw32-objdump -p "$build/bin/meshdenoise.dll" |
      sed -n '/\[Ordinal\/Name Pointer\] Table/,/^$/p' | sed '1d' | awk 'NF {print "    " $NF}'
  } >"$stage/lib/meshdenoise.def"
  # (In lib/: dlltool names the import descriptor after the output path, _head_meshdenoise_lib.)
  (cd "$stage/lib" && x86_64-w64-mingw32-dlltool --machine i386:x86-64 --input-def meshdenoise.def \
     --dllname meshdenoise.dll --output-lib meshdenoise.lib)
  "$root/tests/check_import_lib.sh" "$stage/lib/meshdenoise.lib" "$stage/bin/meshdenoise.dll"
  cp "$root/cmake/meshdenoise-windows-config.cmake" \
     "$stage/lib/cmake/meshdenoise/meshdenoise-config.cmake"
  cmake -DVERSION="$version" -DOUT="$stage/lib/cmake/meshdenoise/meshdenoise-config-version.cmake" \
        -P "$root/cmake/write_version_file.cmake"
  mkdir -p "$root/dist"
  rm -f "$root/dist/$name.zip"
  (cd "$build/package" && zip -qr "$root/dist/$name.zip" "$name")
  echo "package: dist/$name.zip ($(stat -c %s "$root/dist/$name.zip") bytes)"
  # A consumer of the unzipped package, linking meshdenoise.lib through the package's config
  # (named by meshdenoise_DIR: the toolchain file confines package searches to its sysroot).
  consumer=$build/consumer
  rm -rf "$consumer"
  mkdir -p "$consumer"
  unzip -q "$root/dist/$name.zip" -d "$consumer"
  cmake -S "$root/tests/packaging/windows_consumer" -B "$consumer/build" \
        -DCMAKE_TOOLCHAIN_FILE="$root/cmake/mingw-w64.cmake" -DCMAKE_BUILD_TYPE=Release \
        -Dmeshdenoise_DIR="$consumer/$name/lib/cmake/meshdenoise" >/dev/null
  cmake --build "$consumer/build" >/dev/null
  cp "$consumer/$name/bin/meshdenoise.dll" "$consumer/build/"
fi

# ---- under wine ----------------------------------------------------------------------------------
if [ -z "$wine" ]; then
  echo "wine is not installed: nothing was run"
  exit 0
fi
export WINEPREFIX=$build/wine WINEDEBUG=-all WINEARCH=win64
# No Mono or Gecko installer prompts, and no X display: the tests are console programs.
export WINEDLLOVERRIDES="mscoree,mshtml="
unset DISPLAY WAYLAND_DISPLAY
if [ ! -d "$WINEPREFIX" ]; then
  echo "creating the wine prefix $WINEPREFIX"
  start=$(date +%s)
  "$wine" wineboot --init
  wineserver --wait
  echo "wine prefix created in $(($(date +%s) - start)) s"
fi
# One test at a time: parallel wine starts race for the wineserver ("wine client error: recvmsg:
# Connection reset by peer", seen once in CI).
ctest --test-dir "$build" --output-on-failure -j1
if [ "$package" -eq 1 ]; then
  "$wine" "$consumer/build/consumer.exe"
  echo "the package's consumer ran under wine"
fi
