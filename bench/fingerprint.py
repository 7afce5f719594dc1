#!/usr/bin/env python3
"""Bit-level fingerprints of every method's output, to prove that a refactoring changed nothing.

For each mesh (noise 0.2 x mean edge, seed 1, added by the CLI and written as the noisy input)
and each configuration, denoises through the Python binding (doubles, no file round trip) and
prints a SHA-256 of the result's bytes plus the largest coordinate difference against a saved
run, so a last-bit change is seen and sized.

usage: bench/fingerprint.py [--meshes .cache/data/meshes] [--save FILE | --against FILE]
"""
import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bindings/python"))
os.environ.setdefault("MESHDENOISE_LIBRARY", os.path.join(ROOT, "build/libmeshdenoise.so"))
import meshdenoise  # noqa: E402

MESHES = ["fandisk", "ChineseDragon-10kv", "armadillo", "bunny00"]
CONFIGS = [
    ("gradient-nlm", None, {}),
    ("gradient-nlm", "paper", {}),
    ("gradient-nlm", None, {"solver": "cg"}),
    ("gradient-nlm", None, {"reuse_domain": 1}),
    ("gradient-nlm", None, {"fix_boundary": 1}),
    ("bilateral", None, {}),
    ("bilateral", "paper", {}),
    ("vertex-nlm", None, {}),
    ("taubin", None, {}),
    ("taubin", None, {"weights": "cotangent"}),
    ("laplacian", None, {}),
]


def read_off(path):
    with open(path) as f:
        words = f.read().split()
    assert words[0] == "OFF"
    n, m = int(words[1]), int(words[2])
    v = np.array(words[4:4 + 3 * n], dtype=np.float64).reshape(n, 3)
    faces = np.array(words[4 + 3 * n:4 + 3 * n + 4 * m], dtype=np.int64).reshape(m, 4)
    return v, faces[:, 1:].astype(np.uint32)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--meshes", default=os.path.join(ROOT, ".cache/data/meshes"))
    ap.add_argument("--cli", default=os.path.join(ROOT, "build/src/tools/meshdenoise"))
    ap.add_argument("--save")
    ap.add_argument("--against")
    args = ap.parse_args()
    saved = {}
    if args.against:
        saved = {k: np.array(v) for k, v in json.load(open(args.against)).items()}
    results, changed = {}, 0
    with tempfile.TemporaryDirectory() as work:
        for name in MESHES:
            noisy = os.path.join(work, name + ".off")
            subprocess.run([args.cli, os.path.join(args.meshes, name + ".off"), "--add-noise",
                            "0.2", "--seed", "1", "--method", "laplacian", "--iterations", "1",
                            "--noisy-output", noisy, "-o", os.path.join(work, "x.off"), "-q"],
                           check=True, stdout=subprocess.DEVNULL)
            v, t = read_off(noisy)
            for method, preset, extra in CONFIGS:
                key = f"{name} {method} {preset or ''} {extra}"
                out = meshdenoise.denoise(v, t, method, preset=preset, **extra)
                digest = hashlib.sha256(np.ascontiguousarray(out).tobytes()).hexdigest()[:16]
                line = f"{key:60s} {digest}"
                if key in saved:
                    diff = float(np.max(np.abs(saved[key] - out)))
                    changed += diff != 0.0
                    line += f"  max |diff| {diff:.3g}"
                print(line, flush=True)
                results[key] = out.tolist()
    if args.save:
        json.dump(results, open(args.save, "w"))
    if args.against:
        print(f"{changed} of {len(results)} outputs differ")


if __name__ == "__main__":
    main()
