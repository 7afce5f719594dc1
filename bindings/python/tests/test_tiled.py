"""Tests of meshdenoise.denoise_tiled and denoise_tiled_file (local processes and
dask.distributed), meshdenoise.meshio and meshdenoise.batch. numpy is required; the dask parts skip, saying so, when
distributed is not importable (Debian: apt-get install python3-distributed).

Run: MESHDENOISE_LIBRARY=/path/to/libmeshdenoise.so.0 PYTHONPATH=bindings/python \
     python3 -m unittest discover -s bindings/python/tests -p 'test_tiled.py' -v
"""

import io
import os
import sys
import tempfile
import time
import unittest
from unittest import mock

try:
    import meshdenoise
except ImportError:  # run in place: the package is one directory up
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    import meshdenoise

try:
    import numpy as np
except ImportError:
    np = None

try:
    import distributed
except ImportError:
    distributed = None

needs_numpy = unittest.skipIf(np is None, "numpy is not installed for this interpreter")
needs_dask = unittest.skipIf(distributed is None or np is None,
                             "dask.distributed is not importable (Debian: python3-distributed)")


def noisy_torus(nu=120, nv=50, sigma=0.2, seed=3):
    """A closed torus of nu x nv vertices with Gaussian noise of sigma mean edges."""
    u = np.linspace(0, 2 * np.pi, nu, endpoint=False)[:, None]
    v = np.linspace(0, 2 * np.pi, nv, endpoint=False)[None, :]
    vertices = np.stack([((1 + 0.4 * np.cos(v)) * np.cos(u)).ravel(),
                         ((1 + 0.4 * np.cos(v)) * np.sin(u)).ravel(),
                         np.broadcast_to(0.4 * np.sin(v), (nu, nv)).ravel()], axis=1)
    i, j = np.arange(nu)[:, None], np.arange(nv)[None, :]
    a, b = (i * nv + j).ravel(), (((i + 1) % nu) * nv + j).ravel()
    c, d = (((i + 1) % nu) * nv + (j + 1) % nv).ravel(), (i * nv + (j + 1) % nv).ravel()
    triangles = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    unit = mean_edge(vertices, triangles)
    vertices = vertices + np.random.default_rng(seed).normal(0, sigma * unit, vertices.shape)
    return vertices, triangles


def mean_edge(vertices, triangles):
    edges = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    return np.linalg.norm(vertices[edges[:, 0]] - vertices[edges[:, 1]], axis=1).mean()


@needs_numpy
class LocalTilesTest(unittest.TestCase):
    def test_matches_the_whole_mesh_run(self):
        vertices, triangles = noisy_torus()
        whole = meshdenoise.denoise(vertices, triangles, iterations=2)
        seen, stats = [], []
        tiled = meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=1500, workers=2,
                                          progress=lambda f, s: seen.append(f), stats=stats,
                                          iterations=2)
        difference = np.linalg.norm(tiled - whole, axis=1) / mean_edge(vertices, triangles)
        self.assertLess(difference.mean(), 0.02)
        self.assertLess(difference.max(), 0.25)
        self.assertEqual(sorted(s["tile"] for s in stats), [0, 1, 2, 3])
        self.assertEqual(seen, sorted(seen))
        self.assertEqual(seen[-1], 1.0)

    def test_cancel_raises_and_returns_nothing(self):
        vertices, triangles = noisy_torus()
        with self.assertRaises(meshdenoise.CancelledError):
            meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=1500, workers=1,
                                      iterations=1, progress=lambda f, s: s == "tiles")

    def test_a_dying_worker_is_a_worker_error_naming_the_tile(self):
        vertices, triangles = noisy_torus()
        with mock.patch.object(meshdenoise._tiled._LocalPool, "submit",
                               lambda pool, function, task: pool.pool.submit(os._exit, 1)):
            with self.assertRaisesRegex(meshdenoise.WorkerError, r"^tile \d+: its worker failed"):
                meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=1500, workers=1,
                                          iterations=1)

    def test_bad_arguments(self):
        vertices, triangles = noisy_torus(40, 20)
        with self.assertRaisesRegex(TypeError, "stats must be a list"):
            meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=200, stats={})
        with self.assertRaisesRegex(TypeError, "tile_vertices must be an integer"):
            meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=True)
        with self.assertRaisesRegex(meshdenoise.InvalidArgumentError, "gradient-nlm"):
            meshdenoise.denoise_tiled(vertices, triangles, "taubin", tile_vertices=200)
        with self.assertRaisesRegex(meshdenoise.InvalidArgumentError, "halo_width"):
            meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=200, halo_width=-1)
        with self.assertRaisesRegex(meshdenoise.InvalidArgumentError, "no parameter"):
            meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=200, radius=2)


