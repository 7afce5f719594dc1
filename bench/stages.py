#!/usr/bin/python3
"""One denoise through the Python binding, timed by stage: the time at which each stage of the
progress callback begins (its name as the library reports it) and the process's resident
memory then, and the run's peak RSS. The mesh is read by meshdenoise.meshio (e.g. a noisy copy
written by `meshdenoise MESH --add-noise 0.2 --noisy-output noisy.ply`).

usage: /usr/bin/python3 bench/stages.py MESH [--method M] [--runs N]
Needs numpy and the built library (MESHDENOISE_LIBRARY, or the installed one).
"""
import argparse
import resource
import time

import numpy as np

import meshdenoise
from meshdenoise import meshio


def resident_mib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096 / 2 ** 20


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("--method", default=None)
    ap.add_argument("--runs", type=int, default=1)
    args = ap.parse_args()
    vertices, triangles = meshio.read_mesh(args.mesh)
    vertices = np.asarray(vertices, dtype=np.float64)
    triangles = np.asarray(triangles, dtype=np.int32)
    mesh = meshdenoise.Mesh(vertices, triangles)
    print(f"{args.mesh}: {len(vertices)} vertices; resident {resident_mib():.0f} MiB with the mesh")
    for run in range(args.runs):
        mesh.set_vertices(vertices)
        start = time.perf_counter()
        last = [None]

        def progress(fraction, stage):
            if stage != last[0]:
                print(f"{time.perf_counter() - start:8.4f} s  {stage:<14} {resident_mib():7.0f} MiB")
                last[0] = stage

        if args.method:
            mesh.denoise(method=args.method, progress=progress)
        else:
            mesh.denoise(progress=progress)
        print(f"run {run + 1}: {time.perf_counter() - start:.4f} s")
    print(f"peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB")


if __name__ == "__main__":
    main()
