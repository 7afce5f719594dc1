#!/usr/bin/env python3
"""How many rounds the default's adaptive rule runs against the best fixed count, per case.

For every benchmark mesh, sigma in --levels and kind in --kinds (as bench/ablation.py), the
default method runs with --iterations 1..--most; the table gives the MSAE of each count, the
best count, the adaptive default's MSAE and Taubin's and Laplacian's. The per-case best is an
oracle (it needs the clean mesh): it bounds what any stopping rule can reach with this filter.

usage: bench/rounds.py [--only a,b] [--levels 0.1,0.2,0.3,0.5] [--kinds isotropic,normal]
                       [--most 8] [--out bench/results/rounds]
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BENCHMARK = ["fandisk", "ChineseDragon-10kv", "armadillo", "bunny00", "turbine", "holes"]


def msae(tools, source, method, extra, output):
    out = subprocess.run([os.path.join(tools, "meshdenoise")] + source +
                         ["--method", method, "-o", output, "--tsv", "-q"] + extra,
                         check=True, capture_output=True, text=True).stdout
    return float(dict(i.split("=", 1) for i in out.strip().split("\t"))["normal_error_deg"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--meshes", default=os.path.join(ROOT, ".cache/data/meshes"))
    ap.add_argument("--tools", default=os.path.join(ROOT, "build/src/tools"))
    ap.add_argument("--only")
    ap.add_argument("--levels", default="0.1,0.2,0.3,0.5")
    ap.add_argument("--kinds", default="isotropic,normal")
    ap.add_argument("--most", type=int, default=8)
    ap.add_argument("--out", default=os.path.join(ROOT, "bench/results/rounds"))
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, "out.off")
        for name in (args.only.split(",") if args.only else BENCHMARK):
            path = os.path.join(args.meshes, name + ".off")
            if not os.path.exists(path):
                sys.exit(f"{path} is missing: run scripts/fetch_data.sh")
            for kind in args.kinds.split(","):
                for level in (float(x) for x in args.levels.split(",")):
                    source = [path, "--add-noise", str(level), "--noise-direction", kind,
                              "--seed", "1"]
                    row = {"case": (name, kind, level),
                           "default": msae(args.tools, source, "gradient-nlm", [], out),
                           "taubin": msae(args.tools, source, "taubin", [], out),
                           "laplacian": msae(args.tools, source, "laplacian", [], out),
                           "counts": [msae(args.tools, source, "gradient-nlm",
                                           ["--iterations", str(k)], out)
                                      for k in range(1, args.most + 1)]}
                    rows.append(row)
                    print(name, kind, level, row["default"], min(row["counts"]), file=sys.stderr,
                          flush=True)
    write(args, rows)


def write(args, rows):
    command = " ".join(["bench/rounds.py"] + sys.argv[1:])
    best = [min(r["counts"]) for r in rows]
    lose_t = sum(b > r["taubin"] for b, r in zip(best, rows))
    lose_l = sum(b > r["laplacian"] for b, r in zip(best, rows))
    lines = ["# Adaptive rounds against the best fixed count", "", f"Command: `{command}`", "",
             f"{len(rows)} cases. Best fixed count per case (an oracle) / adaptive default: "
             f"{statistics.mean(b / r['default'] for b, r in zip(best, rows)):.3f} on average. "
             f"Even at its best count the method's MSAE is above Taubin's in {lose_t} and above "
             f"Laplacian's in {lose_l} of {len(rows)} cases: there, no stopping rule closes the gap.",
             "", "| mesh | kind | sigma | adaptive | best count | best | taubin | laplacian | " +
             " | ".join(f"{k} rounds" for k in range(1, args.most + 1)) + " |",
             "|---|---|---|---|---|---|---|---|" + "---|" * args.most]
    for b, r in zip(best, rows):
        name, kind, level = r["case"]
        lines.append(f"| {name} | {kind} | {level} | {r['default']:.2f} | "
                     f"{r['counts'].index(b) + 1} | {b:.2f} | {r['taubin']:.2f} | "
                     f"{r['laplacian']:.2f} | " + " | ".join(f"{m:.2f}" for m in r["counts"]) +
                     " |")
    with open(args.out + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines[:6]))


if __name__ == "__main__":
    main()
