#!/usr/bin/env python3
"""Tiled denoising (issue #16) measured: accuracy of tiles against the whole-mesh run, and the
memory of tiles on a dask.distributed LocalCluster.

Cases (--cases, default all):
  acc416   the 416k armadillo (armadillo.off subdivided twice, noise 0.2 mean edges, seed 1):
           the whole-mesh run (the CLI) against tiles of 100k on a 2-worker LocalCluster:
           mean and max distance between the two results in mean edge lengths (seams
           included), and both results' quality against the clean mesh (meshdenoise-eval:
           normal error = MSAE, point-to-surface distance, vertex distance, volume ratio).
           --halos adds runs at other halo widths (in mean edge lengths; 0 = derived).
  rss166   the 1.66M armadillo (subdivided three times), tiles of 200k on the cluster: peak
           RSS of every worker, time and memory per tile, and the same accuracy figures.
  big10m   a 10M-vertex surface made in numpy (a ridged torus, 5000 x 2000 vertices, noise
           0.2 mean edges, seed 1), tiles of 200k on the cluster: peak RSS of every process
           (this client with the scheduler, the nannies, the workers), time and memory per tile.

Every process's peak is its VmHWM; the workers' are read inside each tile task (the peak so far
of that worker) and by polling /proc of every process of the run every 0.5 s (psutil). Tiles
run with threads=1 (one tile per worker thread; two workers on two cores). Writes --out
(Markdown) and prints the commands that made each figure.

usage: bench/tiles.py [--cases acc416,rss166,big10m] [--halos 3,6] [--workers 2]
                      [--out bench/results/tiles.md] [--work bench/results/work/tiles]
"""
import argparse
import json
import os
import subprocess
import sys
import threading
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bindings/python"))
import meshdenoise  # noqa: E402
from meshdenoise import meshio  # noqa: E402

CLI = os.path.join(ROOT, "build/src/tools/meshdenoise")
EVAL = os.path.join(ROOT, "build/src/tools/meshdenoise-eval")
ARMADILLO = os.path.join(ROOT, ".cache/data/meshes/armadillo.off")
GIB = 1024.0 ** 3


def vmhwm(pid="self"):
    try:
        with open("/proc/%s/status" % pid) as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        return 0
    return 0


class PeakWatcher:
    """Polls VmHWM of this process and all its descendants."""

    def __init__(self):
        import psutil
        self.psutil = psutil
        self.peaks, self.names = {}, {}
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        me = self.psutil.Process()
        while not self.stop.is_set():
            for process in [me] + me.children(recursive=True):
                peak = vmhwm(process.pid)
                if peak:
                    self.peaks[process.pid] = max(self.peaks.get(process.pid, 0), peak)
                    if process.pid not in self.names:
                        try:
                            self.names[process.pid] = " ".join(process.cmdline())[:80]
                        except self.psutil.Error:
                            self.names[process.pid] = "?"
            self.stop.wait(0.5)

    def finish(self):
        self.stop.set()
        self.thread.join()
        return self.peaks, self.names


def mean_edge(vertices, triangles):
    edges = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    return float(np.linalg.norm(vertices[edges[:, 0]] - vertices[edges[:, 1]], axis=1).mean())


def cli_case(work, name, subdivide):
    """Noisy, clean and whole-mesh-denoised armadillo through the CLI; returns its summary."""
    paths = {kind: os.path.join(work, "%s_%s.ply" % (name, kind))
             for kind in ("noisy", "clean", "whole")}
    command = [CLI, ARMADILLO, "--subdivide", str(subdivide), "--add-noise", "0.2", "--seed", "1",
               "--noisy-output", paths["noisy"], "--clean-output", paths["clean"], "-o",
               paths["whole"], "--binary", "-q", "--tsv"]
    start = time.perf_counter()
    out = subprocess.run(["/usr/bin/time", "-f", "%M"] + command, capture_output=True, text=True,
                         check=True)
    seconds = time.perf_counter() - start
    summary = dict(f.split("=", 1) for f in out.stdout.split() if "=" in f)
    summary["wall_seconds"] = seconds
    summary["peak_rss"] = int(out.stderr.strip().splitlines()[-1]) * 1024
    print("$ " + " ".join(command), flush=True)
    return paths, summary


def evaluate(clean, denoised, noisy):
    out = subprocess.run([EVAL, clean, denoised, "--noisy", noisy, "--json"], capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout)