@needs_dask
class DaskTilesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1,
                                               processes=False, dashboard_address=None)
        cls.client = distributed.Client(cls.cluster)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.cluster.close()

    def test_same_result_as_local_processes(self):
        vertices, triangles = noisy_torus()
        on_dask = meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=1500,
                                            client=self.client, iterations=2)
        local = meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=1500, workers=2,
                                          iterations=2)
        self.assertTrue(np.array_equal(on_dask, local))

    def test_a_failing_tile_fails_the_call_with_its_message(self):
        vertices, triangles = noisy_torus()
        marker = vertices[0].copy()
        real = meshdenoise._tiled.denoise

        def failing(tile_vertices, *args, **kwargs):
            if np.any(np.all(tile_vertices == marker, axis=1)):
                raise meshdenoise.NumericalError("boom", 4)
            return real(tile_vertices, *args, **kwargs)

        with mock.patch.object(meshdenoise._tiled, "denoise", failing):
            with self.assertRaisesRegex(meshdenoise.NumericalError, r"^tile \d+: boom$"):
                meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=1500,
                                          client=self.client, iterations=1)

    def test_a_tile_the_cluster_cancels_is_a_worker_error(self):
        # What a killed worker surfaces as: the tile's future cancelled by the cluster.
        vertices, triangles = noisy_torus()
        client = self.client

        def lost(pool, function, task):
            future = client.submit(time.sleep, 30, pure=False)
            client.cancel(future)
            return future

        with mock.patch.object(meshdenoise._tiled._DaskPool, "submit", lost):
            with self.assertRaisesRegex(meshdenoise.WorkerError,
                                        r"^tile \d+: its worker failed \(CancelledError"):
                meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=1500,
                                          client=self.client, iterations=1)

    def test_batch_reports_a_failed_file_and_finishes_the_others(self):
        from meshdenoise import batch, meshio
        vertices, triangles = noisy_torus(40, 20)
        with tempfile.TemporaryDirectory() as scans, tempfile.TemporaryDirectory() as out:
            meshio.write_off(os.path.join(scans, "a.off"), vertices, triangles)
            meshio.write_ply(os.path.join(scans, "b.ply"), vertices, triangles)
            with open(os.path.join(scans, "broken.off"), "w") as f:
                f.write("OFF\n3 1 0\n0 0 0\n1 0 0\n")
            summary = io.StringIO()
            results = batch.run(self.client, scans, out, None, {"iterations": 1}, summary)
            self.assertEqual(list(results), ["a.off", "b.ply", "broken.off"])
            self.assertIsInstance(results["broken.off"], Exception)
            self.assertIn("broken.off | | | | failed", summary.getvalue())
            self.assertIn("2 of 3 files denoised, 1 failed", summary.getvalue())
            for name in ("a.off", "b.ply"):
                denoised, faces = meshio.read_mesh(os.path.join(out, name))
                self.assertTrue(np.array_equal(faces, triangles))
                expected = meshdenoise.denoise(vertices, triangles, iterations=1)
                self.assertLess(np.abs(denoised - expected).max(), 1e-12)


    def test_file_tiles_on_dask_and_batch_tile_vertices(self):
        from meshdenoise import batch, meshio
        vertices, triangles = noisy_torus()
        with tempfile.TemporaryDirectory() as scans, tempfile.TemporaryDirectory() as out:
            meshio.write_mesh(os.path.join(scans, "a.ply"), vertices, triangles, binary=True)
            meshio.write_mesh(os.path.join(scans, "b.stl"), vertices, triangles)
            expected = meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=2000,
                                                 workers=1)
            summary = io.StringIO()
            results = batch.run(self.client, scans, out, None, {}, summary, tile_vertices=2000)
            self.assertEqual(results["a.ply"]["vertices"], len(vertices))
            self.assertIn("b.stl | | | | failed: InvalidArgumentError", summary.getvalue())
            denoised, faces = meshio.read_mesh(os.path.join(out, "a.ply"))
            self.assertTrue(np.array_equal(denoised, expected))
            self.assertEqual(sorted(os.listdir(out)), ["a.ply"])  # no spill left behind


