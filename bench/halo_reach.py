#!/usr/bin/env python3
"""How wide a tile's halo must be: tiled runs at several halo widths against the whole-mesh run,
on training meshes only (bench/fusion/training_meshes.txt: the halo rule is chosen here, never on
the benchmark or held-out meshes, which bench/tiles.py then reports).

For each mesh: subdivided until it has at least --min-vertices vertices, Gaussian noise of 0.2
mean edges (seed 1), the default method whole (the CLI, 2 threads) and tiled
(meshdenoise.denoise_tiled, tiles of --tile-vertices on --workers local processes) at each
--halos width (mean edge lengths; 0 = the library's derived width). Prints per width: the
vertices the halos add (sum of tile vertices / mesh vertices - 1), the mean, p99.9 and max
distance between tiled and whole results in mean edges, and both times.

usage: bench/halo_reach.py [--meshes elk,joint] [--halos 2,3,4,6,8,12,0]
                           [--tile-vertices 50000] [--min-vertices 200000] [--workers 2]
                           [--tools build/src/tools] [--work bench/results/work/halo]
"""
import argparse
import os
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bindings", "python"))
sys.path.insert(0, os.path.join(ROOT, "bench"))
from train_fusion import LIST, read_list  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--meshes", default="elk,joint")
    parser.add_argument("--halos", default="2,3,4,6,8,12,0")
    parser.add_argument("--tile-vertices", type=int, default=50000)
    parser.add_argument("--min-vertices", type=int, default=200000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--tools", default=os.path.join(ROOT, "build", "src", "tools"))
    parser.add_argument("--work", default=os.path.join(ROOT, "bench", "results", "work", "halo"))
    args = parser.parse_args()
    build = os.path.dirname(os.path.dirname(os.path.abspath(args.tools)))
    os.environ.setdefault("MESHDENOISE_LIBRARY", os.path.join(build, "libmeshdenoise.so"))
    os.environ.setdefault("MESHDENOISE_IO_LIBRARY", os.path.join(build, "libmeshdenoise-io.so"))
    import meshdenoise
    from meshdenoise import meshio

    allowed = {name for names in read_list(LIST).values() for name in names}
    os.makedirs(args.work, exist_ok=True)
    cli = os.path.join(args.tools, "meshdenoise")
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    print("# Halo width against accuracy (training meshes)\n")
    print("Command: `bench/halo_reach.py %s` at commit %s, %d cores; tiles of %d core vertices on "
          "%d local worker processes.\n" % (" ".join(sys.argv[1:]), commit, os.cpu_count(),
                                            args.tile_vertices, args.workers))
    for name in args.meshes.split(","):
        if name not in allowed:
            sys.exit("%s is not a training mesh (bench/fusion/training_meshes.txt)" % name)
        source = os.path.join(ROOT, ".cache", "data", "training", name + ".off")
        base, _ = meshio.read_mesh(source)
        levels = 0
        while len(base) * 4 ** levels < args.min_vertices:
            levels += 1
        noisy_path = os.path.join(args.work, name + "-noisy.ply")
        whole_path = os.path.join(args.work, name + "-whole.ply")
        start = time.perf_counter()
        subprocess.run([cli, source, "--subdivide", str(levels), "--add-noise", "0.2", "--seed", "1",
                        "--noisy-output", noisy_path, "-o", whole_path, "--threads", "2", "-q"],
                       check=True, stdout=subprocess.DEVNULL)
        whole_seconds = time.perf_counter() - start
        noisy, triangles = meshio.read_mesh(noisy_path)
        whole, _ = meshio.read_mesh(whole_path)
        with meshdenoise.Mesh(noisy, triangles) as mesh:
            unit = mesh.mean_edge_length()
        print("### %s: %d vertices (subdivided %d times)\n" % (name, len(noisy), levels))
        print("Whole-mesh run (the CLI, including its file I/O): %.1f s.\n" % whole_seconds)
        print("| halo (mean edges) | tiles | vertices added | mean diff | p99.9 diff | max diff | tiled s |")
        print("|---|---|---|---|---|---|---|")
        for halo in (float(h) for h in args.halos.split(",")):
            stats = []
            start = time.perf_counter()
            tiled = meshdenoise.denoise_tiled(noisy, triangles, tile_vertices=args.tile_vertices,
                                              halo_width=halo, workers=args.workers, stats=stats)
            seconds = time.perf_counter() - start
            distance = np.linalg.norm(tiled - whole, axis=1) / unit
            added = sum(s["vertex_count"] for s in stats) / len(noisy) - 1
            label = "derived: %.1f" % stats[0]["halo_width"] if halo == 0 else "%.1f" % halo
            print("| %s | %d | %.1f%% | %.5f | %.5f | %.5f | %.1f |" % (
                label, len(stats), 100 * added, distance.mean(), np.quantile(distance, 0.999),
                distance.max(), seconds), flush=True)
        print()


if __name__ == "__main__":
    main()
