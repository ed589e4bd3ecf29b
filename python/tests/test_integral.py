"""Prints and displays through Python against the command line: integral prints, their viewing
simulator, Looking Glass quilts and lenticular prints, for the same view file and options.

PFM outputs hold float32 exactly, so those comparisons are bit for bit. `drlf quilt` writes only
PNG or JPEG: there the Python quilt is encoded the same way (drlf.write_image, 8-bit sRGB PNG) and
the decoded codes must be equal, every one."""

import os

import numpy as np
import pytest

import drlf
from conftest import run_cli

# Views saved as view files and given to both front ends. "row" names a camera off the middle row
# (t = -1.5), which places a quilt's row of cameras and a print's sheet (Section 9.3).
VIEWS = {
    "depth": dict(focus_depth=40, aperture_size=3),
    "row": dict(focus_depth=30, aperture="disc", aperture_size=3, position=(0.5, -1.5, 0)),
}


def codes(path):
    return drlf.read_image(path, linear=False)


def cli_ok(cli, *args):
    r = run_cli(cli, *args)
    assert r.returncode == 0, r.stderr
    return r


@pytest.fixture(scope="module", params=sorted(VIEWS))
def view_file(request, tmp_path_factory):
    path = tmp_path_factory.mktemp("views") / f"{request.param}.json"
    drlf.View(**VIEWS[request.param]).save(path)
    return path


# ---- Looking Glass quilts.

def test_quilt_equals_cli_for_the_same_view_file(sample, sample_dir, cli, view_file, tmp_path):
    cli_ok(cli, "quilt", sample_dir, "-o", tmp_path / "q", "--view", view_file, "--tiles", "5x3",
           "--size", "400x300", "--aspect", "1.25", "--from", "-2.5", "--to", "3")
    expected = tmp_path / (drlf.quilt_name("q", 5, 3, 1.25) + ".png")
    assert expected.name == "q_qs5x3a1.25.png"
    got = sample.quilt(drlf.View.load(view_file), columns=5, rows=3, width=400, height=300,
                       aspect=1.25, s_min=-2.5, s_max=3)
    assert got.dtype == np.float32 and got.shape == (300, 400, 3)
    drlf.write_image(tmp_path / "mine.png", got)
    assert np.array_equal(codes(tmp_path / "mine.png"), codes(expected))
    # The view file's path works as the view too.
    assert np.array_equal(sample.quilt(str(view_file), columns=5, rows=3, width=400, height=300,
                                       aspect=1.25, s_min=-2.5, s_max=3), got)


def test_quilt_keywords_and_device_preset_equal_cli_flags(sample, sample_dir, cli, tmp_path):
    cli_ok(cli, "quilt", sample_dir, "-o", tmp_path / "g.png", "--device", "go", "--size",
           "660x360", "--focus-disparity", 2, "--aperture", "gaussian", "--aperture-size", 4)
    got = sample.quilt(device="go", width=660, height=360, focus_disparity=2, aperture="gaussian",
                       aperture_size=4)
    p = drlf.quilt_presets()["go"]
    assert (p["columns"], p["rows"]) == (11, 6)
    drlf.write_image(tmp_path / "mine.png", got)
    expected = tmp_path / (drlf.quilt_name("g", 11, 6, p["aspect"]) + ".png")
    assert np.array_equal(codes(tmp_path / "mine.png"), codes(expected))


def test_quilt_with_the_gl_renderer_equals_cli(sample, sample_dir, cli, tmp_path):
    # OpenGL (headless EGL) where there is one; skipped without, a failure under DRLF_REQUIRE_GL.
    try:
        got = sample.quilt(columns=2, rows=2, width=200, height=200, focus_depth=40,
                           renderer="gl")
    except ValueError as e:
        if "no OpenGL" not in str(e) or os.environ.get("DRLF_REQUIRE_GL", "") not in ("", "0"):
            raise
        pytest.skip(str(e))
    cli_ok(cli, "quilt", sample_dir, "-o", tmp_path / "q", "--tiles", "2x2", "--size", "200x200",
           "--focus-depth", 40, "--renderer", "gl")
    drlf.write_image(tmp_path / "mine.png", got)
    assert np.array_equal(codes(tmp_path / "mine.png"), codes(tmp_path / "q_qs2x2a0.75.png"))


