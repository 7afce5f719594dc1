"""Writes a large noisy mesh as a binary PLY by streaming: every triangle of a base mesh split
into parts x parts triangles (each edge in `parts` equal segments, flat), then Gaussian noise of
`noise` mean edges (of the fine mesh) on every coordinate. Memory is the base mesh's and one
batch of its triangles', whatever the output's size, so meshes larger than the machine's memory
can be made (the 100M-triangle case of bench/tiles_file.py: the armadillo with parts 44).

    python3 bench/large_mesh.py BASE.off OUT.ply --parts 44 [--noise 0.2] [--seed 1]

Vertices: the base mesh's, then each base edge's inner points (edge by edge, from its lower
vertex), then each base triangle's inner points; triangles base triangle by base triangle.
Coordinates are written as float (as scanners write them).
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir,
                                "bindings", "python"))
from meshdenoise import meshio  # noqa: E402

BATCH = 512  # base triangles per batch


def grid(parts):
    """The points (i, j) of a base triangle's grid, i + j <= parts (P = a + (b-a) i/parts +
    (c-a) j/parts), and its triangles as indices into that list, oriented as (a, b, c)."""
    points = [(i, j) for i in range(parts + 1) for j in range(parts + 1 - i)]
    index = {p: k for k, p in enumerate(points)}
    triangles = []
    for i, j in points:
        if i + j <= parts - 1:
            triangles.append((index[i, j], index[i + 1, j], index[i, j + 1]))
        if i + j <= parts - 2:
            triangles.append((index[i + 1, j], index[i + 1, j + 1], index[i, j + 1]))
    return np.array(points), np.array(triangles, dtype=np.int64)


def write(base_path, out_path, parts, noise, seed):
    vertices, triangles = meshio.read_mesh(base_path)
    triangles = triangles.astype(np.int64)
    n, m = len(vertices), len(triangles)
    edges = np.sort(np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]],
                                    triangles[:, [0, 2]]]), axis=1)
    unique, edge_of = np.unique(edges, axis=0, return_inverse=True)
    edge_of = edge_of.reshape(3, m).T  # per triangle: edges ab, bc, ac
    inner_per_edge, inner_per_face = parts - 1, (parts - 1) * (parts - 2) // 2
    first_edge_point = n
    first_face_point = n + len(unique) * inner_per_edge
    vertex_count = first_face_point + m * inner_per_face
    points, fine = grid(parts)
    fine_count = m * len(fine)
    base_edge = np.mean(np.linalg.norm(vertices[unique[:, 0]] - vertices[unique[:, 1]], axis=1))
    sigma = noise * base_edge / parts
    rng = np.random.default_rng(seed)
    i, j = points[:, 0], points[:, 1]
    inner = (i >= 1) & (j >= 1) & (i + j <= parts - 1)
    # A face's inner points in grid order are numbered consecutively.
    inner_rank = np.cumsum(inner) - 1

    def noisy(xyz):
        return (xyz + rng.normal(0.0, sigma, xyz.shape)).astype("<f4")

    with open(out_path + ".partial", "wb") as out:
        out.write(("ply\nformat binary_little_endian 1.0\ncomment bench/large_mesh.py %s "
                   "parts %d noise %g seed %d\nelement vertex %d\nproperty float x\n"
                   "property float y\nproperty float z\nelement face %d\n"
                   "property list uchar int vertex_indices\nend_header\n"
                   % (os.path.basename(base_path), parts, noise, seed, vertex_count,
                      fine_count)).encode())
        out.write(noisy(vertices).tobytes())
        t = np.arange(1, parts) / parts
        for first in range(0, len(unique), 4096):
            e = unique[first:first + 4096]
            lo, hi = vertices[e[:, 0]], vertices[e[:, 1]]
            out.write(noisy(lo[:, None, :] + (hi - lo)[:, None, :] * t[None, :, None])
                      .reshape(-1, 3).tobytes())
        for first in range(0, m, BATCH):
            f = triangles[first:first + BATCH]
            a, b, c = vertices[f[:, 0]], vertices[f[:, 1]], vertices[f[:, 2]]
            xyz = (a[:, None, :] + (b - a)[:, None, :] * (i[inner] / parts)[None, :, None]
                   + (c - a)[:, None, :] * (j[inner] / parts)[None, :, None])
            out.write(noisy(xyz).reshape(-1, 3).tobytes())
        record = np.dtype([("count", "u1"), ("corners", "<i4", (3,))])
        for first in range(0, m, BATCH):
            f = triangles[first:first + BATCH]
            count = len(f)
            ids = np.empty((count, len(points)), dtype=np.int64)
            faces = first + np.arange(count)
            ids[:, inner] = (first_face_point + faces[:, None] * inner_per_face
                             + inner_rank[inner][None, :])
            # Corners, then the edges' points, each edge walked from its lower vertex.
            for corner, at in ((0, (i == 0) & (j == 0)), (1, i == parts), (2, j == parts)):
                ids[:, at] = f[:, corner][:, None]
            for side, at, step, start in ((0, (j == 0) & (i > 0) & (i < parts), i, 0),
                                          (2, (i == 0) & (j > 0) & (j < parts), j, 0),
                                          (1, (i + j == parts) & (i > 0) & (j > 0), j, 1)):
                # side: edge ab (parameter i from a), ac (j from a), bc (j from b).
                origin = f[:, start]
                lower = np.minimum(f[:, [0, 1, 0][side]], f[:, [1, 2, 2][side]])
                forward = origin == lower
                k = step[at][None, :]
                along = np.where(forward[:, None], k - 1, parts - k - 1)
                ids[:, at] = (first_edge_point + edge_of[first:first + count, side][:, None]
                              * inner_per_edge + along)
            records = np.empty(count * len(fine), dtype=record)
            records["count"] = 3
            records["corners"] = ids[:, fine].reshape(-1, 3)
            out.write(records.tobytes())
    os.replace(out_path + ".partial", out_path)
    return vertex_count, fine_count


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("base")
    parser.add_argument("out")
    parser.add_argument("--parts", type=int, default=44)
    parser.add_argument("--noise", type=float, default=0.2)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    vertices, triangles = write(args.base, args.out, args.parts, args.noise, args.seed)
    print("%s: %d vertices, %d triangles" % (args.out, vertices, triangles))


if __name__ == "__main__":
    main()
