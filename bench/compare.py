#!/usr/bin/env python3
"""The paper's experiment (Wu et al. 2011, Table 1) on real meshes, every method side by side.

For each mesh: Gaussian noise with sigma = 0.2 x mean edge length (seed 1; --levels and --kinds
add other levels and noise along the normals), then every method at
its defaults and, where the library has one, at its "paper" preset. The meshes go through the
meshdenoise CLI (which times the denoising alone); meshdenoise-eval measures each result against
the clean mesh (volume ratio, method noise, vertex and point-to-surface distances, normal error).
The medical case, a staircase surface extracted from a CT segmentation (bench/volume_surface.py),
has no clean reference: as in the paper, only its volume ratio and method noise are reported.

Writes OUT.md (a Markdown table, the paper's own figures beside ours) and OUT.csv, and keeps the
clean, noisy and denoised meshes in --work for bench/render.py. Seconds are the median of
--repeat runs. Only the standard library is needed, except for the medical case, whose surface
extraction needs numpy (Debian's /usr/bin/python3 has it; the runner then calls that).

usage: bench/compare.py [--cli build/src/tools/meshdenoise] [--eval build/src/tools/meshdenoise-eval]
                        [--meshes DIR] [--only fandisk,ChineseDragon-10kv,armadillo,bunny00]
                        [--levels 0.2] [--kinds isotropic] (e.g. --levels 0.1,0.2,0.3,0.5
                        --kinds isotropic,normal: a case per level and kind)
                        [--generated SHAPE] [--volume .cache/data/images/liver.inr.gz | --no-volume]
                        [--repeat 3] [--out bench/results/table] [--work bench/results/work]
"""
import argparse
import csv
import json
import os
import re
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOLS = os.path.join(ROOT, "build/src/tools")
MEDICAL = "liver127"  # the name of the medical case in the table

# (label, method, extra CLI arguments); the label's slug names the result file in --work.
CONFIGS = [
    ("gradient-nlm", "gradient-nlm", []),
    ("gradient-nlm, paper preset", "gradient-nlm", ["--preset", "paper"]),
    ("bilateral", "bilateral", []),
    ("bilateral, paper preset (1.5, 2.0)", "bilateral", ["--preset", "paper"]),
    ("vertex-nlm", "vertex-nlm", []),
    ("taubin", "taubin", []),
    ("laplacian", "laplacian", []),
]

# Wu et al. 2011, Table 1: (vol, ave, seconds on a Pentium D 2.8 GHz). The paper's vessel is not
# our liver surface; its figures stand beside it as the same kind of case, not the same mesh.
PAPER = {
    ("fandisk", "gradient-nlm, paper preset"): (0.9989, 0.002, 7.75),
    ("fandisk", "bilateral, paper preset (1.5, 2.0)"): (0.9605, 0.006, 0.34),
    ("fandisk", "vertex-nlm"): (0.9801, 0.004, 9.83),
    ("ChineseDragon-10kv", "gradient-nlm, paper preset"): (0.9956, 0.004, 149.1),
    ("ChineseDragon-10kv", "bilateral, paper preset (1.5, 2.0)"): (0.9789, 0.006, 10.04),
    ("ChineseDragon-10kv", "vertex-nlm"): (0.9827, 0.005, 176.5),
    (MEDICAL, "gradient-nlm, paper preset"): (0.9990, 0.003, 22.42),
    (MEDICAL, "bilateral, paper preset (1.5, 2.0)"): (0.9758, 0.007, 1.51),
    (MEDICAL, "vertex-nlm"): (0.9795, 0.005, 28.75),
}

# Keys of meshdenoise-eval's JSON (and the CLI's seconds), in table and CSV order.
METRICS = ["volume_ratio", "method_noise", "method_noise_diag", "p2s_mean_diag", "p2s_max_diag",
           "vertex_distance_mean_diag", "vertex_distance_max_diag", "normal_error_deg", "seconds"]
REFERENCE_ONLY = {"p2s_mean_diag", "p2s_max_diag", "vertex_distance_mean_diag",
                  "vertex_distance_max_diag", "normal_error_deg"}


def slug(label):
    return re.sub(r"[^A-Za-z0-9]+", "-", label).strip("-")


def denoise(cli, source, method, extra, output, files=()):
    """Runs the CLI on source (its input arguments) and returns its --tsv summary."""
    out = subprocess.run([cli] + source + ["--method", method, "-o", output, "--tsv", "-q"]
                         + list(files) + extra, check=True, capture_output=True, text=True).stdout
    return dict(item.split("=", 1) for item in out.strip().split("\t"))


def evaluate(eval_tool, clean, result, noisy=None):
    command = [eval_tool, clean, result, "--json"] + (["--noisy", noisy] if noisy else [])
    return json.loads(subprocess.run(command, check=True, capture_output=True, text=True).stdout)


