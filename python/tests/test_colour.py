"""Colour: integer arrays are sRGB codes (write_image writes them as they are, to_srgb refuses
them), float arrays linear light; drlf.to_linear decodes as the renderers do."""

import numpy as np
import pytest

import drlf


def test_write_image_of_a_view_gives_the_view_back(sample, tmp_path):
    view = sample.view(5)
    assert view.dtype == np.uint8 and sample.encoding == "srgb"
    drlf.write_image(tmp_path / "v.png", view)
    back = drlf.read_image(tmp_path / "v.png", linear=False)
    np.testing.assert_array_equal(back, view)  # it used to come back white (128 -> 255)
    # 16-bit codes too, and a linear file holds the decoded values.
    codes16 = (view.astype(np.uint16) * 257)
    drlf.write_image(tmp_path / "v16.png", codes16, bits=16)
    np.testing.assert_array_equal(drlf.read_image(tmp_path / "v16.png", linear=False), codes16)
    drlf.write_image(tmp_path / "v.pfm", view)
    np.testing.assert_allclose(drlf.read_image(tmp_path / "v.pfm"), drlf.to_linear(view),
                               rtol=0, atol=1e-6)
    # Floats are linear light, as before: 0.5 is code 188.
    drlf.write_image(tmp_path / "half.png", np.full((2, 2, 3), 0.5, np.float32))
    assert drlf.read_image(tmp_path / "half.png", linear=False)[0, 0, 0] == 188


def test_write_image_refuses_other_integers():
    with pytest.raises(TypeError, match=r"image: expected float linear values or uint8 / uint16 "
                                        r"sRGB codes, got int64"):
        drlf.write_image("never.png", np.zeros((2, 2, 3), np.int64))


def test_to_linear_decodes_as_the_renderer_does(sample):
    codes = np.arange(256, dtype=np.uint8)
    linear = drlf.to_linear(codes)
    assert linear.dtype == np.float32 and linear.shape == (256,)
    assert linear[0] == 0 and linear[255] == 1 and np.all(np.diff(linear) > 0)
    assert linear[188] == pytest.approx(0.5, abs=3e-3)
    # A float sRGB value decodes to the same light as its code, up to the tables' rounding.
    np.testing.assert_allclose(drlf.to_linear(codes / 255.0), linear, rtol=2e-5, atol=1e-7)
    np.testing.assert_allclose(drlf.to_linear(np.array([0, 65535], np.uint16)), [0, 1])
    # The round trip through to_srgb gives the codes back.
    np.testing.assert_array_equal(np.round(drlf.to_srgb(linear) * 255).astype(np.uint8), codes)
    assert drlf.to_linear(sample.view(0)).shape == sample.view(0).shape
    with pytest.raises(TypeError, match="to_linear"):
        drlf.to_linear(np.zeros(3, np.int32))


def test_to_srgb_refuses_integer_codes(sample):
    with pytest.raises(TypeError, match=r"to_srgb\(\): expected float linear values, got uint8 "
                                        r"codes, which are already encoded"):
        drlf.to_srgb(sample.view(0))  # it used to come back white
    x = np.array([-1.0, 0.0, 0.0031308, 0.5, 1.0, 2.0])
    np.testing.assert_allclose(drlf.to_srgb(x), [0, 0, 0.04045, 0.7353569, 1, 1], atol=1e-6)