def tiled(client, vertices, triangles, tile_vertices, halo_width=0.0):
    stats, seen = [], []
    start = time.perf_counter()
    result = meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=tile_vertices,
                                       client=client, stats=stats, halo_width=halo_width,
                                       threads=1, progress=lambda f, s: seen.append(f))
    return result, stats, time.perf_counter() - start


def quality_row(label, q):
    keys = [("normal_error_deg", "%.4f"), ("p2s_mean_diag", "%.4e"),
            ("vertex_distance_mean_diag", "%.4e"), ("volume_ratio", "%.6f")]
    return "| %s | " % label + " | ".join(fmt % q[k] if k in q else "?" for k, fmt in keys) + " |"


def accuracy(lines, client, work, name, subdivide, tile_vertices, halos):
    paths, summary = cli_case(work, name, subdivide)
    noisy, _ = meshio.read_ply(paths["noisy"])
    whole, triangles = meshio.read_ply(paths["whole"])
    triangles = triangles.astype(np.uint32)
    unit = mean_edge(noisy, triangles)
    lines.append("### %s: %d vertices, tiles of %d\n" % (name, len(noisy), tile_vertices))
    lines.append("Whole-mesh run (CLI, %s threads available): %.1f s, peak RSS %.2f GiB.\n"
                 % (os.cpu_count(), float(summary["seconds"]), summary["peak_rss"] / GIB))
    lines.append("| halo (mean edges) | tiles | rounds | tiled s | mean diff | max diff |"
                 " p99.9 diff | worker peak RSS GiB |")
    lines.append("|---|---|---|---|---|---|---|---|")
    quality, stats_first = {}, None
    for halo in halos:
        result, stats, seconds = tiled(client, noisy, triangles, tile_vertices, halo)
        d = np.linalg.norm(result - whole, axis=1) / unit
        tiles_path = os.path.join(work, "%s_tiled_%g.ply" % (name, halo))
        meshio.write_ply(tiles_path, result, triangles)
        width = stats[0]["halo_width"]
        lines.append("| %s%.1f | %d | %d | %.1f | %.5f | %.5f | %.5f | %.2f |" % (
            "derived: " if halo == 0 else "", width, len(stats), stats[0]["iterations"],
            seconds, d.mean(), d.max(),
            np.percentile(d, 99.9), max(s["peak_rss"] for s in stats) / GIB))
        quality["tiled, halo %.1f" % width] = evaluate(paths["clean"], tiles_path, paths["noisy"])
        if stats_first is None:
            stats_first = stats
        print(lines[-1], flush=True)
    quality["whole"] = evaluate(paths["clean"], paths["whole"], paths["noisy"])
    lines.append("\nQuality against the clean mesh (meshdenoise-eval):\n")
    lines.append("| run | normal error (MSAE) deg | P2S mean / diag | vertex dist mean / diag |"
                 " volume ratio |")
    lines.append("|---|---|---|---|---|")
    for label in ["whole"] + [k for k in quality if k != "whole"]:
        lines.append(quality_row(label, quality[label]))
    w = quality["whole"]
    for label, q in quality.items():
        if label != "whole":
            lines.append("\n%s vs whole: MSAE %+.3f%%, P2S %+.3f%%, vertex distance %+.3f%%."
                         % (label, 100 * (q["normal_error_deg"] / w["normal_error_deg"] - 1),
                            100 * (q["p2s_mean_diag"] /
                                   w["p2s_mean_diag"] - 1),
                            100 * (q["vertex_distance_mean_diag"] /
                                   w["vertex_distance_mean_diag"] - 1)))
    per_tile(lines, stats_first)


def per_tile(lines, stats):
    lines.append("\nPer tile (first configuration): seconds, vertices (core + halo), worker peak"
                 " RSS so far:\n")
    lines.append("| tile | vertices | seconds | worker peak RSS GiB | worker pid |")
    lines.append("|---|---|---|---|---|")
    for s in sorted(stats, key=lambda s: s["tile"]):
        lines.append("| %d | %d | %.1f | %.3f | %d |" % (s["tile"], s["vertex_count"],
                                                       s["seconds"], s["peak_rss"] / GIB,
                                                       s["pid"]))
    lines.append("")


