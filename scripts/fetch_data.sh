#!/usr/bin/env bash
# Fetches CGAL's Debian data package (libcgal-demo) and unpacks its meshes into .cache/data
# (ignored by git): the benchmark meshes fandisk.off (the paper's model), ChineseDragon-10kv.off,
# armadillo.off, bunny00.off, turbine.off (CAD, many sharp edges), holes.off (open boundaries);
# the held-out meshes (bench/ablation.py --held-out: never used to choose a default) blade,
# camel, cheese, anchor_dense, bull, elephant-with-holes, femur, man, mech-holes-shark, lion;
# the fusion model's training meshes (bench/fusion/training_meshes.txt, into .cache/data/training);
# and the .inr CT volumes. Prints the mesh folder. Fails quietly (exit 1) offline.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cache=$root/.cache/data
if [ -f "$cache/meshes/mech-holes-shark.off" ] && [ -f "$cache/training/joint.off" ]; then
  echo "$cache/meshes"; exit 0
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
( cd "$work" && apt-get download libcgal-demo >/dev/null 2>&1 ) || { echo "cannot download libcgal-demo" >&2; exit 1; }
dpkg -x "$work"/libcgal-demo_*.deb "$work/x"
mkdir -p "$cache"
meshes=(fandisk ChineseDragon-10kv armadillo bunny00 turbine holes
        blade camel cheese anchor_dense bull elephant-with-holes femur man mech-holes-shark lion)
paths=()
for m in "${meshes[@]}"; do paths+=("data/meshes/$m.off"); done
tar -xzf "$work/x/usr/share/doc/libcgal-dev/data.tar.gz" -C "$work" "${paths[@]}" data/images
cp -r "$work/data/meshes" "$work/data/images" "$cache/"
# The fusion model's training and validation meshes (bench/fusion/training_meshes.txt).
training=()
while read -r name; do
  case "$name" in ''|'#'*|generate:*) ;; *) training+=("data/meshes/$name.off") ;; esac
done < "$root/bench/fusion/training_meshes.txt"
mkdir -p "$work/training" "$cache/training"
tar -xzf "$work/x/usr/share/doc/libcgal-dev/data.tar.gz" -C "$work/training" "${training[@]}"
cp "$work/training/data/meshes/"*.off "$cache/training/"
echo "$cache/meshes"
