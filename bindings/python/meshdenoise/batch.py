"""Denoises a directory of scans on a dask.distributed cluster, one task per file.

    python3 -m meshdenoise.batch SCANS --out DENOISED [--scheduler tcp://host:8786]
                                 [--workers 2] [--method gradient-nlm] [--preset paper]
                                 [--vertex-weights PROPERTY] [--binary | --ascii]
                                 [--tile-vertices N]
                                 [--param NAME=VALUE ...] [--NAME VALUE ...]

Every *.off, *.obj, *.ply and *.stl file of SCANS (not recursive) becomes one task that a
worker runs on its own: it reads the file with the CLI's own reader (meshdenoise.meshio over
libmeshdenoise-io, so a worker needs neither the CLI nor the input's directory beyond a shared
path), denoises it whole with meshdenoise.denoise and writes OUT/<name> in the input's format
and encoding, every vertex property, comment and coordinate type kept, as the CLI does. The
options are the CLI's: --method, --preset, --vertex-weights (a vertex property of each input
PLY, e.g. confidence: 0 holds a vertex, 1 frees it), and the method's parameters as
--NAME VALUE (either spelling, --stop-ratio or --stop_ratio) or --param NAME=VALUE. Without
--scheduler a LocalCluster of --workers processes on this machine runs the tasks. A failed
file is reported with its message and the others finish; the summary table lists every file.
With --tile-vertices N each file is denoised as tiles of at most N core vertices instead
(meshdenoise.denoise_tiled_file: PLY or OFF, streamed, never held whole by any process), one
file after the other, its tiles spread over the workers; the spill goes to a folder beside
the output (OUT must then be a path every worker can read and write).
Exit status 0 when every file was denoised, 1 when any failed, 2 for a usage error.
"""

import argparse
import os
import sys
import time

from ._core import denoise
from ._tiled import _peak_rss_bytes, denoise_tiled_file
from . import meshio

EXTENSIONS = meshio.EXTENSIONS


def denoise_file(source, target, method, params, weights=None, preset=None, binary=None):
    """One task: reads, denoises and writes one mesh with what its file held; returns its
    figures (and, under "left_out", what the written file could not keep)."""
    start = time.perf_counter()
    with meshio.MeshFile.read(source) as mesh:
        vertex_weights = None
        if weights is not None:
            if weights not in mesh.properties:
                raise ValueError("%s has no vertex property %r for --vertex-weights (it has: %s)"
                                 % (source, weights, ", ".join(mesh.properties) or "none"))
            vertex_weights = mesh.properties[weights]
        denoised = denoise(mesh.vertices, mesh.triangles, method, preset=preset,
                           weights=vertex_weights, **params)
        left_out = mesh.left_out(target)
        mesh.write(target, denoised, binary=binary)
        return {"vertices": len(mesh.vertices), "triangles": len(mesh.triangles),
                "seconds": time.perf_counter() - start, "peak_rss": _peak_rss_bytes(),
                "left_out": left_out}


def _value(text):
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text  # a choice's option name


def parse_params(pairs):
    """{name: value} from NAME=VALUE strings (the --param arguments); values become int, float
    or, failing both, a choice's option name."""
    params = {}
    for pair in pairs:
        name, separator, value = pair.partition("=")
        if not separator or not name:
            raise ValueError("--param takes NAME=VALUE, got %r" % pair)
        params[name] = _value(value)
    return params


def parse_flags(words):
    """{name: value} from the CLI's --NAME VALUE pairs (the words parse_known_args left),
    '-' and '_' alike in the name."""
    params = {}
    words = list(words)
    while words:
        flag = words.pop(0)
        if not flag.startswith("--") or len(flag) < 3:
            raise ValueError("unexpected argument %r" % flag)
        if not words:
            raise ValueError("option %s needs a value" % flag)
        params[flag[2:].replace("-", "_")] = _value(words.pop(0))
    return params


def denoise_file_tiled(client, source, target, method, params, tile_vertices, preset=None):
    """One file as tiles on the client's workers (denoise_tiled_file); its figures, peak_rss
    the largest worker's."""
    start = time.perf_counter()
    stats = []
    if preset is not None:
        params = dict(params, preset=preset)
    counts = denoise_tiled_file(source, target, method,
                                tile_vertices=tile_vertices, client=client, stats=stats, **params)
    return {"vertices": counts["vertices"], "triangles": counts["triangles"],
            "seconds": time.perf_counter() - start,
            "peak_rss": max((s["peak_rss"] for s in stats), default=0), "left_out": ""}


