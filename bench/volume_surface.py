#!/usr/bin/python3
"""A staircase surface from a segmented CT volume, the benchmark's stand-in for the paper's vessel.

Reads an INRIMAGE-4 volume (.inr or .inr.gz: a text header padded to a multiple of 256 bytes,
then raw voxels, x fastest), selects one label and extracts the iso-surface between it and the
rest by marching tetrahedra: each voxel cube is split into the six tetrahedra of the Kuhn
triangulation around its main diagonal. That split is conforming between neighbouring cubes,
so the surface is a closed 2-manifold; on a binary mask the vertices are edge midpoints, which
gives the terrace (staircase) artefacts of marching cubes that the paper's vessel shows.

Needs numpy: run it with Debian's /usr/bin/python3 (the pyenv python3 on PATH has no numpy).

usage: bench/volume_surface.py VOLUME.inr[.gz] OUT.off [--label 127] [--step 2,2,1]
"""
import argparse
import gzip
import re

import numpy as np

INR_TYPES = {("unsigned fixed", 8): np.uint8, ("unsigned fixed", 16): np.uint16,
             ("signed fixed", 16): np.int16, ("float", 32): np.float32, ("float", 64): np.float64}


def read_inr(path):
    """(volume indexed [z, y, x], voxel size (vx, vy, vz))."""
    raw = (gzip.open if path.endswith(".gz") else open)(path, "rb").read()
    end = raw.index(b"##}\n") + 4
    header = dict(re.findall(r"(\w+)=([^\n]*)", raw[:end].decode("ascii")))
    bits = int(header["PIXSIZE"].split()[0])
    dtype = np.dtype(INR_TYPES[(header["TYPE"], bits)])
    dtype = dtype.newbyteorder(">" if header.get("CPU", "decm") in ("sun", "sgi") else "<")
    shape = (int(header["ZDIM"]), int(header["YDIM"]), int(header["XDIM"]))
    volume = np.frombuffer(raw, dtype, count=int(np.prod(shape)), offset=end).reshape(shape)
    spacing = tuple(float(header.get(k, 1)) for k in ("VX", "VY", "VZ"))
    return volume, spacing


# Cube corners as (dx, dy, dz) bits, corner = dx + 2 dy + 4 dz; six tetrahedra around 0-7.
CORNERS = np.array([[(c >> 0) & 1, (c >> 1) & 1, (c >> 2) & 1] for c in range(8)])
TETRAHEDRA = [(0, 1, 3, 7), (0, 3, 2, 7), (0, 2, 6, 7), (0, 6, 4, 7), (0, 4, 5, 7), (0, 5, 1, 7)]


