#!/usr/bin/env python3
"""Open boundaries: the mean face-normal error of the faces touching a boundary against the
interior's, with the default (boundary vertices slide along the surface), with
fix_boundary 1 (they stay) and with the filter alone (shape prismatic), on meshes with holes. Noise sigma = --level x mean edge, seed 1.

usage: bench/boundary.py [--meshes DIR] [--only holes,elephant-with-holes] [--level 0.2]
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
from fingerprint import read_off  # noqa: E402


def face_errors(clean, result, t):
    a = np.cross(clean[t[:, 1]] - clean[t[:, 0]], clean[t[:, 2]] - clean[t[:, 0]])
    b = np.cross(result[t[:, 1]] - result[t[:, 0]], result[t[:, 2]] - result[t[:, 0]])
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.sum(a * b, axis=1)))


def boundary_faces(t):
    edges = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    keys, counts = np.unique(edges, axis=0, return_counts=True)
    rim = np.zeros(t.max() + 1, bool)
    rim[keys[counts == 1].ravel()] = True
    return rim[t].any(axis=1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--meshes", default=os.path.join(ROOT, ".cache/data/meshes"))
    ap.add_argument("--cli", default=os.path.join(ROOT, "build/src/tools/meshdenoise"))
    ap.add_argument("--only", default="holes,elephant-with-holes")
    ap.add_argument("--level", default="0.2")
    args = ap.parse_args()
    print("| mesh | setting | boundary faces deg | interior deg | noisy boundary / interior |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as work:
        for name in args.only.split(","):
            files = {k: os.path.join(work, k + ".off") for k in ("clean", "noisy", "out")}
            for setting, extra in (("default", []), ("fix_boundary 1", ["--fix_boundary", "1"]),
                                   ("filter alone (shape prismatic)", ["--shape", "prismatic"])):
                subprocess.run([args.cli, os.path.join(args.meshes, name + ".off"), "--add-noise",
                                args.level, "--seed", "1", "-q", "--clean-output", files["clean"],
                                "--noisy-output", files["noisy"], "-o", files["out"]] + extra,
                               check=True, stdout=subprocess.DEVNULL)
                clean, t = read_off(files["clean"])
                noisy, _ = read_off(files["noisy"])
                out, _ = read_off(files["out"])
                rim = boundary_faces(t)
                e, n = face_errors(clean, out, t), face_errors(clean, noisy, t)
                print(f"| {name} | {setting} | {e[rim].mean():.2f} | {e[~rim].mean():.2f} | "
                      f"{n[rim].mean():.1f} / {n[~rim].mean():.1f} |")


if __name__ == "__main__":
    main()
