"""Posed captures from Python (docs/formats.md, posed captures): drlf.open reads a pose list with
data_fov= as `drlf --data-fov` does, refuses one without it naming the keyword, and renders it."""

import numpy as np
import pytest

import drlf
from conftest import run_cli, shared_data


def test_a_pose_list_opens_with_its_field_of_view_and_renders(cli):
    path = shared_data("aos-conifer-10")
    lf = drlf.open(path, data_fov=50)
    assert len(lf) == 10
    assert lf.grid is None and all(c.grid is None for c in lf.cameras)
    with pytest.raises(ValueError, match="^data_fov: .*states no field of view"):
        drlf.open(path)
    with pytest.raises(ValueError, match="^data_fov: expected a field of view in \\(0, 180\\)"):
        drlf.open(path, data_fov=200)
    image = lf.render(drlf.View(focus_depth=20, aperture="disc", aperture_size=6, size=(96, 96)))
    assert image.shape == (96, 96, 3) and np.isfinite(image).all() and image.mean() > 0.01
    p = run_cli(cli, "info", path, "--data-fov", "50")
    assert p.returncode == 0, p.stderr
    assert "format           poses" in p.stdout
    p = run_cli(cli, "info", path)
    assert p.returncode == 1 and "--data-fov: " in p.stderr, p.stderr


def test_a_synthetic_posed_capture_opens_as_llff_and_colmap(tmp_path, cli):
    out = tmp_path / "arc"
    drlf.synth(out, rows=2, cols=3, size=(48, 36), supersample=1, layout="handheld", seed=3)
    assert (out / "poses_bounds.npy").is_file() and (out / "sparse" / "0" / "images.txt").is_file()
    llff = drlf.open(out)
    colmap = drlf.open(out, format="colmap")
    assert len(llff) == len(colmap) == 6 and llff.grid is None
    for a, b in zip(llff.cameras, colmap.cameras):
        pa, pb = np.asarray(a.P), np.asarray(b.P)
        np.testing.assert_allclose(pa, pb, rtol=1e-7, atol=1e-7 * np.abs(pa).max())
        np.testing.assert_allclose(a.centre, b.centre, atol=1e-9)
    image = llff.render(drlf.View(size=(48, 36)))  # the defaults: mean pose, mid-range focus
    assert image.shape == (36, 48, 3) and np.isfinite(image).all() and image.mean() > 0.01
    with pytest.raises(ValueError, match="^layout: expected grid, jittered, handheld or flight"):
        drlf.synth(tmp_path / "x", rows=2, cols=2, size=(8, 8), layout="spiral")
    p = run_cli(cli, "synth", "-o", str(tmp_path / "flight"), "--layout", "flight", "--rows", "1",
                "--cols", "4", "--size", "40x30", "--supersample", "1")
    assert p.returncode == 0, p.stderr
    p = run_cli(cli, "info", str(tmp_path / "flight"), "--format", "colmap")
    assert p.returncode == 0, p.stderr
    assert "format           colmap" in p.stdout and "unstructured" in p.stdout
    assert "default aperture a disc" in p.stdout
    p = run_cli(cli, "synth", "-o", str(tmp_path / "bad"), "--layout", "spiral")
    assert p.returncode != 0 and "--layout: expected grid, jittered, handheld or flight" in p.stderr
    assert not (tmp_path / "bad").exists()
