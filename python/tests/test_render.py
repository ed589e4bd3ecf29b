"""Renders through Python against the command line, and the View <-> view.json round trip."""

import json
import os

import numpy as np
import pytest

import drlf
from conftest import run_cli

# Views as `drlf render` takes them; each is saved as view.json and rendered both ways.
VIEWS = {
    "default": {},
    "disc": dict(focus_depth=40, aperture="disc", aperture_size=5),
    "moved": dict(focus_depth=25, aperture="gaussian", aperture_size=4, position=(1.5, -0.5, -6),
                  look_at=(0, 0, 40), fov=55, size=(80, 60), vignetting="raw"),
    "raytrace": dict(focus_disparity=2.0, aperture="box", aperture_size=3, renderer="raytrace",
                     exclude=["3,4", (4, 4)]),
    "tilted": dict(focus_plane=((-20.75, 0.5, 47.5), (-0.819, 0, -0.574)), aperture_size=4),
    "planes": dict(focus_planes=(14, 110, 8), squash_to=3, aperture_size=3),
}


@pytest.mark.parametrize("name", sorted(VIEWS))
def test_render_equals_cli_for_the_same_view_file(name, sample, sample_dir, cli, tmp_path):
    view_file = tmp_path / "v.json"
    drlf.View(**VIEWS[name]).save(view_file)
    out = tmp_path / "cli.pfm"
    r = run_cli(cli, "render", sample_dir, "--view", view_file, "-o", out)
    assert r.returncode == 0, r.stderr
    expected = drlf.read_image(out)
    got = lf_render = sample.render(drlf.View.load(view_file))
    assert got.dtype == np.float32 and got.shape == expected.shape
    # The same library calls on the same float32 data: bit for bit (PFM holds float32 exactly).
    assert np.array_equal(got, expected)
    # A view file's path works as the view too.
    assert np.array_equal(sample.render(str(view_file)), lf_render)


def test_default_view_saved_by_cli_renders_the_same(sample, sample_dir, cli, tmp_path):
    # --save-view makes the camera and the default focus explicit; Python's resolve_view too.
    out, saved = tmp_path / "a.pfm", tmp_path / "saved.json"
    r = run_cli(cli, "render", sample_dir, "-o", out, "--aperture-size", "4", "--save-view", saved)
    assert r.returncode == 0, r.stderr
    assert np.array_equal(sample.render(drlf.View.load(saved)), drlf.read_image(out))
    mine = sample.resolve_view(drlf.View(aperture_size=4))
    assert mine.to_dict() == drlf.View.load(saved).to_dict()


def test_data_focal_scale_matches_the_cli(sample, sample_dir, cli, tmp_path):
    # Section 9.2: a view saved with --data-focal-scale renders on the light field scaled alike.
    out, saved = tmp_path / "a.pfm", tmp_path / "v.json"
    r = run_cli(cli, "render", sample_dir, "-o", out, "--data-focal-scale", "1.4",
                "--position", "0.5,0.5,3", "--focus-depth", "40", "--save-view", saved)
    assert r.returncode == 0, r.stderr
    assert json.loads(saved.read_text())["data_cameras"] == {"focal_scale": 1.4}
    scaled = sample.with_data_focal_scale(1.4)
    assert np.array_equal(scaled.render(str(saved)), drlf.read_image(out))
    # The pixels are shared; the model's disparities scale with the focal length.
    assert np.shares_memory(scaled.view(0), sample.view(0))
    assert scaled.disparity_model.alpha == pytest.approx(1.4 * sample.disparity_model.alpha)
    # A view made for scaled cameras refuses the light field as opened, naming the cure.
    with pytest.raises(ValueError, match="with_data_focal_scale"):
        sample.render(str(saved))
    assert scaled.resolve_view(focus_depth=40).to_dict()["data_cameras"] == {"focal_scale": 1.4}
    with pytest.raises(ValueError, match="scale"):
        sample.with_data_focal_scale(0)


def test_keywords_replace_fields_of_a_view(sample):
    v = drlf.View(focus_depth=40, aperture="disc", aperture_size=6)
    assert v.replace(aperture_size=3).aperture_size == 3 and v.aperture_size == 6
    assert np.array_equal(sample.render(v, aperture_size=3),
                          sample.render(focus_depth=40, aperture="disc", aperture_size=3))
    assert v.focus == {"type": "depth", "depth": 40.0}


def test_view_round_trips_through_json(tmp_path):
    v = drlf.View(focus_disparity=1.5, aperture="gaussian", aperture_size=7, position=(1, 2, -3),
                  exclude=[(0, 1)], renderer="raytrace")
    v.save(tmp_path / "v.json")
    data = json.loads((tmp_path / "v.json").read_text())
    assert data["drlf_view"] == 1 and data["aperture"]["shape"] == "gaussian"
    assert drlf.View.load(tmp_path / "v.json").to_dict() == v.to_dict()


def test_weights_on_request(sample):
    rgb, weight = sample.render(focus_depth=40, aperture_size=30, vignetting="raw", weights=True)
    assert rgb.shape == (72, 96, 3) and weight.shape == (72, 96) and weight.dtype == np.float32
    # An aperture wider than the 8x8 grid finds only part of its weight (Fig. 4-4).
    assert 0 < weight.min() and weight.max() < 1
    assert rgb.flags.owndata is False and rgb.flags.writeable  # handed over, no copy


def test_depth_map_array_is_the_same_focus_as_its_file(sample, sample_dir):
    depth_file = os.path.join(sample_dir, "depth", "depth_03_04.pfm")
    depth = drlf.read_image(depth_file)
    assert depth.shape == (72, 96) and depth.dtype == np.float32
    a = sample.render(camera_of=(3, 4), focus_depthmap=depth, depthmap_camera=(3, 4),
                      aperture_size=4)
    b = sample.render(camera_of=(3, 4), focus_depthmap=depth_file, depthmap_camera=(3, 4),
                      aperture_size=4)
    assert np.array_equal(a, b)


def test_aperture_array_is_the_same_filter_as_its_file(sample, tmp_path):
    y, x = np.mgrid[-1:1:33j, -1:1:33j]
    mask = (x * x + y * y <= 1).astype(np.float32)  # 0 and 1: the same in sRGB and linear
    drlf.write_image(tmp_path / "disc.png", mask)
    a = sample.render(focus_depth=40, aperture=mask, aperture_size=5)
    b = sample.render(focus_depth=40, aperture=str(tmp_path / "disc.png"), aperture_size=5)
    assert np.array_equal(a, b)


def test_renders_are_deterministic_across_threads(sample):
    from concurrent.futures import ThreadPoolExecutor

    kwargs = dict(focus_depth=30, aperture="disc", aperture_size=5)
    one = sample.render(**kwargs)
    with ThreadPoolExecutor(4) as pool:  # the GIL is released: these run at once
        for got in pool.map(lambda _: sample.render(**kwargs), range(4)):
            assert np.array_equal(got, one)