def write_binary_ply(path, vertices, triangles, rng):
    """A binary little-endian PLY with float coordinates, normals, colours, a confidence, a
    comment and an element after the faces; returns the vertex records written."""
    n = len(vertices)
    vertex = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("nx", "<f4"), ("ny", "<f4"),
                       ("nz", "<f4"), ("red", "u1"), ("green", "u1"), ("blue", "u1"),
                       ("confidence", "<f4")])
    records = np.zeros(n, dtype=vertex)
    for axis, name in enumerate("xyz"):
        records[name] = vertices[:, axis]
    records["nz"] = 1.0
    for name in ("red", "green", "blue"):
        records[name] = rng.integers(0, 256, n)
    records["confidence"] = rng.random(n)
    face = np.dtype([("count", "u1"), ("corners", "<i4", (3,))])
    faces = np.zeros(len(triangles), dtype=face)
    faces["count"], faces["corners"] = 3, triangles
    header = ("ply\nformat binary_little_endian 1.0\ncomment scanner 7\nelement vertex %d\n"
              "property float x\nproperty float y\nproperty float z\nproperty float nx\n"
              "property float ny\nproperty float nz\nproperty uchar red\n"
              "property uchar green\nproperty uchar blue\nproperty float confidence\n"
              "element face %d\nproperty list uchar int vertex_indices\n"
              "element camera 1\nproperty double focal\nend_header\n" % (n, len(triangles)))
    with open(path, "wb") as f:
        f.write(header.encode())
        f.write(records.tobytes())
        f.write(faces.tobytes())
        f.write(np.array([35.5], dtype="<f8").tobytes())
    return records, len(header)


def vertex_normals(vertices, triangles):
    """Area-weighted unit vertex normals."""
    area = np.cross(vertices[triangles[:, 1]] - vertices[triangles[:, 0]],
                    vertices[triangles[:, 2]] - vertices[triangles[:, 0]])
    normals = np.zeros_like(vertices)
    for corner in range(3):
        np.add.at(normals, triangles[:, corner], area)
    return normals / np.linalg.norm(normals, axis=1)[:, None]


