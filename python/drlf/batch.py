"""Batches of drlf work on a Dask cluster: one task per light field (or per frame of a light field
video), on ``dask.distributed`` (a ``LocalCluster`` on one machine, the same code on many).

The exchange format is drlf's memory-mapped cache (``.drlfcache``, docs/performance.md): each
light field is decoded once, by one task, into a cache file; every later task opens that file
with ``drlf.open``, which maps it instead of decoding the views again, so a worker pays only for
the pages it reads. On several machines ``cache_dir`` must be storage they share.

    from drlf import batch

    if __name__ == "__main__":          # worker processes import the main script again
        with batch.local_client(workers=2) as client:
            maps = batch.map(lambda lf: lf.depth()["disparity"], paths, client=client,
                             cache_dir="caches")

Paths travel as absolute paths, so a worker started in another folder finds them. A cache is
used while every file it was decoded from is as it was then (size and modification time, listed
beside it in <cache>.sources.json); otherwise it is decoded again. Results come back in the order
of the inputs, as lists, or as futures or one dask.array when asked (``result=``). Each task is one deterministic library call whose
result does not depend on the thread count, so the results do not depend on the number of workers
either (python/tests/test_batch.py checks two workers against one process).
"""

import ast
import contextlib
import hashlib
import json
import os
import sys

import drlf

__all__ = ["cache_path", "ensure_caches", "find_light_fields", "local_client", "map", "map_frames",
           "tile_view", "tiles"]


def find_light_fields(root, marker=None):
    """Every folder under root (root included) that holds a light field, sorted by path.

    marker: a file name that marks the folders wanted, e.g. "parameters.cfg" for the HCI 4D
    benchmark's scenes; default any folder with a lightfield.json, a parameters.cfg, a
    lightfield.drlfcache or Stanford / HCI view names that drlf recognises by opening it.
    """
    found = []
    for folder, dirs, files in os.walk(root):
        dirs.sort()
        names = set(files)
        if marker is not None:
            if marker in names:
                found.append(folder)
            continue
        if names & {"lightfield.json", "parameters.cfg", "lightfield.drlfcache"}:
            found.append(folder)
            dirs[:] = []  # a light field's own subfolders (views/, depth/) are not others
    return sorted(found)


def cache_path(path, cache_dir):
    """Where the cache of light field `path` lives in cache_dir: <name>-<hash of the path>.drlfcache
    (the hash tells apart folders of the same name)."""
    full = os.path.abspath(path)
    digest = hashlib.sha1(full.encode()).hexdigest()[:10]
    name = os.path.basename(full.rstrip(os.sep)) or "lightfield"
    return os.path.join(cache_dir, f"{name}-{digest}.drlfcache")


def _write_cache(path, cache, loader_options):
    # One decode per light field: the cache is written atomically, so a task that fails or a
    # second writer leaves either no file or a whole one. Its sources are listed beside it.
    if _is_fresh(path, cache):
        return cache
    lf = drlf.open(path, **(loader_options or {}))
    sources = _sources(path, lf, os.path.dirname(cache))
    lf.write_cache(cache, overwrite=True)
    _write_json_atomically(_sources_path(cache), sources)
    return cache


def _sources_path(cache):
    return cache + ".sources.json"


def _sources(path, lf=None, skip=None):
    """{file: [size, mtime_ns]} of every file the light field at `path` was read from: every file
    under its folder (subfolders too, but not `skip`, where the caches go), or the file itself,
    and the views the light field names outside it."""
    files = set()
    if os.path.isdir(path):
        skip = os.path.abspath(skip) if skip else None
        for folder, dirs, names in os.walk(path):
            dirs[:] = sorted(d for d in dirs if os.path.join(folder, d) != skip)
            files.update(os.path.join(folder, n) for n in names)
    else:
        files.add(path)
    if lf is not None:
        files.update(os.path.abspath(c.name) for c in lf.cameras if os.path.isfile(c.name))
    out = {}
    for f in sorted(files):
        st = os.stat(f)
        out[f] = [st.st_size, st.st_mtime_ns]
    return out


def _is_fresh(path, cache):
    """Whether cache holds the light field at path as its files are now: each listed source
    unchanged, and no file added to its folder."""
    try:
        with open(_sources_path(cache)) as f:
            listed = json.load(f)
    except (OSError, ValueError):
        return False
    if not os.path.exists(cache):
        return False
    now = _sources(path, skip=os.path.dirname(cache))
    for f, stat in listed.items():
        try:
            st = os.stat(f)
        except OSError:
            return False
        if [st.st_size, st.st_mtime_ns] != stat:
            return False
    return set(now) <= set(listed)