def test_quilt_row_follows_the_views_camera(sample):
    # The same focus on two rows of the camera surface: the vertical parallax of 1.5 camera
    # spacings moves the scene in every tile, so the quilts differ (by far more than rounding).
    kw = dict(columns=3, rows=2, width=240, height=120, aspect=1.0)
    middle = sample.quilt(drlf.View(focus_depth=40), **kw)
    low = sample.quilt(drlf.View(focus_depth=40, position=(0, 1.5, 0)), **kw)
    assert np.abs(middle - low).mean() > 1e-3
    # Without a view the views lie on the middle row: the centre camera's own row.
    assert np.array_equal(sample.quilt(focus_depth=40, **kw), middle)


@pytest.mark.parametrize("kwargs, error, message", [
    (dict(device="hologram"), ValueError, r"^device: unknown device 'hologram' \(presets: por"),
    (dict(columns=0), ValueError, r"^columns: expected 1 to 100"),
    (dict(rows=101), ValueError, r"^rows: expected 1 to 100"),
    (dict(width=4, columns=4), ValueError, r"^columns, rows, width, height: "),
    (dict(aspect=-1.0), ValueError, r"^aspect: "),
    (dict(s_min=float("nan")), ValueError, r"^s_min: "),
    (dict(s_min=1, s_max=1), ValueError, r"^s_min, s_max: quilt camera line from s = 1 to 1 is"),
    (dict(focus_depth=float("inf")), ValueError, r"^focus: meets the central view's axis at"),
    (dict(aperture_size=-2), ValueError, r"^aperture_size: "),
    (dict(position=(0, 1, 0)), TypeError, r"quilt\(\) got the camera keyword 'position'"),
    (dict(colour=1), TypeError, r"colour"),
])
def test_quilt_bad_arguments(sample, kwargs, error, message):
    args = dict(columns=2, rows=2, width=64, height=64, focus_depth=40)
    args.update(kwargs)
    with pytest.raises(error, match=message):
        sample.quilt(**args)


# ---- Lenticular prints.

def test_lenticular_equals_cli_for_the_same_view_file(sample, sample_dir, cli, view_file,
                                                      tmp_path):
    out = tmp_path / "l.pfm"
    cli_ok(cli, "lenticular", sample_dir, "-o", out, "--view", view_file, "--lens", "lpi75",
           "--sheet", "25x18", "--dpi", 200, "--views", 6, "--from", -2, "--to", 2)
    got = sample.lenticular(drlf.View.load(view_file), lens="lpi75", sheet=(25, 18), dpi=200,
                            views=6, s_min=-2, s_max=2)
    expected = drlf.read_image(out)
    assert got.dtype == np.float32 and got.shape == expected.shape
    assert np.array_equal(got, expected)


def test_lenticular_default_views_and_lens_overrides_equal_cli(sample, sample_dir, cli, tmp_path):
    # Default view count: the printed pixels per lens (here 300 dpi / 40 lpi = 7.5 -> 8).
    out = tmp_path / "l.pfm"
    cli_ok(cli, "lenticular", sample_dir, "-o", out, "--lens", "lpi40", "--pitch", "0.6",
           "--lens-focal", "1.5", "--sheet", "30x20", "--dpi", 300, "--focus-depth", 40)
    got = sample.lenticular(lens="lpi40", pitch=0.6, lens_focal=1.5, sheet=(30, 20), dpi=300,
                            focus_depth=40)
    assert np.array_equal(got, drlf.read_image(out))


