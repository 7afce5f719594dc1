#!/usr/bin/env bash
# cmocka for a cross build, from Debian's source package (Debian ships no cmocka for MinGW, and
# one built here needs no foreign architecture in dpkg): apt-get source through an apt
# configuration of the script's own (the system's stays untouched), built with TOOLCHAIN and
# installed into DIR/prefix. Does nothing when DIR/prefix already holds it. Needs dpkg-dev.
# Used by scripts/cross_windows.sh and scripts/cross_arm64.sh.
# Usage: cross_cmocka.sh TOOLCHAIN_FILE DIR
set -euo pipefail
toolchain=$1 cmocka=$2
[ -f "$cmocka/prefix/lib/cmake/cmocka/cmocka-config.cmake" ] && exit 0
rm -rf "$cmocka"
mkdir -p "$cmocka/apt/lists/partial" "$cmocka/apt/cache" "$cmocka/source"
codename=$(sed -n "s/^VERSION_CODENAME=//p" /etc/os-release)
echo "deb-src [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg]" \
     "${MDN_DEBIAN_MIRROR:-http://deb.debian.org/debian} $codename main" >"$cmocka/apt/sources.list"
apt_options=(-o "Dir::Etc::SourceList=$cmocka/apt/sources.list"
             -o "Dir::Etc::SourceParts=$cmocka/apt/sources.list.d"
             -o "Dir::State::Lists=$cmocka/apt/lists" -o "Dir::Cache=$cmocka/apt/cache"
             -o "APT::Sandbox::User=$(id -un)")
apt-get "${apt_options[@]}" update -qq
(cd "$cmocka/source" && apt-get "${apt_options[@]}" source -qq cmocka)
source_dir=$(find "$cmocka/source" -mindepth 1 -maxdepth 1 -type d -name 'cmocka-*')
echo "cmocka: $(basename "$source_dir") from Debian's source package ($(basename "$toolchain"))"
cmake -S "$source_dir" -B "$cmocka/build" -DCMAKE_TOOLCHAIN_FILE="$toolchain" \
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$cmocka/prefix" \
      -DCMAKE_INSTALL_LIBDIR=lib -DWITH_EXAMPLES=OFF -DUNIT_TESTING=OFF >/dev/null
cmake --build "$cmocka/build" -j"$(nproc)" >/dev/null
cmake --install "$cmocka/build" >/dev/null
