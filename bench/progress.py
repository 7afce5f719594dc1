#!/usr/bin/env python3
"""Progress cadence and cancel latency at scan size (issue #14): armadillo from CGAL's data,
subdivided (1-to-4) to 104k / 416k / 1.66M vertices, the paper's noise, through the Python
binding on one thread (the target is per core). Reports

- create: seconds of Mesh() (mdn_mesh_create: validation, locality order, topology; the C
  contract has no callback there);
- the longest silence between two progress callbacks of the default method (and where), and
  of gradient-nlm with the direct solver at the smaller sizes;
- cancel latency: a second thread asks to cancel at a few moments of the run (the callback
  returns its flag); the time from the request to mdn_denoise returning.

Targets: a callback at least every 0.25 s, cancel within 0.5 s.

--eta MESH,... instead measures how honest the fraction is (issue: honest progress): each mesh
(a CGAL data name, or NAME@K for it subdivided K times) with the paper's noise, the default
method on the default threads; at every report between 10% and 95% of the run, the time to go
estimated from the fraction, elapsed x (1 - f) / f, against the true one; the worst ratio
(either way) and where. Target: within 2x.

--runs picks the silence runs (default,direct; direct only up to 500k vertices), --cancel-solver
the solver of the cancel runs (the default's when not given), --cancel-at their moments in seconds
(default: 0.3 s and 30% and 70% of the last silence run).

usage: bench/progress.py [--rounds 1,2,3] [--runs default,direct] [--cancel-solver direct]
                         [--cancel-at 0.3,1.6] [--out bench/results/progress]
       bench/progress.py --eta armadillo@1,armadillo@2,fandisk [--library L] [--out FILE]
"""
import argparse
import os
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bindings/python"))
os.environ.setdefault("MESHDENOISE_LIBRARY", os.path.join(ROOT, "build/libmeshdenoise.so"))
import meshdenoise  # noqa: E402

CLI = os.path.join(ROOT, "build/src/tools/meshdenoise")


