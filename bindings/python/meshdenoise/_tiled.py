"""Tiled denoising (mdn_tiling_*): a mesh planned as overlapping tiles on this process, the
tiles denoised on a dask.distributed cluster or in local processes, the cores stitched here.

Only the plan and the stitch run on the calling process; each tile travels to a worker as plain
arrays (its vertices, triangles in tile-local indices, weights) and a dict of parameters, so a
worker needs nothing but this package and the library.
"""

import concurrent.futures
import ctypes
import multiprocessing
import numbers
import os
import tempfile
import time

from . import _capi, _errors
from ._core import Mesh, Params, _CtrlC, _Progress, denoise

try:
    import numpy as _np
except ImportError:  # pragma: no cover - the tiled path needs numpy
    _np = None


def _peak_rss_bytes():
    """This process's peak resident set (VmHWM), in bytes; 0 where /proc is missing."""
    try:
        with open("/proc/self/status") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def _run_tile(task):
    """A worker's part: denoises one tile. Module level, so it pickles by reference."""
    start = time.perf_counter()
    try:
        xyz = denoise(task["vertices"], task["triangles"], task["method"],
                      weights=task["weights"], **task["params"])
    except _errors.MeshDenoiseError as error:
        raise type(error)("tile %d: %s" % (task["tile"], error.message), error.status) from None
    return {"tile": task["tile"], "vertices": xyz,
            "seconds": time.perf_counter() - start, "peak_rss": _peak_rss_bytes(),
            "pid": os.getpid(), "vertex_count": len(xyz),
            "iterations": task["params"].get("iterations")}


def _run_tile_file(task):
    """A worker's part of denoise_tiled_file: denoises one tile of the plan in the spill folder
    (which the worker reads and writes). Module level, so it pickles by reference."""
    start = time.perf_counter()
    with Params(task["method"], **task["params"]) as settings:
        _capi.check(_capi.lib().mdn_tiling_run_file(os.fsencode(task["folder"]), task["tile"],
                                                     settings._live(), _capi.PROGRESS_FN(), None))
    return {"tile": task["tile"], "seconds": time.perf_counter() - start,
            "peak_rss": _peak_rss_bytes(), "pid": os.getpid()}


def _tile_result(future, tile):
    """The result of a tile's future. A tile's own failure raises its error ("tile K: ...");
    anything else the pool raises (a killed or lost worker, a future the cluster cancelled,
    a broken process pool) becomes a WorkerError saying which tile, the cause chained."""
    try:
        return future.result()
    except _errors.MeshDenoiseError:
        raise
    except Exception as error:  # concurrent.futures.CancelledError is one, KeyboardInterrupt not
        raise _errors.WorkerError("tile %d: its worker failed (%s: %s)"
                                  % (tile, type(error).__name__, error),
                                  _errors.ERROR_INTERNAL) from error


def _param_values(handle):
    """Every parameter of an mdn_params handle by name, as Python keywords for denoise()."""
    lib, values = _capi.lib(), {}
    for index in range(lib.mdn_params_count(handle)):
        name = lib.mdn_params_name(handle, index)
        kind = _capi.c_enum()
        _capi.check(lib.mdn_params_type(handle, name, ctypes.byref(kind)))
        if kind.value == _capi.PARAM_CHOICE:
            option = ctypes.c_char_p()
            _capi.check(lib.mdn_params_get_choice(handle, name, ctypes.byref(option)))
            values[name.decode()] = option.value.decode()
        elif kind.value == _capi.PARAM_INT:
            number = ctypes.c_longlong()
            _capi.check(lib.mdn_params_get_int(handle, name, ctypes.byref(number)))
            values[name.decode()] = number.value
        else:
            number = ctypes.c_double()
            _capi.check(lib.mdn_params_get_double(handle, name, ctypes.byref(number)))
            values[name.decode()] = number.value
    return values


def _planned(progress, plan):
    """Runs plan(progress_function) (a C call that reports progress and returns a status) with
    progress(fraction, stage) and Ctrl-C as cancel; raises its error or the callback's."""
    with _CtrlC() as ctrl_c:
        callback = _Progress(progress, ctrl_c)
        status = plan(callback.function)
        message = _capi.last_error() if status != _errors.OK else None
        callback.function = None
        callback.reraise()
        if status != _errors.OK:
            raise _errors.error_class(status)(message, status)


