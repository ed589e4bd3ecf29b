"""drlf.batch on a Dask LocalCluster: the same maps as one process, whatever the worker count."""

import os

import numpy as np
import pytest

import drlf
from drlf import batch


@pytest.fixture(scope="module")
def three_light_fields(tmp_path_factory):
    root = tmp_path_factory.mktemp("three")
    paths = []
    for scene in ("default", "slanted", "weak-texture"):
        p = str(root / scene)
        drlf.synth(p, scene=scene, rows=5, cols=5, size=(64, 48), supersample=1)
        paths.append(p)
    return root, paths


def depth_map(lf):
    # The whole pipeline, weighted median included: a pure function of its inputs, whatever
    # the worker ran before.
    return lf.depth(planes=16)["disparity"]


def focal_stack(lf, depth):
    return lf.render(focus_depth=depth, aperture="disc", aperture_size=4)


def test_find_light_fields(three_light_fields):
    root, paths = three_light_fields
    assert batch.find_light_fields(root) == sorted(paths)


def test_two_workers_give_the_maps_of_one_process(three_light_fields, tmp_path):
    _, paths = three_light_fields
    serial = batch.map(depth_map, paths, cache_dir=tmp_path / "c1", threads=0)
    stack_serial = batch.map(focal_stack, paths, [20, 40], cache_dir=tmp_path / "c1")
    with batch.local_client(workers=2, threads=1) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        parallel = batch.map(depth_map, paths, client=client, cache_dir=tmp_path / "c2")
        stack = batch.map(focal_stack, paths, [20, 40], client=client, cache_dir=tmp_path / "c2")
    assert len(parallel) == 3
    for a, b in zip(serial, parallel):
        assert np.array_equal(a, b, equal_nan=True)
    for row_a, row_b in zip(stack_serial, stack):
        assert len(row_b) == 2
        for a, b in zip(row_a, row_b):
            assert np.array_equal(a, b)
    # The exchange format: one memory-mapped cache per light field.
    caches = sorted(c for c in os.listdir(tmp_path / "c2") if c.endswith(".drlfcache"))
    assert len(caches) == 3  # each with its <cache>.sources.json
    assert drlf.open(os.path.join(tmp_path / "c2", caches[0])).cache is not None


# Issue 30: absolute paths, freshness over every source file, futures and dask.array results, no
# dashboard, scripts without the __main__ guard, tile-by-tile rendering.

def mean_colour(lf):
    return lf.render(aperture_size=3).mean(axis=(0, 1))


class RecordingClient:
    """A stand-in for a dask.distributed Client that runs tasks here and records their arguments."""

    def __init__(self):
        self.args = []

    def submit(self, fn, *args, pure=True):
        self.args.append(args)
        from concurrent.futures import Future
        f = Future()
        f.set_result(fn(*args))
        return f

    def map(self, fn, *iterables, pure=True):
        return [self.submit(fn, *a) for a in zip(*iterables)]

    def gather(self, futures):
        return [f.result() for f in futures]


def test_paths_travel_absolute(three_light_fields, tmp_path, monkeypatch):
    root, paths = three_light_fields
    monkeypatch.chdir(root)
    client = RecordingClient()
    out = batch.map(mean_colour, [os.path.basename(p) for p in paths], client=client,
                    cache_dir="relative-caches")
    assert len(out) == 3
    strings = [a for args in client.args for a in args if isinstance(a, str)]
    assert strings and all(os.path.isabs(s) for s in strings), strings
    assert all(s.startswith(str(root)) for s in strings)


def test_a_worker_started_elsewhere_finds_relative_inputs(three_light_fields, tmp_path,
                                                          monkeypatch):
    root, paths = three_light_fields
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # the workers start here
    with batch.local_client(workers=1, threads=1) as client:
        monkeypatch.chdir(root)   # and the inputs are named from here
        out = batch.map(mean_colour, [os.path.basename(paths[0])], client=client,
                        cache_dir="caches")
        # No dashboard: the scheduler's HTTP endpoints (health, metrics) on a free port of
        # 127.0.0.1, not on 8787 (where it was), and no dashboard page there.
        import urllib.error
        import urllib.request
        port = client.scheduler_info()["services"]["dashboard"]
        assert port != 8787
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/health", timeout=10) as r:
            assert r.status == 200
        with pytest.raises(urllib.error.HTTPError):
            urllib.request.urlopen(f"http://127.0.0.1:{port}/status", timeout=10)
    np.testing.assert_array_equal(out[0], mean_colour(drlf.open(paths[0])))


