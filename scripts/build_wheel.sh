#!/usr/bin/env bash
# Builds the Python wheel dist/meshdenoise-VERSION-py3-none-PLATFORM.whl, offline, with the
# shared libraries inside the package (meshdenoise/libmeshdenoise.so.0, which the binding's
# loader tries right after MESHDENOISE_LIBRARY, and meshdenoise/libmeshdenoise-io.so.0 beside it
# for meshdenoise.meshio). Those copies are the build tree's meshdenoise_bundled and
# meshdenoise_io_bundled targets: linked with -static-libstdc++ -static-libgcc, so they need
# glibc only.
# PLATFORM is manylinux_2_Y_ARCH, Y the newest GLIBC_2.Y symbol version the library uses (checked
# here, with the rule that it needs no library beyond glibc's), so pip installs it on any glibc
# >= 2.Y. The package itself is pure Python (ctypes): one wheel serves every Python 3.
#
# Usage: scripts/build_wheel.sh [BUILD_DIR [DIST_DIR]]   (defaults: build, dist)
# BUILD_DIR is configured (library only) if it is not a build tree yet; the target is built
# there (a link when the tree is current; on a shared machine wrap the script in the build lock).
# PYTHON names the interpreter that packs the wheel (default /usr/bin/python3); it needs pip,
# setuptools and wheel: Debian packages python3-pip python3-setuptools python3-wheel.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath -m "${1:-$root/build}")
dist=$(realpath -m "${2:-$root/dist}")
python=${PYTHON:-/usr/bin/python3}

if ! "$python" -c 'import setuptools, wheel' 2>/dev/null ||
   ! "$python" -m pip --version >/dev/null 2>&1; then
  echo "FAIL: $python lacks pip, setuptools or wheel (Debian: apt-get install python3-pip" \
       "python3-setuptools python3-wheel; or set PYTHON)" >&2
  exit 1
fi

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DMDN_BUILD_TOOLS=OFF \
        -DMDN_BUILD_TESTS=OFF >/dev/null
fi
cmake --build "$build" --target meshdenoise_bundled meshdenoise_io_bundled -j2 >/dev/null
library=$build/bundled/libmeshdenoise.so.0 io_library=$build/bundled/libmeshdenoise-io.so.0
glibc_minor=0
# Self-contained: only glibc's libraries (the program interpreter among them), no C++ runtime.
for built in "$library" "$io_library"; do
  [ -f "$built" ] || { echo "FAIL: $built was not built" >&2; exit 1; }
  needed=$(readelf -d "$built" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
  for lib in $needed; do
    case $lib in
      libc.so.6 | libm.so.6 | libpthread.so.0 | libdl.so.2 | librt.so.1 | ld-linux*.so.*) ;;
      *) echo "FAIL: $built needs $lib, which is not part of glibc" >&2; exit 1 ;;
    esac
  done
  symbols=$(objdump -T "$built")
  if grep -Eq 'GLIBCXX_|CXXABI_|GCC_[0-9]' <<<"$symbols"; then
    echo "FAIL: $built takes symbols from libstdc++ or libgcc_s:" >&2
    grep -E 'GLIBCXX_|CXXABI_|GCC_[0-9]' <<<"$symbols" | head >&2
    exit 1
  fi
  minor=$(grep -o 'GLIBC_2\.[0-9]*' <<<"$symbols" | cut -d. -f2 | sort -n | tail -n 1)
  [ "$minor" -le "$glibc_minor" ] || glibc_minor=$minor
done
platform=manylinux_2_${glibc_minor}_$(uname -m)

stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
source=$root/bindings/python
cp -r "$source/meshdenoise" "$source/pyproject.toml" "$source/README.md" "$stage/"
# The licences go into the wheel's .dist-info (pyproject.toml's license-files).
cp "$root/LICENSE" "$root/THIRD-PARTY.md" "$stage/"
find "$stage" -name __pycache__ -prune -exec rm -rf {} +
cp -L "$library" "$stage/meshdenoise/libmeshdenoise.so.0"
cp -L "$io_library" "$stage/meshdenoise/libmeshdenoise-io.so.0"
# The platform tag of a wheel whose platform-specific part setuptools does not see (package data).
printf '[bdist_wheel]\nplat_name = %s\n' "$platform" >"$stage/setup.cfg"

mkdir -p "$dist"
PIP_NO_INDEX=1 PIP_DISABLE_PIP_VERSION_CHECK=1 PYTHONDONTWRITEBYTECODE=1 \
  "$python" -m pip wheel --no-deps --no-build-isolation -q -w "$dist" "$stage"
version=$(sed -n 's/^version = "\(.*\)"/\1/p' "$source/pyproject.toml")
# One version (docs/compatibility.md): the package's is the header's.
header_version=$("$root/scripts/header_version.sh")
[ "$version" = "$header_version" ] ||
  { echo "FAIL: pyproject.toml says $version, the header $header_version" >&2; exit 1; }
wheel=$dist/meshdenoise-$version-py3-none-$platform.whl
[ -f "$wheel" ] || { echo "FAIL: pip wheel did not write $wheel" >&2; ls "$dist" >&2; exit 1; }
echo "$wheel"
