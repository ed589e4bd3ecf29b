"""Analyses through Python: depth from focus and the HCI metrics, auto-focus, EPIs, spectra."""

import os

import numpy as np
import pytest

import drlf
from conftest import run_cli, shared_data


def test_hci_metrics_are_the_benchmark_definitions():
    rng = np.random.default_rng(3)
    truth = rng.uniform(-2, 2, (60, 70)).astype(np.float32)
    assert drlf.evaluate_disparity(truth, truth)["bad_pixel_percent"] == 0
    off = truth + np.float32(0.1)
    e = drlf.evaluate_disparity(off, truth, threshold=0.07, border=15)
    # Every pixel is 0.1 off: all bad, MSE*100 = 100 * 0.01; the border frame is left out.
    assert e["bad_pixel_percent"] == 100 and e["pixels"] == 30 * 40
    assert e["mse_x100"] == pytest.approx(1.0, rel=1e-5)
    half = truth.copy()
    half[:, 35:] += 0.5
    assert drlf.evaluate_disparity(half, truth, border=0)["bad_pixel_percent"] == pytest.approx(50)


def test_depth_matches_ground_truth_and_the_cli(sample, sample_dir, cli, tmp_path):
    r = sample.depth(planes=24)
    centre = sample.cameras[r["view"]]
    truth_z = drlf.read_image(os.path.join(sample_dir, "depth",
                                           "depth_%02d_%02d.pfm" % centre.grid))
    truth = np.vectorize(sample.disparity_model.disparity_from_depth)(truth_z).astype(np.float32)
    e = drlf.evaluate_disparity(r["disparity"], truth, threshold=0.3, border=8)
    # An independent ground truth (the ray caster's z): most pixels within 0.3 px of it.
    assert e["bad_pixel_percent"] < 20, e
    assert r["disparity"].shape == (72, 96) and r["confidence"].max() <= 1
    # Against `drlf depth`, the whole pipeline (the weighted median too: it is repeatable, so
    # this process's later calls match the CLI's first).
    out = tmp_path / "d.pfm"
    c = run_cli(cli, "depth", sample_dir, "-o", out, "--planes", 24, "--no-png")
    assert c.returncode == 0, c.stderr
    mine = sample.depth(planes=24)["disparity"]
    assert np.array_equal(mine, drlf.read_image(out), equal_nan=True)
    assert np.array_equal(mine, sample.depth(planes=24)["disparity"], equal_nan=True)


def check_depth_option(sample, sample_dir, cli, out, flags, kwargs, bad):
    """`drlf depth` with flags equals lf.depth(**kwargs), which differs from the default map; each
    of the bad keyword sets is refused with a ValueError naming its first key."""
    c = run_cli(cli, "depth", sample_dir, "-o", out, "--planes", 24, "--no-png", *flags)
    assert c.returncode == 0, c.stderr
    mine = sample.depth(planes=24, **kwargs)["disparity"]
    assert np.array_equal(mine, drlf.read_image(out), equal_nan=True)
    assert not np.array_equal(mine, sample.depth(planes=24)["disparity"], equal_nan=True)
    for b in bad:
        with pytest.raises(ValueError, match=next(iter(b))):
            sample.depth(planes=8, **b)


def test_depth_focus_cue_matches_the_cli_and_refuses_bad_weights(sample, sample_dir, cli,
                                                                  tmp_path):
    check_depth_option(sample, sample_dir, cli, tmp_path / "f.pfm",
                       ["--focus-cue", 0.3, "--focus-radius", 2],
                       {"focus_cue": 0.3, "focus_radius": 2},
                       [{"focus_cue": 1.5}, {"focus_cue": float("nan")}, {"focus_radius": -1},
                        {"focus_cue": 0.5, "method": "wta"}])


def test_depth_window_and_median_keep_match_the_cli(sample, sample_dir, cli, tmp_path):
    check_depth_option(sample, sample_dir, cli, tmp_path / "w.pfm",
                       ["--deviation-window", 0, "--median-keep", 0],
                       {"deviation_window": 0, "median_keep": 0},
                       [{"deviation_window": 9}, {"deviation_window": -1}, {"median_keep": -1.0},
                        {"median_keep": float("nan")}])


def test_autofocus_finds_the_middle_panel(sample):
    # The middle panel (z = 40) fills the centre right of the default view (synthetic.h).
    r = sample.autofocus(region=(50, 26, 20, 20), depths=(20, 80, 25))
    assert r["depths"][r["best"]] == pytest.approx(40, rel=0.08), r
    assert r["energy"].shape == (25,) and r["best"] in r["n_best"]


def test_click_to_focus(sample):
    f = sample.click_to_focus(60, 36, depths=(14, 110, 40))
    assert f is not None and f["depth"] == pytest.approx(40, rel=0.05), f


def test_epi_rows_are_the_views_rows(sample):
    e = sample.epi(row=3, v=30)
    assert e["image"].shape == (8, 96, 3) and e["image"].dtype == np.uint8
    for k, cam in enumerate(e["cameras"]):
        assert np.array_equal(e["image"][k], sample.view(cam)[30])
    f = sample.epi(row=3, v=30, focus_disparity=1.0)
    assert f["image"].dtype == np.float32 and f["image"].shape == (8, 96, 3)


def test_spectrum_of_a_sheared_pattern_finds_its_disparity():
    # I(u, s) = g(u + d s): its spectrum lies on k_s = d k_u (Appendix A).
    d = 0.75
    u = np.arange(128)[None, :]
    s = np.arange(32)[:, None]
    epi = np.cos(2 * np.pi * (u + d * s) / 16) + 0.5 * np.cos(2 * np.pi * (u + d * s) / 9)
    power = drlf.power_spectrum(epi)
    assert power.shape == (32, 128)
    assert drlf.dominant_disparity(power, -2, 2, 0.01) == pytest.approx(d, abs=0.05)


def test_scores_and_plane_set(sample):
    s = sample.scores(depths=(20, 80, 6))
    assert s["score"].shape == (6, 72, 96) and 0 <= s["score"].min() <= s["score"].max() <= 1
    p = sample.focal_surface_set(depths=(14, 110, 12), squash_to=3)
    assert p["score"].shape == (3, 72, 96) and len(p["depths"]) == 3


def test_real_data_render_equals_cli(cli, tmp_path):
    path = shared_data("stanford-lego-knights-17x17")
    lf = drlf.open(path)
    assert lf.grid == (17, 17) and lf.format == "stanford"
    view = drlf.View(focus_disparity=1, aperture="disc", aperture_size=8, size=(128, 128))
    view.save(tmp_path / "v.json")
    r = run_cli(cli, "render", path, "--view", tmp_path / "v.json", "-o", tmp_path / "k.pfm")
    assert r.returncode == 0, r.stderr
    assert np.array_equal(lf.render(view), drlf.read_image(tmp_path / "k.pfm"))
