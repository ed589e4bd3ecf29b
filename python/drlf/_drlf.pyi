"""Type stubs of drlf's compiled core (python/src). See help(drlf) and docs/python.md."""

import os
from typing import Any, Literal, Sequence, overload

import numpy as np
import numpy.typing as npt

__version__: str

CameraName = int | tuple[int, int] | str
PathLike = str | os.PathLike[str]
FloatArray = npt.NDArray[np.float32]

class DisparityModel:
    alpha: float
    beta: float
    def depth_from_disparity(self, disparity: float) -> float: ...
    def disparity_from_depth(self, depth: float) -> float: ...

class CameraSurface:
    origin: npt.NDArray[np.float64]
    s_axis: npt.NDArray[np.float64]
    t_axis: npt.NDArray[np.float64]
    normal: npt.NDArray[np.float64]
    def world_from_st(self, st: Sequence[float]) -> npt.NDArray[np.float64]: ...
    def st_from_world(self, p_world: Sequence[float]) -> npt.NDArray[np.float64]: ...

class Camera:
    index: int
    name: str
    grid: tuple[int, int] | None
    st: npt.NDArray[np.float64]
    P: npt.NDArray[np.float64]
    centre: npt.NDArray[np.float64]

class View:
    def __init__(
        self,
        *,
        camera: tuple[npt.ArrayLike, int, int] | None = ...,
        camera_of: CameraName | None = ...,
        size: tuple[int, int] | None = ...,
        fov: float | None = ...,
        focal_length: float | None = ...,
        principal_point: tuple[float, float] | None = ...,
        position: tuple[float, float, float] | None = ...,
        rotate: tuple[float, float, float] | None = ...,
        look_at: tuple[float, float, float] | None = ...,
        focus: Literal["default"] | None = ...,
        focus_depth: float | str | None = ...,
        focus_disparity: float | None = ...,
        focus_plane: tuple[Sequence[float], Sequence[float]] | None = ...,
        focus_points: Sequence[Sequence[float]] | None = ...,
        focus_depth_map: PathLike | npt.ArrayLike | None = ...,
        focus_disparity_map: PathLike | npt.ArrayLike | None = ...,
        focus_map_camera: CameraName | None = ...,
        focus_planes: tuple[float, float, int] | int | None = ...,
        planes_by_disparity: bool | None = ...,
        squash_to: int | None = ...,
        squash_function: Literal["max", "mean", "sum"] | None = ...,
        cost: Literal["trimmed", "variance", "mad", "robust"] | None = ...,
        keep: float | None = ...,
        tolerance: float | None = ...,
        scores_camera: CameraName | None = ...,
        n_best: int | None = ...,
        shrink_aperture: bool | None = ...,
        aperture: str | PathLike | npt.ArrayLike | None = ...,
        aperture_size: float | None = ...,
        aperture_aspect: float | None = ...,
        aperture_angle: float | None = ...,
        vignetting: Literal["renormalize", "raw"] | None = ...,
        exclude: CameraName | Sequence[CameraName] | None = ...,
        renderer: Literal["coherent", "raytrace", "gl", "gl-accum"] | None = ...,
    ) -> None: ...
    @staticmethod
    def load(path: PathLike) -> View: ...
    def save(self, path: PathLike, overwrite: bool = ...) -> None: ...
    def replace(self, **kwargs: Any) -> View: ...
    def to_dict(self) -> dict[str, Any]: ...
    aperture_size: float
    aperture: str
    renderer: str
    focus: dict[str, Any]