class _Tiling:
    """An mdn_tiling handle: the plan of a mesh's tiles."""

    def __init__(self, vertices, triangles, settings, tile_vertices, halo_width, progress):
        handle = _capi.tiling_p()
        with Mesh(vertices, triangles) as mesh:
            _planned(progress, lambda function: _capi.lib().mdn_tiling_create(
                mesh._live(), settings._live(), tile_vertices, halo_width, function, None,
                ctypes.byref(handle)))
        self._handle = handle
        self.vertex_count = len(vertices)

    def close(self):
        handle, self._handle = self._handle, None
        if handle:
            _capi.lib().mdn_tiling_destroy(handle)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __len__(self):
        return _capi.lib().mdn_tiling_count(self._handle)

    @property
    def halo_width(self):
        return _capi.lib().mdn_tiling_halo_width(self._handle)

    def task(self, tile, vertices, method):
        """Everything a worker needs to denoise tile number tile, as plain data."""
        lib = _capi.lib()
        count, core, faces = ctypes.c_size_t(), ctypes.c_size_t(), ctypes.c_size_t()
        _capi.check(lib.mdn_tiling_tile_size(self._handle, tile, ctypes.byref(count),
                                             ctypes.byref(core), ctypes.byref(faces)))
        indices = _np.empty(count.value, dtype=_np.uint32)
        triangles = _np.empty((faces.value, 3), dtype=_np.uint32)
        weights = _np.empty(count.value, dtype=_np.float64)
        _capi.check(lib.mdn_tiling_tile_vertices(
            self._handle, tile, indices.ctypes.data_as(ctypes.POINTER(ctypes.c_uint32)),
            count.value))
        _capi.check(lib.mdn_tiling_tile_triangles(
            self._handle, tile, triangles.ctypes.data_as(ctypes.POINTER(ctypes.c_uint32)),
            faces.value))
        _capi.check(lib.mdn_tiling_tile_weights(
            self._handle, tile, weights.ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
            count.value))
        params = _capi.params_p()
        _capi.check(lib.mdn_tiling_tile_params(self._handle, tile, ctypes.byref(params)))
        try:
            values = _param_values(params)
        finally:
            lib.mdn_params_destroy(params)
        return {"tile": tile, "method": method, "params": values, "core": core.value,
                "vertices": _np.ascontiguousarray(vertices[indices], dtype=_np.float64),
                "triangles": triangles, "weights": weights}

    def finish(self, out):
        """The volume correction, once every tile is stitched (mdn_tiling_finish)."""
        _capi.check(_capi.lib().mdn_tiling_finish(
            self._handle, out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), len(out)))

    def stitch(self, tile, tile_vertices, out):
        tile_vertices = _np.ascontiguousarray(tile_vertices, dtype=_np.float64)
        _capi.check(_capi.lib().mdn_tiling_stitch(
            self._handle, tile, tile_vertices.ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
            len(tile_vertices), out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), len(out)))


class _LocalPool:
    """Tiles in local processes (spawned: the library's threads do not survive a fork)."""

    def __init__(self, workers):
        self.workers = workers or os.cpu_count() or 1
        self.pool = concurrent.futures.ProcessPoolExecutor(
            max_workers=self.workers, mp_context=multiprocessing.get_context("spawn"))

    def submit(self, function, task):
        return self.pool.submit(function, task)

    def wait_one(self, pending):
        done, _ = concurrent.futures.wait(pending, return_when=concurrent.futures.FIRST_COMPLETED)
        return next(iter(done))

    def cancel(self, pending):
        for future in pending:
            future.cancel()

    def close(self):
        self.pool.shutdown(wait=True, cancel_futures=True)


class _DaskPool:
    """Tiles on a dask.distributed Client's workers; each tile's data is scattered straight to
    a worker, not embedded in the task graph."""

    def __init__(self, client):
        from distributed import wait  # noqa: F401 - fails early without distributed

        self.client = client
        self.workers = max(1, len(client.scheduler_info().get("workers", {})))

    def submit(self, function, task):
        [data] = self.client.scatter([task])
        return self.client.submit(function, data, pure=False)

    def wait_one(self, pending):
        from distributed import wait

        try:
            done = wait(list(pending), return_when="FIRST_COMPLETED").done
        except concurrent.futures.CancelledError:
            # The cluster cancelled a tile (a killed or lost worker): hand that future over,
            # its result() raises, reported as the tile's WorkerError.
            done = [future for future in pending if future.cancelled()]
            if not done:
                raise
        return next(iter(done))

    def cancel(self, pending):
        if pending:
            self.client.cancel(list(pending))

    def close(self):
        pass


