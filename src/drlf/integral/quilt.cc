#include "drlf/integral/quilt.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "drlf/integral/presets_internal.h"
#include "drlf/util/error.h"
#include "drlf/util/progress.h"

namespace drlf {

const std::vector<QuiltPreset>& QuiltPresets() {
  // Grids and quilt sizes from the Looking Glass documentation (FORMATS.md); aspects are the
  // displays' own (Portrait 3:4, Go and the portrait displays 9:16, the landscape ones 16:9).
  static const std::vector<QuiltPreset> presets = {
      {"portrait", "Looking Glass Portrait", 8, 6, 3360, 3360, 0.75},
      {"go", "Looking Glass Go", 11, 6, 4092, 4092, 0.5625},
      {"16-landscape", "Looking Glass 16\" landscape", 7, 7, 5999, 5999, 16.0 / 9.0},
      {"16-portrait", "Looking Glass 16\" portrait", 11, 6, 5995, 6000, 0.5625},
      {"32-landscape", "Looking Glass 32\" landscape", 7, 7, 8190, 8190, 16.0 / 9.0},
      {"32-portrait", "Looking Glass 32\" portrait", 11, 6, 8184, 8184, 0.5625},
      {"65", "Looking Glass 65\"", 8, 9, 8192, 8192, 16.0 / 9.0},
  };
  return presets;
}

QuiltLayout QuiltLayoutOf(const QuiltPreset& preset) {
  return {preset.cols, preset.rows, preset.width, preset.height, preset.aspect};
}

QuiltCameraOptions QuiltCameraOptionsForView(const LightField& lf, const FocalSurface& focal,
                                             const DesiredCamera* row_camera,
                                             std::optional<double> s_min,
                                             std::optional<double> s_max) {
  QuiltCameraOptions co;
  if (row_camera) co.t = lf.surface().st_from_world(row_camera->projection().centre()).y();
  const auto z = FocusDistanceOnAxis(lf, focal);
  if (!z)
    ThrowParameterError("focus",
                        "meets the central view's axis at infinity (or on the camera surface); "
                        "the views converge on a finite plane");
  co.focus_depth = *z;
  co.s_min = s_min;
  co.s_max = s_max;
  return co;
}

std::optional<QuiltPreset> FindQuiltPreset(const std::string& name) {
  return internal::FindPresetNamed(QuiltPresets(), name);
}

void ValidateQuiltLayout(const QuiltLayout& l) {
  if (l.cols < 1 || l.rows < 1 || l.cols > 100 || l.rows > 100)
    ThrowInputError("quilt grid {}x{}: expected 1 to 100 columns and rows", l.cols, l.rows);
  if (l.width < 2 * l.cols || l.height < 2 * l.rows || l.width > 32768 || l.height > 32768)
    ThrowInputError("quilt size {}x{}: tiles of a {}x{} grid would be {}x{} pixels", l.width,
                    l.height, l.cols, l.rows, l.width / l.cols, l.height / l.rows);
  if (!(std::isfinite(l.aspect) && l.aspect > 0 && l.aspect < 100))
    ThrowInputError("quilt aspect {}: expected a positive width / height ratio", l.aspect);
}

std::vector<DesiredCamera> QuiltCameras(const LightField& lf, const QuiltLayout& layout,
                                        const QuiltCameraOptions& options) {
  ValidateQuiltLayout(layout);
  if (!(std::isfinite(options.focus_depth) && options.focus_depth != 0))
    ThrowInputError("quilt focus depth must be a finite, non-zero distance, got {}",
                    options.focus_depth);
  Vec2 lo = lf.camera(0).st, hi = lo;
  for (const auto& c : lf.cameras()) {
    lo = lo.cwiseMin(c.st);
    hi = hi.cwiseMax(c.st);
  }
  const double s0 = options.s_min.value_or(lo.x()), s1 = options.s_max.value_or(hi.x());
  const double t = options.t.value_or(0.5 * (lo.y() + hi.y()));
  if (!(std::isfinite(s0) && std::isfinite(s1) && std::isfinite(t)))
    ThrowInputError("quilt camera line must be finite");
  const int n = layout.views();
  if (n > 1 && s0 == s1)
    ThrowInputError("quilt camera line from s = {} to {} is empty: views need a baseline", s0, s1);

  const DesiredCamera base = DesiredCamera::Default(lf);
  Mat3 K, R;
  Vec3 tvec;
  base.projection().Decompose(&K, &R, &tvec);
  const int tw = layout.tile_width(), th = layout.tile_height();
  // The default camera's vertical field of view over the tile height, the display's aspect
  // across: a tile pixel is aspect * th / tw as wide as tall on the display.
  const double fy = K(1, 1) * th / base.height();
  const double fx = fy * tw / (layout.aspect * th);
  const CameraSurface& c = lf.surface();
  // The point the views converge on: where the centre view's axis meets the focal plane.
  const Vec3 centre0 = c.world_from_st(Vec2(0.5 * (s0 + s1), t));
  const Vec3 axis = R.row(2).transpose();
  const double along = axis.dot(c.normal());
  if (std::abs(along) < 1e-9) ThrowInputError("the default camera looks along the camera surface");
  const Vec3 target = centre0 + axis * (options.focus_depth * c.s_axis().norm() / along);

  std::vector<DesiredCamera> cameras;
  cameras.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double s = n == 1 ? 0.5 * (s0 + s1) : s0 + (s1 - s0) * k / (n - 1);
    const Vec3 centre = c.world_from_st(Vec2(s, t));
    // Shear the frustum: the principal point puts the target at the tile's centre in every view.
    const Vec3 p = R * (target - centre);
    Mat3 Kk = Mat3::Identity();
    Kk(0, 0) = fx;
    Kk(1, 1) = fy;
    Kk(0, 2) = 0.5 * (tw - 1) - fx * p.x() / p.z();
    Kk(1, 2) = 0.5 * (th - 1) - fy * p.y() / p.z();
    cameras.emplace_back(Projection::FromKRt(Kk, R, -R * centre), tw, th);
  }
  return cameras;
}