class LightField:
    path: str
    cache: str | None
    format: str
    width: int
    height: int
    grid: tuple[int, int] | None
    calibrated: bool
    surface: CameraSurface
    disparity_model: DisparityModel
    depth_range: tuple[float, float] | None
    focus_range: tuple[float, float]
    centre_camera: int
    provenance: dict[str, Any]
    encoding: Literal["srgb", "linear"]
    cameras: list[Camera]
    views: list[npt.NDArray[Any]]
    def __len__(self) -> int: ...
    def camera_index(self, camera: CameraName) -> int: ...
    def view(self, camera: CameraName) -> npt.NDArray[Any]: ...
    def with_data_focal_scale(self, scale: float) -> LightField: ...
    def write_cache(self, path: PathLike, overwrite: bool = ...) -> None: ...
    @overload
    def render(self, view: View | PathLike | None = ..., *, weights: Literal[False] = ...,
               **kwargs: Any) -> FloatArray: ...
    @overload
    def render(self, view: View | PathLike | None = ..., *, weights: Literal[True],
               **kwargs: Any) -> tuple[FloatArray, FloatArray]: ...
    def resolve_view(self, view: View | PathLike | None = ..., **kwargs: Any) -> View: ...
    def desired_camera(self, view: View | PathLike | None = ...,
                       **kwargs: Any) -> tuple[npt.NDArray[np.float64], int, int]: ...
    def depth(self, view: CameraName | None = ..., *, method: Literal["sgm", "wta"] = ...,
              disparity_range: tuple[float, float] | None = ..., planes: int = ...,
              cost: str = ..., keep: float | None = ..., tolerance: float = ...,
              filter: Literal["cubic", "bilinear"] = ...,
              exclude: CameraName | Sequence[CameraName] | None = ..., median_radius: int = ...,
              refine: bool = ..., p1: float = ..., p2: float = ..., focus_cue: float = ...,
              focus_radius: int = ..., deviation_window: int = ...,
              median_keep: float = ...) -> dict[str, Any]: ...
    def autofocus(self, view: View | PathLike | None = ..., *,
                  depths: tuple[float, float, int] | None = ...,
                  disparities: tuple[float, float, int] | None = ...,
                  region: tuple[int, int, int, int] | None = ..., n_best: int = ...,
                  **kwargs: Any) -> dict[str, Any]: ...
    def click_to_focus(self, x: float, y: float, view: View | PathLike | None = ..., *,
                       depths: tuple[float, float, int] | None = ...,
                       disparities: tuple[float, float, int] | None = ...,
                       window_radius: int = ..., **kwargs: Any) -> dict[str, Any] | None: ...
    def scores(self, camera: CameraName | None = ..., *,
               depths: tuple[float, float, int] | None = ...,
               disparities: tuple[float, float, int] | None = ..., cost: str = ...,
               keep: float = ..., tolerance: float = ...,
               exclude: CameraName | Sequence[CameraName] | None = ...) -> dict[str, Any]: ...
    def focal_surface_set(self, *, depths: tuple[float, float, int] | None = ...,
                          disparities: tuple[float, float, int] | None = ...,
                          squash_to: int = ..., squash_function: str = ...,
                          camera: CameraName | None = ..., cost: str = ..., keep: float = ...,
                          tolerance: float = ...) -> dict[str, Any]: ...
    def epi(self, *, row: int | None = ..., v: int | None = ..., col: int | None = ...,
            u: int | None = ..., focus_disparity: float | None = ..., gradient: float = ...,
            u0: float = ...) -> dict[str, Any]: ...
    def integral(self, view: View | PathLike | None = ..., *, lens: str = ...,
                 layout: str | None = ..., pitch: float | None = ...,
                 lens_focal: float | None = ..., sheet: tuple[float, float] | None = ...,
                 dpi: float | None = ..., place: tuple[float, float, float] | None = ...,
                 array_width: float | None = ..., **kwargs: Any) -> FloatArray: ...
    def quilt(self, view: View | PathLike | None = ..., *, device: str = ...,
              columns: int | None = ..., rows: int | None = ..., width: int | None = ...,
              height: int | None = ..., aspect: float | None = ..., s_min: float | None = ...,
              s_max: float | None = ..., **kwargs: Any) -> FloatArray: ...
    def lenticular(self, view: View | PathLike | None = ..., *, lens: str = ...,
                   layout: str | None = ..., pitch: float | None = ...,
                   lens_focal: float | None = ..., sheet: tuple[float, float] | None = ...,
                   dpi: float | None = ..., views: int | None = ..., s_min: float | None = ...,
                   s_max: float | None = ..., **kwargs: Any) -> FloatArray: ...
    def radiance(self, x: float, y: float, view: View | PathLike | None = ...,
                 **kwargs: Any) -> dict[str, Any]: ...
    def rectify(self, *, focal_px: float | None = ...,
                per_view: bool = ...) -> tuple[LightField, dict[str, Any]]: ...