def run_mesh(args, name, source, noisy_input, level=0.2, kind="isotropic"):
    """Every config on one mesh. source: the CLI's input arguments; noisy_input: whether the CLI
    adds noise of sigma = level x mean edge (kind: isotropic or along the normals; then the
    clean mesh is the reference) or the input is the noisy one."""
    work = os.path.join(args.work, name)
    os.makedirs(work, exist_ok=True)
    clean, noisy = os.path.join(work, "clean.off"), os.path.join(work, "noisy.off")
    if noisy_input:
        source = source + ["--add-noise", str(level), "--noise-direction", kind, "--seed", "1"]
        files = ["--clean-output", clean, "--noisy-output", noisy]
    else:
        clean = noisy = source[0]
        files = []
    rows = []
    for label, method, extra in CONFIGS:
        output = os.path.join(work, slug(label) + ".off")
        runs = [denoise(args.cli, source, method, extra, output, files if i == 0 else ())
                for i in range(args.repeat)]
        r = evaluate(args.eval, clean, output, noisy if noisy_input else None)
        r["seconds"] = statistics.median(float(x["seconds"]) for x in runs)
        r["vertices"] = int(runs[0]["vertices"])
        rows.append((name, label, r))
        print(f"{name:20s} {label:36s} {r['seconds']:8.3f} s", file=sys.stderr)
    if noisy_input:
        r = evaluate(args.eval, clean, noisy)
        r.update(method_noise=0.0, method_noise_diag=0.0, seconds=0.0)
        rows.append((name, "noisy input", r))
    else:  # no reference: the ground-truth columns would compare the result with its own input
        for _, _, r in rows:
            for key in REFERENCE_ONLY:
                r[key] = None
    return rows


def cell(key, value):
    if value is None:
        return ""
    if key == "volume_ratio":
        return f"{value:.4f}"
    if key == "method_noise":
        return f"{value:.4g}"
    if key == "normal_error_deg":
        return f"{value:.2f}"
    if key == "seconds":
        return f"{value:.3f}"
    return f"{value:.2e}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cli", default=os.path.join(TOOLS, "meshdenoise"))
    parser.add_argument("--eval", default=os.path.join(TOOLS, "meshdenoise-eval"))
    parser.add_argument("--meshes", default=os.path.join(ROOT, ".cache/data/meshes"))
    parser.add_argument("--only", default="fandisk,ChineseDragon-10kv,armadillo,bunny00",
                        help="comma-separated OFF names in --meshes; empty for none")
    parser.add_argument("--generated", help="also a mesh made by the CLI: box, sphere or torus")
    parser.add_argument("--volume", default=os.path.join(ROOT, ".cache/data/images/liver.inr.gz"),
                        help="the CT segmentation of the medical case (label 127 of liver.inr)")
    parser.add_argument("--no-volume", action="store_true", help="skip the medical case")
    parser.add_argument("--levels", default="0.2",
                        help="noise sigmas in mean edge lengths (the paper's: 0.2)")
    parser.add_argument("--kinds", default="isotropic", help="isotropic and/or normal")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--out", default=os.path.join(ROOT, "bench/results/table"))
    parser.add_argument("--work", default=os.path.join(ROOT, "bench/results/work"))
    args = parser.parse_args()
    for tool in (args.cli, args.eval):
        if not os.access(tool, os.X_OK):
            sys.exit(f"missing {tool}: build it first (meshdenoise-eval needs CGAL: libcgal-dev)")

    rows = []
    for name in filter(None, args.only.split(",")):
        path = os.path.join(args.meshes, name + ".off")
        if not os.path.exists(path):
            sys.exit(f"missing {path}: run scripts/fetch_data.sh first")
        for kind in args.kinds.split(","):
            for level in (float(x) for x in args.levels.split(",")):
                case = name if (level, kind) == (0.2, "isotropic") else f"{name} {kind} {level}"
                rows += run_mesh(args, case, [path], True, level, kind)
    if args.generated:
        rows += run_mesh(args, args.generated, ["--generate", args.generated], noisy_input=True)
    if not args.no_volume:
        surface = os.path.join(args.work, MEDICAL + ".off")
        os.makedirs(args.work, exist_ok=True)
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "bench/volume_surface.py"),
                        args.volume, surface, "--label", "127"], check=True, stdout=subprocess.DEVNULL)
        rows += run_mesh(args, MEDICAL, [surface], noisy_input=False)

    header = ("| mesh | method | vol | ave: method noise | ave / diag | P2S / diag | max P2S / diag | "
              "vertex dist / diag | max vertex dist / diag | normal error deg | seconds | "
              "paper vol | paper ave | paper s |")
    lines = [header, "|" + "---|" * 14]
    for name, label, r in rows:
        paper = PAPER.get((name, label), ("", "", ""))
        cells = [cell(key, r[key]) for key in METRICS]
        lines.append(f"| {name} | {label} | " + " | ".join(cells) + " | "
                     + " | ".join(str(p) for p in paper) + " |")
    table = "\n".join(lines)
    print(table)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    command = " ".join(["bench/compare.py"] + sys.argv[1:])
    with open(args.out + ".md", "w") as f:
        f.write(f"Command: `{command}`\n\n{table}\n")
    with open(args.out + ".csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["mesh", "method", "vertices"] + METRICS
                   + ["paper_vol", "paper_ave", "paper_seconds"])
        for name, label, r in rows:
            w.writerow([name, label, r["vertices"]] + [r[key] for key in METRICS]
                       + list(PAPER.get((name, label), ("", "", ""))))


if __name__ == "__main__":
    main()