def _write_json_atomically(path, value):
    tmp = f"{path}.{os.getpid()}.tmp"
    with open(tmp, "w") as f:
        json.dump(value, f)
    os.replace(tmp, path)


def ensure_caches(paths, cache_dir, client=None, loader_options=None):
    """Decodes each light field once into cache_dir (one task each on `client`, or here when
    None) unless a cache of it as its files are now is there. Returns the caches' absolute paths,
    in the order of paths."""
    paths = [os.path.abspath(os.fspath(p)) for p in paths]
    cache_dir = os.path.abspath(os.fspath(cache_dir))
    os.makedirs(cache_dir, exist_ok=True)
    caches = [cache_path(p, cache_dir) for p in paths]
    # A cache given as the input is used as it is.
    todo = [i for i, p in enumerate(paths) if not str(p).endswith(".drlfcache")]
    for i, p in enumerate(paths):
        if i not in todo:
            caches[i] = os.fspath(p)
    if not todo:
        return caches
    if client is None:
        for i in todo:
            _write_cache(paths[i], caches[i], loader_options)
        return caches
    futures = client.map(_write_cache, [paths[i] for i in todo], [caches[i] for i in todo],
                         [loader_options] * len(todo), pure=False)
    client.gather(futures)
    return caches


_opened = {}


def _open_cached(path):
    # A worker keeps the few light fields it last mapped open; reopening is cheap anyway.
    key = (path, os.path.getmtime(path))
    lf = _opened.get(key)
    if lf is None:
        if len(_opened) >= 4:
            _opened.pop(next(iter(_opened)))
        lf = _opened[key] = drlf.open(path)
    return lf


def _run(fn, path, item, threads, has_item):
    if threads:
        drlf.set_threads(threads)
    lf = _open_cached(path)
    return fn(lf, item) if has_item else fn(lf)


def map(fn, paths, items=None, *, client=None, cache_dir=None, threads=1, loader_options=None,
        result="list"):
    """Runs fn(lf) for every light field in paths (or fn(lf, item) for every light field and every
    item, when items is given), one task each, and returns the results in input order.

    client: a dask.distributed Client (None: run here, one task after another). cache_dir: where
    the caches go (default ./drlf-caches). threads: oneTBB threads per task (1 suits one Dask
    thread per core; 0: all cores). loader_options: drlf.open's keywords for the inputs.
    Paths and cache_dir are made absolute here, so workers started elsewhere find them.
    result: "list" (the results, a list of lists with items), "futures" (the same shape of
    dask.distributed Futures, not waited for; needs a client) or "array" (one dask.array
    (len(paths), [len(items),] *shape) of the results stacked, computed when asked; every
    result must be an array of one shape and dtype, which the first task's gives).
    """
    if result not in ("list", "futures", "array"):
        raise ValueError(f"result: expected 'list', 'futures' or 'array', got {result!r}")
    if result == "futures" and client is None:
        raise ValueError("result: 'futures' needs a client")
    paths = [os.path.abspath(os.fspath(p)) for p in paths]
    cache_dir = os.path.abspath(os.fspath(cache_dir or "drlf-caches"))
    caches = ensure_caches(paths, cache_dir, client, loader_options)
    has_item = items is not None
    items = list(items) if has_item else [None]
    jobs = [(c, it) for c in caches for it in items]
    if result == "array":
        flat = _array_tasks(fn, jobs, threads, has_item, client)
    elif client is None:
        flat = [_run(fn, c, it, threads, has_item) for c, it in jobs]
    else:
        flat = [client.submit(_run, fn, c, it, threads, has_item, pure=False) for c, it in jobs]
        if result == "list":
            flat = client.gather(flat)
    if result == "array":
        import dask.array as da
        stacked = da.stack(flat)
        return stacked.reshape((len(caches), len(items)) + stacked.shape[1:]) if has_item \
            else stacked
    if not has_item:
        return flat
    n = len(items)
    return [flat[i * n:(i + 1) * n] for i in range(len(caches))]


