"""Tests of the meshdenoise Python binding (unittest, standard library; numpy parts are skipped
when numpy is missing).

Run: MESHDENOISE_LIBRARY=/path/to/libmeshdenoise.so.0 PYTHONPATH=bindings/python \
     python3 -m unittest discover -s bindings/python/tests -v
"""

import math
import os
import random
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import textwrap
import threading
import unittest

try:
    import meshdenoise
except ImportError:  # run in place: the package is one directory up
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    import meshdenoise
from meshdenoise import _core

try:
    import numpy as np
except ImportError:
    np = None

needs_numpy = unittest.skipIf(np is None, "numpy is not installed for this interpreter")

WORKING = ("gradient-nlm", "taubin", "laplacian")
MAYBE_UNBUILT = ("bilateral", "vertex-nlm")
EXAMPLE = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "example.py")


def icosphere(level):
    """A unit icosphere: 10 * 4**level + 2 vertices, consistently oriented outwards."""
    t = (1 + 5 ** 0.5) / 2
    vertices = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
                [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    faces = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
             [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
             [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]

    def unit(v):
        norm = math.sqrt(sum(c * c for c in v))
        return [c / norm for c in v]

    vertices = [unit(v) for v in vertices]
    for _ in range(level):
        midpoints = {}

        def middle(a, b):
            key = (min(a, b), max(a, b))
            if key not in midpoints:
                midpoints[key] = len(vertices)
                vertices.append(unit([(p + q) / 2 for p, q in zip(vertices[a], vertices[b])]))
            return midpoints[key]

        refined = []
        for a, b, c in faces:
            ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
            refined += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        faces = refined
    return vertices, faces


def add_noise(vertices, sigma=0.02, seed=1):
    rng = random.Random(seed)
    return [[c + rng.gauss(0.0, sigma) for c in v] for v in vertices]


def sphere_error(vertices):
    """Mean deviation of the vertex norms from their mean: how far from a (centred) sphere,
    whatever its radius (Laplacian smoothing shrinks)."""
    norms = [math.sqrt(sum(float(c) ** 2 for c in v)) for v in vertices]
    mean = sum(norms) / len(norms)
    return sum(abs(n - mean) for n in norms) / len(norms)


SPHERE, SPHERE_TRIANGLES = icosphere(3)
NOISY = add_noise(SPHERE)
TETRA = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -1.0, -1.0]]
TETRA_TRIANGLES = [[0, 1, 2], [0, 3, 1], [1, 3, 2], [0, 2, 3]]


def bits(vertices):
    """The exact bytes of a list of vertices (NaN-safe, -0.0-aware equality)."""
    return b"".join(struct.pack("<3d", *v) for v in vertices)


