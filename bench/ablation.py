#!/usr/bin/env python3
"""Ablation of the default method: each stage or extension switched off in turn, against the
project's other methods, over meshes x noise levels x noise kinds.

For every mesh, sigma in --levels (x mean edge length, seed 1) and kind in --kinds (isotropic:
sigma per coordinate; normal: along the vertex normals), the CLI makes the noisy copy; every
variant below denoises it; the CLI's --tsv gives the mean face-normal error (MSAE, degrees), the
volume ratio against the clean mesh and the seconds, and meshdenoise-eval the mean
point-to-surface distance (P2S, over the bounding-box diagonal). Writes OUT.md (per-variant
means and ratios to the default, then every case) and OUT.csv.

usage: bench/ablation.py [--meshes DIR] [--only a,b] [--held-out] [--levels 0.1,0.2,0.3,0.5]
                         [--kinds isotropic,normal] [--variants name,name] [--out bench/results/ablation]
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOLS = os.path.join(ROOT, "build/src/tools")
BENCHMARK = ["fandisk", "ChineseDragon-10kv", "armadillo", "bunny00", "turbine", "holes"]
# Never used to choose a default: a check that the rules generalise.
HELD_OUT = ["blade", "camel", "cheese", "anchor_dense", "bull", "elephant-with-holes", "femur",
            "man", "mech-holes-shark", "lion"]

# (name, method, extra CLI arguments). "default" is the reference of the ratios.
VARIANTS = [
    ("default", "gradient-nlm", []),
    ("filter alone (shape prismatic)", "gradient-nlm", ["--shape", "prismatic"]),
    ("fixed weights (shape freeform)", "gradient-nlm", ["--shape", "freeform"]),
    ("no fusion solve", "gradient-nlm", ["--fusion_solve", "0"]),
    ("patch similarity on (paper)", "gradient-nlm", ["--patch_similarity", "1"]),
    ("no range term", "gradient-nlm", ["--normal_sigma", "0"]),
    ("no re-projection", "gradient-nlm", ["--reproject", "0"]),
    ("linear field fit", "gradient-nlm", ["--field_fit", "linear"]),
    ("no domain smoothing", "gradient-nlm", ["--domain_smoothing", "0"]),
    ("domain smoothing every round", "gradient-nlm", ["--domain_fold_fraction", "0"]),
    ("first round's domain only", "gradient-nlm", ["--domain_fold_fraction", "1"]),
    ("3 fixed iterations", "gradient-nlm", ["--iterations", "3"]),
    ("boundary fixed", "gradient-nlm", ["--fix_boundary", "1"]),
    ("no volume correction", "gradient-nlm", ["--preserve_volume", "0"]),
    ("paper preset", "gradient-nlm", ["--preset", "paper"]),
    ("taubin", "taubin", []),
    ("laplacian", "laplacian", []),
    ("bilateral", "bilateral", []),
]


def run_cli(args, source, method, extra, output, files=()):
    command = [os.path.join(args.tools, "meshdenoise")] + source + [
        "--method", method, "-o", output, "--tsv", "-q"] + list(files) + extra
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    return dict(item.split("=", 1) for item in out.strip().split("\t"))


def p2s(args, clean, result):
    out = subprocess.run([os.path.join(args.tools, "meshdenoise-eval"), clean, result, "--json"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["p2s_mean_diag"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--meshes", default=os.path.join(ROOT, ".cache/data/meshes"))
    ap.add_argument("--tools", default=TOOLS)
    ap.add_argument("--only", help="comma-separated mesh names")
    ap.add_argument("--held-out", action="store_true", help="the held-out meshes instead")
    ap.add_argument("--levels", default="0.1,0.2,0.3,0.5")
    ap.add_argument("--kinds", default="isotropic,normal")
    ap.add_argument("--variants", help="comma-separated variant names (default: all)")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench/results/ablation"))
    args = ap.parse_args()
    meshes = args.only.split(",") if args.only else HELD_OUT if args.held_out else BENCHMARK
    variants = VARIANTS
    if args.variants:
        wanted = ["default"] + args.variants.split(",")
        variants = [v for v in VARIANTS if v[0] in wanted]
    levels = [float(x) for x in args.levels.split(",")]
    kinds = args.kinds.split(",")

    rows = []
    with tempfile.TemporaryDirectory() as work:
        for name in meshes:
            path = os.path.join(args.meshes, name + ".off")
            if not os.path.exists(path):
                sys.exit(f"{path} is missing: run scripts/fetch_data.sh")
            for kind in kinds:
                for level in levels:
                    clean, noisy = os.path.join(work, "clean.off"), os.path.join(work, "noisy.off")
                    source = [path, "--add-noise", str(level), "--noise-direction", kind,
                              "--seed", "1"]
                    for i, (variant, method, extra) in enumerate(variants):
                        output = os.path.join(work, "out.off")
                        files = ["--clean-output", clean, "--noisy-output", noisy] if i == 0 else []
                        r = run_cli(args, source, method, extra, output, files)
                        rows.append({
                            "mesh": name, "kind": kind, "sigma": level, "variant": variant,
                            "msae": float(r["normal_error_deg"]),
                            "p2s": p2s(args, clean, output),
                            "volume": float(r["volume_ratio_clean"]),
                            "seconds": float(r["seconds"]),
                            "noise_estimate": float(r["noise_sigma_edges"]),
                        })
                    print(f"{name:20s} {kind:9s} {level:.1f} " + " ".join(
                        f"{row['msae']:6.2f}" for row in rows[-len(variants):]), file=sys.stderr,
                        flush=True)
    write(args.out, rows, [v[0] for v in variants])


def write(out, rows, names):
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(out + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    cases = sorted({(r["mesh"], r["kind"], r["sigma"]) for r in rows},
                   key=lambda c: (c[0], c[1], c[2]))
    by = {(r["mesh"], r["kind"], r["sigma"], r["variant"]): r for r in rows}
    command = " ".join(["bench/ablation.py"] + [f"'{a}'" if " " in a else a for a in sys.argv[1:]])
    lines = ["# Ablation of the default", "", f"Command: `{command}`", "",
             f"{len(cases)} cases: " + ", ".join(sorted({c[0] for c in cases})) +
             "; sigma " + ", ".join(str(s) for s in sorted({c[2] for c in cases})) +
             " x mean edge; " + " and ".join(sorted({c[1] for c in cases})) + " noise, seed 1.",
             "Ratios are to the default, averaged over the cases (< 1: better than the default); "
             "'worse than default' counts the cases where MSAE is higher by more than 2%.", "",
             "| variant | mean MSAE deg | MSAE / default | P2S / default | mean abs(vol - 1) | "
             "seconds / default | worse than default |", "|---|---|---|---|---|---|---|"]
    for name in names:
        mine = [by[c + (name,)] for c in cases]
        base = [by[c + ("default",)] for c in cases]
        ratio = lambda key: statistics.mean(m[key] / b[key] for m, b in zip(mine, base))
        worse = sum(m["msae"] > 1.02 * b["msae"] for m, b in zip(mine, base))
        lines.append(f"| {name} | {statistics.mean(m['msae'] for m in mine):.3f} | "
                     f"{ratio('msae'):.3f} | {ratio('p2s'):.3f} | "
                     f"{statistics.mean(abs(m['volume'] - 1) for m in mine):.4f} | "
                     f"{ratio('seconds'):.2f} | {worse} / {len(cases)} |")
    lines += ["", "MSAE (degrees) per case; the noise estimate is in mean edges of the noisy mesh.",
              "", "| mesh | kind | sigma | estimate | " + " | ".join(names) + " |",
              "|---|---|---|---|" + "---|" * len(names)]
    for c in cases:
        d = by[c + ("default",)]
        lines.append(f"| {c[0]} | {c[1]} | {c[2]} | {d['noise_estimate']:.3f} | " +
                     " | ".join(f"{by[c + (n,)]['msae']:.2f}" for n in names) + " |")
    with open(out + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines[:len(names) + 7]))


if __name__ == "__main__":
    main()
