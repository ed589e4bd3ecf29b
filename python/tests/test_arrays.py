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


# Light fields from arrays, and the 5-D view of one (issue 30: arrays in, a 5-D view).

def test_from_arrays_shares_a_float32_array_and_renders_as_the_file_set(sample):
    codes = sample.array  # (8, 8, 72, 96, 3) uint8 sRGB codes
    assert codes.shape == (8, 8, 72, 96, 3) and not codes.flags.writeable
    linear = np.ascontiguousarray(drlf.to_linear(codes))
    P = np.array([c.P for c in sample.cameras])
    lf = drlf.LightField.from_arrays(linear, projections=P)
    assert lf.encoding == "linear" and lf.grid == (8, 8) and (lf.width, lf.height) == (96, 72)
    assert np.shares_memory(lf.array, linear) and np.shares_memory(lf[3, 4], linear)
    assert lf.array.__array_interface__["data"][0] == linear.__array_interface__["data"][0]
    np.testing.assert_array_equal(lf[3, 4], linear[3, 4])
    # The same pixels and cameras render the same picture.
    view = dict(focus_depth=40, aperture="disc", aperture_size=4)
    np.testing.assert_allclose(lf.render(**view), sample.render(**view), rtol=0, atol=2e-6)
    # uint8 codes are taken as sRGB and used in place too: the very same render.
    lf8 = drlf.LightField.from_arrays(np.ascontiguousarray(codes), projections=P)
    assert lf8.encoding == "srgb" and np.shares_memory(lf8.array, lf8[0, 0])
    np.testing.assert_array_equal(lf8.render(**view), sample.render(**view))


def test_from_arrays_lists_encodings_and_copies():
    rng = np.random.default_rng(3)
    a = rng.random((2, 3, 10, 12, 3))  # float64: converted to float32 copies
    lf = drlf.LightField.from_arrays(a)
    assert lf.array.dtype == np.float32 and not np.shares_memory(lf.array, a)
    np.testing.assert_allclose(lf[1, 2], a[1, 2], rtol=1e-6)
    rows = [[np.ascontiguousarray(a[r, c], dtype=np.float32) for c in range(3)] for r in range(2)]
    lf = drlf.LightField.from_arrays(rows)
    assert lf.grid == (2, 3) and np.shares_memory(lf[1, 2], rows[1][2])
    # Separate buffers: lf.array is a copy, read-only all the same.
    assert not np.shares_memory(lf.array, rows[0][0]) and not lf.array.flags.writeable
    np.testing.assert_array_equal(lf.array[1, 2], rows[1][2])
    # 16-bit linear codes: 65535 is 1.
    u16 = np.full((1, 2, 4, 4, 3), 65535, np.uint16)
    lf = drlf.LightField.from_arrays(u16, encoding="linear")
    np.testing.assert_allclose(lf.render(aperture="box", aperture_size=3), 1.0, atol=1e-6)
    # A strided uint8 array is copied, codes kept.
    codes = np.random.default_rng(2).integers(0, 256, (2, 2, 8, 10, 3), dtype=np.uint8)
    lf = drlf.LightField.from_arrays(codes[:, :, ::2, ::2])
    assert lf.encoding == "srgb" and not np.shares_memory(lf[1, 1], codes)
    np.testing.assert_array_equal(lf[1, 1], codes[1, 1, ::2, ::2])
    # (rows, cols, H, W): one channel.
    assert drlf.LightField.from_arrays(np.zeros((2, 2, 5, 6), np.float32))[0, 0].shape == (5, 6, 1)


def test_from_arrays_cameras_from_a_baseline_or_projections():
    a = np.zeros((3, 4, 16, 20, 3), np.float32)
    lf = drlf.LightField.from_arrays(a, baseline=2.5, focal_length=30)
    # Camera (r, c) at ((c - 1.5) * 2.5, (r - 1) * 2.5, 0), focal length 30 px.
    cam = lf[0, 0] is not None and lf.cameras[lf.camera_index((2, 3))]
    assert np.allclose(cam.centre, [1.5 * 2.5, 2.5, 0])
    assert cam.P[0, 0] == pytest.approx(30) and not lf.calibrated
    P = np.array([c.P for c in lf.cameras]).reshape(3, 4, 3, 4)
    lf2 = drlf.LightField.from_arrays(a, projections=P)
    assert lf2.calibrated
    for c, d in zip(lf.cameras, lf2.cameras):
        np.testing.assert_allclose(c.P, d.P)
    np.testing.assert_allclose(lf2.disparity_model.alpha, lf.disparity_model.alpha)