class LibraryTest(unittest.TestCase):
    def test_version_and_methods(self):
        self.assertRegex(meshdenoise.version(), r"^0\.\d+\.\d+$")
        self.assertIn(meshdenoise.isa(), ("baseline", "avx2", "avx512"))
        self.assertEqual(meshdenoise.methods(),
                         ["gradient-nlm", "bilateral", "vertex-nlm", "taubin", "laplacian"][
                             :len(meshdenoise.methods())])
        self.assertTrue(meshdenoise.library_path())

    def test_default_method_comes_from_the_library(self):
        lib = meshdenoise._capi.lib()
        expected = lib.mdn_method_name(lib.mdn_default_method()).decode()
        self.assertEqual(meshdenoise.default_method(), expected)
        self.assertEqual(meshdenoise.DEFAULT_METHOD, expected)
        with meshdenoise.Params() as params:
            self.assertEqual(params.method, expected)

    def test_every_header_function_is_declared(self):
        header = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir,
                              os.pardir, "include", "meshdenoise", "meshdenoise.h")
        if not os.path.exists(header):
            self.skipTest("the C header is not next to this copy of the tests")
        with open(header) as f:
            text = re.sub(r"/\*.*?\*/", "", f.read(), flags=re.S)
        declared = re.findall(r"^MDN_API\b[^;(]*?\b(mdn_\w+)\s*\(", text, flags=re.M)
        self.assertGreaterEqual(len(declared), 30)
        from meshdenoise import _capi
        self.assertEqual(sorted(declared), sorted(_capi.PROTOTYPES))
        lib = _capi.lib()
        for name, (restype, argtypes) in _capi.PROTOTYPES.items():
            self.assertEqual(getattr(lib, name).argtypes, argtypes, name)
            self.assertIs(getattr(lib, name).restype, restype, name)

    def test_typing(self):
        package = os.path.dirname(meshdenoise.__file__)
        self.assertTrue(os.path.exists(os.path.join(package, "py.typed")))
        from meshdenoise import _parameters
        self.assertEqual(list(_parameters.MethodName.__args__), meshdenoise.methods())
        generator = os.path.join(os.path.dirname(package), "generate_typing.py")
        if not os.path.exists(generator):
            self.skipTest("generate_typing.py is not next to this copy of the package")
        run = subprocess.run([sys.executable, generator, "--check"], capture_output=True,
                             text=True, env=dict(os.environ,
                                                 MESHDENOISE_LIBRARY=meshdenoise.library_path()))
        self.assertEqual(run.returncode, 0, run.stderr)

    def test_parameters_introspection(self):
        taubin = {p.name: p for p in meshdenoise.parameters("taubin")}
        self.assertIn("iterations", taubin)
        self.assertEqual(taubin["iterations"].type, "int")
        self.assertIsInstance(taubin["iterations"].default, int)
        self.assertEqual(taubin["lambda"].type, "double")
        lo, hi = taubin["lambda"].bounds
        self.assertLess(lo, taubin["lambda"].default)
        self.assertLessEqual(taubin["lambda"].default, hi)
        self.assertEqual(taubin["weights"].type, "choice")
        self.assertEqual(taubin["weights"].choices, ("uniform", "cotangent"))
        self.assertEqual(taubin["weights"].default, "uniform")
        self.assertTrue(all(p.doc for p in taubin.values()))
        for method in meshdenoise.methods():
            self.assertIsInstance(meshdenoise.parameters(method), list)
        self.assertIn("paper", meshdenoise.presets("gradient-nlm"))

    def test_params_object(self):
        with meshdenoise.Params("taubin", iterations=7, weights="cotangent") as params:
            self.assertEqual(params.method, "taubin")
            self.assertEqual(params["iterations"], 7)
            self.assertEqual(params["weights"], "cotangent")
            params["weights"] = 0  # a choice by its index
            self.assertEqual(params["weights"], "uniform")
            params["lambda"] = 1  # a Python int for a double parameter
            self.assertEqual(params["lambda"], 1.0)
            params.update(lambda_=0.25)  # 'lambda' is a Python keyword
            self.assertEqual(params["lambda"], 0.25)
            self.assertEqual(params.names(), [p.name for p in params.describe()])
            copy = params.copy()
            self.assertEqual(copy.as_dict(), params.as_dict())
            self.assertIn("iterations=7", repr(params))
            with self.assertRaises(TypeError):
                params["iterations"] = 2.5
            with self.assertRaises(TypeError):
                params["lambda"] = "big"
            copy.close()
        self.assertTrue(params.closed)
        with self.assertRaises(ValueError):
            params["iterations"]

    def test_presets(self):
        with meshdenoise.Params("gradient-nlm", preset="paper") as params:
            self.assertEqual(params["search_radius"], 6.0)
            params.apply_preset("paper")
            with self.assertRaises(meshdenoise.InvalidArgumentError) as caught:
                params.apply_preset("no-such-preset")
            self.assertIn("paper", str(caught.exception))
        result = meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, preset="paper")
        self.assertLess(sphere_error(result), sphere_error(NOISY))


class LoaderTest(unittest.TestCase):
    def test_library_names_per_platform(self):
        from meshdenoise import _capi
        self.assertEqual(_capi.library_names("win32"), ["meshdenoise.dll"])
        self.assertEqual(_capi.library_names("darwin"),
                         ["libmeshdenoise.0.dylib", "libmeshdenoise.dylib"])
        for platform in ("linux", "freebsd14", "sunos5"):
            self.assertEqual(_capi.library_names(platform), ["libmeshdenoise.so.0"], platform)
        self.assertEqual(_capi.LIBRARY_NAMES, _capi.library_names(sys.platform))

    def test_a_copy_inside_the_package_comes_first(self):
        # A copy of the package with the library next to its modules (a wheel's layout) loads
        # that copy rather than the prefix's or the system's, MESHDENOISE_LIBRARY unset.
        from meshdenoise import _capi
        loaded = meshdenoise.library_path()
        if not os.path.isfile(loaded):
            self.skipTest("the library was loaded by name (%s), not from a file" % loaded)
        package = os.path.dirname(os.path.abspath(meshdenoise.__file__))
        with tempfile.TemporaryDirectory() as folder:
            copy = os.path.join(folder, "meshdenoise")
            shutil.copytree(package, copy, ignore=shutil.ignore_patterns("__pycache__"))
            bundled = os.path.join(copy, _capi.LIBRARY_NAMES[0])
            if not os.path.exists(bundled):
                shutil.copyfile(loaded, bundled)
            env = {k: v for k, v in os.environ.items() if k != "MESHDENOISE_LIBRARY"}
            env["PYTHONPATH"] = folder
            done = subprocess.run([sys.executable, "-c", "import meshdenoise; "
                                   "print(meshdenoise.library_path())"], env=env, cwd=folder,
                                  capture_output=True, text=True, timeout=60)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(done.stdout.strip(), bundled)


