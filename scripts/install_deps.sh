#!/usr/bin/env bash
# Installs the Debian 12 packages the build, the tests and the benchmark need. As root it runs
# apt-get; otherwise it prints the command to run.
# Usage: scripts/install_deps.sh [test|bench|train|arm64|wasm]
set -euo pipefail
packages=(build-essential cmake pkg-config libeigen3-dev libopenmesh-dev libcmocka-dev)
case "${1:-test}" in
  test) packages+=(doxygen libcgal-dev python3 python3-numpy python3-pip python3-setuptools python3-wheel valgrind clang libclang-rt-14-dev clang-format abigail-tools dpkg-dev fakeroot groff-base python3-venv python3-distributed) ;;
  bench) packages+=(libcgal-dev python3 python3-numpy python3-matplotlib python3-distributed) ;;
  train) packages+=(python3 python3-numpy python3-torch) ;; # bench/train_fusion.py
  arm64) packages+=(dpkg-dev gcc-aarch64-linux-gnu g++-aarch64-linux-gnu qemu-user) ;; # scripts/cross_arm64.sh
  # scripts/build_wasm.sh and the demo's browser test; Debian's Node.js and npm only where no
  # Node.js is installed (one from elsewhere, e.g. NodeSource's, is kept).
  wasm) packages+=(emscripten node-typescript chromium)
        command -v node >/dev/null || packages+=(nodejs)
        command -v npm >/dev/null || packages+=(npm) ;;
esac
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -eq 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "missing Debian packages; run as root: apt-get install ${missing[*]}" >&2
  exit 1
fi