def _run_tiles(client, workers, count, task_of, finish, progress, share, stats):
    """Runs the tiles 0..count-1 on client's workers (None: local processes), at most two per
    worker in flight: task_of(tile) gives (function, task); finish(result) takes each result as
    it arrives and returns its stats entry. progress(fraction, "tiles") after each, past the
    plan's share; a true answer cancels. The other tiles are cancelled on any failure."""
    pool = _DaskPool(client) if client is not None else _LocalPool(workers)
    pending, tasks_left = {}, list(range(count))
    tasks_left.reverse()
    done = 0
    try:
        while tasks_left or pending:
            while tasks_left and len(pending) < 2 * pool.workers:
                tile = tasks_left.pop()
                function, task = task_of(tile)
                pending[pool.submit(function, task)] = tile
            future = pool.wait_one(pending)
            pending_tile = pending.pop(future)
            entry = finish(_tile_result(future, pending_tile))
            if stats is not None:
                stats.append(entry)
            done += 1
            if progress is not None and progress(share + (1 - share) * done / count, "tiles"):
                raise _errors.CancelledError(
                    "cancelled by the progress callback after %d of %d tiles" % (done, count),
                    _errors.ERROR_CANCELLED)
    except BaseException:
        pool.cancel(list(pending))
        raise
    finally:
        pool.close()


def _check_arguments(stats, tile_vertices, workers):
    if stats is not None and not callable(getattr(stats, "append", None)):
        raise TypeError("stats must be a list (it receives one dict per tile); got %r" % (stats,))
    for name, value in (("tile_vertices", tile_vertices), ("workers", workers)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, numbers.Integral)):
            raise TypeError("%s must be an integer; got %r" % (name, value))