class RoundTripTest(unittest.TestCase):
    def test_lists(self):
        with meshdenoise.Mesh(NOISY, SPHERE_TRIANGLES) as mesh:
            self.assertEqual(mesh.vertex_count, len(NOISY))
            self.assertEqual(mesh.triangle_count, len(SPHERE_TRIANGLES))
            fetched = mesh.vertices
            self.assertIsInstance(fetched, list)
            self.assertEqual(bits(fetched), bits(NOISY))
        self.assertTrue(mesh.closed)
        mesh.close()  # idempotent
        with self.assertRaises(ValueError):
            mesh.vertices

    def test_tuples_and_unused_vertex(self):
        vertices = tuple(tuple(v) for v in TETRA) + ((5.0, 5.0, 5.0),)
        result = meshdenoise.denoise(vertices, tuple(tuple(t) for t in TETRA_TRIANGLES),
                                     "laplacian")
        self.assertEqual(len(result), 5)
        self.assertEqual(result[4], [5.0, 5.0, 5.0])  # no triangle uses it: never moved

    def test_denoise_returns_a_new_list(self):
        noisy = [list(v) for v in NOISY]
        result = meshdenoise.denoise(noisy, SPHERE_TRIANGLES, "taubin")
        self.assertEqual(bits(noisy), bits(NOISY))
        self.assertIsNot(result, noisy)

    def test_repr_and_del(self):
        mesh = meshdenoise.Mesh(TETRA, TETRA_TRIANGLES)
        self.assertIn("4 vertices", repr(mesh))
        del mesh  # the finaliser releases the handle


class MethodTest(unittest.TestCase):
    def test_each_method(self):
        before = sphere_error(NOISY)
        for method in meshdenoise.methods():
            with self.subTest(method=method):
                try:
                    result = meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, method)
                except meshdenoise.InvalidArgumentError as error:
                    self.assertIn(method, MAYBE_UNBUILT)
                    self.assertIn("not built yet", str(error))
                    self.assertEqual(error.status, 1)
                    continue
                self.assertEqual(len(result), len(NOISY))
                self.assertTrue(all(math.isfinite(c) for v in result for c in v))
                self.assertLess(sphere_error(result), 0.6 * before, method)

    def test_working_methods_are_built(self):
        for method in WORKING:
            result = meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, method)
            self.assertLess(sphere_error(result), 0.6 * sphere_error(NOISY))

    def test_parameters_take_effect(self):
        few = meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, "laplacian", iterations=1)
        many = meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, "laplacian", iterations=20,
                                   weights="cotangent", lambda_=0.6)
        self.assertLess(sphere_error(many), sphere_error(few))

    def test_mesh_repeated_runs(self):
        with meshdenoise.Mesh(NOISY, SPHERE_TRIANGLES) as mesh:
            mesh.denoise("taubin", iterations=2)
            once = mesh.vertices
            mesh.denoise("taubin", iterations=2)
            twice = mesh.vertices
        self.assertLess(sphere_error(twice), sphere_error(once))
        self.assertEqual(bits(once), bits(meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, "taubin",
                                                              iterations=2)))

    def test_set_vertices(self):
        # New positions for the same triangles: bit-identical to a fresh Mesh; errors keep it.
        other = add_noise(SPHERE, sigma=0.03, seed=7)
        fresh = meshdenoise.denoise(other, SPHERE_TRIANGLES, "taubin")
        with meshdenoise.Mesh(NOISY, SPHERE_TRIANGLES) as mesh:
            mesh.denoise("taubin")
            mesh.set_vertices(other)
            self.assertEqual(bits(mesh.vertices), bits(other))
            mesh.denoise("taubin")
            self.assertEqual(bits(mesh.vertices), bits(fresh))
            before = bits(mesh.vertices)
            with self.assertRaises(meshdenoise.InvalidArgumentError):
                mesh.set_vertices(other[:-1])
            broken = [list(v) for v in other]
            broken[5][0] = float("nan")
            with self.assertRaises(meshdenoise.InvalidMeshError) as caught:
                mesh.set_vertices(broken)
            self.assertIn("vertex 5", str(caught.exception))
            self.assertEqual(bits(mesh.vertices), before)

    def test_vertex_weights(self):
        free = meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, "taubin")
        ones = meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, "taubin", weights=[1.0] * len(NOISY))
        self.assertEqual(bits(ones), bits(free))
        weights = [0.0 if i % 5 == 0 else 1.0 for i in range(len(NOISY))]
        held = meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, "taubin", weights=weights)
        for i in range(0, len(NOISY), 5):
            self.assertEqual(bits([held[i]]), bits([NOISY[i]]))
        if np is not None:  # a numpy array gives the same
            again = meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, "taubin",
                                        weights=np.array(weights, dtype=np.float32))
            self.assertEqual(bits(again), bits(held))
        # A string is still the umbrella methods' own "weights" parameter.
        meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, "taubin", weights="cotangent")
        with meshdenoise.Mesh(NOISY, SPHERE_TRIANGLES) as mesh:
            with self.assertRaises(meshdenoise.InvalidArgumentError) as caught:
                mesh.set_vertex_weights([2.0] * len(NOISY))
            self.assertIn("vertex 0", str(caught.exception))
            with self.assertRaises(meshdenoise.InvalidArgumentError):
                mesh.set_vertex_weights([1.0] * 3)
            with self.assertRaises(TypeError):
                mesh.set_vertex_weights(["a"] * len(NOISY))
            with self.assertRaises(TypeError):
                mesh.set_vertex_weights([True] * len(NOISY))
            if np is not None:  # one weight per vertex: a 2-d array of n elements is refused
                with self.assertRaisesRegex(ValueError, "1-d array"):
                    mesh.set_vertex_weights(np.ones((len(NOISY), 1)))
                with self.assertRaises(TypeError):
                    mesh.set_vertex_weights(np.ones(len(NOISY), dtype=bool))
            with self.assertRaisesRegex(TypeError, "bool"):
                meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, "taubin", iterations=True)
            with self.assertRaisesRegex(TypeError, "bool"):
                meshdenoise.Params("taubin", lambda_=False)
            mesh.set_vertex_weights(weights)
            mesh.set_vertex_weights(None)
            mesh.denoise("taubin")
            self.assertEqual(bits(mesh.vertices), bits(free))

    def test_params_object_as_method(self):
        with meshdenoise.Params("taubin", iterations=3) as params:
            a = meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, params)
            b = meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, "taubin", iterations=3)
            c = meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, params, iterations=4)
            self.assertEqual(params["iterations"], 3)  # the override used a copy
        self.assertEqual(bits(a), bits(b))
        self.assertNotEqual(bits(a), bits(c))

    def test_default_progress_reaches_one(self):
        seen = []
        meshdenoise.denoise(NOISY, SPHERE_TRIANGLES,
                            progress=lambda fraction, stage: seen.append((fraction, stage)))
        self.assertTrue(seen)
        fractions = [f for f, _ in seen]
        self.assertEqual(fractions, sorted(fractions))
        self.assertEqual(fractions[-1], 1.0)
        self.assertTrue(all(isinstance(s, str) and s for _, s in seen))