def read_binary_ply(path):
    """The CLI's binary PLY: double x y z, then uchar-counted int triangles."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().split("\n")
    nv = int(next(l for l in header if l.startswith("element vertex")).split()[2])
    nf = int(next(l for l in header if l.startswith("element face")).split()[2])
    vertices = np.frombuffer(data, dtype="<f8", count=3 * nv, offset=end).reshape(nv, 3)
    faces = np.frombuffer(data, dtype=np.dtype([("n", "u1"), ("v", "<i4", 3)]), count=nf,
                          offset=end + 24 * nv)
    assert (faces["n"] == 3).all()
    return vertices.copy(), faces["v"].copy()


def noisy_mesh(mesh, rounds, work):
    out = os.path.join(work, "noisy%d.ply" % rounds)
    subprocess.run([CLI, mesh, "--subdivide", str(rounds), "--add-noise", "0.2", "--seed", "1",
                    "--method", "taubin", "--iterations", "1", "--noisy-output", out, "--binary",
                    "-q", "-o", os.path.join(work, "ignored.ply")], check=True,
                   stdout=subprocess.DEVNULL)
    return read_binary_ply(out)


def silences(mesh, **params):
    """Seconds of the run and the longest gap between callbacks, with the stages around it."""
    stamps = []
    start = time.perf_counter()

    def hear(fraction, stage):
        stamps.append((time.perf_counter() - start, stage))

    mesh.denoise(progress=hear, threads=1, **params)
    total = time.perf_counter() - start
    points = [(0.0, "start")] + stamps + [(total, "return")]
    gap, where = max((b[0] - a[0], "%s -> %s at %.1f s" % (a[1], b[1], a[0]))
                     for a, b in zip(points, points[1:]))
    return total, len(stamps), gap, where


def cancel_latency(vertices, triangles, at, **params):
    """Seconds from a cancel request at `at` seconds to denoise returning (mesh untouched)."""
    mesh = meshdenoise.Mesh(vertices, triangles)
    flag = threading.Event()
    asked = []

    def ask():
        asked.append(time.perf_counter())
        flag.set()

    timer = threading.Timer(at, ask)
    start = time.perf_counter()
    timer.start()
    try:
        mesh.denoise(progress=lambda fraction, stage: flag.is_set(), threads=1, **params)
        returned, cancelled = time.perf_counter(), False
    except meshdenoise.CancelledError:
        returned, cancelled = time.perf_counter(), True
    timer.cancel()
    untouched = np.array_equal(mesh.get_vertices(), vertices)
    mesh.close()
    if not cancelled:
        return None, returned - start, untouched
    return returned - asked[0], returned - start, untouched


def eta_honesty(vertices, triangles):
    """Seconds of a default run, reports, and the worst ratio of the time to go estimated from
    the fraction to the true one (either way) between 10% and 95% of the run, with where."""
    mesh = meshdenoise.Mesh(vertices, triangles)
    stamps = []
    start = time.perf_counter()
    mesh.denoise(progress=lambda f, s: stamps.append((time.perf_counter() - start, f, s)))
    total = time.perf_counter() - start
    mesh.close()
    worst, where = 1.0, ""
    for at, fraction, stage in stamps:
        if 0.1 * total < at < 0.95 * total and fraction > 0.0:
            estimate, truth = at * (1.0 - fraction) / fraction, total - at
            ratio = max(estimate / truth, truth / estimate) if estimate > 0 else float("inf")
            if ratio > worst:
                worst, where = ratio, "%s at %.0f%% of the time, fraction %.2f" % (
                    stage, 100 * at / total, fraction)
    return total, len(stamps), worst, where


def eta_table(names, out):
    lines = ["# Progress honesty: the time to go estimated from the fraction", "",
             "Command: `bench/progress.py %s` (library %s at commit %s, %d processors)" % (
                 " ".join(sys.argv[1:]), meshdenoise.version(), subprocess.run(
                     ["git", "-C", ROOT, "describe", "--always", "--dirty"], capture_output=True,
                     text=True).stdout.strip(), os.cpu_count()),
             "", "| mesh | vertices | run s | reports | worst ratio | where |", "|---|---|---|---|---|---|"]
    print("\n".join(lines), flush=True)
    with tempfile.TemporaryDirectory() as work:
        for name in names:
            base, _, rounds = name.partition("@")
            path = os.path.join(ROOT, ".cache/data/meshes", base + ".off")
            if not os.path.exists(path):
                path = os.path.join(ROOT, ".cache/data/training", base + ".off")
            vertices, triangles = noisy_mesh(path, int(rounds or 0), work)
            total, reports, worst, where = eta_honesty(vertices, triangles)
            lines.append("| %s | %d | %.2f | %d | %.2f | %s |" % (
                name, len(vertices), total, reports, worst, where))
            print(lines[-1], flush=True)
    if out:
        with open(out, "w") as f:
            f.write("\n".join(lines) + "\n")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--mesh", default=os.path.join(ROOT, ".cache/data/meshes/armadillo.off"))
    parser.add_argument("--rounds", default="1,2,3")
    parser.add_argument("--runs", default="default,direct")
    parser.add_argument("--cancel-solver", default=None)
    parser.add_argument("--cancel-at", default=None)
    parser.add_argument("--out", default=None)
    parser.add_argument("--eta", default=None)
    args = parser.parse_args()
    if args.eta:
        eta_table(args.eta.split(","), args.out)
        return
    wanted = args.runs.split(",")
    cancel_params = {"solver": args.cancel_solver} if args.cancel_solver else {}
    lines = ["# Progress cadence and cancel latency (one thread)", "",
             "Command: `bench/progress.py %s`" % " ".join(sys.argv[1:]), "",
             "| vertices | create s | run | run s | callbacks | longest silence s | where |",
             "|---|---|---|---|---|---|---|"]
    cancels = ["", "| vertices | cancel solver | cancel asked at s | returned after s | mesh unchanged |",
               "|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as work:
        for rounds in [int(r) for r in args.rounds.split(",")]:
            vertices, triangles = noisy_mesh(args.mesh, rounds, work)
            n = len(vertices)
            start = time.perf_counter()
            mesh = meshdenoise.Mesh(vertices, triangles)
            create = time.perf_counter() - start
            runs = [("default", {})] if "default" in wanted else []
            if n <= 500000 and "direct" in wanted:
                runs.append(("direct solver", {"solver": "direct"}))
            for name, params in runs:
                total, calls, gap, where = silences(mesh, **params)
                mesh.set_vertices(vertices)
                lines.append("| %d | %.2f | %s | %.1f | %d | %.3f | %s |"
                             % (n, create, name, total, calls, gap, where))
                print(lines[-1], flush=True)
            mesh.close()
            moments = ([float(a) for a in args.cancel_at.split(",")] if args.cancel_at
                       else (0.3, 0.3 * total, 0.7 * total))
            for at in moments:
                latency, after, untouched = cancel_latency(vertices, triangles, at, **cancel_params)
                cancels.append("| %d | %s | %.2f | %s | %s |" % (
                    n, args.cancel_solver or "default", at,
                    "%.3f" % latency if latency is not None else "finished first",
                    "yes" if untouched else "NO"))
                print(cancels[-1], flush=True)
    text = "\n".join(lines + cancels) + "\n"
    if args.out:
        with open(args.out + ".md", "w") as f:
            f.write(text)
    print(text)


if __name__ == "__main__":
    main()
