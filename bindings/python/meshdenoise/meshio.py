"""Reading and writing triangle meshes as OFF and PLY (ascii, binary little and big endian),
numpy only: what meshdenoise.batch needs on a worker without the CLI. Faces with more than
three corners are fanned into triangles; vertex properties other than x, y, z are skipped.
"""

import os

import numpy as np

_PLY_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
    "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}


def _fan(polygons):
    """Triangles of polygons (lists of corner indices), fanned from their first corner."""
    triangles = []
    for corners in polygons:
        for k in range(1, len(corners) - 1):
            triangles.append((corners[0], corners[k], corners[k + 1]))
    return np.asarray(triangles, dtype=np.int64).reshape(-1, 3)


def _tokens(handle):
    for line in handle:
        line = line.split(b"#", 1)[0]
        yield from line.split()


def read_off(path):
    """(vertices (n, 3) float64, triangles (m, 3) int64) of an OFF file; polygons are fanned
    into triangles. A malformed or truncated file raises ValueError naming it."""
    try:
        return _read_off(path)
    except StopIteration:
        raise ValueError("%s: the OFF file ends early" % path) from None


def _read_off(path):
    with open(path, "rb") as handle:
        tokens = _tokens(handle)
        header = next(tokens)
        if not header.endswith(b"OFF"):
            raise ValueError("%s: not an OFF file" % path)
        nv, nf = int(next(tokens)), int(next(tokens))
        next(tokens)  # edges
        vertices = np.array([float(next(tokens)) for _ in range(3 * nv)]).reshape(nv, 3)
        polygons = []
        for _ in range(nf):
            count = int(next(tokens))
            polygons.append([int(next(tokens)) for _ in range(count)])
    return vertices, _fan(polygons)


def _ply_header(handle, path):
    if handle.readline().strip() != b"ply":
        raise ValueError("%s: not a PLY file" % path)
    encoding, elements = None, []
    while True:
        line = handle.readline()
        if not line:
            raise ValueError("%s: PLY header without end_header" % path)
        words = line.decode("ascii", "replace").split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "end_header":
            return encoding, elements
        if words[0] == "format":
            encoding = words[1]
        elif words[0] == "element":
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property":
            if words[1] == "list":
                elements[-1][2].append((words[4], ("list", _PLY_TYPES[words[2]],
                                                   _PLY_TYPES[words[3]])))
            else:
                elements[-1][2].append((words[2], _PLY_TYPES[words[1]]))


def _read_binary_element(handle, count, properties, order):
    if all(not isinstance(kind, tuple) for _, kind in properties):
        dtype = np.dtype([(name, order + kind) for name, kind in properties])
        return np.frombuffer(handle.read(dtype.itemsize * count), dtype=dtype, count=count), None
    # A list property (faces): a fast path for "one uchar/int count then indices" all of one
    # length, else element by element.
    if len(properties) == 1:
        _, (_, count_type, item_type) = properties[0]
        start = handle.tell()
        first = np.frombuffer(handle.read(np.dtype(count_type).itemsize), order + count_type)[0]
        handle.seek(start)
        dtype = np.dtype([("n", order + count_type), ("i", order + item_type, (int(first),))])
        data = handle.read(dtype.itemsize * count)
        records = np.frombuffer(data, dtype=dtype, count=len(data) // dtype.itemsize)
        if len(records) == count and np.all(records["n"] == first):
            return None, [list(map(int, row)) for row in records["i"]] if first != 3 else records["i"]
        handle.seek(start)
    polygons = []
    for _ in range(count):
        polygon = None
        for _, kind in properties:
            if isinstance(kind, tuple):
                size_type = np.dtype(order + kind[1])
                n = int(np.frombuffer(handle.read(size_type.itemsize), size_type)[0])
                item_type = np.dtype(order + kind[2])
                polygon = np.frombuffer(handle.read(item_type.itemsize * n), item_type).tolist()
            else:
                handle.read(np.dtype(kind).itemsize)
        polygons.append(polygon)
    return None, polygons


def read_ply(path):
    """(vertices (n, 3) float64, triangles (m, 3) int64) of an ASCII or binary PLY file;
    polygons are fanned into triangles. A malformed file raises ValueError naming it."""
    with open(path, "rb") as handle:
        encoding, elements = _ply_header(handle, path)
        vertices, triangles = None, None
        if encoding == "ascii":
            tokens = _tokens(handle)
            for name, count, properties in elements:
                rows = []
                for _ in range(count):
                    row = {}
                    for prop, kind in properties:
                        if isinstance(kind, tuple):
                            row[prop] = [int(next(tokens)) for _ in range(int(next(tokens)))]
                        else:
                            row[prop] = float(next(tokens))
                    rows.append(row)
                if name == "vertex":
                    vertices = np.array([[r["x"], r["y"], r["z"]] for r in rows], dtype=float)
                elif name == "face":
                    key = next(p for p, k in properties if isinstance(k, tuple))
                    triangles = _fan([r[key] for r in rows])
        else:
            order = "<" if encoding == "binary_little_endian" else ">"
            for name, count, properties in elements:
                records, polygons = _read_binary_element(handle, count, properties, order)
                if name == "vertex":
                    vertices = np.stack([records["x"], records["y"], records["z"]], axis=1)
                    vertices = vertices.astype(np.float64)
                elif name == "face":
                    if isinstance(polygons, np.ndarray):
                        triangles = polygons.astype(np.int64)
                    else:
                        triangles = _fan(polygons)
        if vertices is None or triangles is None:
            raise ValueError("%s: a PLY file needs vertex and face elements" % path)
    return vertices, triangles


def write_ply(path, vertices, triangles):
    """Binary little-endian PLY, double coordinates, int indices."""
    vertices = np.ascontiguousarray(vertices, dtype="<f8")
    faces = np.empty(len(triangles), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    faces["n"], faces["i"] = 3, triangles
    with open(path, "wb") as handle:
        handle.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
                      "property double x\nproperty double y\nproperty double z\n"
                      "element face %d\nproperty list uchar int vertex_indices\nend_header\n"
                      % (len(vertices), len(faces))).encode())
        handle.write(vertices.tobytes())
        handle.write(faces.tobytes())


def write_off(path, vertices, triangles):
    """Writes an OFF file: every coordinate as the shortest exact decimal (%.17g)."""
    with open(path, "w") as handle:
        handle.write("OFF\n%d %d 0\n" % (len(vertices), len(triangles)))
        np.savetxt(handle, np.asarray(vertices, dtype=float), fmt="%.17g")
        np.savetxt(handle, np.column_stack([np.full(len(triangles), 3), triangles]), fmt="%d")


READERS = {".off": read_off, ".ply": read_ply}
WRITERS = {".off": write_off, ".ply": write_ply}


def read_mesh(path):
    """(vertices (n, 3) float64, triangles (m, 3) int64) of an OFF or PLY file."""
    extension = os.path.splitext(path)[1].lower()
    if extension not in READERS:
        raise ValueError("%s: unsupported format (OFF and PLY are read)" % path)
    return READERS[extension](path)


def write_mesh(path, vertices, triangles):
    """Writes an OFF or PLY file, chosen by the extension (write_off, write_ply)."""
    extension = os.path.splitext(path)[1].lower()
    if extension not in WRITERS:
        raise ValueError("%s: unsupported format (OFF and PLY are written)" % path)
    WRITERS[extension](path, vertices, triangles)
