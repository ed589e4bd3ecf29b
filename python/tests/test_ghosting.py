"""The ghosting measure through Python (lf.ghosting), against drlf ghosting and the ground truth."""

import json
import os

import numpy as np
import pytest

import drlf
from conftest import run_cli

WIDE = dict(focus_depth=400, aperture="disc", aperture_size=6)
WIDE_FLAGS = ["--focus-depth", 400, "--aperture", "disc", "--aperture-size", 6]


def test_ghosting_matches_the_cli_and_its_map(sample, sample_dir, cli):
    r = sample.ghosting(**WIDE)
    assert 0 < r["energy"] < 1 and 0.1 < r["fraction"] <= 1
    assert r["map"].shape == (72, 96) and r["image"].shape == (72, 96, 3)
    measured = np.isfinite(r["map"])
    assert measured.sum() == r["pixels"]
    # The map's mean over the measured pixels is G.
    assert r["map"][measured].mean() == pytest.approx(r["energy"], rel=1e-5)
    assert np.array_equal(r["image"], sample.render(**WIDE))
    c = run_cli(cli, "ghosting", sample_dir, "--json", *WIDE_FLAGS)
    assert c.returncode == 0, c.stderr
    j = json.loads(c.stdout)
    assert j["energy"] == pytest.approx(r["energy"], rel=1e-9)
    assert j["pixels"] == r["pixels"]


def test_focused_on_the_true_surface_nothing_is_defocused(sample, sample_dir):
    view = sample.ghosting(**WIDE)["view"]
    grid = sample.cameras[view].grid
    depth_file = os.path.join(sample_dir, "depth", "depth_%02d_%02d.pfm" % grid)
    z = drlf.read_image(depth_file)
    truth = np.vectorize(sample.disparity_model.disparity_from_depth)(z).astype(np.float32)
    far = sample.ghosting(disparity_map=truth, **WIDE)
    assert far["fraction"] > 0.1 and far["view"] == view
    # Focused on the scene's own surface (the same camera's true depth), no ray is defocused.
    on = sample.ghosting(disparity_map=truth, focus_depthmap=depth_file,
                         depthmap_camera="%d,%d" % grid, aperture="disc", aperture_size=6)
    assert on["pixels"] == 0 and on["energy"] == 0
    # A higher threshold measures fewer pixels.
    assert sample.ghosting(disparity_map=truth, threshold=3, **WIDE)["pixels"] < far["pixels"]


def test_ghosting_refuses_bad_input_naming_it(sample):
    with pytest.raises(ValueError, match="threshold"):
        sample.ghosting(threshold=float("nan"), **WIDE)
    with pytest.raises(ValueError, match="disparity_map"):
        sample.ghosting(disparity_map=np.zeros((72, 96, 3), np.float32), **WIDE)
    with pytest.raises(Exception, match="disparity"):
        sample.ghosting(disparity_map=np.zeros((10, 10), np.float32), **WIDE)
