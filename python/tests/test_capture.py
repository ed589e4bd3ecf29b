"""Capture preprocessing, rectification and radiance images through Python: against the
command line for the same inputs, and against values known by construction."""

import json
import os

import numpy as np
import pytest

import drlf
from conftest import run_cli


def psnr(a, b):
    mse = float(np.mean((np.asarray(a, np.float64) - np.asarray(b, np.float64)) ** 2))
    return 10 * np.log10(1.0 / mse) if mse > 0 else float("inf")


def test_demosaic_recovers_a_view_and_beats_the_thesis_2x2(sample):
    rgb = np.clip(np.asarray(sample.views[0], np.float32) / 255.0, 0, 1) ** 2.2  # ~linear
    mosaic = drlf.mosaic(rgb, "grbg")
    assert mosaic.shape == rgb.shape[:2] and mosaic.dtype == np.float32
    # Each pixel keeps its filter's colour: green at (0, 0) of GRBG, red at (1, 0).
    assert mosaic[0, 0] == rgb[0, 0, 1] and mosaic[0, 1] == rgb[0, 1, 0]
    good = drlf.demosaic(mosaic, "grbg", "directional")
    rough = drlf.demosaic(mosaic, "grbg", "2x2")
    assert good.shape == rgb.shape
    assert psnr(good[2:-2, 2:-2], rgb[2:-2, 2:-2]) > psnr(rough[2:-2, 2:-2], rgb[2:-2, 2:-2]) + 1
    with pytest.raises(ValueError, match="pattern"):
        drlf.demosaic(mosaic, "rgbx")
    with pytest.raises(ValueError, match="method"):
        drlf.demosaic(mosaic, "grbg", "magic")


def test_correct_frame_undoes_dark_and_vignetting_exactly():
    rng = np.random.default_rng(3)
    h, w = 40, 50
    scene = rng.uniform(0.1, 0.6, (h, w)).astype(np.float32)
    dark = rng.uniform(0.01, 0.03, (h, w)).astype(np.float32)
    yy, xx = np.mgrid[0:h, 0:w]
    vignette = (1 - 0.4 * ((xx - w / 2) ** 2 + (yy - h / 2) ** 2) / (w * w / 4)).astype(np.float32)
    raw = dark + vignette * scene
    flat = dark + vignette * np.float32(0.8)
    out = drlf.correct_frame(raw, dark=dark, flat=flat, flat_target=0.8)
    assert out.shape == (h, w)
    np.testing.assert_allclose(out, scene, rtol=1e-4, atol=1e-5)
    np.testing.assert_allclose(drlf.correct_frame(raw, dark=dark), vignette * scene, atol=1e-6)
    with pytest.raises(ValueError, match="dark"):
        drlf.correct_frame(raw, dark=dark[:10])
    with pytest.raises(ValueError, match="flat_target"):
        drlf.correct_frame(raw, flat_target=0.5)


def test_radiance_image_is_tight_on_the_surface_and_spread_off_it(sample):
    # The centre pixel of the default view sees the back wall (depth 110 in the built-in scene).
    on = sample.radiance(48, 36, focus_depth=110)
    off = sample.radiance(48, 36, focus_depth=20)
    assert on["image"].shape == (8, 8, 3) and on["valid"].shape == (8, 8)
    assert on["valid"].sum() > 32
    assert on["cost"] < off["cost"]
    assert on["score"] > off["score"]
    with pytest.raises(ValueError):
        sample.radiance(-1, 5)


def test_rectify_equals_the_cli(sample, sample_dir, cli, tmp_path):
    r = run_cli(cli, "rectify", sample_dir, "-o", tmp_path / "rect")
    assert r.returncode == 0, r.stderr
    with open(tmp_path / "rect" / "lightfield.json") as f:
        manifest = json.load(f)
    lf, info = sample.rectify()
    assert info["focal_px"] > 0 and info["focal_source"]
    assert len(lf.cameras) == len(manifest["cameras"]) == len(sample.cameras)
    for cam, entry in zip(lf.cameras, manifest["cameras"]):
        np.testing.assert_allclose(cam.P, np.asarray(entry["P"]), rtol=1e-9, atol=1e-9)
    # The rectified light field renders like any other.
    assert lf.render(focus_depth=40).shape == sample.render(focus_depth=40).shape
