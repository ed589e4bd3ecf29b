"""The light field's views are NumPy arrays onto the library's storage, without a copy."""

import gc
import pickle

import numpy as np
import pytest

import drlf


def test_metadata(sample):
    assert len(sample) == 64 and sample.grid == (8, 8)
    assert (sample.width, sample.height) == (96, 72)
    assert sample.calibrated and sample.format == "manifest"
    cam = sample.cameras[sample.camera_index((2, 5))]
    assert cam.grid == (2, 5) and cam.P.shape == (3, 4)
    # The sample's cameras sit at (col - 3.5, row - 3.5, 0), one unit apart (synthetic.h).
    assert np.allclose(cam.centre, [1.5, -1.5, 0])
    assert np.allclose(np.linalg.norm(sample.surface.s_axis), 1)
    # A point at depth z has disparity alpha / z + beta; beta = 0 for cameras looking along z.
    d = sample.disparity_model
    assert d.disparity_from_depth(float("inf")) == pytest.approx(d.beta)
    assert d.depth_from_disparity(d.disparity_from_depth(40)) == pytest.approx(40)


def test_views_share_memory_with_the_library(sample):
    a = sample.view((2, 5))
    b = sample.views[sample.camera_index((2, 5))]
    assert a.shape == (72, 96, 3) and a.dtype == np.uint8 and sample.encoding == "srgb"
    assert a.base is sample and not a.flags.owndata and not a.flags.writeable
    # Two accessors, one storage: the same pixels, not copies of them.
    assert np.shares_memory(a, b)
    assert a.__array_interface__["data"][0] == b.__array_interface__["data"][0]
    with pytest.raises(ValueError):
        a[0, 0, 0] = 1


def test_an_array_keeps_its_light_field_alive(sample_dir):
    lf = drlf.open(sample_dir)
    view = lf.view(0)
    expected = view.copy()
    del lf
    gc.collect()
    assert np.array_equal(view, expected)


def mapped_files(array):
    """The files mapped at the array's address in this process (/proc/self/maps)."""
    address = array.__array_interface__["data"][0]
    files = []
    with open("/proc/self/maps") as maps:
        for line in maps:
            parts = line.split()
            lo, hi = (int(x, 16) for x in parts[0].split("-"))
            if lo <= address < hi and len(parts) >= 6:
                files.append(parts[5])
    return files


def test_cache_views_are_the_memory_mapped_file(sample, tmp_path):
    cache = tmp_path / "sample.drlfcache"
    sample.write_cache(cache)
    lf = drlf.open(cache)
    assert lf.cache == str(cache) and sample.cache is None
    for i in (0, 27, 63):
        v = lf.view(i)
        assert np.array_equal(v, sample.view(i))
        assert v.base is lf and not v.flags.writeable
        # The array points into the mapping of the cache file itself: no copy was made.
        assert mapped_files(v) == [str(cache)]
        assert np.shares_memory(v, lf.views[i])
    with pytest.raises(FileExistsError):
        sample.write_cache(cache)


def test_a_light_field_pickles_by_its_cache(sample, tmp_path):
    cache = tmp_path / "p.drlfcache"
    sample.write_cache(cache)
    lf = pickle.loads(pickle.dumps(drlf.open(cache)))
    assert lf.cache == str(cache) and np.array_equal(lf.view(5), sample.view(5))
