"""Type stubs of drlf's compiled core (python/src). See help(drlf) and docs/python.md."""

import os
from typing import Any, Callable, Literal, Sequence, overload

import numpy as np
import numpy.typing as npt

__version__: str

_CameraName = int | tuple[int, int] | str
_PathLike = str | os.PathLike[str]
_FloatArray = npt.NDArray[np.float32]

class DisparityModel:
    @property
    def alpha(self) -> float: ...
    @property
    def beta(self) -> float: ...
    def depth_from_disparity(self, disparity: float) -> float: ...
    def disparity_from_depth(self, depth: float) -> float: ...

class CameraSurface:
    @property
    def origin(self) -> npt.NDArray[np.float64]: ...
    @property
    def s_axis(self) -> npt.NDArray[np.float64]: ...
    @property
    def t_axis(self) -> npt.NDArray[np.float64]: ...
    @property
    def normal(self) -> npt.NDArray[np.float64]: ...
    def world_from_st(self, st: Sequence[float]) -> npt.NDArray[np.float64]: ...
    def st_from_world(self, p_world: Sequence[float]) -> npt.NDArray[np.float64]: ...

class Camera:
    @property
    def index(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def grid(self) -> tuple[int, int] | None: ...
    @property
    def st(self) -> npt.NDArray[np.float64]: ...
    @property
    def P(self) -> npt.NDArray[np.float64]: ...
    @property
    def centre(self) -> npt.NDArray[np.float64]: ...

class View:
    def __init__(
        self,
        *,
        camera: tuple[npt.ArrayLike, int, int] | None = ...,
        camera_of: _CameraName | None = ...,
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
        focus_depthmap: _PathLike | npt.ArrayLike | None = ...,
        focus_disparitymap: _PathLike | npt.ArrayLike | None = ...,
        depthmap_camera: _CameraName | None = ...,
        focus_planes: tuple[float, float, int] | int | None = ...,
        focus_planes_disparity: bool | None = ...,
        squash_to: int | None = ...,
        squash_function: Literal["max", "mean", "sum"] | None = ...,
        cost: Literal["trimmed", "variance", "mad", "robust"] | None = ...,
        keep: float | None = ...,
        tolerance: float | None = ...,
        scores_camera: _CameraName | None = ...,
        n_best: int | None = ...,
        shrink_aperture: bool | None = ...,
        aperture: str | _PathLike | npt.ArrayLike | None = ...,
        aperture_size: float | None = ...,
        aperture_aspect: float | None = ...,
        aperture_angle: float | None = ...,
        vignetting: Literal["renormalize", "raw"] | None = ...,
        exclude: _CameraName | Sequence[_CameraName] | None = ...,
        renderer: Literal["coherent", "raytrace", "gl", "gl-accum"] | None = ...,
        virtual_cameras: Literal["off", "auto", "2", "3", "4", "5", "6", "7", "8"] | int | None = ...,
        occlusion: Literal["auto", "on", "off"] | None = ...,
        camera_depth: Literal["auto", "given", "focus"] | None = ...,
        max_copy_px: float | None = ...,
        occlusion_tolerance: float | None = ...,
    ) -> None: ...
    @staticmethod
    def load(path: _PathLike) -> View: ...
    def save(self, path: _PathLike, overwrite: bool = ...) -> None: ...
    def replace(
        self,
        *,
        camera: tuple[npt.ArrayLike, int, int] | None = ...,
        camera_of: _CameraName | None = ...,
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
        focus_depthmap: _PathLike | npt.ArrayLike | None = ...,
        focus_disparitymap: _PathLike | npt.ArrayLike | None = ...,
        depthmap_camera: _CameraName | None = ...,
        focus_planes: tuple[float, float, int] | int | None = ...,
        focus_planes_disparity: bool | None = ...,
        squash_to: int | None = ...,
        squash_function: Literal["max", "mean", "sum"] | None = ...,
        cost: Literal["trimmed", "variance", "mad", "robust"] | None = ...,
        keep: float | None = ...,
        tolerance: float | None = ...,
        scores_camera: _CameraName | None = ...,
        n_best: int | None = ...,
        shrink_aperture: bool | None = ...,
        aperture: str | _PathLike | npt.ArrayLike | None = ...,
        aperture_size: float | None = ...,
        aperture_aspect: float | None = ...,
        aperture_angle: float | None = ...,
        vignetting: Literal["renormalize", "raw"] | None = ...,
        exclude: _CameraName | Sequence[_CameraName] | None = ...,
        renderer: Literal["coherent", "raytrace", "gl", "gl-accum"] | None = ...,
        virtual_cameras: Literal["off", "auto", "2", "3", "4", "5", "6", "7", "8"] | int | None = ...,
        occlusion: Literal["auto", "on", "off"] | None = ...,
        camera_depth: Literal["auto", "given", "focus"] | None = ...,
        max_copy_px: float | None = ...,
        occlusion_tolerance: float | None = ...,
    ) -> View: ...
    def to_dict(self) -> dict[str, Any]: ...
    @staticmethod
    def from_dict(d: dict[str, Any]) -> View: ...
    def __eq__(self, other: object) -> bool: ...
    @property
    def aperture_size(self) -> float: ...
    @property
    def aperture(self) -> str: ...
    @property
    def renderer(self) -> str: ...
    @property
    def focus(self) -> dict[str, Any]: ...

class LightField:
    @property
    def path(self) -> str: ...
    @property
    def cache(self) -> str | None: ...
    @property
    def format(self) -> str: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def grid(self) -> tuple[int, int] | None: ...
    @property
    def calibrated(self) -> bool: ...
    @property
    def surface(self) -> CameraSurface: ...
    @property
    def disparity_model(self) -> DisparityModel: ...
    @property
    def depth_range(self) -> tuple[float, float] | None: ...
    @property
    def focus_range(self) -> tuple[float, float]: ...
    @property
    def centre_camera(self) -> int: ...
    @property
    def provenance(self) -> dict[str, Any]: ...
    @property
    def encoding(self) -> Literal["srgb", "linear"]: ...
    @property
    def cameras(self) -> list[Camera]: ...
    @property
    def views(self) -> list[npt.NDArray[Any]]: ...
    @property
    def array(self) -> npt.NDArray[Any]: ...
    @staticmethod
    def from_arrays(views: npt.ArrayLike | Sequence[Sequence[npt.ArrayLike]], *,
                    baseline: float | None = ..., focal_length: float | None = ...,
                    projections: npt.ArrayLike | None = ...,
                    encoding: Literal["srgb", "linear"] | None = ...) -> LightField: ...
    def __getitem__(self, key: Any) -> npt.NDArray[Any]: ...
    def __len__(self) -> int: ...
    def camera_index(self, camera: _CameraName) -> int: ...
    def view(self, camera: _CameraName) -> npt.NDArray[Any]: ...
    def with_data_focal_scale(self, scale: float) -> LightField: ...
    def write_cache(self, path: _PathLike, overwrite: bool = ...) -> None: ...
    @overload
    def render(
        self,
        view: View | _PathLike | None = ...,
        *,
        weights: Literal[False] = ...,
        camera: tuple[npt.ArrayLike, int, int] | None = ...,
        camera_of: _CameraName | None = ...,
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
        focus_depthmap: _PathLike | npt.ArrayLike | None = ...,
        focus_disparitymap: _PathLike | npt.ArrayLike | None = ...,
        depthmap_camera: _CameraName | None = ...,
        focus_planes: tuple[float, float, int] | int | None = ...,
        focus_planes_disparity: bool | None = ...,
        squash_to: int | None = ...,
        squash_function: Literal["max", "mean", "sum"] | None = ...,
        cost: Literal["trimmed", "variance", "mad", "robust"] | None = ...,
        keep: float | None = ...,
        tolerance: float | None = ...,
        scores_camera: _CameraName | None = ...,
        n_best: int | None = ...,
        shrink_aperture: bool | None = ...,
        aperture: str | _PathLike | npt.ArrayLike | None = ...,
        aperture_size: float | None = ...,
        aperture_aspect: float | None = ...,
        aperture_angle: float | None = ...,
        vignetting: Literal["renormalize", "raw"] | None = ...,
        exclude: _CameraName | Sequence[_CameraName] | None = ...,
        renderer: Literal["coherent", "raytrace", "gl", "gl-accum"] | None = ...,
        virtual_cameras: Literal["off", "auto", "2", "3", "4", "5", "6", "7", "8"] | int | None = ...,
        occlusion: Literal["auto", "on", "off"] | None = ...,
        camera_depth: Literal["auto", "given", "focus"] | None = ...,
        max_copy_px: float | None = ...,
        occlusion_tolerance: float | None = ...,
    ) -> _FloatArray: ...
    @overload
    def render(
        self,
        view: View | _PathLike | None = ...,
        *,
        weights: Literal[True],
        camera: tuple[npt.ArrayLike, int, int] | None = ...,
        camera_of: _CameraName | None = ...,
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
        focus_depthmap: _PathLike | npt.ArrayLike | None = ...,
        focus_disparitymap: _PathLike | npt.ArrayLike | None = ...,
        depthmap_camera: _CameraName | None = ...,
        focus_planes: tuple[float, float, int] | int | None = ...,
        focus_planes_disparity: bool | None = ...,
        squash_to: int | None = ...,
        squash_function: Literal["max", "mean", "sum"] | None = ...,
        cost: Literal["trimmed", "variance", "mad", "robust"] | None = ...,
        keep: float | None = ...,
        tolerance: float | None = ...,
        scores_camera: _CameraName | None = ...,
        n_best: int | None = ...,
        shrink_aperture: bool | None = ...,
        aperture: str | _PathLike | npt.ArrayLike | None = ...,
        aperture_size: float | None = ...,
        aperture_aspect: float | None = ...,
        aperture_angle: float | None = ...,
        vignetting: Literal["renormalize", "raw"] | None = ...,
        exclude: _CameraName | Sequence[_CameraName] | None = ...,
        renderer: Literal["coherent", "raytrace", "gl", "gl-accum"] | None = ...,
        virtual_cameras: Literal["off", "auto", "2", "3", "4", "5", "6", "7", "8"] | int | None = ...,
        occlusion: Literal["auto", "on", "off"] | None = ...,
        camera_depth: Literal["auto", "given", "focus"] | None = ...,
        max_copy_px: float | None = ...,
        occlusion_tolerance: float | None = ...,
    ) -> tuple[_FloatArray, _FloatArray]: ...
    def resolve_view(
        self,
        view: View | _PathLike | None = ...,
        *,
        camera: tuple[npt.ArrayLike, int, int] | None = ...,
        camera_of: _CameraName | None = ...,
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
        focus_depthmap: _PathLike | npt.ArrayLike | None = ...,
        focus_disparitymap: _PathLike | npt.ArrayLike | None = ...,
        depthmap_camera: _CameraName | None = ...,
        focus_planes: tuple[float, float, int] | int | None = ...,
        focus_planes_disparity: bool | None = ...,
        squash_to: int | None = ...,
        squash_function: Literal["max", "mean", "sum"] | None = ...,
        cost: Literal["trimmed", "variance", "mad", "robust"] | None = ...,
        keep: float | None = ...,
        tolerance: float | None = ...,
        scores_camera: _CameraName | None = ...,
        n_best: int | None = ...,
        shrink_aperture: bool | None = ...,
        aperture: str | _PathLike | npt.ArrayLike | None = ...,
        aperture_size: float | None = ...,
        aperture_aspect: float | None = ...,
        aperture_angle: float | None = ...,
        vignetting: Literal["renormalize", "raw"] | None = ...,
        exclude: _CameraName | Sequence[_CameraName] | None = ...,
        renderer: Literal["coherent", "raytrace", "gl", "gl-accum"] | None = ...,
        virtual_cameras: Literal["off", "auto", "2", "3", "4", "5", "6", "7", "8"] | int | None = ...,
        occlusion: Literal["auto", "on", "off"] | None = ...,
        camera_depth: Literal["auto", "given", "focus"] | None = ...,
        max_copy_px: float | None = ...,
        occlusion_tolerance: float | None = ...,
    ) -> View: ...
    def desired_camera(
        self,
        view: View | _PathLike | None = ...,
        *,
        camera: tuple[npt.ArrayLike, int, int] | None = ...,
        camera_of: _CameraName | None = ...,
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
        focus_depthmap: _PathLike | npt.ArrayLike | None = ...,
        focus_disparitymap: _PathLike | npt.ArrayLike | None = ...,
        depthmap_camera: _CameraName | None = ...,
        focus_planes: tuple[float, float, int] | int | None = ...,
        focus_planes_disparity: bool | None = ...,
        squash_to: int | None = ...,
        squash_function: Literal["max", "mean", "sum"] | None = ...,
        cost: Literal["trimmed", "variance", "mad", "robust"] | None = ...,
        keep: float | None = ...,
        tolerance: float | None = ...,
        scores_camera: _CameraName | None = ...,
        n_best: int | None = ...,
        shrink_aperture: bool | None = ...,
        aperture: str | _PathLike | npt.ArrayLike | None = ...,
        aperture_size: float | None = ...,
        aperture_aspect: float | None = ...,
        aperture_angle: float | None = ...,
        vignetting: Literal["renormalize", "raw"] | None = ...,
        exclude: _CameraName | Sequence[_CameraName] | None = ...,
        renderer: Literal["coherent", "raytrace", "gl", "gl-accum"] | None = ...,
        virtual_cameras: Literal["off", "auto", "2", "3", "4", "5", "6", "7", "8"] | int | None = ...,
        occlusion: Literal["auto", "on", "off"] | None = ...,
        camera_depth: Literal["auto", "given", "focus"] | None = ...,
        max_copy_px: float | None = ...,
        occlusion_tolerance: float | None = ...,
    ) -> tuple[npt.NDArray[np.float64], int, int]: ...
    def depth(self, view: _CameraName | None = ..., *, method: Literal["sgm", "wta"] = ...,
              range: tuple[float, float] | None = ..., planes: int = ...,
              cost: str = ..., keep: float | None = ..., tolerance: float = ...,
              filter: Literal["cubic", "bilinear"] = ...,
              exclude: _CameraName | Sequence[_CameraName] | None = ..., median_radius: int = ...,
              refine: bool = ..., p1: float = ..., p2: float = ..., focus_cue: float = ...,
              focus_radius: int = ..., deviation_window: int = ...,
              median_keep: float = ...) -> dict[str, Any]: ...
    def ghosting(self, view: View | _PathLike | None = ..., *,
                 disparity_map: npt.ArrayLike | None = ..., threshold: float = ...,
                 **kwargs: Any) -> dict[str, Any]: ...
    def autofocus(self, view: View | _PathLike | None = ..., *,
                  depths: tuple[float, float, int] | None = ...,
                  disparities: tuple[float, float, int] | None = ...,
                  region: tuple[int, int, int, int] | None = ..., n_best: int = ...,
                  **kwargs: Any) -> dict[str, Any]: ...
    def click_to_focus(self, x: float, y: float, view: View | _PathLike | None = ..., *,
                       depths: tuple[float, float, int] | None = ...,
                       disparities: tuple[float, float, int] | None = ...,
                       window_radius: int = ..., **kwargs: Any) -> dict[str, Any] | None: ...
    def scores(self, camera: _CameraName | None = ..., *,
               depths: tuple[float, float, int] | None = ...,
               disparities: tuple[float, float, int] | None = ..., cost: str = ...,
               keep: float = ..., tolerance: float = ...,
               exclude: _CameraName | Sequence[_CameraName] | None = ...) -> dict[str, Any]: ...
    def focal_surface_set(self, *, depths: tuple[float, float, int] | None = ...,
                          disparities: tuple[float, float, int] | None = ...,
                          squash_to: int = ..., squash_function: str = ...,
                          camera: _CameraName | None = ..., cost: str = ..., keep: float = ...,
                          tolerance: float = ...) -> dict[str, Any]: ...
    def epi(self, *, row: int | None = ..., v: int | None = ..., col: int | None = ...,
            u: int | None = ..., focus_disparity: float | None = ..., gradient: float = ...,
            u0: float = ...) -> dict[str, Any]: ...
    def integral(self, view: View | _PathLike | None = ..., *, lens: str = ...,
                 layout: str | None = ..., pitch: float | None = ...,
                 lens_focal: float | None = ..., sheet: tuple[float, float] | None = ...,
                 dpi: float | None = ..., place: tuple[float, float, float] | None = ...,
                 array_width: float | None = ..., **kwargs: Any) -> _FloatArray: ...
    def quilt(self, view: View | _PathLike | None = ..., *, device: str = ...,
              columns: int | None = ..., rows: int | None = ..., width: int | None = ...,
              height: int | None = ..., aspect: float | None = ..., s_min: float | None = ...,
              s_max: float | None = ..., **kwargs: Any) -> _FloatArray: ...
    def lenticular(self, view: View | _PathLike | None = ..., *, lens: str = ...,
                   layout: str | None = ..., pitch: float | None = ...,
                   lens_focal: float | None = ..., sheet: tuple[float, float] | None = ...,
                   dpi: float | None = ..., views: int | None = ..., s_min: float | None = ...,
                   s_max: float | None = ..., **kwargs: Any) -> _FloatArray: ...
    def radiance(self, x: float, y: float, view: View | _PathLike | None = ...,
                 **kwargs: Any) -> dict[str, Any]: ...
    def rectify(self, *, focal_px: float | None = ...,
                per_view: bool = ...) -> tuple[LightField, dict[str, Any]]: ...

def open(path: _PathLike, *, format: str = ..., grid: str | tuple[int, int] | None = ...,
         pattern: str = ..., data_fov: float | None = ..., downscale: int | None = ...,
         progress: bool = ...) -> LightField: ...
def read_image(path: _PathLike, linear: bool = ...) -> npt.NDArray[Any]: ...
def write_image(path: _PathLike, image: npt.ArrayLike, bits: int = ...,
                overwrite: bool = ...) -> None: ...
def to_linear(values: npt.ArrayLike) -> _FloatArray: ...
def to_srgb(linear: npt.ArrayLike) -> _FloatArray: ...
def synth(path: _PathLike, scene: str = ..., rows: int = ..., cols: int = ...,
          size: tuple[int, int] = ..., supersample: int = ..., overwrite: bool = ...,
          layout: str = ..., seed: int = ...) -> None: ...
def evaluate_disparity(estimate: npt.ArrayLike, truth: npt.ArrayLike, threshold: float = ...,
                       border: int = ...) -> dict[str, float]: ...
def power_spectrum(epi: npt.ArrayLike, *, window: bool = ...,
                   log: bool = ...) -> npt.NDArray[np.float64]: ...
def dominant_disparity(power: npt.ArrayLike, min_disparity: float = ...,
                       max_disparity: float = ..., step: float = ...) -> float: ...
def mosaic(rgb: npt.ArrayLike, pattern: str = ...) -> _FloatArray: ...
def demosaic(mosaic: npt.ArrayLike, pattern: str = ..., method: str = ...) -> _FloatArray: ...
def correct_frame(raw: npt.ArrayLike, *, dark: npt.ArrayLike | None = ...,
                  flat: npt.ArrayLike | None = ...,
                  flat_target: float | None = ...) -> _FloatArray: ...
@overload
def integral_view(print: npt.ArrayLike | _PathLike, *, lens: str | None = ...,
                  layout: str | None = ..., pitch: float | None = ...,
                  lens_focal: float | None = ..., sheet: tuple[float, float] | None = ...,
                  dpi: float | None = ..., eye: tuple[float, float, float] = ...,
                  eye_world: tuple[float, float, float] | None = ...,
                  direction: tuple[float, float, float] | None = ..., blockers: bool = ...,
                  scale: float = ..., lenslets: Literal[False] = ...) -> _FloatArray: ...
@overload
def integral_view(print: npt.ArrayLike | _PathLike, *, lens: str | None = ...,
                  layout: str | None = ..., pitch: float | None = ...,
                  lens_focal: float | None = ..., sheet: tuple[float, float] | None = ...,
                  dpi: float | None = ..., eye: tuple[float, float, float] = ...,
                  eye_world: tuple[float, float, float] | None = ...,
                  direction: tuple[float, float, float] | None = ..., blockers: bool = ...,
                  scale: float = ...,
                  lenslets: Literal[True]) -> tuple[_FloatArray, _FloatArray, npt.NDArray[np.bool_]]: ...
def lenticular_test_strip(*, lens: str = ..., layout: str | None = ..., pitch: float | None = ...,
                          lens_focal: float | None = ...,
                          sheet: tuple[float, float] | None = ..., dpi: float | None = ...,
                          step: float = ...,
                          bands: int = ...) -> tuple[_FloatArray, list[float]]: ...
def quilt_name(stem: str, columns: int, rows: int, aspect: float) -> str: ...
def quilt_presets() -> dict[str, dict[str, Any]]: ...
def lens_arrays() -> dict[str, dict[str, Any]]: ...
def schema(name: Literal["view", "depth", "autofocus", "integral", "export"] = ...) -> list[dict[str, Any]]: ...
def set_threads(threads: int) -> None: ...
def set_log_level(level: Literal["quiet", "normal", "verbose"]) -> None: ...
def _install_text_signatures(rewrite: Callable[[str, str], str | None]) -> None: ...
def _time_render_cpp(lf: LightField, view: View, repeats: int) -> list[float]: ...
