#!/usr/bin/env python3
"""Side-by-side comparison of every method on the paper's protocol (Wu et al. 2011, Table 1).

For each mesh: Gaussian noise with sigma = 0.2 x mean edge length (seed 1), then every method at
its defaults and, where the library has one, at its "paper" preset. Prints a Markdown table and
writes it with a CSV to bench/results/. Seconds are the median of --repeat runs (2 threads).

usage: bench/compare.py [--cli build/src/tools/meshdenoise] [--meshes DIR] [--repeat 3]
                        [--only fandisk,ChineseDragon-10kv]
"""
import argparse
import csv
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (label, method, extra CLI arguments)
CONFIGS = [
    ("gradient-nlm", "gradient-nlm", []),
    ("gradient-nlm, paper preset", "gradient-nlm", ["--preset", "paper"]),
    ("bilateral", "bilateral", []),
    ("bilateral, paper preset (1.5, 2.0)", "bilateral", ["--preset", "paper"]),
    ("vertex-nlm", "vertex-nlm", []),
    ("taubin", "taubin", []),
    ("laplacian", "laplacian", []),
]

# Wu et al. 2011, Table 1: (vol, ave, seconds on a Pentium D 2.8 GHz).
PAPER = {
    ("fandisk", "gradient-nlm, paper preset"): (0.9989, 0.002, 7.75),
    ("fandisk", "bilateral, paper preset (1.5, 2.0)"): (0.9605, 0.006, 0.34),
    ("fandisk", "vertex-nlm"): (0.9801, 0.004, 9.83),
    ("ChineseDragon-10kv", "gradient-nlm, paper preset"): (0.9956, 0.004, 149.1),
    ("ChineseDragon-10kv", "bilateral, paper preset (1.5, 2.0)"): (0.9789, 0.006, 10.04),
    ("ChineseDragon-10kv", "vertex-nlm"): (0.9827, 0.005, 176.5),
}


def run(cli, mesh, method, extra):
    out = subprocess.run([cli, mesh, "--add-noise", "0.2", "--seed", "1", "--method", method,
                          "--tsv", "-q"] + extra, check=True, capture_output=True, text=True).stdout
    fields = dict(item.split("=", 1) for item in out.strip().split("\t"))
    return {k: (v if k == "method" else float(v)) for k, v in fields.items()}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", default=os.path.join(ROOT, "build/src/tools/meshdenoise"))
    parser.add_argument("--meshes", default=os.path.join(ROOT, ".cache/data/meshes"))
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--only", default="fandisk,ChineseDragon-10kv")
    parser.add_argument("--out", default=os.path.join(ROOT, "bench/results/comparison"))
    args = parser.parse_args()

    rows = []
    for name in args.only.split(","):
        path = os.path.join(args.meshes, name + ".off")
        if not os.path.exists(path):
            sys.exit(f"missing {path}: run scripts/fetch_data.sh first")
        noisy = None
        for label, method, extra in CONFIGS:
            runs = [run(args.cli, path, method, extra) for _ in range(args.repeat)]
            r = runs[0]
            r["seconds"] = statistics.median(x["seconds"] for x in runs)
            noisy = r
            rows.append((name, label, r, PAPER.get((name, label))))
        rows.append((name, "noisy input", {
            "volume_ratio_clean": noisy["noisy_volume_ratio_clean"], "method_noise": 0.0,
            "method_noise_diag": 0.0, "vertex_distance_diag": noisy["noisy_vertex_distance_diag"],
            "normal_error_deg": noisy["noisy_normal_error_deg"], "seconds": 0.0,
            "vertices": noisy["vertices"]}, None))

    header = ("| mesh | method | vol (vs clean) | ave: method noise | ave / diag | "
              "vertex dist / diag | normal error deg | seconds | paper vol | paper ave | paper s |")
    lines = [header, "|" + "---|" * 11]
    for name, label, r, paper in rows:
        p = paper or ("", "", "")
        lines.append(f"| {name} | {label} | {r['volume_ratio_clean']:.4f} | {r['method_noise']:.4g} | "
                     f"{r['method_noise_diag']:.2e} | {r['vertex_distance_diag']:.2e} | "
                     f"{r['normal_error_deg']:.2f} | {r['seconds']:.3f} | {p[0]} | {p[1]} | {p[2]} |")
    table = "\n".join(lines)
    print(table)
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out + ".md", "w") as f:
        f.write(f"Command: bench/compare.py --repeat {args.repeat}\n\n{table}\n")
    with open(args.out + ".csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["mesh", "method", "volume_ratio_clean", "method_noise", "method_noise_diag",
                    "vertex_distance_diag", "normal_error_deg", "seconds"])
        for name, label, r, _ in rows:
            w.writerow([name, label] + [r[k] for k in ("volume_ratio_clean", "method_noise",
                        "method_noise_diag", "vertex_distance_diag", "normal_error_deg", "seconds")])


if __name__ == "__main__":
    main()
