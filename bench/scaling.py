#!/usr/bin/python3
"""Scaling benchmark (issue 8): armadillo from CGAL's data, 0..3 rounds of 1-to-4 subdivision
(26k to 1.66M vertices), the paper's noise, each method at its defaults. Reports seconds per
stage, total seconds, peak RSS (of the whole CLI process: reading, noise, metrics included) and
the fitted growth exponent of the time, and draws bench/results/scaling.png (log-log).

usage: /usr/bin/python3 bench/scaling.py [--rounds 0,1,2,3] [--methods gradient-nlm,taubin,...]
Needs numpy and matplotlib (Debian's python3-numpy, python3-matplotlib) for the plot only.
"""
import argparse
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cli, mesh, rounds, method):
    out = subprocess.run(["/usr/bin/time", "-f", "%M", cli, mesh, "--subdivide", str(rounds),
                          "--add-noise", "0.2", "--seed", "1", "--method", method, "--tsv", "-q"],
                         check=True, capture_output=True, text=True)
    fields = dict(item.split("=", 1) for item in out.stdout.strip().split("\t"))
    fields["rss_mib"] = int(out.stderr.strip().splitlines()[-1]) / 1024.0
    return fields


def exponent(xs, ys):
    if len(set(xs)) < 2:
        return float("nan")  # one size: no growth to fit
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", default=os.path.join(ROOT, "build/src/tools/meshdenoise"))
    parser.add_argument("--mesh", default=os.path.join(ROOT, ".cache/data/meshes/armadillo.off"))
    parser.add_argument("--rounds", default="0,1,2,3")
    parser.add_argument("--methods", default="gradient-nlm,bilateral,vertex-nlm,taubin,laplacian")
    parser.add_argument("--out", default=os.path.join(ROOT, "bench/results/scaling"))
    args = parser.parse_args()
    if not os.path.exists(args.mesh):
        sys.exit(f"missing {args.mesh}: run scripts/fetch_data.sh first")

    rows = []
    for method in args.methods.split(","):
        for rounds in (int(r) for r in args.rounds.split(",")):
            r = run(args.cli, args.mesh, rounds, method)
            r["rounds"] = rounds
            rows.append(r)
            print(f"{method:13s} {int(r['vertices']):>8d} vertices {float(r['seconds']):8.2f} s "
                  f"{r['rss_mib']:8.0f} MiB", flush=True)

    lines = ["| method | vertices | total s | descriptors s | filter s | solve s | peak RSS MiB | "
             "RSS / face (bytes) | normal error deg (noisy) |", "|" + "---|" * 9]
    exponents = {}
    for method in args.methods.split(","):
        mine = [r for r in rows if r["method"] == method]
        exponents[method] = exponent([float(r["vertices"]) for r in mine], [float(r["seconds"]) for r in mine])
        for r in mine:
            per_face = r["rss_mib"] * 1048576 / float(r["triangles"])
            lines.append(f"| {method} | {int(r['vertices'])} | {float(r['seconds']):.2f} | "
                         f"{float(r.get('seconds_descriptors', 0)):.2f} | {float(r.get('seconds_filter', 0)):.2f} | "
                         f"{float(r.get('seconds_solve', 0)):.2f} | {r['rss_mib']:.0f} | {per_face:.0f} | "
                         f"{float(r['normal_error_deg']):.2f} ({float(r['noisy_normal_error_deg']):.2f}) |")
    lines.append("")
    lines.append("Time growth exponent (least-squares fit of log seconds on log vertices): " +
                 ", ".join(f"{m} {e:.2f}" for m, e in exponents.items()))
    table = "\n".join(lines)
    print(table)
    with open(args.out + ".md", "w") as f:
        f.write(f"Command: /usr/bin/python3 bench/scaling.py --rounds {args.rounds} --methods {args.methods}\n\n{table}\n")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no plot")
        return
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for method in args.methods.split(","):
        mine = [r for r in rows if r["method"] == method]
        n = [float(r["vertices"]) for r in mine]
        a.loglog(n, [float(r["seconds"]) for r in mine], "o-", label=f"{method} (n^{exponents[method]:.2f})")
        b.loglog(n, [r["rss_mib"] for r in mine], "o-", label=method)
    a.set(xlabel="vertices", ylabel="seconds (3 iterations, 2 cores)", title="time")
    b.set(xlabel="vertices", ylabel="peak RSS, MiB (whole CLI)", title="memory")
    for ax in (a, b):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out + ".png", dpi=90)
    print(f"wrote {args.out}.md and {args.out}.png")


if __name__ == "__main__":
    main()
