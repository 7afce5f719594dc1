#!/usr/bin/python3
"""Pictures like the paper's Figs. 4-5: noisy | bilateral | vertex NLM | gradient NLM, shaded
(top row) and coloured by mean curvature (bottom row), from the meshes bench/compare.py keeps.

Headless (matplotlib's Agg backend), painter's algorithm on the back-face-culled triangles with
an orthographic camera; PNGs are quantised to a 256-colour palette to stay small. Needs numpy and
matplotlib: Debian's /usr/bin/python3 (python3-numpy, python3-matplotlib), not the pyenv python3.

usage: bench/render.py [--work bench/results/work] [--out bench/results] [MESH ...]
       bench/render.py --deviation-map MAP.ply [--view fandisk] [--out bench/results]
--deviation-map renders a map of the CLI's --deviation-map: shaded, and in the file's own
vertex colours (how far each point moved along the input's normal), its range from the file's
comment; written as OUT/<map name>.png.
"""
import argparse
import io
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from PIL import Image  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (file in the mesh's work directory, panel title): the methods at their defaults.
PANELS = [("noisy.off", "noisy (sigma 0.2 x mean edge)"), ("bilateral.off", "bilateral"),
          ("vertex-nlm.off", "vertex NLM"), ("gradient-nlm.off", "gradient NLM")]

# Camera per mesh: azimuth about the vertical axis and elevation, degrees; vertical axis index.
VIEWS = {"fandisk": (35, 25, 2), "ChineseDragon-10kv": (-70, 15, 1)}
DEFAULT_VIEW = (-35, 20, 2)


def read_off(path):
    with open(path) as f:
        tokens = f.read().split()
    assert tokens[0] == "OFF", path
    nv, nf = int(tokens[1]), int(tokens[2])
    xyz = np.array(tokens[4:4 + 3 * nv], float).reshape(nv, 3)
    faces = np.array(tokens[4 + 3 * nv:4 + 3 * nv + 4 * nf], int).reshape(nf, 4)
    assert np.all(faces[:, 0] == 3), "triangles only"
    return xyz, faces[:, 1:]


def mean_curvature(xyz, tri):
    """Signed mean curvature per vertex: |cotangent Laplacian| / 2 over the barycentric area,
    positive where the surface is convex (the Laplacian points against the outward normal)."""
    p = xyz[tri]
    lap = np.zeros_like(xyz)
    area = np.zeros(len(xyz))
    normal = np.zeros_like(xyz)
    face_normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    for k in range(3):
        i, j, o = tri[:, k], tri[:, (k + 1) % 3], tri[:, (k + 2) % 3]
        u, v = xyz[i] - xyz[o], xyz[j] - xyz[o]  # the angle at o faces edge (i, j)
        cot = np.einsum("ij,ij->i", u, v) / np.maximum(np.linalg.norm(np.cross(u, v), axis=1), 1e-300)
        edge = (xyz[j] - xyz[i]) * cot[:, None] / 2
        np.add.at(lap, i, edge)
        np.add.at(lap, j, -edge)
        np.add.at(area, tri[:, k], np.linalg.norm(face_normal, axis=1) / 6)
        np.add.at(normal, tri[:, k], face_normal)
    lap /= np.maximum(area, 1e-300)[:, None]  # = -2 H n for a convex surface with outward n
    return -np.einsum("ij,ij->i", lap, normal) / np.maximum(np.linalg.norm(normal, axis=1), 1e-300) / 2


def camera(xyz, view):
    """Rotates the mesh into view space: x right, y up, z towards the viewer."""
    azimuth, elevation, up = np.radians(view[0]), np.radians(view[1]), view[2]
    axes = [a for a in range(3) if a != up] + [up]  # (horizontal, horizontal, vertical)
    p = xyz[:, axes] - xyz.mean(axis=0)[axes]
    ca, sa, ce, se = np.cos(azimuth), np.sin(azimuth), np.cos(elevation), np.sin(elevation)
    x = ca * p[:, 0] - sa * p[:, 1]
    depth = sa * p[:, 0] + ca * p[:, 1]
    y = ce * p[:, 2] + se * depth
    z = se * p[:, 2] - ce * depth
    return np.stack([x, y, z], axis=1)


def draw(ax, xyz, tri, face_colours):
    p = xyz[tri]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    front = n[:, 2] > 0
    order = np.argsort(p[front][:, :, 2].mean(axis=1))  # far first
    polys = p[front][order][:, :, :2]
    colours = face_colours[front][order]
    ax.add_collection(PolyCollection(polys, facecolors=colours, edgecolors=colours, linewidths=0.25,
                                     antialiased=False))
    ax.set_aspect("equal")
    ax.axis("off")


def shade(xyz, tri):
    n = np.cross(xyz[tri[:, 1]] - xyz[tri[:, 0]], xyz[tri[:, 2]] - xyz[tri[:, 0]])
    n /= np.maximum(np.linalg.norm(n, axis=1), 1e-300)[:, None]
    key = np.array([-0.4, 0.6, 0.7]) / np.linalg.norm([-0.4, 0.6, 0.7])
    fill = np.array([0.6, 0.2, 0.8]) / np.linalg.norm([0.6, 0.2, 0.8])
    # Ambient plus a headlight keep faces turned from the key light readable, not black.
    light = 0.2 + 0.55 * np.clip(n @ key, 0, 1) + 0.2 * np.clip(n @ fill, 0, 1) + 0.15 * n[:, 2]
    base = np.array([0.72, 0.76, 0.84])
    return np.clip(light[:, None] * base, 0, 1)


def render(name, work, out):
    directory = os.path.join(work, name)
    view = VIEWS.get(name, DEFAULT_VIEW)
    meshes = [read_off(os.path.join(directory, f)) for f, _ in PANELS]
    clean_xyz, clean_tri = read_off(os.path.join(directory, "clean.off"))
    edge = np.linalg.norm(clean_xyz[clean_tri[:, 1]] - clean_xyz[clean_tri[:, 0]], axis=1).mean()
    # One colour scale for all panels, dimensionless (H x mean edge), from the clean mesh.
    limit = np.percentile(np.abs(mean_curvature(clean_xyz, clean_tri)) * edge, 95)
    colormap = plt.get_cmap("coolwarm")
    fig, axes = plt.subplots(2, len(PANELS), figsize=(4 * len(PANELS), 7.4), dpi=100)
    for column, ((xyz, tri), (_, title)) in enumerate(zip(meshes, PANELS)):
        view_xyz = camera(xyz, view)
        draw(axes[0, column], view_xyz, tri, shade(view_xyz, tri))
        h = mean_curvature(xyz, tri) * edge
        face_h = h[tri].mean(axis=1)
        draw(axes[1, column], view_xyz, tri, colormap(np.clip(0.5 + face_h / (2 * limit), 0, 1))[:, :3])
        axes[0, column].set_title(title, fontsize=12)
        for row in range(2):
            axes[row, column].autoscale_view()
    fig.suptitle(f"{name}: shaded (top), mean curvature x mean edge length, blue -{limit:.2g} .. "
                 f"red +{limit:.2g} (bottom)", fontsize=12)
    fig.subplots_adjust(left=0.01, right=0.99, bottom=0.01, top=0.92, wspace=0.02, hspace=0.04)
    save(fig, os.path.join(out, f"{name}.png"))


def save(fig, path):
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    Image.open(buffer).convert("RGB").quantize(256).save(path, optimize=True)
    print(f"{path}: {os.path.getsize(path) // 1024} KB")


def render_deviation_map(path, view_name, out):
    """A deviation map (the CLI's --deviation-map PLY, read by libmeshdenoise-io): shaded and
    in its vertex colours, with the scale its comment gives."""
    import sys
    sys.path.insert(0, os.path.join(ROOT, "bindings/python"))
    from meshdenoise import meshio
    with meshio.MeshFile.read(path) as mesh:
        xyz, tri = mesh.vertices, mesh.triangles.astype(np.int64)
        colours = np.stack([mesh.properties[c] for c in ("red", "green", "blue")], axis=1) / 255
        scale = next((c for c in mesh.comments if c.startswith("comment deviation colours:")), "")
    view_xyz = camera(xyz, VIEWS.get(view_name, DEFAULT_VIEW))
    fig, axes = plt.subplots(1, 2, figsize=(8, 4.2), dpi=100)
    draw(axes[0], view_xyz, tri, shade(view_xyz, tri))
    draw(axes[1], view_xyz, tri, colours[tri].mean(axis=1))
    axes[0].set_title("result, shaded", fontsize=11)
    axes[1].set_title("deviation along the input's normal", fontsize=11)
    for ax in axes:
        ax.autoscale_view()
    fig.suptitle(scale.replace("comment deviation colours: ", ""), fontsize=10)
    fig.subplots_adjust(left=0.01, right=0.99, bottom=0.01, top=0.86, wspace=0.02)
    save(fig, os.path.join(out, os.path.splitext(os.path.basename(path))[0] + ".png"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("meshes", nargs="*", default=["fandisk", "ChineseDragon-10kv"])
    parser.add_argument("--work", default=os.path.join(ROOT, "bench/results/work"))
    parser.add_argument("--out", default=os.path.join(ROOT, "bench/results"))
    parser.add_argument("--deviation-map", default=None)
    parser.add_argument("--view", default="fandisk", help="the camera of that mesh's view")
    args = parser.parse_args()
    if args.deviation_map:
        render_deviation_map(args.deviation_map, args.view, args.out)
        return
    for name in args.meshes:
        render(name, args.work, args.out)


if __name__ == "__main__":
    main()