def marching_tetrahedra(inside, spacing):
    """Vertices (n x 3, in the volume's units) and outward triangles (m x 3) of the boundary of
    the boolean mask inside[z, y, x]. Every voxel outside the mask pads the volume, so the
    surface is closed."""
    mask = np.pad(inside, 1)
    nz, ny, nx = mask.shape
    flat = mask.ravel()
    # Cubes by their corner 0; keep the ones with corners both in and out of the mask.
    cz, cy, cx = np.meshgrid(np.arange(nz - 1), np.arange(ny - 1), np.arange(nx - 1), indexing="ij")
    base = (cx + nx * (cy + ny * cz)).ravel()
    corner_offset = CORNERS[:, 0] + nx * (CORNERS[:, 1] + ny * CORNERS[:, 2])
    count = sum(flat[base + o].astype(np.int8) for o in corner_offset)
    base = base[(count > 0) & (count < 8)]

    triangles = []
    for tet in TETRAHEDRA:
        ids = np.stack([base + corner_offset[c] for c in tet], axis=1)  # cubes x 4 grid points
        val = flat[ids]
        # Kuhn edges join corners i < j with the bits of i inside those of j: key them by their
        # lower grid point and the corner difference, unique across the whole grid.
        def edge(a, b):
            return ids[:, a] * 8 + (tet[b] - tet[a])
        for a_in in range(16):
            ins = [(a_in >> k) & 1 for k in range(4)]
            if sum(ins) in (0, 4):
                continue
            rows = np.all(val == np.array(ins, bool), axis=1)
            if not rows.any():
                continue
            inner = [k for k in range(4) if ins[k]]
            outer = [k for k in range(4) if not ins[k]]
            # Each crossed edge as (lower corner, upper corner) in the cube's bit order.
            crossing = [tuple(sorted((a, b), key=lambda k: tet[k])) for a in inner for b in outer]
            keys = np.stack([edge(a, b)[rows] for a, b in crossing], axis=1)
            if len(crossing) == 3:
                tris = [[0, 1, 2]]
            else:  # 2 in, 2 out: the four crossings form a quad (a0b0, a0b1, a1b1, a1b0)
                tris = [[0, 1, 3], [0, 3, 2]]
            # Every cube has the same geometry, so one test on the unit cube orients the case:
            # the normal must point from the inner corners towards the outer ones.
            mid = np.array([(CORNERS[tet[a]] + CORNERS[tet[b]]) / 2 for a, b in crossing])
            outward = CORNERS[[tet[k] for k in outer]].mean(0) - CORNERS[[tet[k] for k in inner]].mean(0)
            t = tris[0]
            if np.dot(np.cross(mid[t[1]] - mid[t[0]], mid[t[2]] - mid[t[0]]), outward) < 0:
                tris = [tri[::-1] for tri in tris]
            triangles.extend(keys[:, tri] for tri in tris)
    triangles = np.concatenate(triangles)
    unique, index = np.unique(triangles.ravel(), return_inverse=True)
    triangles = index.reshape(-1, 3)
    # A vertex is the midpoint of its grid edge (the iso-level of a 0/1 mask, halfway).
    lower, kind = unique // 8, unique % 8
    xyz = np.stack([lower % nx, (lower // nx) % ny, lower // (nx * ny)], axis=1).astype(float)
    xyz += CORNERS[kind] / 2.0
    xyz = (xyz - 1) * np.array(spacing)  # undo the padding, to the volume's units
    return xyz, triangles


def largest_component(xyz, triangles):
    """The connected piece with the most triangles (the diagonal joins of the tetrahedra leave
    specks of a voxel or two beside the organ), its vertices renumbered."""
    label = np.arange(len(xyz))
    while True:  # propagate the smallest vertex label over triangles, with pointer jumping
        low = label[triangles].min(axis=1)
        before = label.copy()
        for k in range(3):
            np.minimum.at(label, triangles[:, k], low)
        label = label[label]
        if np.array_equal(label, before):
            break
    face_label = label[triangles[:, 0]]
    keep = triangles[face_label == np.bincount(face_label).argmax()]
    used, index = np.unique(keep.ravel(), return_inverse=True)
    return xyz[used], index.reshape(-1, 3)


def write_off(path, xyz, triangles):
    with open(path, "w") as f:
        f.write(f"OFF\n{len(xyz)} {len(triangles)} 0\n")
        np.savetxt(f, xyz, fmt="%.6f")
        np.savetxt(f, np.hstack([np.full((len(triangles), 1), 3), triangles]), fmt="%d")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("volume")
    parser.add_argument("out")
    parser.add_argument("--label", type=int, default=127)
    parser.add_argument("--step", default="2,2,1",
                        help="keep every k-th voxel along x,y,z (default 2,2,1: liver.inr's "
                             "0.62 x 0.62 x 1.33 mm voxels become about 1.2 mm cubes)")
    args = parser.parse_args()
    volume, spacing = read_inr(args.volume)
    sx, sy, sz = (int(k) for k in args.step.split(","))
    volume = volume[::sz, ::sy, ::sx]
    spacing = (spacing[0] * sx, spacing[1] * sy, spacing[2] * sz)
    xyz, triangles = largest_component(*marching_tetrahedra(volume == args.label, spacing))
    write_off(args.out, xyz, triangles)
    print(f"{args.out}: {len(xyz)} vertices, {len(triangles)} triangles")


if __name__ == "__main__":
    main()
