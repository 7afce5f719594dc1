#!/usr/bin/env bash
# The main job: installs dependencies (as root), builds, and denoises the paper's Fandisk with
# the paper's noise protocol (sigma = 0.2 x mean edge length, seed 1), printing the figures.
# Without the data package it uses a box with sharp edges generated in code.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install_deps.sh" test
"$root/scripts/build.sh" >/dev/null
cli=$root/build/src/tools/meshdenoise
if meshes=$("$root/scripts/fetch_data.sh"); then input=("$meshes/fandisk.off"); else input=(--generate box); fi
out=$root/build/demo
mkdir -p "$out"
for method in ${METHODS:-gradient-nlm bilateral vertex-nlm taubin laplacian}; do
  echo "== $method"
  "$cli" "${input[@]}" --add-noise 0.2 --seed 1 --method "$method" -q \
         --noisy-output "$out/noisy.off" -o "$out/$method.off" || echo "($method: not available)"
done
echo "results in $out"