def test_lenticular_test_strip_equals_cli(cli, tmp_path):
    cli_ok(cli, "lenticular", "-o", tmp_path / "s.png", "--test-strip", "--lens", "lpi60",
           "--step", "0.05", "--bands", 3, "--sheet", "40x30", "--dpi", 300)
    strip, lpi = drlf.lenticular_test_strip(lens="lpi60", step=0.05, bands=3, sheet=(40, 30),
                                            dpi=300)
    assert lpi == pytest.approx([60 + 0.05 * k for k in (-3, -2, -1, 0, 1, 2, 3)])
    drlf.write_image(tmp_path / "mine.png", strip)
    assert np.array_equal(codes(tmp_path / "mine.png"), codes(tmp_path / "s.png"))


@pytest.mark.parametrize("kwargs, error, message", [
    (dict(lens="hex300"), ValueError, r"^lens: 'hex300' is not a lenticular sheet"),
    (dict(lens="lpi9999"), ValueError, r"^lens: unknown lens array 'lpi9999' \(presets: hex300"),
    (dict(views=1), ValueError, r"^views: expected 2\.\.256 views, got 1$"),
    (dict(pitch=-0.3), ValueError, r"^pitch: expected a pitch in \(0, 1000\] mm, got -0.3$"),
    (dict(sheet=(0, 10)), ValueError, r"^sheet: "),
    (dict(dpi=1e6), ValueError, r"^dpi: "),
    (dict(layout="hexagonal"), ValueError, r"^layout: expected hex, square or lenticular, got 'hexagonal'$"),
    (dict(pitch=50), ValueError, r"^lens: "),  # a lens wider than the 20 mm sheet
    (dict(focus_depth=float("inf")), ValueError, r"^focus: "),
    (dict(look_at=(0, 0, 1)), TypeError, r"camera keyword 'look_at'"),
])
def test_lenticular_bad_arguments(sample, kwargs, error, message):
    args = dict(lens="lpi60", sheet=(20, 10), dpi=300, focus_depth=40)
    args.update(kwargs)
    with pytest.raises(error, match=message):
        sample.lenticular(**args)


# ---- Integral prints and the viewing simulator.

PRINT = ["--lens", "hex300", "--sheet", "30x20", "--dpi", 150]


def test_integral_print_equals_cli_for_the_same_view_file(sample, sample_dir, cli, view_file,
                                                          tmp_path):
    out = tmp_path / "print.pfm"
    cli_ok(cli, "integral", sample_dir, "-o", out, "--view", view_file, *PRINT)
    got = sample.integral(drlf.View.load(view_file), lens="hex300", sheet=(30, 20), dpi=150)
    assert np.array_equal(got, drlf.read_image(out))


def test_integral_print_keywords_equal_cli(sample, sample_dir, cli, tmp_path):
    out = tmp_path / "print.pfm"
    cli_ok(cli, "integral", sample_dir, "-o", out, *PRINT, "--focus-depth", 40,
           "--aperture-size", 3, "--place", "0.5,0,50", "--array-width", 9)
    got = sample.integral(lens="hex300", sheet=(30, 20), dpi=150, focus_depth=40, aperture_size=3,
                          place=(0.5, 0, 50), array_width=9)
    assert got.shape == (118, 177, 3)
    assert np.array_equal(got, drlf.read_image(out))
    # The default focus (no keyword) is finite: the sheet goes on it, as on the command line.
    cli_ok(cli, "integral", sample_dir, "-o", tmp_path / "d.pfm", *PRINT)
    assert np.array_equal(sample.integral(lens="hex300", sheet=(30, 20), dpi=150),
                          drlf.read_image(tmp_path / "d.pfm"))


