from typing import Any

from ._drlf import (
    Camera as Camera,
    CameraSurface as CameraSurface,
    DisparityModel as DisparityModel,
    LightField as LightField,
    View as View,
    __version__ as __version__,
    _time_render_cpp as _time_render_cpp,
    correct_frame as correct_frame,
    demosaic as demosaic,
    dominant_disparity as dominant_disparity,
    evaluate_disparity as evaluate_disparity,
    integral_view as integral_view,
    lens_arrays as lens_arrays,
    lenticular_test_strip as lenticular_test_strip,
    mosaic as mosaic,
    open as open,
    power_spectrum as power_spectrum,
    quilt_name as quilt_name,
    quilt_presets as quilt_presets,
    read_image as read_image,
    schema as schema,
    set_log_level as set_log_level,
    set_threads as set_threads,
    synth as synth,
    to_linear as to_linear,
    to_srgb as to_srgb,
    write_image as write_image,
)

def _reopen(path: str, options: dict[str, Any]) -> LightField: ...