class NoiseEstimateTest(unittest.TestCase):
    def test_estimate_of_a_noisy_sphere(self):
        with meshdenoise.Mesh(add_noise(SPHERE, sigma=0.02), SPHERE_TRIANGLES) as mesh:
            self.assertAlmostEqual(mesh.estimate_noise() / 0.02, 1.0, delta=0.2)
        with meshdenoise.Mesh(SPHERE, SPHERE_TRIANGLES) as mesh:
            self.assertLess(mesh.estimate_noise(), 0.002)

    def test_noise_in_mean_edges(self):
        edges = {tuple(sorted((t[k], t[(k + 1) % 3]))) for t in SPHERE_TRIANGLES for k in range(3)}
        lengths = [math.dist(SPHERE[a], SPHERE[b]) for a, b in edges]
        with meshdenoise.Mesh(SPHERE, SPHERE_TRIANGLES) as mesh:
            self.assertAlmostEqual(mesh.mean_edge_length() / (sum(lengths) / len(lengths)), 1.0,
                                   delta=1e-12)


class DeviationTest(unittest.TestCase):
    def test_a_sphere_moved_outwards(self):
        # Every vertex moved 0.01 along its own direction (the sphere's normal): deviation 0.01
        # up to the vertex normal's tilt; inwards is negative; lists and numpy agree.
        out = [[x * 1.01 for x in v] for v in SPHERE]
        values = meshdenoise.deviation(SPHERE, out, SPHERE_TRIANGLES)
        self.assertEqual(len(values), len(SPHERE))
        self.assertTrue(all(abs(d - 0.01) < 1e-4 for d in values), (min(values), max(values)))
        inwards = meshdenoise.deviation(SPHERE, [[x * 0.99 for x in v] for v in SPHERE],
                                        SPHERE_TRIANGLES)
        self.assertTrue(all(abs(d + 0.01) < 1e-4 for d in inwards))
        if np is not None:
            array = meshdenoise.deviation(np.array(SPHERE), np.array(out),
                                          np.array(SPHERE_TRIANGLES))
            self.assertEqual(array.dtype, np.float64)
            self.assertTrue(np.allclose(array, values, rtol=0, atol=1e-15))
        with self.assertRaises(meshdenoise.InvalidArgumentError):
            meshdenoise.deviation(SPHERE, out[:-1], SPHERE_TRIANGLES)
        with self.assertRaises(meshdenoise.InvalidArgumentError):
            meshdenoise.deviation(SPHERE, out, [[0, 1, len(SPHERE)]])


