#!/usr/bin/env python3
"""Seconds of mesh creation (mdn_mesh_create through the Python binding: validation, locality
order, topology) at scan size, issue #14: the C contract has no callback there, so it must be
short. Armadillo subdivided (1-to-4) as in bench/progress.py; the median of --repeat runs.
Creation uses one thread per processor the process may run on: `taskset -c 0` measures one.

usage: bench/create.py [--rounds 2,3] [--repeat 5]
"""
import argparse
import os
import statistics
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import progress  # noqa: E402  (its mesh generation and its library)

meshdenoise = progress.meshdenoise


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--mesh", default=os.path.join(progress.ROOT,
                                                       ".cache/data/meshes/armadillo.off"))
    parser.add_argument("--rounds", default="2,3")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    print("| vertices | processors | create s (median of %d) | min | max |" % args.repeat)
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as work:
        for rounds in [int(r) for r in args.rounds.split(",")]:
            vertices, triangles = progress.noisy_mesh(args.mesh, rounds, work)
            seconds = []
            for _ in range(args.repeat):
                start = time.perf_counter()
                mesh = meshdenoise.Mesh(vertices, triangles)
                seconds.append(time.perf_counter() - start)
                mesh.close()
            print("| %d | %d | %.3f | %.3f | %.3f |" % (
                len(vertices), len(os.sched_getaffinity(0)), statistics.median(seconds),
                min(seconds), max(seconds)), flush=True)


if __name__ == "__main__":
    main()
