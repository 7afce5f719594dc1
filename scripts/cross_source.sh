#!/usr/bin/env bash
# A library for a cross build from Debian's source package (Debian ships no cmocka for MinGW,
# nor OpenMesh for a foreign architecture without adding that architecture to dpkg): apt-get
# source through an apt configuration of the script's own (the system's stays untouched), built
# with CMake and TOOLCHAIN, installed into DIR/prefix. Does nothing when DIR/prefix/DONE exists.
# Needs dpkg-dev. Used by scripts/cross_windows.sh and scripts/cross_arm64.sh.
# Usage: cross_source.sh SOURCE_PACKAGE TOOLCHAIN_FILE DIR [CMAKE_ARGUMENT...]
set -euo pipefail
name=$1 toolchain=$(realpath "$2") dir=$3
shift 3
[ -f "$dir/prefix/DONE" ] && exit 0
rm -rf "$dir"
mkdir -p "$dir/apt/lists/partial" "$dir/apt/cache" "$dir/source"
codename=$(sed -n "s/^VERSION_CODENAME=//p" /etc/os-release)
echo "deb-src [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg]" \
     "${MDN_DEBIAN_MIRROR:-http://deb.debian.org/debian} $codename main" >"$dir/apt/sources.list"
apt_options=(-o "Dir::Etc::SourceList=$dir/apt/sources.list"
             -o "Dir::Etc::SourceParts=$dir/apt/sources.list.d"
             -o "Dir::State::Lists=$dir/apt/lists" -o "Dir::Cache=$dir/apt/cache"
             -o "APT::Sandbox::User=$(id -un)")
apt-get "${apt_options[@]}" update -qq
(cd "$dir/source" && apt-get "${apt_options[@]}" source -qq "$name")
source_dir=$(find "$dir/source" -mindepth 1 -maxdepth 1 -type d -iname "$name-*")
echo "$name: $(basename "$source_dir") from Debian's source package ($(basename "$toolchain"))"
cmake -S "$source_dir" -B "$dir/build" -DCMAKE_TOOLCHAIN_FILE="$toolchain" \
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$dir/prefix" \
      -DCMAKE_INSTALL_LIBDIR=lib "$@" >/dev/null
cmake --build "$dir/build" -j"$(nproc)" >/dev/null
cmake --install "$dir/build" >/dev/null
touch "$dir/prefix/DONE"