class ErrorTest(unittest.TestCase):
    def test_nan_vertex(self):
        vertices = [list(v) for v in TETRA]
        vertices[2][1] = float("nan")
        with self.assertRaises(meshdenoise.InvalidMeshError) as caught:
            meshdenoise.Mesh(vertices, TETRA_TRIANGLES)
        self.assertIn("vertex", str(caught.exception))
        self.assertIn("2", str(caught.exception))
        self.assertEqual(caught.exception.status, 2)
        self.assertIsInstance(caught.exception, meshdenoise.MeshDenoiseError)
        self.assertIsInstance(caught.exception, ValueError)

    def test_infinite_vertex(self):
        vertices = [list(v) for v in TETRA]
        vertices[0][0] = float("inf")
        with self.assertRaises(meshdenoise.InvalidMeshError):
            meshdenoise.denoise(vertices, TETRA_TRIANGLES)

    def test_index_out_of_range(self):
        triangles = [list(t) for t in TETRA_TRIANGLES]
        triangles[3][1] = 4
        with self.assertRaises(meshdenoise.InvalidMeshError) as caught:
            meshdenoise.Mesh(TETRA, triangles)
        self.assertIn("triangle 3", str(caught.exception))

    def test_negative_index(self):
        with self.assertRaises(meshdenoise.InvalidMeshError) as caught:
            meshdenoise.Mesh(TETRA, [[0, 1, 2], [0, -1, 3]])
        self.assertIn("triangle 1", str(caught.exception))

    def test_bad_shapes(self):
        with self.assertRaises(ValueError):
            meshdenoise.Mesh([[0.0, 0.0]], TETRA_TRIANGLES)
        with self.assertRaises(ValueError):
            meshdenoise.Mesh(TETRA, [[0, 1]])
        with self.assertRaises(meshdenoise.InvalidMeshError):
            meshdenoise.Mesh(TETRA, [])
        with self.assertRaises(meshdenoise.InvalidMeshError):
            meshdenoise.Mesh(TETRA, [[0, 1, 1]])
        with self.assertRaises(TypeError):
            meshdenoise.Mesh(TETRA, [[0, 1, 2.0]])

    def test_unknown_parameter(self):
        with self.assertRaises(ValueError) as caught:
            meshdenoise.denoise(TETRA, TETRA_TRIANGLES, "taubin", iteration=3)
        message = str(caught.exception)
        self.assertIn("iteration", message)
        for name in ("iterations", "lambda", "mu", "weights"):
            self.assertIn(name, message)
        self.assertIsInstance(caught.exception, meshdenoise.InvalidArgumentError)
        self.assertEqual(caught.exception.status, 1)

    def test_out_of_bounds(self):
        with self.assertRaises(ValueError) as caught:
            meshdenoise.denoise(TETRA, TETRA_TRIANGLES, "taubin", iterations=0)
        self.assertIn("iterations", str(caught.exception))
        with self.assertRaises(ValueError):
            meshdenoise.denoise(TETRA, TETRA_TRIANGLES, "taubin", **{"lambda": 2.0})
        with self.assertRaises(ValueError):
            meshdenoise.denoise(TETRA, TETRA_TRIANGLES, "taubin", iterations=2 ** 80)
        with self.assertRaises(ValueError):
            meshdenoise.denoise(TETRA, TETRA_TRIANGLES, "taubin", mu=float("nan"))
        for huge in (10 ** 400, -10 ** 400):  # beyond a double: the library's own error
            with self.subTest(negative=huge < 0), meshdenoise.Params("taubin") as params:
                with self.assertRaises(meshdenoise.InvalidArgumentError) as caught:
                    params["lambda"] = huge
                self.assertIn("lambda", str(caught.exception))
        with self.assertRaises(ValueError) as caught:
            meshdenoise.denoise(TETRA, TETRA_TRIANGLES, "taubin", weights="cubic")
        self.assertIn("cotangent", str(caught.exception))

    def test_unknown_method(self):
        with self.assertRaises(meshdenoise.InvalidArgumentError) as caught:
            meshdenoise.denoise(TETRA, TETRA_TRIANGLES, "gaussian")
        self.assertIn("gradient-nlm", str(caught.exception))