def open(path: PathLike, *, format: str = ..., grid: str | tuple[int, int] | None = ...,
         pattern: str = ..., progress: bool = ...) -> LightField: ...
def read_image(path: PathLike, linear: bool = ...) -> npt.NDArray[Any]: ...
def write_image(path: PathLike, image: npt.ArrayLike, bits: int = ...,
                overwrite: bool = ...) -> None: ...
def synth(path: PathLike, scene: str = ..., rows: int = ..., cols: int = ...,
          size: tuple[int, int] = ..., supersample: int = ..., overwrite: bool = ...) -> None: ...
def evaluate_disparity(estimate: npt.ArrayLike, truth: npt.ArrayLike, threshold: float = ...,
                       border: int = ...) -> dict[str, float]: ...
def power_spectrum(epi: npt.ArrayLike, *, window: bool = ...,
                   log: bool = ...) -> npt.NDArray[np.float64]: ...
def dominant_disparity(power: npt.ArrayLike, min_disparity: float = ...,
                       max_disparity: float = ..., step: float = ...) -> float: ...
def mosaic(rgb: npt.ArrayLike, pattern: str = ...) -> FloatArray: ...
def demosaic(mosaic: npt.ArrayLike, pattern: str = ..., method: str = ...) -> FloatArray: ...
def correct_frame(raw: npt.ArrayLike, *, dark: npt.ArrayLike | None = ...,
                  flat: npt.ArrayLike | None = ...,
                  flat_target: float | None = ...) -> FloatArray: ...
@overload
def integral_view(print: npt.ArrayLike | PathLike, *, lens: str | None = ...,
                  layout: str | None = ..., pitch: float | None = ...,
                  lens_focal: float | None = ..., sheet: tuple[float, float] | None = ...,
                  dpi: float | None = ..., eye: tuple[float, float, float] = ...,
                  eye_world: tuple[float, float, float] | None = ...,
                  direction: tuple[float, float, float] | None = ..., blockers: bool = ...,
                  scale: float = ..., lenslets: Literal[False] = ...) -> FloatArray: ...
@overload
def integral_view(print: npt.ArrayLike | PathLike, *, lenslets: Literal[True],
                  **options: Any) -> tuple[FloatArray, FloatArray, npt.NDArray[np.bool_]]: ...
def lenticular_test_strip(*, lens: str = ..., layout: str | None = ..., pitch: float | None = ...,
                          lens_focal: float | None = ...,
                          sheet: tuple[float, float] | None = ..., dpi: float | None = ...,
                          step: float = ...,
                          bands: int = ...) -> tuple[FloatArray, list[float]]: ...
def quilt_name(stem: str, columns: int, rows: int, aspect: float) -> str: ...
def quilt_presets() -> dict[str, dict[str, Any]]: ...
def lens_arrays() -> dict[str, dict[str, Any]]: ...
def schema(name: Literal["view", "depth", "autofocus", "integral", "export"] = ...) -> list[dict[str, Any]]: ...
def set_threads(threads: int) -> None: ...
def set_log_level(level: Literal["quiet", "normal", "verbose"]) -> None: ...
def _time_render_cpp(lf: LightField, view: View, repeats: int) -> list[float]: ...