Image RenderQuilt(const LightField& lf, const QuiltLayout& layout,
                  const std::vector<DesiredCamera>& cameras, const RenderSettings& settings,
                  const Renderer& renderer, bool show_progress) {
  ValidateQuiltLayout(layout);
  if (static_cast<int>(cameras.size()) != layout.views())
    ThrowInvalidArgument("RenderQuilt: {} cameras for {} views", cameras.size(), layout.views());
  Image quilt = MakeRgbImage(layout.width, layout.height);
  std::optional<Progress> progress;
  if (show_progress)
    progress.emplace(fmt::format("rendering {} quilt views", layout.views()), layout.views());
  // One view at a time: each is a full frame, which the renderer parallelises itself.
  for (int k = 0; k < layout.views(); ++k) {
    const RenderOutput out = renderer.Render(lf, cameras[k], settings);
    const auto [x0, y0] = QuiltTileOrigin(k, layout.cols, layout.rows, layout.width, layout.height);
    for (int y = 0; y < out.color.height(); ++y)
      for (int x = 0; x < out.color.width(); ++x)
        for (int ch = 0; ch < 3; ++ch) quilt.at(x0 + x, y0 + y, ch) = out.color.at(x, y, ch);
    if (progress) progress->Advance();
  }
  if (progress) progress->Finish();
  return quilt;
}

std::filesystem::path QuiltOutputPath(const std::filesystem::path& output,
                                      const QuiltLayout& layout) {
  std::filesystem::path stem = output;
  std::string ext = stem.extension().string();
  if (ext == ".png" || ext == ".jpg" || ext == ".jpeg")
    stem.replace_extension();
  else
    ext = ".png";
  return stem.parent_path() /
         (QuiltFileStem(stem.filename().string(), layout.cols, layout.rows, layout.aspect) + ext);
}

}  // namespace drlf