def denoise_tiled(vertices, triangles, method="gradient-nlm", tile_vertices=200000, client=None,
                  progress=None, halo_width=0.0, workers=None, stats=None, **params):
    """Denoises a mesh as overlapping tiles of at most tile_vertices core vertices and returns
    the stitched vertices (an (n, 3) array of the input's float dtype, float64 for others).

    client: a dask.distributed.Client whose workers run the tiles; None = local processes
    (workers of them, default one per processor). The plan (and, for adaptive rounds, one
    calibration run of the middle tile) runs here; see mdn_tiling_create for what the tiles
    share with a whole-mesh run. progress(fraction, stage): called with the plan's progress and
    then the fraction of tiles done (stage "tiles"); a true result cancels (CancelledError), so
    does Ctrl-C. halo_width: in mean edge lengths, 0 = derived from the parameters. stats: a
    list that receives one dict per tile (tile, seconds, peak_rss bytes of the worker process so
    far, pid, vertex_count, iterations, halo_width). A failing tile fails the call with the
    tile's error ("tile K: ..."), a worker killed or lost with WorkerError ("tile K: its worker
    failed ..."), and nothing is returned; the other tiles are cancelled. params: the method's parameters."""
    if _np is None:
        raise TypeError("denoise_tiled needs numpy")
    _check_arguments(stats, tile_vertices, workers)
    source = _np.asarray(vertices)
    positions = _np.ascontiguousarray(source, dtype=_np.float64)
    faces = _np.asarray(triangles)
    # The plan's share of the progress: one tile's run (the calibration) among all tiles'.
    share = 1.0 / (1 + -(-len(positions) // max(1, tile_vertices)))
    planning = None if progress is None else (lambda fraction, stage:
                                              progress(share * fraction, stage))
    with Params(method, **params) as settings:
        method_name = settings.method
        plan = _Tiling(positions, faces, settings, tile_vertices, halo_width, planning)
    with plan:
        out = positions.copy()

        def stitch(result):
            plan.stitch(result["tile"], result["vertices"], out)
            return dict({k: v for k, v in result.items() if k != "vertices"},
                        halo_width=plan.halo_width)

        _run_tiles(client, workers, len(plan),
                   lambda tile: (_run_tile, plan.task(tile, positions, method_name)),
                   stitch, progress, share, stats)
        plan.finish(out)
    if source.dtype in (_np.float32, _np.float64):
        return out.astype(source.dtype, copy=False)
    return out


#: The spill folder's files (mdn_tiling_plan_files), removed when denoise_tiled_file is done.
_SPILL_FILES = ("positions", "triangles", "plan")
_SPILL_PREFIXES = ("tile-", "result-", "vertices-", "faces-", "corner-tiles")


def _clear_spill(folder, remove_folder):
    for name in os.listdir(folder):
        if name in _SPILL_FILES or name.startswith(_SPILL_PREFIXES) or name.endswith(".partial"):
            os.remove(os.path.join(folder, name))
    if remove_folder:
        os.rmdir(folder)


def _stitch_file(folder, source, target):
    """Streams source to target with the tiles' results (mdn_tiling_results_read as the
    vertex source of mdn_io_rewrite)."""
    lib, io = _capi.lib(), _capi.io_lib()
    reader = _capi.results_p()
    _capi.check(lib.mdn_tiling_results_open(os.fsencode(folder), ctypes.byref(reader)))
    failure = []

    def read(user, xyz, normals, capacity, count):
        status = lib.mdn_tiling_results_read(reader, xyz, normals, capacity, count)
        if status != _errors.OK:
            failure.append((status, _capi.last_error()))
        return status

    try:
        status = io.mdn_io_rewrite(os.fsencode(source), os.fsencode(target),
                                   _capi.VERTEX_SOURCE_FN(read), None)
    finally:
        lib.mdn_tiling_results_close(reader)
    if failure:
        raise _errors.error_class(failure[0][0])(failure[0][1], failure[0][0])
    _capi.io_check(status)


def denoise_tiled_file(source, target, method="gradient-nlm", tile_vertices=200000, client=None,
                       progress=None, halo_width=0.0, workers=None, stats=None, spill=None,
                       **params):
    """Denoises the mesh file source (PLY, binary or ASCII, or OFF) as tiles into target (the
    same format), never holding the mesh whole: the mesh is streamed into a spill folder, planned
    there in passes of bounded memory (mdn_tiling_plan_files), each tile is read, denoised and
    written back there by a worker (mdn_tiling_run_file), and the results are streamed into
    target around everything else the file held (mdn_io_rewrite: every vertex property, element
    and comment, the normals recomputed). The result is bit-identical to denoise_tiled on the
    file's vertices and triangles with the same arguments.

    spill: the folder for the spill (created if missing, its spill files removed afterwards;
    default a new folder beside target, removed afterwards); with a client, a path every worker
    can read and write (a shared file system). client, workers, progress, halo_width, stats
    (tile, seconds, peak_rss, pid per tile) and params as of denoise_tiled; failures too, and
    target is then as it was. Returns {"vertices", "triangles", "tiles"}: the counts."""
    _check_arguments(stats, tile_vertices, workers)
    source, target = os.fspath(source), os.fspath(target)
    folder = spill if spill is not None else tempfile.mkdtemp(
        prefix=".meshdenoise-tiles-", dir=os.path.dirname(os.path.abspath(target)))
    if spill is not None:
        os.makedirs(folder, exist_ok=True)
    try:
        vertex_count, triangle_count, count = (ctypes.c_size_t(), ctypes.c_size_t(),
                                               ctypes.c_size_t())
        _capi.io_check(_capi.io_lib().mdn_io_spill(
            os.fsencode(source), os.fsencode(os.path.join(folder, "positions")),
            os.fsencode(os.path.join(folder, "triangles")), ctypes.byref(vertex_count),
            ctypes.byref(triangle_count)))
        share = 1.0 / (1 + -(-vertex_count.value // max(1, tile_vertices)))
        planning = None if progress is None else (lambda fraction, stage:
                                                  progress(share * fraction, stage))
        with Params(method, **params) as settings:
            method_name = settings.method
            _planned(planning, lambda function: _capi.lib().mdn_tiling_plan_files(
                os.fsencode(folder), settings._live(), tile_vertices, halo_width, function, None,
                ctypes.byref(count)))
        _run_tiles(client, workers, count.value,
                   lambda tile: (_run_tile_file, {"folder": folder, "tile": tile,
                                                  "method": method_name, "params": params}),
                   lambda result: result, progress, share, stats)
        _stitch_file(folder, source, target)
        return {"vertices": vertex_count.value, "triangles": triangle_count.value,
                "tiles": count.value}
    finally:
        _clear_spill(folder, spill is None)