@needs_numpy
class TiledFileTest(unittest.TestCase):
    def test_a_200k_file_is_bit_identical_to_tiles_in_memory(self):
        from meshdenoise import meshio
        vertices, triangles = noisy_torus(500, 400)
        with tempfile.TemporaryDirectory() as directory:
            source, target = (os.path.join(directory, name) for name in ("scan.ply", "out.ply"))
            meshio.write_mesh(source, vertices, triangles, binary=True)
            stats = []
            counts = meshdenoise.denoise_tiled_file(source, target, tile_vertices=60000,
                                                    workers=2, stats=stats)
            self.assertEqual(counts, {"vertices": 200000, "triangles": 400000, "tiles": 4})
            self.assertEqual(sorted(s["tile"] for s in stats), [0, 1, 2, 3])
            expected = meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=60000,
                                                 workers=2)
            denoised, faces = meshio.read_mesh(target)
            self.assertTrue(np.array_equal(faces, triangles))
            self.assertTrue(np.array_equal(denoised, expected))
            self.assertGreater(np.abs(denoised - vertices).max(), 0.0)
            self.assertEqual(sorted(os.listdir(directory)), ["out.ply", "scan.ply"])

    def test_every_property_element_and_comment_is_kept(self):
        rng = np.random.default_rng(5)
        vertices, triangles = noisy_torus()
        with tempfile.TemporaryDirectory() as directory:
            source, target = (os.path.join(directory, name) for name in ("in.ply", "out.ply"))
            records, header_bytes = write_binary_ply(source, vertices, triangles, rng)
            spill = os.path.join(directory, "spill")
            meshdenoise.denoise_tiled_file(source, target, tile_vertices=2000, workers=1,
                                           spill=spill)
            self.assertEqual(os.listdir(spill), [])  # the spill files are removed, not the folder
            read = np.stack([records[name].astype(np.float64) for name in "xyz"], axis=1)
            expected = meshdenoise.denoise_tiled(read, triangles, tile_vertices=2000, workers=1)
            with open(source, "rb") as f:
                before = f.read()
            with open(target, "rb") as f:
                after = f.read()
            self.assertEqual(len(after), len(before))
            self.assertEqual(after[:header_bytes], before[:header_bytes])
            self.assertEqual(after[header_bytes + records.nbytes:],
                             before[header_bytes + records.nbytes:])  # faces, camera
            written = np.frombuffer(after[header_bytes:header_bytes + records.nbytes],
                                    dtype=records.dtype)
            for name in ("red", "green", "blue", "confidence"):
                self.assertTrue(np.array_equal(written[name], records[name]), name)
            result = np.stack([written[name] for name in "xyz"], axis=1)
            self.assertTrue(np.array_equal(result, expected.astype(np.float32)))
            normals = np.stack([written[name] for name in ("nx", "ny", "nz")], axis=1)
            self.assertLess(np.abs(np.linalg.norm(normals, axis=1) - 1).max(), 1e-6)
            # From each tile's result: the stitched result's own normals but within the tiles'
            # agreement at the seams.
            angle = np.degrees(np.arccos(np.clip(
                np.sum(normals * vertex_normals(expected, triangles), axis=1), -1, 1)))
            self.assertLess(np.median(angle), 0.01)
            self.assertLess(angle.max(), 2.0)

    def test_off_text_keeps_its_colours(self):
        vertices, triangles = noisy_torus(40, 20)
        with tempfile.TemporaryDirectory() as directory:
            source, target = (os.path.join(directory, name) for name in ("in.off", "out.off"))
            with open(source, "w") as f:
                f.write("COFF\n# a comment\n%d %d 0\n" % (len(vertices), len(triangles)))
                for i, v in enumerate(vertices):
                    f.write("%r %r %r  %d 128 7 255\n" % (v[0], v[1], v[2], i % 256))
                for t in triangles:
                    f.write("3 %d %d %d\n" % tuple(t))
            meshdenoise.denoise_tiled_file(source, target, tile_vertices=300, workers=1)
            expected = meshdenoise.denoise_tiled(vertices, triangles, tile_vertices=300,
                                                 workers=1)
            with open(target) as f:
                lines = f.read().split("\n")
            self.assertEqual(lines[:3], ["COFF", "# a comment", "%d %d 0" % (len(vertices),
                                                                             len(triangles))])
            for i in range(len(vertices)):
                x, y, z, colour = lines[3 + i].split(" ", 3)
                self.assertEqual(colour, " %d 128 7 255" % (i % 256))
                self.assertEqual([float(x), float(y), float(z)], expected[i].tolist())
            self.assertEqual(lines[3 + len(vertices)], "3 %d %d %d" % tuple(triangles[0]))

    def test_failures_leave_the_target_and_no_spill(self):
        from meshdenoise import meshio
        vertices, triangles = noisy_torus(40, 20)
        with tempfile.TemporaryDirectory() as directory:
            target = os.path.join(directory, "out.ply")
            with open(target, "w") as f:
                f.write("the caller's file")
            stl = os.path.join(directory, "in.stl")
            meshio.write_mesh(stl, vertices, triangles)
            with self.assertRaises(meshdenoise.InvalidArgumentError):
                meshdenoise.denoise_tiled_file(stl, target, workers=1)
            source = os.path.join(directory, "in.ply")
            meshio.write_mesh(source, vertices, triangles, binary=True)
            with open(source, "rb") as f:
                data = f.read()
            truncated = os.path.join(directory, "truncated.ply")
            with open(truncated, "wb") as f:
                f.write(data[:-100])
            with self.assertRaises(meshdenoise.InvalidMeshError) as raised:
                meshdenoise.denoise_tiled_file(truncated, target, workers=1)
            self.assertIn("face", str(raised.exception))
            with self.assertRaises(meshdenoise.InvalidArgumentError):  # another format
                meshdenoise.denoise_tiled_file(source, os.path.join(directory, "out.off"),
                                               workers=1)
            with self.assertRaises(meshdenoise.CancelledError):
                meshdenoise.denoise_tiled_file(source, target, tile_vertices=300, workers=1,
                                               progress=lambda fraction, stage: stage == "tiles")
            with open(target) as f:
                self.assertEqual(f.read(), "the caller's file")
            self.assertEqual(sorted(os.listdir(directory)),
                             ["in.ply", "in.stl", "out.ply", "truncated.ply"])