def _array_tasks(fn, jobs, threads, has_item, client):
    """One dask.array chunk per task: the first task runs now (its result gives the shape and
    dtype), the others when the array is computed."""
    import dask
    import dask.array as da
    import numpy as np

    if client is not None:
        tasks = [client.submit(_run, fn, c, it, threads, has_item, pure=False) for c, it in jobs]
        first = np.asarray(tasks[0].result())
        delayed = [dask.delayed(t) for t in tasks]
    else:
        first = np.asarray(_run(fn, jobs[0][0], jobs[0][1], threads, has_item))
        delayed = [dask.delayed(first)] + [
            dask.delayed(_run, pure=False)(fn, c, it, threads, has_item) for c, it in jobs[1:]]
    return [da.from_delayed(d, shape=first.shape, dtype=first.dtype) for d in delayed]


def map_frames(fn, frames, **kwargs):
    """map() over the frames of a light field video (one light field per frame, in frame order):
    one task per frame, results in frame order."""
    return map(fn, frames, **kwargs)


def tiles(width, height, tile):
    """The regions (x, y, w, h) that cover a width x height image in tiles of tile x tile pixels
    (the last row and column narrower), row by row."""
    return [(x, y, min(tile, width - x), min(tile, height - y))
            for y in range(0, height, tile) for x in range(0, width, tile)]


def tile_view(lf, view, region):
    """The view of one region (x, y, w, h) of the picture `view` renders on lf: the same desired
    camera, cropped (its projection shifted by (x, y), w x h pixels), so that its render is that
    region of the whole render. view: a drlf.View (or a view file)."""
    import numpy as np

    resolved = lf.resolve_view(view)  # the desired camera as its exact projection, no edits
    P, _, _ = lf.desired_camera(resolved)
    x, y, w, h = region
    shift = np.array([[1.0, 0.0, -x], [0.0, 1.0, -y], [0.0, 0.0, 1.0]])
    return resolved.replace(camera=(shift @ P, w, h))


def _is_main_guard(test):
    """Whether an if's test is __name__ == "__main__" (either way round)."""
    if not (isinstance(test, ast.Compare) and len(test.ops) == 1 and
            isinstance(test.ops[0], ast.Eq)):
        return False
    sides = [test.left, test.comparators[0]]
    return any(isinstance(a, ast.Name) and a.id == "__name__" for a in sides) and \
        any(isinstance(a, ast.Constant) and a.value == "__main__" for a in sides)


def _unguarded_main_line():
    """(script, line) when this call comes from a line of the main script that runs on import,
    outside its `if __name__ == "__main__":`; else None (a guarded line, no script file: -c,
    Jupyter, pytest). The worker processes import the main script again, and a cluster started
    there would start workers for ever (multiprocessing's spawn)."""
    main = sys.modules.get("__main__")
    path = getattr(main, "__file__", None)
    if not path or not os.path.isfile(path):
        return None
    top, frame = None, sys._getframe(1)
    while frame is not None:
        if frame.f_globals is vars(main) and frame.f_code.co_name == "<module>":
            top = frame
        frame = frame.f_back
    if top is None:
        return None
    try:
        with open(path) as f:
            tree = ast.parse(f.read())
    except (OSError, SyntaxError, ValueError):
        return None
    line = top.f_lineno
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and _is_main_guard(node.test) and \
                node.lineno <= line <= node.end_lineno:
            return None
    return path, line


@contextlib.contextmanager
def local_client(workers=2, threads=1, dashboard=None, **cluster_options):
    """A dask.distributed Client on a LocalCluster of `workers` processes with `threads` threads
    each (processes, so that each worker has its own GIL and its own oneTBB), closed on exit.

    dashboard: None (no dashboard, and the scheduler's HTTP endpoints on a free port of
    127.0.0.1 rather than 8787) or an address for it ("localhost:8787", ":0").
    A script must call it under ``if __name__ == "__main__":``: the worker processes import the
    main script again and would start clusters of their own; RuntimeError, naming the line, when
    it is called from a line of the main script outside that guard.
    """
    unguarded = _unguarded_main_line()
    if unguarded:
        raise RuntimeError(
            f"{unguarded[0]}:{unguarded[1]}: batch.local_client is started where the worker "
            "processes, which import the script again, would start it too; put the code that "
            "starts the cluster under `if __name__ == \"__main__\":`")
    from dask.distributed import Client, LocalCluster

    options = dict(n_workers=workers, threads_per_worker=threads, processes=True,
                   dashboard_address=dashboard)
    if dashboard is None:
        options["scheduler_kwargs"] = {"dashboard": False, "dashboard_address": "127.0.0.1:0"}
    options.update(cluster_options)
    cluster = LocalCluster(**options)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()