class CancellationTest(unittest.TestCase):
    def check_unchanged(self, mesh):
        self.assertEqual(bits(mesh.vertices), bits(NOISY))

    def test_progress_returning_true(self):
        for method in WORKING:
            with self.subTest(method=method), meshdenoise.Mesh(NOISY, SPHERE_TRIANGLES) as mesh:
                calls = []

                def progress(fraction, stage):
                    calls.append(stage)
                    return len(calls) >= 2  # cancel on the second report, mid-run

                with self.assertRaises(meshdenoise.CancelledError) as caught:
                    mesh.denoise(method, progress=progress)
                self.assertEqual(caught.exception.status, 5)
                self.assertEqual(len(calls), 2)
                self.check_unchanged(mesh)
                mesh.denoise(method)  # still usable
                self.assertNotEqual(bits(mesh.vertices), bits(NOISY))

    def test_cancel_on_the_last_report(self):
        with meshdenoise.Mesh(NOISY, SPHERE_TRIANGLES) as mesh:
            with self.assertRaises(meshdenoise.CancelledError):
                mesh.denoise("taubin", progress=lambda fraction, stage: fraction >= 1.0)
            self.check_unchanged(mesh)

    def test_progress_raising(self):
        class Stop(Exception):
            pass

        for method in WORKING:
            with self.subTest(method=method), meshdenoise.Mesh(NOISY, SPHERE_TRIANGLES) as mesh:
                calls = []

                def progress(fraction, stage):
                    calls.append(fraction)
                    raise Stop("from the callback")

                with self.assertRaises(Stop) as caught:
                    mesh.denoise(method, progress=progress)
                self.assertEqual(str(caught.exception), "from the callback")
                self.assertEqual(len(calls), 1)  # the exception cancelled the run
                self.check_unchanged(mesh)

    def test_progress_raising_in_function(self):
        def progress(fraction, stage):
            raise KeyError(stage)

        with self.assertRaises(KeyError):
            meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, progress=progress)

    def test_ctrl_c_in_a_callback_raises_keyboard_interrupt(self):
        # A real SIGINT during the call (issue #13: it used to surface as CancelledError and
        # "Exception ignored"): the run is cancelled, the mesh stays, KeyboardInterrupt follows.
        with meshdenoise.Mesh(NOISY, SPHERE_TRIANGLES) as mesh:
            calls = []

            def progress(fraction, stage):
                calls.append(fraction)
                if len(calls) == 1:
                    os.kill(os.getpid(), signal.SIGINT)

            with self.assertRaises(KeyboardInterrupt):
                mesh.denoise("gradient-nlm", progress=progress)
            self.check_unchanged(mesh)
            self.assertIs(signal.getsignal(signal.SIGINT), signal.default_int_handler)
            mesh.denoise("taubin")  # still usable

    def test_ctrl_c_without_a_callback(self):
        # A separate interpreter, so stderr can be checked: nothing printed, exit by
        # KeyboardInterrupt, vertices unchanged.
        script = textwrap.dedent("""
            import os, signal, struct, sys, threading
            sys.path[:0] = [%r, %r]
            import meshdenoise
            from test_meshdenoise import icosphere, add_noise, bits
            vertices, triangles = icosphere(6)
            noisy = add_noise(vertices)
            mesh = meshdenoise.Mesh(noisy, triangles)
            threading.Timer(0.2, os.kill, (os.getpid(), signal.SIGINT)).start()
            try:
                mesh.denoise("gradient-nlm")
            except KeyboardInterrupt:
                print("interrupted", bits(mesh.vertices) == bits(noisy))
        """) % (os.path.dirname(os.path.dirname(os.path.abspath(meshdenoise.__file__))),
                os.path.dirname(os.path.abspath(__file__)))
        run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                             timeout=300, env=dict(os.environ,
                                                   MESHDENOISE_LIBRARY=meshdenoise.library_path()))
        self.assertEqual(run.stderr, "")
        self.assertEqual(run.stdout.strip(), "interrupted True")

    def test_reentrant_use_from_callback(self):
        with meshdenoise.Mesh(NOISY, SPHERE_TRIANGLES) as mesh:
            def progress(fraction, stage):
                self.assertEqual(bits(mesh.vertices), bits(NOISY))  # reading is fine
                mesh.denoise("taubin")  # running again is not

            with self.assertRaises(RuntimeError):
                mesh.denoise("taubin", progress=progress)
            self.check_unchanged(mesh)


class ThreadTest(unittest.TestCase):
    def test_two_threads(self):
        sphere, triangles = icosphere(4)
        inputs = [add_noise(sphere, seed=seed) for seed in (2, 3)]
        for method in ("gradient-nlm", "taubin"):
            expected = [bits(meshdenoise.denoise(v, triangles, method)) for v in inputs]
            results, failures = [None, None], []
            barrier = threading.Barrier(2)

            def work(index):
                try:
                    with meshdenoise.Mesh(inputs[index], triangles) as mesh:
                        barrier.wait()
                        mesh.denoise(method)
                        results[index] = bits(mesh.vertices)
                except BaseException as error:  # reported by the main thread
                    failures.append(error)

            threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
            for thread in threads:
                thread.start()
            for thread in threads:
                thread.join()
            self.assertEqual(failures, [])
            self.assertEqual(results, expected, method)

    def test_errors_are_per_thread(self):
        messages = {}

        def fail(name, vertices, triangles):
            try:
                meshdenoise.Mesh(vertices, triangles)
            except meshdenoise.InvalidMeshError as error:
                messages[name] = str(error)

        nan = [list(v) for v in TETRA]
        nan[1][2] = float("nan")
        threads = [threading.Thread(target=fail, args=("nan", nan, TETRA_TRIANGLES)),
                   threading.Thread(target=fail, args=("index", TETRA, [[0, 1, 9]]))]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        self.assertIn("vertex 1", messages["nan"])
        self.assertIn("triangle 0", messages["index"])


