"""Every public name of the meshdenoise package has a docstring, so help() documents it: the
names in meshdenoise.__all__, the public methods and properties of its classes, the modules
batch and meshio and their public functions, and the typed parameter dictionaries of the typing
stub (meshdenoise._parameters, written by generate_typing.py)."""
import importlib
import inspect
import pydoc
import unittest

import meshdenoise


def _public_members(cls):
    for name, value in vars(cls).items():
        if name.startswith("_"):
            continue
        yield name, value.fget if isinstance(value, property) else value


def _doc(obj):
    # A class's own docstring: inspect.getdoc would fall back to a base class's (dict's, say).
    return vars(obj).get("__doc__") if inspect.isclass(obj) else inspect.getdoc(obj)


def _missing(objects):
    return [name for name, obj in objects if not (_doc(obj) or "").strip()]


def _module_names(module):
    names = getattr(module, "__all__", None)
    if names is None:
        names = [n for n, v in vars(module).items()
                 if not n.startswith("_") and getattr(v, "__module__", None) == module.__name__
                 and (inspect.isfunction(v) or inspect.isclass(v))]
    return names


def _objects(module):
    out = [(module.__name__, module)]
    for name in _module_names(module):
        if name == "DEFAULT_METHOD":  # a str read from the library; the module docstring says
            continue
        value = getattr(module, name)
        out.append(("%s.%s" % (module.__name__, name), value))
        if inspect.isclass(value) and not issubclass(value, tuple):
            out += [("%s.%s.%s" % (module.__name__, name, m), v)
                    for m, v in _public_members(value) if callable(v)]
    return out


class Docstrings(unittest.TestCase):
    def test_package(self):
        objects = _objects(meshdenoise)
        self.assertGreater(len(objects), 30)
        self.assertEqual(_missing(objects), [])
        self.assertIn("DEFAULT_METHOD", meshdenoise.__doc__)

    def test_help_shows_them(self):
        text = pydoc.render_doc(meshdenoise.Mesh, renderer=pydoc.plaintext)
        for name, value in _public_members(meshdenoise.Mesh):
            first = inspect.getdoc(value).splitlines()[0]
            self.assertIn(first, text, name)

    def test_modules(self):
        for name in ("batch", "meshio"):
            try:
                module = importlib.import_module("meshdenoise." + name)
            except ImportError as error:  # numpy is optional
                if "numpy" not in str(error):
                    raise
                continue
            with self.subTest(module=name):
                self.assertEqual(_missing(_objects(module)), [])

    def test_typing_stub(self):
        from meshdenoise import _parameters
        self.assertTrue(_parameters.__doc__)
        classes = [(n, v) for n, v in vars(_parameters).items() if n.endswith("Parameters")]
        self.assertEqual(len(classes), len(meshdenoise.methods()))
        self.assertEqual(_missing(classes), [])


if __name__ == "__main__":
    unittest.main()
