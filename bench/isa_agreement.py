#!/usr/bin/env python3
"""The kernels' instruction-set variants agree (issue: results may differ by rounding only):
bench/ablation.py run once per variant (the environment variable MDN_ISA), every case and
variant's MSAE, P2S and volume compared with the baseline variant's, to 3 significant digits.
Writes OUT.md with the largest differences and any case that disagrees.

usage: bench/isa_agreement.py [--tools DIR] [--isas baseline,avx2,avx512]
                              [--variants default,taubin,laplacian,bilateral]
                              [--out bench/results/isa_agreement] [--work DIR]
(--work keeps each variant's bench/ablation.py results there, ISA.csv and ISA.md; default: a
temporary directory.)
Needs what bench/ablation.py needs (the CLI and meshdenoise-eval, CGAL's data meshes).
"""
import argparse
import contextlib
import csv
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
METRICS = ("msae", "p2s", "volume")


def same_to_3_digits(a, b):
    scale = max(abs(a), abs(b))
    if scale == 0.0:
        return True
    unit = 10.0 ** (math.floor(math.log10(scale)) - 2)
    return abs(a - b) <= 0.5 * unit


def run_ablation(tools, isa, variants, out):
    env = dict(os.environ, MDN_ISA=isa)
    subprocess.run([sys.executable, os.path.join(ROOT, "bench/ablation.py"), "--tools", tools,
                    "--variants", variants, "--out", out], check=True, env=env,
                   stdout=subprocess.DEVNULL)
    kernels = subprocess.run([os.path.join(tools, "meshdenoise"), "--version"], env=env,
                             check=True, capture_output=True, text=True).stdout.split()[-1]
    with open(out + ".csv") as f:
        rows = {(r["mesh"], r["kind"], r["sigma"], r["variant"]): r for r in csv.DictReader(f)}
    return kernels, rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tools", default=os.path.join(ROOT, "build/src/tools"))
    ap.add_argument("--isas", default="baseline,avx2,avx512")
    ap.add_argument("--variants", default="default,taubin,laplacian,bilateral")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench/results/isa_agreement"))
    ap.add_argument("--work", default=None)
    args = ap.parse_args()
    if args.work:
        os.makedirs(args.work, exist_ok=True)
    with tempfile.TemporaryDirectory() if not args.work else contextlib.nullcontext(
            args.work) as work:
        results = []
        for isa in args.isas.split(","):
            kernels, rows = run_ablation(args.tools, isa, args.variants,
                                         os.path.join(work, isa))
            if kernels != isa:
                print(f"MDN_ISA={isa}: this CPU runs {kernels}; skipped", file=sys.stderr)
                continue
            results.append((isa, rows))
    if len(results) < 2:
        sys.exit("fewer than two variants on this CPU: nothing to compare")
    (base_isa, base), others = results[0], results[1:]
    lines = [f"Command: `bench/isa_agreement.py --isas {args.isas} --variants {args.variants}`",
             "", f"Every case of bench/ablation.py ({len(base)} case x variant results), each "
             f"instruction-set variant against {base_isa}: the largest relative difference per "
             "metric and the results not equal to 3 significant digits.", "",
             "| kernels | results | " + " | ".join(f"largest {m} difference" for m in METRICS) +
             " | not equal to 3 digits |", "|---|---|" + "---|" * (len(METRICS) + 1)]
    disagreements = []
    for isa, rows in others:
        worst = dict.fromkeys(METRICS, 0.0)
        bad = 0
        for key, row in base.items():
            other = rows[key]
            for m in METRICS:
                a, b = float(row[m]), float(other[m])
                worst[m] = max(worst[m], abs(a - b) / max(abs(a), 1e-300))
                if not same_to_3_digits(a, b):
                    bad += 1
                    disagreements.append(f"- {isa}: {' '.join(key)} {m} {a:.6g} vs {b:.6g}")
        lines.append(f"| {isa} | {len(rows)} | " +
                     " | ".join(f"{worst[m]:.2g}" for m in METRICS) + f" | {bad} |")
    lines += [""] + (disagreements or ["Every result equal to 3 significant digits."])
    with open(args.out + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 1 if disagreements else 0


if __name__ == "__main__":
    sys.exit(main())
