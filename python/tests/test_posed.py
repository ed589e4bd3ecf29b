"""Posed captures from Python (docs/cli.md "Posed captures"): drlf.open reads a pose list with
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
