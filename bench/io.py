#!/usr/bin/env python3
"""Mesh file times through Python's meshdenoise.meshio (libmeshdenoise-io, the CLI's own reader
and writer): the armadillo from CGAL's data subdivided --rounds times (3: 1.66M vertices), as a
binary PLY with double coordinates and as an ASCII OFF; --repeat reads and writes of each.
Target: the 1.66M binary PLY read in <= 1.5 s.

usage: bench/io.py [--rounds 3] [--repeat 2] [--out bench/results/io.md]
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bindings/python"))
os.environ.setdefault("MESHDENOISE_LIBRARY", os.path.join(ROOT, "build/libmeshdenoise.so.0"))
from meshdenoise import meshio  # noqa: E402

CLI = os.path.join(ROOT, "build/src/tools/meshdenoise")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--mesh", default=os.path.join(ROOT, ".cache/data/meshes/armadillo.off"))
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    commit = subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty"],
                            capture_output=True, text=True).stdout.strip()
    lines = ["# Mesh files through meshdenoise.meshio (libmeshdenoise-io)", "",
             "Command: `bench/io.py %s` (commit %s, %d processors)" % (
                 " ".join(sys.argv[1:]), commit, os.cpu_count()), "",
             "| file | vertices | MB | read s | write s |", "|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as work:
        for name, flag in (("mesh.ply", "--binary"), ("mesh.off", "--ascii")):
            path = os.path.join(work, name)
            subprocess.run([CLI, args.mesh, "--subdivide", str(args.rounds), "--method", "taubin",
                            "--iterations", "1", flag, "-q", "-o", path], check=True,
                           stdout=subprocess.DEVNULL)
            reads, writes = [], []
            for _ in range(args.repeat):
                start = time.perf_counter()
                with meshio.MeshFile.read(path) as mesh:
                    reads.append(time.perf_counter() - start)
                    start = time.perf_counter()
                    mesh.write(os.path.join(work, "copy-" + name))
                    writes.append(time.perf_counter() - start)
                    vertices = len(mesh.vertices)
            lines.append("| %s %s | %d | %.0f | %s | %s |" % (
                name.split(".")[1].upper(), "binary" if flag == "--binary" else "ASCII",
                vertices, os.path.getsize(path) / 1e6,
                ", ".join("%.2f" % r for r in reads), ", ".join("%.2f" % w for w in writes)))
            print(lines[-1], flush=True)
    text = "\n".join(lines) + "\n"
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    print(text)


if __name__ == "__main__":
    main()
