"""drlf: light field rendering by dynamic reparameterization, from Python.

The Python face of the drlf library (A. Isaksen, *Dynamically Reparameterized Light Fields*,
MIT 2000): the same loaders, views, renderers and analyses as the ``drlf`` command line, with
NumPy arrays in and out.

    >>> import drlf
    >>> lf = drlf.open("sample")                      # any format `drlf` reads, or a .drlfcache
    >>> rgb = lf.render(focus_depth=40, aperture="disc", aperture_size=8)   # (H, W, 3) float32
    >>> view = drlf.View.load("v.json")               # a view file (docs/view.md)
    >>> rgb, weight = lf.render(view, weights=True)

Views of the light field (``lf.view(i)``, ``lf.views``) are read-only arrays onto the library's
storage, without a copy. Renders are float32 linear RGB; ``drlf.to_srgb`` encodes them for
display. Errors: bad arguments raise ValueError (naming the keyword), bad or missing files
OSError (FileNotFoundError, FileExistsError), with drlf's one-line messages.

Prints and displays: ``lf.integral`` (a fly's-eye print), ``drlf.integral_view`` (the view
through its lens array), ``lf.quilt`` (a Looking Glass quilt) and ``lf.lenticular``, each as the
``drlf`` command of that name places its sheet and cameras.

``drlf.batch`` runs one task per light field or frame on a Dask cluster (docs/python.md).
"""

try:
    from ._drlf import __version__
except ModuleNotFoundError as _e:
    if _e.name != __name__ + "._drlf":
        raise
    import os as _os

    raise ImportError(
        f"drlf's compiled core (drlf._drlf) is not built beside {_os.path.dirname(__file__)}: "
        "build it with `bash scripts/build.sh drlf_python` and put build/python on PYTHONPATH, "
        "or install the package with `pip install --no-build-isolation .` (docs/python.md)"
    ) from None

from . import _drlf  # noqa: E402
from ._drlf import (  # noqa: F401,E402  (re-exported)
    Camera,
    CameraSurface,
    DisparityModel,
    LightField,
    View,
    __version__,
    _time_render_cpp,
    correct_frame,
    demosaic,
    dominant_disparity,
    evaluate_disparity,
    integral_view,
    lens_arrays,
    lenticular_test_strip,
    mosaic,
    open,
    power_spectrum,
    quilt_name,
    quilt_presets,
    read_image,
    schema,
    set_log_level,
    set_threads,
    synth,
    to_linear,
    to_srgb,
    write_image,
)

__all__ = [
    "Camera",
    "CameraSurface",
    "DisparityModel",
    "LightField",
    "View",
    "correct_frame",
    "demosaic",
    "dominant_disparity",
    "evaluate_disparity",
    "integral_view",
    "lens_arrays",
    "lenticular_test_strip",
    "mosaic",
    "open",
    "power_spectrum",
    "quilt_name",
    "quilt_presets",
    "read_image",
    "schema",
    "set_log_level",
    "set_threads",
    "synth",
    "to_linear",
    "to_srgb",
    "write_image",
]

from . import _signatures  # noqa: E402

# inspect.signature and help() then show the core's parameters (a second import leaves them).
_drlf._install_text_signatures(_signatures.rewrite)


def _reopen(path, options):
    """Unpickles a LightField: drlf.open by name (a .drlfcache is memory-mapped again)."""
    return open(path, **options)
