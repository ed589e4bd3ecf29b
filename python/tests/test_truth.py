"""`drlf truth` (docs/cli.md): the exact picture of a view of a synthetic set. Its thin lens is
what `drlf render` approximates with the data cameras, so the render of the same view through
dense cameras is close to it and far from the unblurred picture; its pinhole view is a data
camera's own view where the desired camera is that data camera. (The convergence of the render
to the thin lens as the cameras grow denser is thin_lens_test's.)"""

import numpy as np

import drlf
from conftest import run_cli


def psnr(a, b):
    return 10 * np.log10(1.0 / np.mean((np.asarray(a, float) - np.asarray(b, float)) ** 2))


def test_truth_is_the_limit_the_render_approaches(tmp_path, cli):
    dense = tmp_path / "dense"
    drlf.synth(dense, rows=9, cols=9, size=(64, 48), supersample=2)
    view = ["--focus-depth", "40", "--aperture", "disc", "--aperture-size", "8",
            "--size", "64x48"]
    p = run_cli(cli, "truth", str(dense), "-o", str(tmp_path / "truth.exr"), "--lens-samples",
                "24", *view)
    assert p.returncode == 0, p.stderr
    p = run_cli(cli, "render", str(dense), "-o", str(tmp_path / "render.exr"), *view)
    assert p.returncode == 0, p.stderr
    truth = drlf.read_image(tmp_path / "truth.exr")
    render = drlf.read_image(tmp_path / "render.exr")
    assert truth.shape == render.shape == (48, 64, 3)
    close = psnr(truth, render)
    # Against a render with a pinhole-sized aperture: the truth is blurred, and its blur is the
    # wide render's.
    p = run_cli(cli, "render", str(dense), "-o", str(tmp_path / "pin.exr"), "--focus-depth", "40",
                "--aperture", "tent", "--aperture-size", "2", "--size", "64x48")
    assert p.returncode == 0, p.stderr
    assert close > psnr(truth, drlf.read_image(tmp_path / "pin.exr")) + 3, close
    assert close > 28, close


def test_pinhole_truth_is_the_data_cameras_view_with_its_depth(tmp_path, cli):
    s = tmp_path / "s"
    drlf.synth(s, rows=3, cols=3, size=(48, 36), supersample=4)
    p = run_cli(cli, "truth", str(s), "-o", str(tmp_path / "v.png"), "--pinhole", "--camera-of",
                "1,1", "--depth", str(tmp_path / "d.pfm"))
    assert p.returncode == 0, p.stderr
    mine = drlf.read_image(tmp_path / "v.png").astype(float)
    view = drlf.read_image(s / "views" / "view_01_01.png").astype(float)
    assert np.abs(mine - view).max() <= 1  # the same ray cast, both 4x4 supersampled
    depth = drlf.read_image(tmp_path / "d.pfm")
    truth = drlf.read_image(s / "depth" / "depth_01_01.pfm")
    np.testing.assert_allclose(depth, truth, rtol=1e-5)


def test_truth_refuses_what_it_cannot_cast(tmp_path, cli):
    s = tmp_path / "s"
    drlf.synth(s, rows=2, cols=2, size=(16, 12), supersample=1)
    (s / "scene.json").unlink()
    p = run_cli(cli, "truth", str(s), "-o", str(tmp_path / "t.png"))
    assert p.returncode == 1 and "no scene.json" in p.stderr, p.stderr
    assert not (tmp_path / "t.png").exists()
    s2 = tmp_path / "s2"
    drlf.synth(s2, rows=2, cols=2, size=(16, 12), supersample=1)
    p = run_cli(cli, "truth", str(s2), "-o", str(tmp_path / "t.png"), "--depth", "d.pfm")
    assert p.returncode != 0 and "--depth: only with --pinhole" in p.stderr, p.stderr
    p = run_cli(cli, "truth", str(s2), "-o", str(tmp_path / "t.png"), "--lens-samples", "nan")
    assert p.returncode != 0 and "--lens-samples" in p.stderr, p.stderr
