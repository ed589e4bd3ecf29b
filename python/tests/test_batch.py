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
    caches = sorted(os.listdir(tmp_path / "c2"))
    assert len(caches) == 3 and all(c.endswith(".drlfcache") for c in caches)
    assert drlf.open(os.path.join(tmp_path / "c2", caches[0])).cache is not None
