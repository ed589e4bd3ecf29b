"""Arguments as a NumPy user gives them (issue 30): NumPy integers wherever ints go, TypeError for
a wrong type, ValueError naming the keyword for a bad value or shape, keywords named by one rule
from the flags, real signatures, and Views that compare, come from dicts and pickle."""

import inspect
import pickle
import warnings

import numpy as np
import pytest

import drlf


def test_numpy_integers_are_integers(sample):
    np.testing.assert_array_equal(sample.view(np.int64(3)), sample.view(3))
    np.testing.assert_array_equal(sample.view((np.int32(1), np.uint8(2))), sample.view((1, 2)))
    np.testing.assert_array_equal(sample.view(np.array(5)), sample.view(5))  # a 0-d array
    assert sample.camera_index(np.array([2, 5])) == sample.camera_index((2, 5))
    a = sample.render(camera_of=np.int64(3), exclude=np.array([1, 2]), size=(np.int64(64),) * 2)
    b = sample.render(camera_of=3, exclude=[1, 2], size=(64, 64))
    assert a.shape == (64, 64, 3)
    np.testing.assert_array_equal(a, b)
    c = sample.render(exclude=np.array([[1, 2], [3, 4]]), aperture_size=3)
    np.testing.assert_array_equal(c, sample.render(exclude=[(1, 2), (3, 4)], aperture_size=3))
    assert drlf.View(focus_planes=np.int64(5)).to_dict()["focus"]["count"] == 5
    # A bool is not a camera, nor a float.
    with pytest.raises(ValueError, match="^camera: expected a camera, got a bool"):
        sample.view(True)
    with pytest.raises(ValueError, match=r"^size: expected an integer, got 64\.5"):
        drlf.View(size=(64.5, 64))


def test_wrong_types_are_type_errors(sample):
    with pytest.raises(TypeError, match=r"^view: expected a drlf.View, a view file's path or None, "
                                        r"got <class 'int'>$"):
        sample.render(42)  # was RuntimeError "Unable to cast Python instance..."
    with pytest.raises(TypeError, match="^view: expected a drlf.View"):
        sample.resolve_view(3.5)


def test_an_array_of_the_wrong_shape_is_a_value_error_naming_the_keyword(sample):
    with pytest.raises(ValueError, match=r"^focus_depthmap: the map is 5x5, but the desired camera "
                                         r"is 96x72$"):
        sample.render(focus_depthmap=np.ones((5, 5), np.float32))  # was OSError "in memory: ..."
    with pytest.raises(ValueError, match=r"^focus_disparitymap: the map is 5x5"):
        sample.render(focus_disparitymap=np.ones((5, 5), np.float32))


@pytest.mark.parametrize("mask, message", [
    (np.full((5, 5), np.nan), r"^aperture: the filter array has NaN at \(0, 0\): expected finite"),
    (np.where(np.eye(5) > 0, np.inf, 1.0), r"^aperture: the filter array has an infinite value at "
                                           r"\(0, 0\)"),
    (-np.ones((5, 5)), r"^aperture: the filter array has a negative weight, -1\.0, at \(0, 0\): "
                       r"expected weights >= 0$"),
    (np.zeros((5, 5)), r"^aperture: aperture filter image is all zero"),
])
def test_a_bad_aperture_mask_says_what_is_wrong(sample, mask, message):
    with pytest.raises(ValueError, match=message):
        sample.render(aperture=mask, aperture_size=4)


def test_an_unknown_aperture_name_lists_the_shapes():
    with pytest.raises(ValueError, match=r"^aperture: expected box, tent, gaussian or disc, or an "
                                         r"image file, got 'hexagon'"):
        drlf.View(aperture="hexagon")


# The rule: a keyword is its flag without the leading dashes, '-' read as '_'. The exceptions,
# each with its reason:
EXCEPTIONS = {
    # A negated switch: the keyword is the positive option (refine=False is --no-refine).
    ("depth", "--no-refine"): "refine",
    # `drlf autofocus --planes near:far:n` is a range of depths; lf.depth's planes is a count
    # (--planes 64), and lf.scores and lf.focal_surface_set call the same range depths.
    ("autofocus", "--planes"): "depths",
    # --disparity near:far:n is a range of disparities, not one (as lf.scores' disparities).
    ("autofocus", "--disparity"): "disparities",
}


def schema_names():
    """Every option set drlf.schema knows, as its message for an unknown one lists them."""
    import re
    with pytest.raises(ValueError) as e:
        drlf.schema("")
    listed = re.match(r"^name: expected (.*), got ''$", str(e.value)).group(1)
    return listed.replace(" or ", ", ").split(", ")


def test_the_rule_covers_every_option_set():
    assert {"view", "depth", "autofocus"} <= set(schema_names())
    pairs = sum(1 for name in schema_names() for row in drlf.schema(name)
                if row["flag"] and row["keyword"])
    assert pairs > 40  # the rule below is held over each (a set without keywords has none)


