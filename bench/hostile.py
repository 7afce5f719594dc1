#!/usr/bin/env python3
"""Super-linear blowups on hostile meshes (issue #13): each hostile mesh against a normal mesh
with the same number of triangles (a torus grid), per method: seconds and peak RSS of the CLI
run, and their ratios. Target: every ratio within 3x.

Cases: k triangles on one edge (a book of k pages), one triangle repeated k times, a vertex of
valence k (a disc of k thin triangles around a hub, plus a grid), a dense patch 1e-4 wide beside
a coarse grid.

usage: bench/hostile.py [--methods gradient-nlm,bilateral,...] [--scale 1] [--out bench/results/hostile]
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def write_off(path, vertices, faces):
    with open(path, "w") as f:
        f.write(f"OFF\n{len(vertices)} {len(faces)} 0\n")
        f.writelines(f"{x:.17g} {y:.17g} {z:.17g}\n" for x, y, z in vertices)
        f.writelines(f"3 {a} {b} {c}\n" for a, b, c in faces)


def grid(nx, ny, size=1.0, origin=(0.0, 0.0), offset=0):
    """A wavy grid of 2 (nx - 1)(ny - 1) triangles."""
    v = [(origin[0] + size * i / (nx - 1), origin[1] + size * j / (ny - 1),
          0.02 * size * math.sin(7.0 * i / nx) * math.cos(5.0 * j / ny))
         for j in range(ny) for i in range(nx)]
    f = []
    for j in range(ny - 1):
        for i in range(nx - 1):
            a = offset + j * nx + i
            f += [(a, a + 1, a + nx + 1), (a, a + nx + 1, a + nx)]
    return v, f


def torus(m):
    """A torus grid with about m triangles: the normal mesh."""
    nu = max(3, int(math.sqrt(m / 2 * 2.5)))
    nv = max(3, m // (2 * nu))
    v = []
    for i in range(nu):
        for j in range(nv):
            a, b = 2 * math.pi * i / nu, 2 * math.pi * j / nv
            v.append(((1 + 0.4 * math.cos(b)) * math.cos(a), (1 + 0.4 * math.cos(b)) * math.sin(a),
                      0.4 * math.sin(b)))
    f = []
    for i in range(nu):
        for j in range(nv):
            a, b = i * nv + j, ((i + 1) % nu) * nv + j
            c, d = i * nv + (j + 1) % nv, ((i + 1) % nu) * nv + (j + 1) % nv
            f += [(a, b, d), (a, d, c)]
    return v, f


def book(k):
    """k triangles on the edge (0, 1): pages fanned around it."""
    v = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)]
    f = []
    for p in range(k):
        a = 2 * math.pi * p / k
        v.append((0.5, math.cos(a), math.sin(a)))
        f.append((0, 1, p + 2))
    return v, f


def repeated(k):
    return [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)], [(0, 1, 2)] * k


def hub(k, m):
    """A grid of about m - k triangles and, beside it, a disc of k triangles around one hub."""
    n = max(3, int(math.sqrt((m - k) / 2)) + 1)
    v, f = grid(n, n)
    centre = len(v)
    v.append((2.0, 0.5, 0.0))
    for p in range(k):
        a = 2 * math.pi * p / k
        v.append((2.0 + 0.5 * math.cos(a), 0.5 + 0.5 * math.sin(a), 0.0))
    for p in range(k):
        f.append((centre, centre + 1 + p, centre + 1 + (p + 1) % k))
    return v, f


def dense_patch(m):
    """A coarse grid of m / 2 triangles beside a patch 1e-4 wide holding the other half."""
    n = int(math.sqrt(m / 4)) + 1
    v, f = grid(n, n)
    pv, pf = grid(n, n, size=1e-4, origin=(1.1, 0.0), offset=len(v))
    return v + pv, f + pf


CHILD = """
import resource, sys, time
sys.path.insert(0, {binding!r})
import meshdenoise
with open({path!r}) as f:
    tokens = f.read().split()
n, m = int(tokens[1]), int(tokens[2])
vertices = [[float(x) for x in tokens[4 + 3 * i:7 + 3 * i]] for i in range(n)]
base = 4 + 3 * n
triangles = [[int(x) for x in tokens[base + 4 * j + 1:base + 4 * j + 4]] for j in range(m)]
start = time.perf_counter()
with meshdenoise.Mesh(vertices, triangles) as mesh:
    mesh.denoise({method!r}, preset={preset!r})
print(time.perf_counter() - start, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def measure(library, path, method):
    """Seconds of mesh creation + denoise through the C API (the CLI's reader would split
    non-manifold input), and the peak RSS of the process, in a fresh interpreter."""
    method, _, preset = method.partition(":")
    script = CHILD.format(binding=os.path.join(ROOT, "bindings/python"), path=path, method=method,
                          preset=preset or None)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         env=dict(os.environ, MESHDENOISE_LIBRARY=library))
    if out.returncode != 0:
        print(out.stderr[-2000:], file=sys.stderr)
        return None
    seconds, rss = out.stdout.split()
    return float(seconds), int(rss) / 1024.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--library", default=os.path.join(ROOT, "build/libmeshdenoise.so"))
    ap.add_argument("--methods", help="method[:preset],... (default: every method at its "
                    "defaults, and gradient-nlm's paper preset)",
                    default="gradient-nlm,gradient-nlm:paper,bilateral,vertex-nlm,taubin,laplacian")
    ap.add_argument("--scale", type=float, default=1.0, help="multiplies every size")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench/results/hostile"))
    args = ap.parse_args()
    s = args.scale
    k_edge, k_repeat, k_hub, m_patch = int(20000 * s), int(4000 * s), int(8000 * s), int(64000 * s)
    cases = [(f"{k_edge} triangles on one edge", book(k_edge)),
             (f"one triangle {k_repeat} times", repeated(k_repeat)),
             (f"vertex of valence {k_hub}", hub(k_hub, 4 * k_hub)),
             (f"dense patch 1e-4 wide ({m_patch} triangles)", dense_patch(m_patch))]
    lines = ["# Hostile meshes against normal ones", "",
             "Command: `" + " ".join(["bench/hostile.py"] + sys.argv[1:]) + "`", "",
             "Each hostile mesh against a torus with the same number of triangles, at the method's "
             "defaults, through the C API (Python binding); seconds of mesh creation + denoise, peak RSS of "
             "the process.", "",
             "| case | method | seconds | torus seconds | time ratio | MiB | torus MiB | "
             "memory ratio |", "|---|---|---|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as work:
        for name, (vertices, faces) in cases:
            hostile, normal = os.path.join(work, "hostile.off"), os.path.join(work, "torus.off")
            write_off(hostile, vertices, faces)
            write_off(normal, *torus(len(faces)))
            for method in args.methods.split(","):
                h, t = measure(args.library, hostile, method), measure(args.library, normal, method)
                if h is None or t is None:
                    lines.append(f"| {name} | {method} | failed | | | | | |")
                    continue
                # Times below 10 ms are noise: the ratio uses a 10 ms floor.
                ratio = max(h[0], 0.01) / max(t[0], 0.01)
                lines.append(f"| {name} | {method} | {h[0]:.3f} | {t[0]:.3f} | {ratio:.1f} | "
                             f"{h[1]:.0f} | {t[1]:.0f} | {h[1] / t[1]:.1f} |")
                print(lines[-1], flush=True)
    with open(args.out + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
