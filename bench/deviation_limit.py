#!/usr/bin/env python3
"""What max_deviation costs: the library's limit (a trust region inside the method, after each
iteration or round, then the exact final projection) against a plain clamp of the unlimited
result, at limits of 0.25, 0.5 and 1 x the noise sigma, for every method.

For every mesh and method: the CLI adds noise (--level x mean edge, isotropic, seed 1) and
denoises it without a limit and with --max_deviation L; the plain clamp moves each vertex of the
unlimited result farther than L from its noisy position back onto that distance (numpy).
meshdenoise-eval gives the mean face-normal error (MSAE, degrees) and the point-to-surface
distance (P2S, over the bounding-box diagonal) against the clean mesh. Writes OUT.md and OUT.csv.

usage: bench/deviation_limit.py [--meshes DIR] [--only a,b] [--level 0.2] [--limits 0.25,0.5,1]
                                [--methods m,m] [--out bench/results/deviation_limit]
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOLS = os.path.join(ROOT, "build/src/tools")
sys.path.insert(0, os.path.join(ROOT, "bindings/python"))
os.environ.setdefault("MESHDENOISE_LIBRARY", os.path.join(ROOT, "build/libmeshdenoise.so.0"))
import meshdenoise  # noqa: E402
from meshdenoise.meshio import read_mesh, write_mesh  # noqa: E402

BENCHMARK = ["fandisk", "ChineseDragon-10kv", "armadillo", "bunny00", "turbine", "holes"]
METHODS = ["gradient-nlm", "taubin", "laplacian", "bilateral", "vertex-nlm"]


def clamp(noisy, result, limit):
    moved = result - noisy
    distance = np.linalg.norm(moved, axis=1)
    scale = np.where(distance > limit, limit / np.maximum(distance, 1e-300), 1.0)
    return noisy + moved * scale[:, None]


def evaluate(args, clean, result):
    out = subprocess.run([os.path.join(args.tools, "meshdenoise-eval"), clean, result, "--json"],
                         check=True, capture_output=True, text=True).stdout
    metrics = json.loads(out)
    return metrics["normal_error_deg"], metrics["p2s_mean_diag"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--meshes", default=os.path.join(ROOT, ".cache/data/meshes"))
    ap.add_argument("--tools", default=TOOLS)
    ap.add_argument("--only", help="comma-separated mesh names")
    ap.add_argument("--level", type=float, default=0.2)
    ap.add_argument("--limits", default="0.25,0.5,1")
    ap.add_argument("--methods", default=",".join(METHODS))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench/results/deviation_limit"))
    args = ap.parse_args()
    meshes = args.only.split(",") if args.only else BENCHMARK
    limits = [float(x) for x in args.limits.split(",")]
    rows = []
    with tempfile.TemporaryDirectory() as work:
        clean, noisy = os.path.join(work, "clean.off"), os.path.join(work, "noisy.off")
        out, clamped = os.path.join(work, "out.off"), os.path.join(work, "clamped.off")
        for name in meshes:
            path = os.path.join(args.meshes, name + ".off")
            if not os.path.exists(path):
                sys.exit(f"{path} is missing: run scripts/fetch_data.sh")
            source = [path, "--add-noise", str(args.level), "--seed", "1"]
            for method in args.methods.split(","):
                command = [os.path.join(args.tools, "meshdenoise")] + source + [
                    "--method", method, "-o", out, "-q", "--clean-output", clean,
                    "--noisy-output", noisy]
                subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
                noisy_v, faces = read_mesh(noisy)
                sigma = args.level * meshdenoise.Mesh(*read_mesh(clean)).mean_edge_length()
                free_v, _ = read_mesh(out)
                free = evaluate(args, clean, out)
                for factor in limits:
                    limit = factor * sigma
                    subprocess.run(command[:-4] + ["--max_deviation", repr(limit)], check=True,
                                   stdout=subprocess.DEVNULL)
                    limited_v, _ = read_mesh(out)
                    worst = float(np.linalg.norm(limited_v - noisy_v, axis=1).max())
                    assert worst <= limit, (name, method, worst, limit)
                    limited = evaluate(args, clean, out)
                    write_mesh(clamped, clamp(noisy_v, free_v, limit), faces)
                    plain = evaluate(args, clean, clamped)
                    rows.append({"mesh": name, "method": method, "limit_sigma": factor,
                                 "msae_free": free[0], "msae_limit": limited[0],
                                 "msae_clamp": plain[0], "p2s_free": free[1],
                                 "p2s_limit": limited[1], "p2s_clamp": plain[1]})
                    print(f"{name:20s} {method:13s} {factor:4.2f} MSAE free {free[0]:6.2f} "
                          f"limit {limited[0]:6.2f} clamp {plain[0]:6.2f}", file=sys.stderr,
                          flush=True)
    write(args, rows, limits)


def write(args, rows, limits):
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    command = " ".join(["bench/deviation_limit.py"] + sys.argv[1:])
    lines = ["# What max_deviation costs", "",
             f"Command: `{command}` (commit {commit}, {os.cpu_count()} cores). Noise "
             f"{args.level} x mean edge, isotropic, seed 1; the limit in units of that sigma. "
             "'limit' is the library's max_deviation (a trust region after each iteration or "
             "round, then the exact projection); 'clamp' projects the unlimited result after "
             "the run. MSAE in degrees, P2S over the bounding-box diagonal (x 1e-3).", "",
             "| method | limit / sigma | MSAE free | MSAE limit | MSAE clamp | limit better in "
             "| P2S free | P2S limit | P2S clamp |", "|---|---|---|---|---|---|---|---|---|"]
    for method in dict.fromkeys(r["method"] for r in rows):
        for factor in limits:
            mine = [r for r in rows if r["method"] == method and r["limit_sigma"] == factor]
            mean = lambda key: statistics.mean(r[key] for r in mine)
            better = sum(r["msae_limit"] < r["msae_clamp"] for r in mine)
            lines.append(f"| {method} | {factor:g} | {mean('msae_free'):.2f} | "
                         f"{mean('msae_limit'):.2f} | {mean('msae_clamp'):.2f} | "
                         f"{better} / {len(mine)} | {1e3 * mean('p2s_free'):.3f} | "
                         f"{1e3 * mean('p2s_limit'):.3f} | {1e3 * mean('p2s_clamp'):.3f} |")
    lines += ["", "Per case (MSAE, degrees: free / limit / clamp):", "",
              "| mesh | method | " + " | ".join(f"{f:g} sigma" for f in limits) + " |",
              "|---|---|" + "---|" * len(limits)]
    for mesh in dict.fromkeys(r["mesh"] for r in rows):
        for method in dict.fromkeys(r["method"] for r in rows):
            mine = {r["limit_sigma"]: r for r in rows if r["mesh"] == mesh and
                    r["method"] == method}
            lines.append(f"| {mesh} | {method} | " + " | ".join(
                f"{mine[f]['msae_free']:.2f} / {mine[f]['msae_limit']:.2f} / "
                f"{mine[f]['msae_clamp']:.2f}" for f in limits) + " |")
    with open(args.out + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