@pytest.mark.parametrize("name", schema_names())
def test_every_keyword_is_its_flag_by_one_rule(name):
    for row in drlf.schema(name):
        if not (row["flag"] and row["keyword"]):
            continue
        expected = EXCEPTIONS.get((name, row["flag"]),
                                  row["flag"].lstrip("-").replace("-", "_"))
        assert row["keyword"] == expected, (row["path"], row["flag"], row["keyword"])


def test_the_keywords_before_the_rule_still_work_and_warn(sample):
    depth = np.full((72, 96), 40.0, np.float32)
    with pytest.warns(DeprecationWarning, match="focus_depth_map is deprecated: use focus_depthmap"):
        old = drlf.View(focus_depth_map=depth, focus_map_camera=3)
    new = drlf.View(focus_depthmap=depth, depthmap_camera=3)
    assert old == new
    with pytest.warns(DeprecationWarning, match="planes_by_disparity"):
        drlf.View(focus_planes=(1, 2, 3), planes_by_disparity=True)
    with pytest.raises(TypeError, match="both focus_depth_map and focus_depthmap"):
        drlf.View(focus_depth_map=depth, focus_depthmap=depth)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        drlf.View(focus_depthmap=depth)  # the new name does not warn


def test_signatures_are_real():
    sig = inspect.signature(drlf.open)
    assert list(sig.parameters) == ["path", "kwargs"]
    sig = inspect.signature(drlf.synth)
    assert sig.parameters["rows"].default == 16 and sig.parameters["size"].default == (320, 240)
    sig = inspect.signature(drlf.LightField.depth)
    assert sig.parameters["planes"].default == 64
    assert sig.parameters["range"].kind is inspect.Parameter.KEYWORD_ONLY
    # The view's keywords, from the schema, keyword-only with default None.
    keywords = {r["keyword"] for r in drlf.schema("view") if r["keyword"]}
    for f in (drlf.View, drlf.View.replace, drlf.LightField.render):
        params = inspect.signature(f).parameters
        assert keywords <= set(params), f
        assert all(params[k].kind is inspect.Parameter.KEYWORD_ONLY and params[k].default is None
                   for k in keywords)
    lf = drlf.LightField.from_arrays(np.zeros((1, 2, 4, 4, 3), np.float32))
    assert list(inspect.signature(lf.render).parameters)[:2] == ["view", "weights"]
    assert "self" not in inspect.signature(drlf.View).parameters
    # Every public function and method of the core has one.
    for name in dir(drlf._drlf):
        obj = getattr(drlf._drlf, name)
        members = [obj] if callable(obj) and not isinstance(obj, type) else []
        if isinstance(obj, type):
            members = [getattr(obj, k) for k, v in vars(obj).items()
                       if (not k.startswith("_") or k == "__init__") and callable(v)]
        for f in members:
            inspect.signature(f)  # raises ValueError where there is none
    # Importing again leaves them as they are.
    import importlib
    before = drlf.LightField.render.__text_signature__
    importlib.reload(drlf)
    assert drlf.LightField.render.__text_signature__ == before
    # help() still shows the doc after the signature.
    assert drlf.LightField.render.__doc__.lstrip().startswith("render(self: drlf._drlf.LightField")


def test_views_compare_by_value():
    assert drlf.View(aperture_size=3) == drlf.View(aperture_size=3)  # they used to differ
    assert drlf.View(aperture_size=3) != drlf.View(aperture_size=4)
    mask = np.ones((3, 3), np.float32)
    assert drlf.View(aperture=mask) == drlf.View(aperture=mask.copy())
    assert drlf.View(aperture=mask) != drlf.View(aperture=2 * mask)
    # A view without an aperture takes the data set's; one with the default tent does not.
    assert drlf.View() != drlf.View(aperture="tent", aperture_size=2)
    assert drlf.View() != "View()"


def test_from_dict_is_to_dicts_inverse(tmp_path):
    v = drlf.View(focus_depth=40, aperture="disc", aperture_size=8, position=(2, 1, -10),
                  look_at=(0, 0, 40), exclude=[(1, 1)])
    assert drlf.View.from_dict(v.to_dict()) == v
    v.save(tmp_path / "v.json")
    import json
    assert drlf.View.from_dict(json.loads((tmp_path / "v.json").read_text())) == \
        drlf.View.load(tmp_path / "v.json")
    d = v.to_dict()
    d["aperture"]["size"] = -3
    with pytest.raises(ValueError, match=r"^view: aperture.size: "):
        drlf.View.from_dict(d)


def test_views_holding_arrays_pickle(sample):
    depth = np.full((72, 96), 40.0, np.float32)
    mask = np.outer(np.hanning(7), np.hanning(7)).astype(np.float32) + 0.01
    v = drlf.View(focus_depthmap=depth, aperture=mask, aperture_size=4)
    w = pickle.loads(pickle.dumps(v))  # it raised: a view holding an array could not be written
    assert w == v
    np.testing.assert_array_equal(sample.render(w), sample.render(v))
    plain = drlf.View(focus_disparity=0.5)
    assert pickle.loads(pickle.dumps(plain)) == plain