@pytest.mark.parametrize("kwargs, error, message", [
    (dict(lens="hex9000"), ValueError, r"^lens: unknown lens array"),
    (dict(lens="lpi60"), ValueError, r"^lens: a lenticular sheet"),
    (dict(focus_depth=float("inf")), ValueError, r"^focus: .*\(place=\(s, t, z\)\)"),
    (dict(array_width=0), ValueError, r"^array_width: "),
    (dict(place=(0, 0, float("nan"))), ValueError, r"^place: "),
    (dict(fov=30), TypeError, r"integral\(\) got the camera keyword 'fov'"),
])
def test_integral_bad_arguments(sample, kwargs, error, message):
    args = dict(sheet=(20, 15), dpi=150, focus_depth=40)
    args.update(kwargs)
    with pytest.raises(error, match=message):
        sample.integral(**args)


@pytest.fixture(scope="module")
def cli_print(sample_dir, cli, tmp_path_factory):
    """A print drlf integral made (PNG, and PRINT.json beside it with the lens and placement)."""
    path = tmp_path_factory.mktemp("print") / "print.png"
    cli_ok(cli, "integral", sample_dir, "-o", path, *PRINT, "--focus-depth", 40)
    return path


@pytest.mark.parametrize("eye, flags", [
    (dict(eye=(-20, 5, 250), blockers=True), ["--eye", "-20,5,250", "--blockers"]),
    (dict(eye=(35, 0, 120), scale=3), ["--eye", "35,0,120", "--scale", 3]),
    (dict(eye_world=(1, 0.5, -5)), ["--eye-world", "1,0.5,-5"]),
])
def test_integral_view_equals_cli(cli, cli_print, tmp_path, eye, flags):
    out = tmp_path / "seen.pfm"
    cli_ok(cli, "integral-view", cli_print, "-o", out, *flags)
    expected = drlf.read_image(out)
    # From the print file (the lens and placement from its .json) ...
    got = drlf.integral_view(cli_print, **eye)
    assert got.dtype == np.float32 and got.shape == expected.shape
    assert np.array_equal(got, expected)
    if "eye_world" in eye:
        return
    # ... and from the print as an array with the lens given: the same 8-bit codes decoded the
    # same way, so the same colours.
    array = drlf.read_image(cli_print)
    assert np.array_equal(drlf.integral_view(array, lens="hex300", sheet=(30, 20), dpi=150, **eye),
                          expected)


def test_integral_view_zoning_and_blockers(cli_print):
    # Straight ahead every lenslet shows its own sub-image; far to the side they zone (Ch. 8),
    # and blockers turn exactly the zoned lenslets black.
    _, _, ahead = drlf.integral_view(cli_print, eye=(0, 0, 300), lenslets=True)
    _, colours, zoned = drlf.integral_view(cli_print, eye=(60, 0, 100), lenslets=True)
    _, blocked, zoned_b = drlf.integral_view(cli_print, eye=(60, 0, 100), lenslets=True,
                                             blockers=True)
    assert not ahead.any() and zoned.mean() > 0.5 and np.array_equal(zoned, zoned_b)
    assert colours.shape[:2] == zoned.shape
    assert not blocked[zoned].any() and np.array_equal(blocked[~zoned], colours[~zoned])
    assert colours[zoned].any()


@pytest.mark.parametrize("kwargs, error, message", [
    (dict(lens="hex300", eye=(0, 0, -5)), ValueError, r"^eye: the eye must be in front"),
    (dict(lens="hex300", scale=0), ValueError, r"^scale: "),
    (dict(lens="hex300", direction=(0, 0, -1)), ValueError, r"^direction: "),
    (dict(lens="hex300", eye_world=(0, 0, 0)), ValueError, r"^eye_world: needs the print's"),
    (dict(), ValueError, r"^lens: give the lens array"),
    (dict(lens="hex300"), ValueError, r"^print: 40 x 30 pixels, but the lens array's print"),
])
def test_integral_view_bad_arguments(kwargs, error, message):
    with pytest.raises(error, match=message):
        drlf.integral_view(np.zeros((30, 40, 3), np.float32), **kwargs)


def test_integral_view_missing_print_is_os_error(tmp_path):
    with pytest.raises(OSError, match="nowhere.png: the print does not exist"):
        drlf.integral_view(tmp_path / "nowhere.png")
