"""Denoises a directory of scans on a dask.distributed cluster, one task per file.

    python3 -m meshdenoise.batch SCANS --out DENOISED [--scheduler tcp://host:8786]
                                 [--workers 2] [--method gradient-nlm] [--param NAME=VALUE ...]

Every *.off and *.ply file of SCANS (not recursive) becomes one task that a worker runs on its
own: it reads the file (meshdenoise.meshio, numpy only, so a worker needs neither the CLI nor
the input's directory beyond a shared path), denoises it whole with meshdenoise.denoise and
writes OUT/<name> in the input's format. Without --scheduler a LocalCluster of --workers
processes on this machine runs the tasks. A failed file is reported with its message and the
others finish; the summary table lists every file. Exit status 0 when every file was denoised,
1 when any failed, 2 for a usage error.
"""

import argparse
import os
import sys
import time

from ._core import denoise
from ._tiled import _peak_rss_bytes
from . import meshio

EXTENSIONS = tuple(meshio.READERS)


def denoise_file(source, target, method, params):
    """One task: reads, denoises and writes one mesh; returns its figures."""
    start = time.perf_counter()
    vertices, triangles = meshio.read_mesh(source)
    denoised = denoise(vertices, triangles, method, **params)
    meshio.write_mesh(target, denoised, triangles)
    return {"vertices": len(vertices), "triangles": len(triangles),
            "seconds": time.perf_counter() - start, "peak_rss": _peak_rss_bytes()}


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


def run(client, scans, out, method, params, stream=sys.stdout):
    """Submits every scan of the directory and waits for all; returns {file: figures or
    exception}, in file name order, and prints the summary table."""
    from distributed import as_completed

    files = sorted(name for name in os.listdir(scans) if name.lower().endswith(EXTENSIONS))
    os.makedirs(out, exist_ok=True)
    futures = {client.submit(denoise_file, os.path.join(scans, name), os.path.join(out, name),
                             method, params, pure=False, key="denoise-%s-%s" % (name, time.time())):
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
            stream.write("| %s | %d | %.2f | %.0f | ok |\n" % (
                name, result["vertices"], result["seconds"], result["peak_rss"] / 2 ** 20))
    failed = sum(isinstance(r, BaseException) for r in results.values())
    stream.write("%d of %d files denoised, %d failed\n" % (len(results) - failed, len(results),
                                                           failed))


def main(argv=None):
    """The command line (python3 -m meshdenoise.batch, meshdenoise-batch): argv without the
    program name (default sys.argv[1:]); returns the exit status, 1 if any file failed."""
    parser = argparse.ArgumentParser(prog="python3 -m meshdenoise.batch",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("scans", help="directory of .off and .ply meshes")
    parser.add_argument("--out", required=True, help="directory for the denoised meshes")
    parser.add_argument("--scheduler", help="address of a dask scheduler (tcp://host:8786); "
                                            "default: a LocalCluster on this machine")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="LocalCluster worker processes (without --scheduler)")
    parser.add_argument("--method", default=None, help="default: the library's")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="a method parameter, repeatable")
    args = parser.parse_args(argv)
    try:
        params = parse_params(args.param)
    except ValueError as error:
        parser.error(str(error))
    if not os.path.isdir(args.scans):
        parser.error("%s is not a directory" % args.scans)
    from distributed import Client, LocalCluster

    if args.scheduler:
        with Client(args.scheduler) as client:
            results = run(client, args.scans, args.out, args.method, params)
    else:
        with LocalCluster(n_workers=args.workers, threads_per_worker=1) as cluster, \
                Client(cluster) as client:
            results = run(client, args.scans, args.out, args.method, params)
    return 1 if any(isinstance(r, BaseException) for r in results.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