def test_a_view_overwritten_in_a_subfolder_makes_the_cache_stale(tmp_path):
    lf_dir = tmp_path / "lf"
    drlf.synth(str(lf_dir), rows=3, cols=3, size=(32, 24), supersample=1)
    caches = tmp_path / "caches"
    first = batch.map(mean_colour, [lf_dir], cache_dir=caches)[0]
    cache = batch.cache_path(lf_dir, caches)
    stamp = os.stat(cache).st_mtime_ns
    again = batch.map(mean_colour, [lf_dir], cache_dir=caches)[0]
    assert os.stat(cache).st_mtime_ns == stamp  # fresh: not decoded again
    np.testing.assert_array_equal(first, again)
    # Overwrite every view in views/ (one folder down) with black, in place (the folders' own
    # times do not change): the cache is stale now.
    import shutil
    black_png = tmp_path / "black.png"
    drlf.write_image(black_png, np.zeros((24, 32, 3), np.float32))
    views_dir = lf_dir / "views"
    folder_times = (os.stat(lf_dir).st_mtime_ns, os.stat(views_dir).st_mtime_ns)
    for v in sorted(views_dir.iterdir()):
        shutil.copyfile(black_png, v)
    assert (os.stat(lf_dir).st_mtime_ns, os.stat(views_dir).st_mtime_ns) == folder_times
    black = batch.map(mean_colour, [lf_dir], cache_dir=caches)[0]
    np.testing.assert_array_equal(black, 0)  # it used to give the old, stale colour
    # A file added to the folder makes it stale too.
    stamp = os.stat(cache).st_mtime_ns
    (lf_dir / "views" / "notes.txt").write_text("new")
    batch.map(mean_colour, [lf_dir], cache_dir=caches)
    assert os.stat(cache).st_mtime_ns != stamp


def test_results_as_futures_and_as_a_dask_array(three_light_fields, tmp_path):
    import dask.array as da
    _, paths = three_light_fields
    listed = batch.map(focal_stack, paths, [20, 40], cache_dir=tmp_path / "c")
    stacked = batch.map(focal_stack, paths, [20, 40], cache_dir=tmp_path / "c", result="array")
    assert isinstance(stacked, da.Array) and stacked.shape == (3, 2, 48, 64, 3)
    np.testing.assert_array_equal(stacked.compute(), np.array(listed))
    with batch.local_client(workers=2, threads=1) as client:
        futures = batch.map(focal_stack, paths, [20, 40], client=client,
                            cache_dir=tmp_path / "c", result="futures")
        assert len(futures) == 3 and all(len(row) == 2 for row in futures)
        assert type(futures[0][0]).__name__ == "Future"
        np.testing.assert_array_equal(np.array(client.gather(futures)), np.array(listed))
        on_cluster = batch.map(depth_map, paths, client=client, cache_dir=tmp_path / "c",
                               result="array")
        assert on_cluster.shape == (3, 48, 64)
        np.testing.assert_array_equal(on_cluster.compute(), np.array(batch.map(
            depth_map, paths, cache_dir=tmp_path / "c")))
    with pytest.raises(ValueError, match="result: 'futures' needs a client"):
        batch.map(focal_stack, paths, result="futures")


def test_tiles_put_together_are_the_whole_render(sample):
    view = drlf.View(focus_depth=40, aperture="disc", aperture_size=4, size=(100, 70))
    whole = sample.render(view)
    picture = np.zeros_like(whole)
    regions = batch.tiles(100, 70, 32)
    assert len(regions) == 4 * 3 and regions[-1] == (96, 64, 4, 6)
    for x, y, w, h in regions:
        tile = sample.render(batch.tile_view(sample, view, (x, y, w, h)))
        assert tile.shape == (h, w, 3)
        picture[y:y + h, x:x + w] = tile
    np.testing.assert_allclose(picture, whole, rtol=0, atol=1e-6)


SCRIPT = """
from drlf import batch
{guard}
    with batch.local_client(workers=1, threads=1) as client:
        print("sum", client.submit(sum, [1, 2]).result(), flush=True)
"""


@pytest.mark.parametrize("guarded", [True, False])
def test_a_script_on_a_local_cluster(tmp_path, guarded):
    """With the __main__ guard it runs; without it, it stops at once with a message naming the
    line (it hung, restarting workers for minutes)."""
    import subprocess
    import sys
    script = tmp_path / "script.py"
    script.write_text(SCRIPT.format(guard='if __name__ == "__main__":' if guarded else "if True:"))
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(drlf.__file__)))
    p = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=env,
                       timeout=120, cwd=tmp_path, stdin=subprocess.DEVNULL)
    if guarded:
        assert p.returncode == 0 and "sum 3" in p.stdout, p.stderr[-3000:]
    else:
        assert p.returncode != 0
        last = p.stderr.strip().splitlines()[-1]
        assert last.startswith(f"RuntimeError: {script}:4: batch.local_client is started where") \
            and 'under `if __name__ == "__main__":`' in last, p.stderr[-3000:]


def test_the_docs_start_clusters_only_under_the_main_guard():
    """Every Python block of docs/python.md that starts a local cluster does so under
    `if __name__ == "__main__":`, so that it runs when pasted into a script."""
    import ast
    import re
    from conftest import ROOT
    with open(os.path.join(ROOT, "docs", "python.md")) as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
    checked = 0
    for block in blocks:
        tree = ast.parse(block)
        guards = [n for n in ast.walk(tree) if isinstance(n, ast.If) and batch._is_main_guard(n.test)]
        for call in ast.walk(tree):
            if isinstance(call, ast.Call) and getattr(call.func, "attr", "") == "local_client":
                assert any(g.lineno <= call.lineno <= g.end_lineno for g in guards), block
                checked += 1
    assert checked >= 1
