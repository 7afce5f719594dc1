#!/usr/bin/env python3
"""The noise estimate against the known sigma: for every mesh, sigma in --levels (x the clean
mesh's mean edge length, seed 1) and both noise kinds (isotropic, along the normals), the
CLI's estimate (mdn_mesh_estimate_noise) over the truth. Writes OUT.md.

usage: bench/noise_estimate.py [--meshes DIR] [--only a,b] [--held-out] [--out bench/results/noise_estimate]
"""
import argparse
import os
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
from ablation import BENCHMARK, HELD_OUT  # noqa: E402
from fingerprint import read_off  # noqa: E402

LEVELS = [0.1, 0.2, 0.3, 0.5]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--meshes", default=os.path.join(ROOT, ".cache/data/meshes"))
    ap.add_argument("--cli", default=os.path.join(ROOT, "build/src/tools/meshdenoise"))
    ap.add_argument("--only")
    ap.add_argument("--held-out", action="store_true")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench/results/noise_estimate"))
    args = ap.parse_args()
    meshes = args.only.split(",") if args.only else HELD_OUT if args.held_out else BENCHMARK
    command = " ".join(["bench/noise_estimate.py"] + sys.argv[1:])
    lines = ["# Noise estimate / true sigma", "", f"Command: `{command}`", "",
             "| mesh | " + " | ".join(f"iso {l}" for l in LEVELS) + " | " +
             " | ".join(f"normal {l}" for l in LEVELS) + " |", "|---|" + "---|" * 8]
    worst = {l: 0.0 for l in LEVELS}
    for name in meshes:
        path = os.path.join(args.meshes, name + ".off")
        v, t = read_off(path)
        e = np.unique(np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1),
                      axis=0).astype(np.int64)
        edge = np.linalg.norm(v[e[:, 0]] - v[e[:, 1]], axis=1).mean()
        cells = []
        for kind in ("isotropic", "normal"):
            for level in LEVELS:
                out = subprocess.run([args.cli, path, "--add-noise", str(level), "--noise-direction",
                                      kind, "--seed", "1", "--method", "laplacian", "--iterations",
                                      "1", "--tsv", "-q"], check=True, capture_output=True,
                                     text=True).stdout
                fields = dict(x.split("=", 1) for x in out.strip().split("\t"))
                ratio = float(fields["noise_sigma"]) / (level * edge)
                worst[level] = max(worst[level], abs(ratio - 1))
                cells.append(f"{ratio:.2f}")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines += ["", "Largest |estimate / truth - 1| per level: " +
              ", ".join(f"sigma {l}: {worst[l]:.2f}" for l in LEVELS)]
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
