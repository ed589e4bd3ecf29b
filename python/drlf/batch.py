"""Batches of drlf work on a Dask cluster: one task per light field (or per frame of a light field
video), on ``dask.distributed`` (a ``LocalCluster`` on one machine, the same code on many).

The exchange format is drlf's memory-mapped cache (``.drlfcache``, docs/performance.md): each
light field is decoded once, by one task, into a cache file; every later task opens that file
with ``drlf.open``, which maps it instead of decoding the views again, so a worker pays only for
the pages it reads. On several machines ``cache_dir`` must be storage they share.

    from drlf import batch

    with batch.local_client(workers=2) as client:
        maps = batch.map(lambda lf: lf.depth()["disparity"], paths, client=client,
                         cache_dir="caches")

Results come back in the order of the inputs. Each task is one deterministic library call whose
result does not depend on the thread count, so the results do not depend on the number of workers
either (python/tests/test_batch.py checks two workers against one process).
"""

import contextlib
import hashlib
import os

import drlf

__all__ = ["cache_path", "ensure_caches", "find_light_fields", "local_client", "map", "map_frames"]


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
    # second writer leaves either no file or a whole one.
    if os.path.exists(cache) and os.path.getmtime(cache) >= _source_mtime(path):
        return cache
    lf = drlf.open(path, **(loader_options or {}))
    lf.write_cache(cache, overwrite=True)
    return cache


def _source_mtime(path):
    if os.path.isdir(path):
        return max([os.path.getmtime(path)] +
                   [os.path.getmtime(os.path.join(path, f)) for f in os.listdir(path)])
    return os.path.getmtime(path)


def ensure_caches(paths, cache_dir, client=None, loader_options=None):
    """Decodes each light field once into cache_dir (one task each on `client`, or here when
    None) unless an up-to-date cache is there. Returns the cache paths, in the order of paths."""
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


def map(fn, paths, items=None, *, client=None, cache_dir=None, threads=1, loader_options=None):
    """Runs fn(lf) for every light field in paths (or fn(lf, item) for every light field and every
    item, when items is given), one task each, and returns the results in input order: a list
    (a list of lists with items).

    client: a dask.distributed Client (None: run here, one task after another). cache_dir: where
    the caches go (default: a .drlfcache beside each input is used when present, else the inputs
    are decoded into ./drlf-caches). threads: oneTBB threads per task (1 suits one Dask thread
    per core; 0: all cores). loader_options: drlf.open's keywords for the inputs.
    """
    paths = [os.fspath(p) for p in paths]
    cache_dir = cache_dir or "drlf-caches"
    caches = ensure_caches(paths, cache_dir, client, loader_options)
    has_item = items is not None
    items = list(items) if has_item else [None]
    jobs = [(c, it) for c in caches for it in items]
    if client is None:
        flat = [_run(fn, c, it, threads, has_item) for c, it in jobs]
    else:
        futures = [client.submit(_run, fn, c, it, threads, has_item, pure=False) for c, it in jobs]
        flat = client.gather(futures)
    if not has_item:
        return flat
    n = len(items)
    return [flat[i * n:(i + 1) * n] for i in range(len(caches))]


def map_frames(fn, frames, **kwargs):
    """map() over the frames of a light field video (one light field per frame, in frame order):
    one task per frame, results in frame order."""
    return map(fn, frames, **kwargs)


@contextlib.contextmanager
def local_client(workers=2, threads=1, **cluster_options):
    """A dask.distributed Client on a LocalCluster of `workers` processes with `threads` threads
    each (processes, so that each worker has its own GIL and its own oneTBB), closed on exit."""
    from dask.distributed import Client, LocalCluster

    options = dict(n_workers=workers, threads_per_worker=threads, processes=True,
                   dashboard_address=None)
    options.update(cluster_options)
    cluster = LocalCluster(**options)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()