def ridged_torus(nu, nv, seed):
    u = np.linspace(0, 2 * np.pi, nu, endpoint=False)[:, None]
    v = np.linspace(0, 2 * np.pi, nv, endpoint=False)[None, :]
    r = 0.35 + 0.01 * np.sin(60 * u) * np.sin(20 * v)
    x = ((1 + r * np.cos(v)) * np.cos(u)).ravel()
    y = ((1 + r * np.cos(v)) * np.sin(u)).ravel()
    z = np.broadcast_to(r * np.sin(v), (nu, nv)).ravel()
    vertices = np.stack([x, y, z], axis=1)
    del x, y, z
    i = np.arange(nu, dtype=np.uint32)[:, None]
    j = np.arange(nv, dtype=np.uint32)[None, :]
    a = (i * nv + j).ravel()
    b = (((i + 1) % nu) * nv + j).ravel()
    c = (((i + 1) % nu) * nv + (j + 1) % nv).ravel()
    d = (i * nv + (j + 1) % nv).ravel()
    triangles = np.empty((2 * nu * nv, 3), dtype=np.uint32)
    triangles[0::2] = np.stack([a, b, c], axis=1)
    triangles[1::2] = np.stack([a, c, d], axis=1)
    unit = mean_edge(vertices[: 10 * nv], triangles[: 10 * nv])  # a strip is representative
    vertices += np.random.default_rng(seed).normal(0.0, 0.2 * unit, vertices.shape)
    return vertices, triangles


def big(lines, client, watcher_box, tile_vertices):
    start = time.perf_counter()
    vertices, triangles = ridged_torus(5000, 2000, 1)
    lines.append("### big10m: %d vertices, %d triangles, tiles of %d\n"
                 % (len(vertices), len(triangles), tile_vertices))
    lines.append("Generated in %.1f s." % (time.perf_counter() - start))
    result, stats, seconds = tiled(client, vertices, triangles, tile_vertices)
    moved = np.linalg.norm(result - vertices, axis=1)
    lines.append("Tiled run: %d tiles in %.1f s (%.1f min) on %d workers; mean displacement %.3e."
                 % (len(stats), seconds, seconds / 60, len(client.scheduler_info()["workers"]),
                    moved.mean()))
    per_tile(lines, stats)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", default="acc416,rss166,big10m")
    parser.add_argument("--halos", default="", help="extra halo widths for acc416")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", default=os.path.join(ROOT, "bench/results/tiles.md"))
    parser.add_argument("--work", default=os.path.join(ROOT, "bench/results/work/tiles"))
    args = parser.parse_args()
    from distributed import Client, LocalCluster

    os.makedirs(args.work, exist_ok=True)
    cases = args.cases.split(",")
    lines = ["# Tiled denoising (issue #16)\n",
             "Command: `bench/tiles.py --cases %s%s` (Debian 12, %d cores, a shared machine: "
             "timings vary with its other load). LocalCluster of %d worker processes, one thread "
             "each, tiles with threads=1.\n" % (args.cases, " --halos " + args.halos
                                                 if args.halos else "", os.cpu_count(),
                                                 args.workers)]
    watcher = PeakWatcher()

    def write(final):
        """The results so far (after every case, so a later failure keeps them)."""
        peaks, names = watcher.peaks.copy(), watcher.names.copy()
        table = ["### Peak RSS of every process of the run (VmHWM, polled)%s\n"
                 % ("" if final else ", so far"), "| pid | process | peak RSS GiB |",
                 "|---|---|---|"]
        for pid in sorted(peaks):
            name = names.get(pid, "")
            if "time -f" in name or name.startswith(CLI) or name.startswith(EVAL):
                continue  # the whole-mesh reference runs and the metrics, reported above
            table.append("| %d | %s | %.3f |" % (pid, name.replace("|", "/"), peaks[pid] / GIB))
        with open(args.out, "w") as out:
            out.write("\n".join(lines + table) + "\n")
        return table

    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                      memory_limit=0, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        if "acc416" in cases:
            halos = [0.0] + [float(h) for h in args.halos.split(",") if h]
            accuracy(lines, client, args.work, "armadillo416k", 2, 100000, halos)
            write(False)
        if "rss166" in cases:
            accuracy(lines, client, args.work, "armadillo1660k", 3, 200000, [0.0])
            write(False)
        if "big10m" in cases:
            big(lines, client, watcher, 200000)
            write(False)
    watcher.finish()
    print("\n".join(lines + write(True)))


if __name__ == "__main__":
    main()