@pytest.mark.parametrize("args, kwargs, error, message", [
    ((np.zeros((2, 2, 4, 4, 3, 1), np.float32),), {}, ValueError, r"^views: expected a \(rows"),
    ((np.zeros((2, 2, 4, 4, 3), np.int64),), {}, TypeError, r"views: expected uint8, uint16"),
    ((np.zeros((2, 2, 4, 4, 7), np.float32),), {}, ValueError, r"^views: view \(0, 0\): expected"),
    (([[np.zeros((4, 4, 3))], [np.zeros((4, 5, 3))]],), {}, ValueError,
     r"^views: view \(1, 0\) is 4x5x3, view \(0, 0\) 4x4x3$"),
    (([[np.zeros((4, 4, 3))], []],), {}, ValueError, r"^views: row 1 has 0 views, row 0 has 1"),
    ((42,), {}, TypeError, r"views: expected a \(rows, cols, H, W, C\) array"),
    ((np.zeros((1, 2, 4, 4, 3)),), dict(baseline=-1), ValueError,
     r"^baseline: expected a camera spacing > 0, got -1$"),
    ((np.zeros((1, 2, 4, 4, 3)),), dict(baseline=float("nan")), ValueError, r"^baseline: "),
    ((np.zeros((1, 2, 4, 4, 3)),), dict(baseline="2"), TypeError, r"baseline: expected a number"),
    ((np.zeros((1, 2, 4, 4, 3)),), dict(encoding="gamma"), ValueError,
     r"^encoding: expected 'srgb' or 'linear', got 'gamma'$"),
    ((np.zeros((1, 2, 4, 4, 3)),), dict(projections=np.zeros((2, 3, 3))), ValueError,
     r"^projections: expected a \(1, 2, 3, 4\) or \(2, 3, 4\) array"),
    ((np.zeros((1, 2, 4, 4, 3)),), dict(projections=np.zeros((2, 3, 4))), ValueError,
     r"^projections: camera \(0, 0\): "),
    ((np.zeros((1, 2, 4, 4, 3)),), dict(projections=np.zeros((2, 3, 4)), baseline=1), TypeError,
     r"give projections, or baseline"),
])
def test_from_arrays_refuses_bad_input_naming_it(args, kwargs, error, message):
    with pytest.raises(error, match=message):
        drlf.LightField.from_arrays(*args, **kwargs)


def test_a_light_field_from_arrays_keeps_its_array_alive():
    a = np.random.default_rng(1).random((2, 2, 6, 6, 3)).astype(np.float32)
    expected = a.copy()
    lf = drlf.LightField.from_arrays(a)
    del a
    gc.collect()
    np.testing.assert_array_equal(lf.array, expected)
    view = lf[1, 1]
    del lf
    gc.collect()
    np.testing.assert_array_equal(view, expected[1, 1])


def test_array_of_a_cache_is_the_mapped_file_and_lf_indexes_like_it(sample, tmp_path):
    cache = tmp_path / "five.drlfcache"
    sample.write_cache(cache)
    lf = drlf.open(cache)
    a = lf.array
    assert a.shape == (8, 8, 72, 96, 3) and a.base is lf and not a.flags.writeable
    assert mapped_files(a) == [str(cache)] and np.shares_memory(a, lf.view(63))
    np.testing.assert_array_equal(a, np.stack(sample.views).reshape(a.shape))
    assert np.shares_memory(lf[2, 5], a) and lf[2, 5].base is lf
    np.testing.assert_array_equal(lf[2, 5], lf.view((2, 5)))
    np.testing.assert_array_equal(lf[-1, -1], lf.view(63))
    np.testing.assert_array_equal(lf[np.int64(1), np.int64(2)], lf.view((1, 2)))
    np.testing.assert_array_equal(lf[1], a[1])  # other keys index lf.array
    with pytest.raises(IndexError, match=r"camera \(8, 0\) outside the 8x8 grid"):
        lf[8, 0]
    # A decoded set holds each view apart: its lf.array is an equal, read-only copy.
    assert not np.shares_memory(sample.array, sample.view(0))
    np.testing.assert_array_equal(sample.array, a)


def test_the_light_field_constructor_says_how_to_make_one():
    with pytest.raises(TypeError, match=r"^LightField\(\): open one with drlf.open\(path\), or make "
                                        r"one of arrays with drlf.LightField.from_arrays"):
        drlf.LightField()  # was "No constructor defined!"
    lf = drlf.LightField.from_arrays(np.zeros((2, 3, 4, 5, 3), np.float32))
    assert repr(lf) == "<drlf.LightField in memory 2x3 views of 5x4 (arrays)>"
