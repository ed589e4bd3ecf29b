"""Bad input raises Python exceptions with drlf's one-line messages; nothing crashes."""

import pytest

import drlf


def test_missing_light_field_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="nowhere: no such file"):
        drlf.open(str(tmp_path / "nowhere"))


def test_malformed_manifest_is_os_error_naming_it(tmp_path):
    (tmp_path / "lightfield.json").write_text('{"cameras": 3}')
    with pytest.raises(OSError, match="lightfield.json"):
        drlf.open(str(tmp_path))


def test_folder_without_images_is_os_error(tmp_path):
    with pytest.raises(OSError, match="no images found"):
        drlf.open(str(tmp_path))


def test_bad_loader_option():
    with pytest.raises(ValueError, match="format: expected"):
        drlf.open(".", format="nonsense")
    with pytest.raises(ValueError, match="grid"):
        drlf.open(".", grid="4by4")
    with pytest.raises(TypeError, match="colour"):
        drlf.open(".", colour="srgb")


@pytest.mark.parametrize("kwargs, message", [
    (dict(aperture_size=-1), r"^aperture_size: "),
    (dict(aperture_size=2000), r"^aperture_size: "),
    (dict(fov=200), r"^fov: expected an angle in \(0, 180\) degrees, got 200"),
    (dict(aperture="Disc", aperture_size=0), r"^aperture_size"),
    (dict(aperture="hexagon"), r"^aperture: expected box, tent, gaussian or disc, or an image"),
    (dict(vignetting="sometimes"), r"^vignetting: expected raw or renormalize"),
    (dict(renderer="vulkan"), r"^renderer: expected coherent"),
    (dict(focus_depth=0), r"^focus_depth: "),
    (dict(focus_depth=40, focus_disparity=1), r"^focus: give at most one"),
    (dict(squash_to=2), r"^focus_planes: "),
    (dict(position=(1, 2)), r"^position: expected 3 numbers"),
    (dict(focus_points=((0, 0, 1), (0, 0, 1), (0, 0, 1))), r"^focus_points: "),
    (dict(camera_of="a,b"), r"^camera_of: expected a camera"),
])
def test_bad_view_keywords_are_value_errors_naming_the_keyword(kwargs, message):
    with pytest.raises(ValueError, match=message):
        drlf.View(**kwargs)


def test_unknown_view_keyword_is_type_error(sample):
    with pytest.raises(TypeError, match="focus_dept"):
        drlf.View(focus_dept=40)
    with pytest.raises(TypeError, match="focus_dept"):
        sample.render(focus_dept=40)


def test_cameras_that_do_not_exist(sample):
    with pytest.raises(ValueError, match="camera_of"):
        sample.render(camera_of=(9, 9))
    with pytest.raises(ValueError, match="exclude"):
        sample.render(exclude=[100])
    with pytest.raises(ValueError, match="camera"):
        sample.view(64)
    with pytest.raises(ValueError, match="camera"):
        sample.view(-1)


def test_view_files(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"drlf_view": 1, "aperture": {"size": -3}}')
    with pytest.raises(OSError, match=r"bad.json: aperture.size"):
        drlf.View.load(bad)
    with pytest.raises(OSError, match="missing.json"):
        drlf.View.load(tmp_path / "missing.json")
    drlf.View().save(tmp_path / "v.json")
    with pytest.raises(FileExistsError, match="v.json: already exists"):
        drlf.View().save(tmp_path / "v.json")
    drlf.View(aperture_size=3).save(tmp_path / "v.json", overwrite=True)
    assert drlf.View.load(tmp_path / "v.json").aperture_size == 3


def test_arrays_of_the_wrong_shape(sample):
    import numpy as np

    with pytest.raises(ValueError, match="focus_depthmap: expected 1 channel"):
        drlf.View(focus_depthmap=np.ones((4, 4, 3)))
    with pytest.raises(ValueError, match="aperture: expected an array of shape"):
        drlf.View(aperture=np.ones(5))
    with pytest.raises(ValueError, match="truth: expected the estimate's size"):
        drlf.evaluate_disparity(np.zeros((4, 4)), np.zeros((5, 4)))


def test_analysis_arguments(sample):
    with pytest.raises(ValueError, match="planes"):
        sample.depth(planes=2)
    with pytest.raises(ValueError, match="method: expected sgm or wta"):
        sample.depth(method="best")
    with pytest.raises(ValueError, match="epi: give row= and v="):
        sample.epi(row=1)
    with pytest.raises(ValueError, match="row"):
        sample.epi(row=8, v=0)
    with pytest.raises(ValueError, match="region"):
        sample.autofocus(region=(90, 0, 20, 20))
    # The ranges of the autofocus rows (Schema::kAutofocus), as `drlf autofocus --n-best 0` says.
    with pytest.raises(ValueError, match=r"^n_best: expected 1\.\.4096 planes, got 0$"):
        sample.autofocus(n_best=0)
    with pytest.raises(ValueError, match=r"^window_radius: expected 0\.\.64 pixels, got 65$"):
        sample.click_to_focus(10, 10, window_radius=65)