@needs_numpy
class MeshIoTest(unittest.TestCase):
    def test_round_trips(self):
        from meshdenoise import meshio
        vertices, triangles = noisy_torus(12, 8)
        with tempfile.TemporaryDirectory() as directory:
            for name in ("m.off", "m.ply"):
                path = os.path.join(directory, name)
                meshio.write_mesh(path, vertices, triangles)
                read_vertices, read_triangles = meshio.read_mesh(path)
                self.assertTrue(np.array_equal(read_triangles, triangles))
                self.assertTrue(np.array_equal(read_vertices, vertices))
            ascii_ply = os.path.join(directory, "quad.ply")
            with open(ascii_ply, "w") as f:
                f.write("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                        "property float y\nproperty float z\nelement face 1\n"
                        "property list uchar int vertex_indices\nend_header\n"
                        "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")
            quad_vertices, quad = meshio.read_mesh(ascii_ply)
            self.assertEqual(quad.tolist(), [[0, 1, 2], [0, 2, 3]])
            self.assertEqual(quad_vertices.shape, (4, 3))

    def test_mesh_files_keep_properties_comments_and_types(self):
        # The CLI's reader (libmeshdenoise-io): a scan's confidence and colours, its comments
        # and float coordinates come back around new positions.
        from meshdenoise import meshio
        vertices, triangles = noisy_torus(12, 8)
        n = len(vertices)
        with tempfile.TemporaryDirectory() as directory:
            scan = os.path.join(directory, "scan.ply")
            with open(scan, "w") as f:
                f.write("ply\nformat ascii 1.0\ncomment scanner X, view 3\nelement vertex %d\n"
                        "property float x\nproperty float y\nproperty float z\n"
                        "property uchar red\nproperty float confidence\nelement face %d\n"
                        "property list uchar int vertex_indices\nend_header\n" % (n, len(triangles)))
                for i, v in enumerate(vertices.astype(np.float32)):
                    f.write("%r %r %r %d %r\n" % (float(v[0]), float(v[1]), float(v[2]), i % 256,
                                                  (i % 5) / 4))
                for t in triangles:
                    f.write("3 %d %d %d\n" % tuple(t))
            with meshio.MeshFile.read(scan) as mesh:
                self.assertEqual(list(mesh.properties), ["red", "confidence"])
                self.assertEqual(mesh.property_types, {"red": "uchar", "confidence": "float"})
                self.assertEqual(mesh.comments, ["comment scanner X, view 3"])
                self.assertTrue(np.array_equal(mesh.vertices, vertices.astype(np.float32)))
                self.assertEqual(mesh.left_out(os.path.join(directory, "x.off")),
                                 "red, confidence, comments (.off is not the input's format)")
                moved = mesh.vertices + 0.5
                mesh.write(os.path.join(directory, "out.ply"), moved, binary=True)
            with meshio.MeshFile.read(os.path.join(directory, "out.ply")) as back:
                self.assertTrue(back.binary)
                self.assertEqual(back.comments, ["comment scanner X, view 3"])
                self.assertEqual(back.property_types["confidence"], "float")
                self.assertTrue(np.array_equal(back.properties["red"], np.arange(n) % 256))
                self.assertTrue(np.array_equal(back.vertices, moved.astype(np.float32)))
            with self.assertRaisesRegex(meshdenoise.InvalidMeshError, "line"):
                bad = os.path.join(directory, "bad.off")
                with open(bad, "w") as f:
                    f.write("OFF\n3 1 0\n0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n")
                meshio.read_mesh(bad)
            with self.assertRaises(meshdenoise.InvalidArgumentError):
                meshio.read_mesh(os.path.join(directory, "missing.ply"))


@needs_dask
class BatchOptionsTest(unittest.TestCase):
    def test_batch_takes_the_cli_options_and_keeps_properties(self):
        from meshdenoise import batch, meshio
        vertices, triangles = noisy_torus(40, 20)
        n = len(vertices)
        with tempfile.TemporaryDirectory() as scans, tempfile.TemporaryDirectory() as out:
            with meshio.MeshFile.from_arrays(vertices, triangles) as mesh:
                mesh.write(os.path.join(scans, "plain.ply"))
            path = os.path.join(scans, "scan.ply")
            with open(path, "w") as f:
                f.write("ply\nformat ascii 1.0\ncomment kept\nelement vertex %d\n"
                        "property double x\nproperty double y\nproperty double z\n"
                        "property float confidence\nelement face %d\n"
                        "property list uchar int vertex_indices\nend_header\n" % (n, len(triangles)))
                for i, v in enumerate(vertices):
                    f.write("%r %r %r %s\n" % (v[0], v[1], v[2], "0" if i % 3 == 0 else "1"))
                for t in triangles:
                    f.write("3 %d %d %d\n" % tuple(t))
            status = batch.main([scans, "--out", out, "--workers", "1", "--method", "taubin",
                                 "--iterations", "3", "--vertex-weights", "confidence"])
            self.assertEqual(status, 1)  # plain.ply has no confidence: it fails, scan.ply not
            with meshio.MeshFile.read(os.path.join(out, "scan.ply")) as result:
                self.assertEqual(result.comments, ["comment kept"])
                held = result.properties["confidence"] == 0
                self.assertTrue(np.array_equal(result.vertices[held], vertices[held]))
                expected = meshdenoise.denoise(vertices, triangles, "taubin", iterations=3,
                                               weights=result.properties["confidence"])
                self.assertTrue(np.array_equal(result.vertices, expected))
            self.assertFalse(os.path.exists(os.path.join(out, "plain.ply")))
            with self.assertRaises(SystemExit):
                batch.main([scans, "--out", out, "--vertex-weights", ""])


if __name__ == "__main__":
    unittest.main()