def run(client, scans, out, method, params, stream=sys.stdout, weights=None, preset=None,
        binary=None, tile_vertices=None):
    """Submits every scan of the directory and waits for all; returns {file: figures or
    exception}, in file name order, and prints the summary table. weights: the vertex
    property of each file to take as vertex weights; preset, binary: as denoise_file's;
    tile_vertices: each file as tiles of at most that many core vertices, one file at a time
    (denoise_file_tiled)."""
    from distributed import as_completed

    files = sorted(name for name in os.listdir(scans) if name.lower().endswith(EXTENSIONS))
    os.makedirs(out, exist_ok=True)
    if tile_vertices is not None:
        results = {}
        for name in files:
            try:
                results[name] = denoise_file_tiled(client, os.path.join(scans, name),
                                                   os.path.join(out, name), method, params,
                                                   tile_vertices, preset)
            except Exception as error:  # noqa: BLE001 - a failed file is reported, the rest go on
                results[name] = error
        print_summary(results, stream)
        return results
    futures = {client.submit(denoise_file, os.path.join(scans, name), os.path.join(out, name),
                             method, params, weights, preset, binary, pure=False,
                             key="denoise-%s-%s" % (name, time.time())):
               name for name in files}
    results = {}
    for future in as_completed(futures):
        name = futures[future]
        try:
            results[name] = future.result()
        except Exception as error:  # noqa: BLE001 - a failed file is reported, the rest go on
            results[name] = error
        future.release()
    results = {name: results[name] for name in files}
    print_summary(results, stream)
    return results


def print_summary(results, stream):
    """Writes the Markdown table of run()'s results (one row per file, failures with their
    error) and a count line to stream."""
    stream.write("| file | vertices | seconds | peak RSS MiB | result |\n|---|---|---|---|---|\n")
    for name, result in results.items():
        if isinstance(result, BaseException):
            message = str(result).replace("|", "/").replace("\n", " ")
            stream.write("| %s | | | | failed: %s: %s |\n" % (name, type(result).__name__,
                                                              message))
        else:
            note = " (left out: %s)" % result["left_out"] if result.get("left_out") else ""
            stream.write("| %s | %d | %.2f | %.0f | ok%s |\n" % (
                name, result["vertices"], result["seconds"], result["peak_rss"] / 2 ** 20,
                note.replace("|", "/")))
    failed = sum(isinstance(r, BaseException) for r in results.values())
    stream.write("%d of %d files denoised, %d failed\n" % (len(results) - failed, len(results),
                                                           failed))


def main(argv=None):
    """The command line (python3 -m meshdenoise.batch, meshdenoise-batch): argv without the
    program name (default sys.argv[1:]); returns the exit status, 1 if any file failed."""
    parser = argparse.ArgumentParser(prog="python3 -m meshdenoise.batch",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("scans", help="directory of .off, .obj, .ply and .stl meshes")
    parser.add_argument("--out", required=True, help="directory for the denoised meshes")
    parser.add_argument("--scheduler", help="address of a dask scheduler (tcp://host:8786); "
                                            "default: a LocalCluster on this machine")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="LocalCluster worker processes (without --scheduler)")
    parser.add_argument("--method", default=None, help="default: the library's")
    parser.add_argument("--preset", default=None, help="start from a named preset (e.g. paper)")
    parser.add_argument("--vertex-weights", "--vertex_weights", dest="weights", default=None,
                        metavar="PROPERTY",
                        help="a vertex property of each input PLY as weights in [0, 1]")
    encoding = parser.add_mutually_exclusive_group()
    encoding.add_argument("--binary", dest="binary", action="store_const", const=True,
                          help="write PLY and STL binary (default: each input's encoding)")
    encoding.add_argument("--ascii", dest="binary", action="store_const", const=False,
                          help="write PLY and STL as text")
    parser.add_argument("--tile-vertices", "--tile_vertices", dest="tile_vertices", type=int,
                        default=None, metavar="N",
                        help="denoise each file as tiles of at most N core vertices, streamed "
                             "(PLY and OFF; the tiles spread over the workers)")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="a method parameter, repeatable; or --NAME VALUE as in the CLI")
    args, rest = parser.parse_known_args(argv)
    try:
        params = parse_params(args.param)
        params.update(parse_flags(rest))
    except ValueError as error:
        parser.error(str(error))
    if args.weights == "":
        parser.error("--vertex-weights needs a vertex property name, got ''")
    if args.tile_vertices is not None:
        if args.tile_vertices < 1:
            parser.error("--tile-vertices needs a positive count, got %d" % args.tile_vertices)
        if args.weights is not None:
            parser.error("--tile-vertices cannot take --vertex-weights (tiles through files "
                         "carry no weights)")
        if args.binary is not None:
            parser.error("--tile-vertices keeps each file's encoding: no --binary or --ascii")
    if not os.path.isdir(args.scans):
        parser.error("%s is not a directory" % args.scans)
    from distributed import Client, LocalCluster

    if args.scheduler:
        with Client(args.scheduler) as client:
            results = run(client, args.scans, args.out, args.method, params,
                          weights=args.weights, preset=args.preset, binary=args.binary,
                          tile_vertices=args.tile_vertices)
    else:
        with LocalCluster(n_workers=args.workers, threads_per_worker=1) as cluster, \
                Client(cluster) as client:
            results = run(client, args.scans, args.out, args.method, params,
                          weights=args.weights, preset=args.preset, binary=args.binary,
                          tile_vertices=args.tile_vertices)
    return 1 if any(isinstance(r, BaseException) for r in results.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
