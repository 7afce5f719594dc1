#!/usr/bin/env bash
# Fetches CGAL's Debian data package (libcgal-demo) and unpacks its meshes into .cache/data
# (ignored by git): fandisk.off (the paper's model), ChineseDragon-10kv.off, armadillo.off,
# bunny00.off, and the .inr CT volumes. Prints the mesh folder. Fails quietly (exit 1) offline.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cache=$root/.cache/data
if [ -f "$cache/meshes/fandisk.off" ]; then echo "$cache/meshes"; exit 0; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
( cd "$work" && apt-get download libcgal-demo >/dev/null 2>&1 ) || { echo "cannot download libcgal-demo" >&2; exit 1; }
dpkg -x "$work"/libcgal-demo_*.deb "$work/x"
mkdir -p "$cache"
tar -xzf "$work/x/usr/share/doc/libcgal-dev/data.tar.gz" -C "$work" \
    data/meshes/fandisk.off data/meshes/ChineseDragon-10kv.off data/meshes/armadillo.off \
    data/meshes/bunny00.off data/images
cp -r "$work/data/meshes" "$work/data/images" "$cache/"
echo "$cache/meshes"
