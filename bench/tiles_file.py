"""Tiles through files at scale: a mesh streamed from a binary PLY into tiles and back
(meshdenoise.denoise_tiled_file), with the figures issue #32 asks for: time by stage, the
planning process's peak RSS, the workers' peaks, the spill folder's peak size, and the
denoised result's distance from the clean surface next to the noisy input's.

    python3 bench/tiles_file.py --parts 44 [--base .cache/data/meshes/armadillo.off]
        [--tile-vertices 200000] [--workers 2] [--work DIR] [--markdown bench/results/X.md]

The input is made by bench/large_mesh.py (in a process of its own; kept in --work for the next
run), once noisy and once clean (noise 0) for the distance. The planning process is this one:
the spill, the plan and the stitch run here, each tile in a worker process.
"""

import argparse
import os
import platform
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "bindings", "python"))
import meshdenoise  # noqa: E402
from meshdenoise._tiled import _peak_rss_bytes  # noqa: E402


def folder_bytes(folder):
    total = 0
    for entry in os.scandir(folder):
        try:
            total += entry.stat().st_size
        except FileNotFoundError:  # removed meanwhile
            pass
    return total


class SpillWatch(threading.Thread):
    """Samples the spill folder's size every half second; peak is the largest seen."""

    def __init__(self, folder):
        super().__init__(daemon=True)
        self.folder, self.peak, self.stop = folder, 0, threading.Event()

    def run(self):
        while not self.stop.wait(0.5):
            if os.path.isdir(self.folder):
                self.peak = max(self.peak, folder_bytes(self.folder))


def distance_script():
    """The mean distance of two PLY files' vertices (same header layout: float x y z first),
    in mean edges of the clean mesh, read in chunks (a process of its own: its pages do not
    count against the planner)."""
    return r'''
import sys, numpy as np
def layout(path):
    with open(path, "rb") as f:
        head = f.read(4096)
    end = head.index(b"end_header\n") + len(b"end_header\n")
    n = int([l for l in head[:end].decode().split("\n") if l.startswith("element vertex")][0].split()[2])
    return end, n
clean, other = sys.argv[1], sys.argv[2]
unit = float(sys.argv[3])
(ca, n), (oa, m) = layout(clean), layout(other)
assert n == m
a = np.memmap(clean, dtype="<f4", mode="r", offset=ca, shape=(n, 3))
b = np.memmap(other, dtype="<f4", mode="r", offset=oa, shape=(n, 3))
total = 0.0
for first in range(0, n, 1 << 22):
    d = a[first:first + (1 << 22)].astype(np.float64) - b[first:first + (1 << 22)]
    total += np.sqrt((d * d).sum(axis=1)).sum()
print(total / n / unit)
'''


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--base", default=os.path.join(ROOT, ".cache", "data", "meshes",
                                                       "armadillo.off"))
    parser.add_argument("--parts", type=int, default=44)
    parser.add_argument("--tile-vertices", type=int, default=200000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--work", default=os.path.join(ROOT, ".cache", "tiles-file"))
    parser.add_argument("--markdown", default=None)
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    stem = "%s-parts%d" % (os.path.splitext(os.path.basename(args.base))[0], args.parts)
    noisy, clean = (os.path.join(args.work, stem + suffix) for suffix in (".ply", "-clean.ply"))
    result, spill = os.path.join(args.work, stem + "-denoised.ply"), os.path.join(args.work, "spill")
    generate = [sys.executable, os.path.join(HERE, "large_mesh.py"), args.base]
    for path, noise in ((noisy, "0.2"), (clean, "0")):
        if not os.path.exists(path):
            subprocess.run(generate + [path, "--parts", str(args.parts), "--noise", noise],
                           check=True)
    marks = {}

    def progress(fraction, stage):
        now = time.perf_counter()
        marks.setdefault(stage, now)
        marks["last " + stage] = now
        return False

    watch = SpillWatch(spill)
    watch.start()
    stats = []
    start = time.perf_counter()
    counts = meshdenoise.denoise_tiled_file(noisy, result, tile_vertices=args.tile_vertices,
                                            workers=args.workers, stats=stats, spill=spill,
                                            progress=progress)
    end = time.perf_counter()
    watch.stop.set()
    watch.join()
    planner_peak = _peak_rss_bytes()
    os.rmdir(spill)
    # The fine mesh's mean edge: the base's over parts (flat subdivision).
    from meshdenoise import meshio
    import numpy as np
    base_v, base_t = meshio.read_mesh(args.base)
    edges = np.unique(np.sort(np.concatenate([base_t[:, [0, 1]], base_t[:, [1, 2]],
                                              base_t[:, [0, 2]]]), axis=1), axis=0)
    unit = np.linalg.norm(base_v[edges[:, 0]] - base_v[edges[:, 1]], axis=1).mean() / args.parts

    def distance(path):
        run = subprocess.run([sys.executable, "-c", distance_script(), clean, path, repr(unit)],
                             check=True, capture_output=True, text=True)
        return float(run.stdout)

    noisy_distance, denoised_distance = distance(noisy), distance(result)
    spill_start = start
    plan_start = marks.get("plan", start)
    tiles_start = marks.get("tiles", plan_start)
    tiles_end = marks.get("last tiles", tiles_start)
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    worker_peak = max(s["peak_rss"] for s in stats)
    rows = [
        ("mesh", "%s, each triangle in %d x %d (bench/large_mesh.py), noise 0.2 mean edges"
         % (os.path.basename(args.base), args.parts, args.parts)),
        ("vertices / triangles", "%d / %d" % (counts["vertices"], counts["triangles"])),
        ("input / output PLY", "%.2f / %.2f GB" % (os.path.getsize(noisy) / 1e9,
                                                 os.path.getsize(result) / 1e9)),
        ("tiles", "%d of at most %d core vertices, %d workers"
         % (counts["tiles"], args.tile_vertices, args.workers)),
        ("total", "%.0f s" % (end - start)),
        ("spill (file to raw arrays)", "%.0f s" % (plan_start - spill_start)),
        ("plan (incl. the calibration run)", "%.0f s" % (tiles_start - plan_start)),
        ("tiles", "%.0f s" % (tiles_end - tiles_start)),
        ("stitch (raw results to file)", "%.0f s" % (end - tiles_end)),
        ("planning process peak RSS", "%.2f GiB" % (planner_peak / 2 ** 30)),
        ("worker peak RSS", "%.2f GiB" % (worker_peak / 2 ** 30)),
        ("spill folder peak", "%.1f GB" % (watch.peak / 1e9)),
        ("mean distance to the clean mesh, vertex to vertex",
         "%.3f mean edges (noisy input %.3f)" % (denoised_distance, noisy_distance)),
    ]
    text = ["| figure | value |", "|---|---|"] + ["| %s | %s |" % row for row in rows]
    text.append("")
    text.append("Measured at commit %s on a Debian 12 VM (%d cores, %s), `%s`." % (
        commit, os.cpu_count(), platform.machine(),
        " ".join(["python3", "bench/tiles_file.py"] + sys.argv[1:])))
    print("\n".join(text))
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write("# Tiles through files at scale\n\n" + "\n".join(text) + "\n")


if __name__ == "__main__":
    main()
