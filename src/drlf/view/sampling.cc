// A view's aperture sampling (ViewSampling) made concrete: the cameras' depth maps, loaded or
// estimated, the density and the occlusion test (render/aperture_sampling.h).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "drlf/analysis/depth_from_focus.h"
#include "drlf/image/image_io.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"
#include "drlf/view/view.h"

namespace drlf {

namespace fs = std::filesystem;

namespace {

// The depth map file of camera i, where `drlf synth` writes it: in depth/ beside the views'
// folder, named after the view, or on a grid depth_RR_CC.pfm.
std::vector<fs::path> DepthFileCandidates(const LightField& lf, size_t i) {
  const DataCamera& cam = lf.camera(i);
  const fs::path view(cam.name);
  const fs::path folder = view.parent_path().parent_path() / "depth";
  std::vector<fs::path> out{folder / (view.stem().string() + ".pfm")};
  if (cam.grid)
    out.push_back(folder / fmt::format("depth_{:02d}_{:02d}.pfm", cam.grid->row, cam.grid->col));
  return out;
}

// The focal surface's disparities over the frame (a 9x9 lattice of its pixels).
std::pair<double, double> FocalDisparities(const LightField& lf, const DesiredCamera& camera,
                                           const FocalSurface& focal) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int j = 0; j <= 8; ++j)
    for (int i = 0; i <= 8; ++i) {
      const Ray ray =
          camera.RayThroughPixel(i * (camera.width() - 1) / 8, j * (camera.height() - 1) / 8);
      const auto x = Intersect(focal, ray);
      if (!x) continue;
      const double d = std::abs(x->w()) <= 1e-12
                           ? lf.disparity_model().DisparityFromInverseDistance(0.0)
                           : lf.disparity_model().DisparityFromDepth(
                                 lf.surface().Distance(x->head<3>() / x->w()));
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  if (lo > hi) return {0.0, 0.0};
  return {lo, hi};
}

}  // namespace

std::optional<CameraDepthMaps> LoadCameraDepthMaps(const LightField& lf) {
  if (lf.size() == 0) return std::nullopt;
  CameraDepthMaps maps;
  maps.z.resize(lf.size());
  for (size_t i = 0; i < lf.size(); ++i) {
    const std::vector<fs::path> candidates = DepthFileCandidates(lf, i);
    const auto found = std::find_if(candidates.begin(), candidates.end(),
                                    [](const fs::path& f) { return fs::is_regular_file(f); });
    if (found == candidates.end()) {
      if (i == 0) return std::nullopt;
      ThrowInputError("{}: missing (the depth map of view {}; the others are there)",
                      candidates.back().string(), lf.camera(i).name);
    }
    if (i == 0) maps.source = found->parent_path().string();
    const Image raw = ReadImage(*found, ReadOptions{ColorEncoding::kLinear, false});
    if (raw.width() != lf.width() || raw.height() != lf.height() ||
        raw.format() != PixelFormat::kF32)
      ThrowInputError(
          "{}: a depth map of {}x{} ({}) for views of {}x{}: expected float depths "
          "of the views' size",
          found->string(), raw.width(), raw.height(),
          raw.format() == PixelFormat::kF32 ? "float" : "integer", lf.width(), lf.height());
    Image z(raw.width(), raw.height(), 1);
    for (int y = 0; y < z.height(); ++y)
      for (int x = 0; x < z.width(); ++x) z.at(x, y, 0) = raw.at(x, y, 0);
    maps.z[i] = std::move(z);
  }
  return maps;
}

bool SamplingNeedsDepths(const ViewSampling& v) {
  return v.virtual_cameras != VirtualCameras::kOff || v.occlusion == OcclusionTest::kOn;
}

std::shared_ptr<const CameraDepthMaps> ResolveCameraDepths(const LightField& lf,
                                                           CameraDepthSource source) {
  std::optional<CameraDepthMaps> maps;
  if (source != CameraDepthSource::kFocus) maps = LoadCameraDepthMaps(lf);
  if (!maps && source == CameraDepthSource::kGiven)
    ThrowInputError("{}: no depth maps of the views there (sampling.depth given)",
                    DepthFileCandidates(lf, 0).front().parent_path().string());
  if (!maps) {
    DRLF_LOG_INFO("estimating the cameras' depth maps by depth from focus (aperture sampling)");
    maps = CameraDepthsFromFocus(lf);
  }
  return std::make_shared<const CameraDepthMaps>(std::move(*maps));
}

ApertureSampling ResolveViewSampling(const LightField& lf, const ViewSampling& v,
                                     const DesiredCamera& camera, const FocalSurface& focal,
                                     std::string* description,
                                     std::shared_ptr<const CameraDepthMaps> depths) {
  ApertureSampling s;
  s.max_copy_px = v.max_copy_px;
  s.occlusion_tolerance = v.occlusion_tolerance;
  const bool virtual_on = v.virtual_cameras != VirtualCameras::kOff;
  const bool on_map = std::holds_alternative<std::shared_ptr<const DepthMapSurface>>(focal);
  s.occlusion = v.occlusion == OcclusionTest::kOn ||
                (v.occlusion == OcclusionTest::kAuto && virtual_on && on_map);
  description->clear();
  if (!virtual_on && !s.occlusion) return s;
  if (virtual_on && !lf.grid())
    ThrowParameterError("sampling.virtual_cameras",
                        "virtual cameras need a camera lattice (a grid set); this set is posed");
  s.depths = depths ? std::move(depths) : ResolveCameraDepths(lf, v.depth);
  if (v.virtual_cameras == VirtualCameras::kAuto) {
    const auto scene = DisparityRangeOf(lf, *s.depths);
    s.density =
        scene ? PlenopticDensity(*scene, FocalDisparities(lf, camera, focal), s.max_copy_px) : 1;
  } else if (virtual_on) {
    s.density = static_cast<int>(v.virtual_cameras);
  }
  *description = fmt::format(
      "{} virtual camera{} per spacing{}, occlusion test {}, depth maps from {}", s.density,
      s.density == 1 ? "" : "s", v.virtual_cameras == VirtualCameras::kAuto ? " (auto)" : "",
      s.occlusion ? "on" : "off", s.depths->source);
  return s;
}

}  // namespace drlf