@needs_numpy
class NumpyTest(unittest.TestCase):
    def setUp(self):
        self.vertices = np.array(NOISY, dtype=np.float64)
        self.triangles = np.array(SPHERE_TRIANGLES, dtype=np.uint32)
        self.expected = meshdenoise.denoise(self.vertices, self.triangles, "taubin")

    def test_float64(self):
        with meshdenoise.Mesh(self.vertices, self.triangles) as mesh:
            fetched = mesh.vertices
            self.assertIsInstance(fetched, np.ndarray)
            self.assertEqual(fetched.dtype, np.float64)
            self.assertEqual(fetched.tobytes(), self.vertices.tobytes())
        self.assertEqual(self.expected.dtype, np.float64)
        self.assertEqual(self.expected.shape, self.vertices.shape)
        self.assertEqual(self.expected.tobytes(),
                         np.array(meshdenoise.denoise(NOISY, SPHERE_TRIANGLES, "taubin")).tobytes())
        self.assertEqual(self.vertices.tobytes(), np.array(NOISY).tobytes())  # input untouched

    def test_float32(self):
        vertices = self.vertices.astype(np.float32)
        with meshdenoise.Mesh(vertices, self.triangles) as mesh:
            self.assertEqual(mesh.vertices.dtype, np.float32)
            self.assertEqual(mesh.vertices.tobytes(), vertices.tobytes())  # exact round trip
            self.assertEqual(mesh.get_vertices(np.float64).tobytes(),
                             vertices.astype(np.float64).tobytes())
            self.assertIsInstance(mesh.get_vertices("list"), list)
        result = meshdenoise.denoise(vertices, self.triangles, "taubin")
        self.assertEqual(result.dtype, np.float32)
        self.assertLess(sphere_error(result), 0.6 * sphere_error(vertices))

    def test_fortran_order(self):
        vertices = np.asfortranarray(self.vertices)
        self.assertFalse(vertices.flags.c_contiguous)
        buffer = _core._vertex_buffer(vertices)
        self.assertIsNot(buffer.owner, vertices)  # coordinates n apart: copied
        result = meshdenoise.denoise(vertices, np.asfortranarray(self.triangles), "taubin")
        self.assertEqual(result.tobytes(), self.expected.tobytes())

    def test_strided_views_without_copy(self):
        wide = np.zeros((len(NOISY), 7))
        wide[:, 2:5] = self.vertices
        view = wide[:, 2:5]
        buffer = _core._vertex_buffer(view)
        self.assertIs(buffer.owner, view)  # read in place with a 56-byte stride
        self.assertEqual(buffer.stride, 56)
        self.assertEqual(meshdenoise.denoise(view, self.triangles, "taubin").tobytes(),
                         self.expected.tobytes())
        # every other vertex of a doubled array
        doubled = np.repeat(self.vertices, 2, axis=0)[::2]
        self.assertIs(_core._vertex_buffer(doubled).owner, doubled)
        with meshdenoise.Mesh(doubled, self.triangles) as mesh:
            self.assertEqual(mesh.vertices.tobytes(), self.vertices.tobytes())
        # strided triangles: a column of an interleaved (m, 4) int64 array
        padded = np.zeros((len(SPHERE_TRIANGLES), 4), dtype=np.int64)
        padded[:, :3] = self.triangles
        self.assertTrue(np.shares_memory(_core._triangle_buffer(padded[:, :3]).owner, padded))
        self.assertEqual(meshdenoise.denoise(self.vertices, padded[:, :3], "taubin").tobytes(),
                         self.expected.tobytes())

    def test_views_that_need_a_copy(self):
        reversed_rows = self.vertices[::-1]
        self.assertIsNot(_core._vertex_buffer(reversed_rows).owner, reversed_rows)
        with meshdenoise.Mesh(reversed_rows, self.triangles) as mesh:
            self.assertEqual(mesh.vertices.tobytes(), np.ascontiguousarray(reversed_rows).tobytes())
        swapped = self.vertices[:, ::-1]
        with meshdenoise.Mesh(swapped, self.triangles) as mesh:
            self.assertEqual(mesh.vertices.tobytes(), np.ascontiguousarray(swapped).tobytes())
        big_endian = self.vertices.astype(">f8")
        with meshdenoise.Mesh(big_endian, self.triangles) as mesh:
            self.assertEqual(mesh.vertices.tobytes(), self.vertices.tobytes())

    def test_index_types(self):
        for dtype in (np.uint32, np.uint64, np.int64, np.int32, np.uint16, ">i8"):
            with self.subTest(dtype=dtype):
                result = meshdenoise.denoise(self.vertices, self.triangles.astype(dtype), "taubin")
                self.assertEqual(result.tobytes(), self.expected.tobytes())
        int64 = self.triangles.astype(np.int64)
        self.assertTrue(np.shares_memory(_core._triangle_buffer(int64).owner, int64))  # no copy
        with self.assertRaises(TypeError):
            meshdenoise.Mesh(self.vertices, self.triangles.astype(np.float64))

    def test_negative_int64(self):
        triangles = self.triangles.astype(np.int64)
        triangles[5, 1] = -3
        with self.assertRaises(meshdenoise.InvalidMeshError) as caught:
            meshdenoise.Mesh(self.vertices, triangles)
        self.assertIn("triangle 5", str(caught.exception))
        self.assertIn("-3", str(caught.exception))

    def test_index_out_of_range_uint64(self):
        triangles = self.triangles.astype(np.uint64)
        triangles[7, 2] = 2 ** 40
        with self.assertRaises(meshdenoise.InvalidMeshError) as caught:
            meshdenoise.Mesh(self.vertices, triangles)
        self.assertIn("triangle 7", str(caught.exception))

    def test_shapes_and_dtypes(self):
        with self.assertRaises(ValueError):
            meshdenoise.Mesh(self.vertices[:, :2], self.triangles)
        with self.assertRaises(ValueError):
            meshdenoise.Mesh(self.vertices.ravel(), self.triangles)
        result = meshdenoise.denoise(self.vertices.astype(np.float16), self.triangles, "taubin")
        self.assertEqual(result.dtype, np.float64)
        nan = self.vertices.copy()
        nan[11, 2] = np.nan
        with self.assertRaises(meshdenoise.InvalidMeshError) as caught:
            meshdenoise.Mesh(nan, self.triangles)
        self.assertIn("vertex 11", str(caught.exception))

    def test_cancel_numpy(self):
        with meshdenoise.Mesh(self.vertices.astype(np.float32), self.triangles) as mesh:
            before = mesh.vertices.tobytes()
            with self.assertRaises(meshdenoise.CancelledError):
                mesh.denoise(progress=lambda fraction, stage: True)
            self.assertEqual(mesh.vertices.tobytes(), before)

    def test_out_writes_into_the_callers_array(self):
        vertices = np.array(NOISY, dtype=np.float64)
        triangles = np.array(SPHERE_TRIANGLES, dtype=np.uint32)
        expected = meshdenoise.denoise(vertices, triangles, "taubin")
        out = np.zeros_like(vertices)
        self.assertIs(meshdenoise.denoise(vertices, triangles, "taubin", out=out), out)
        self.assertTrue(np.array_equal(out, expected))
        wide = np.zeros((len(NOISY), 5), dtype=np.float32)  # a strided float32 view
        view = wide[:, 1:4]
        meshdenoise.denoise(vertices, triangles, "taubin", out=view)
        self.assertTrue(np.array_equal(view, expected.astype(np.float32)))
        self.assertTrue(not wide[:, 0].any() and not wide[:, 4].any())
        with self.assertRaises(ValueError):
            meshdenoise.denoise(vertices, triangles, "taubin", out=np.zeros((3, 3)))
        frozen = np.zeros_like(vertices)
        frozen.flags.writeable = False
        with self.assertRaises(ValueError):
            meshdenoise.denoise(vertices, triangles, "taubin", out=frozen)
        with self.assertRaises(TypeError):
            meshdenoise.denoise(vertices, triangles, "taubin", out=[[0.0] * 3] * len(NOISY))
        with self.assertRaises(TypeError):
            meshdenoise.denoise(vertices, triangles, "taubin", out=np.zeros((len(NOISY), 3),
                                                                            dtype=np.int64))

    def test_float16_is_read_exactly(self):
        half = np.array(NOISY, dtype=np.float16)
        result = meshdenoise.denoise(half, SPHERE_TRIANGLES, "taubin")
        self.assertEqual(result.dtype, np.float64)
        same = meshdenoise.denoise(half.astype(np.float64), SPHERE_TRIANGLES, "taubin")
        self.assertTrue(np.array_equal(result, same))

    def test_lists_with_numpy_triangles(self):
        result = meshdenoise.denoise(NOISY, self.triangles, "taubin")
        self.assertIsInstance(result, list)
        self.assertEqual(np.array(result).tobytes(), self.expected.tobytes())


class ExampleTest(unittest.TestCase):
    def test_example_runs_verbatim(self):
        # Run from a temporary folder: next to the sources, the script's own directory would put
        # the in-place package first on sys.path, whichever copy this test imported.
        env = dict(os.environ)
        package_root = os.path.dirname(os.path.dirname(os.path.abspath(meshdenoise.__file__)))
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [package_root,
                                                          env.get("PYTHONPATH")]))
        with tempfile.TemporaryDirectory() as folder:
            script = os.path.join(folder, "example.py")
            shutil.copyfile(EXAMPLE, script)
            done = subprocess.run([sys.executable, script], env=env, cwd=folder,
                                  capture_output=True, text=True, timeout=120)
        self.assertEqual(done.returncode, 0, done.stderr)
        numbers = re.findall(r"noisy ([0-9.]+), denoised ([0-9.]+)", done.stdout)
        self.assertEqual(len(numbers), 1, done.stdout)
        noisy, denoised = map(float, numbers[0])
        self.assertLess(denoised, 0.5 * noisy)


if __name__ == "__main__":
    unittest.main()
