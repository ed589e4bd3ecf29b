#include "drlf/analysis/autofocus.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "drlf/util/error.h"
#include "drlf/util/progress.h"

namespace drlf {

AutoFocusResult AutoFocus(const LightField& lf, const DesiredCamera& camera,
                          const PlaneStack& planes, const AutoFocusOptions& options) {
  if (planes.size() == 0) ThrowInvalidArgument("AutoFocus: the plane stack is empty");
  kAutoFocusNBestSpec.Check(options.n_best);
  DesiredCamera view = camera;
  if (options.region) {
    const PixelRegion r = ClipRegion(*options.region, camera.width(), camera.height());
    if (r.width < 3 || r.height < 3)
      ThrowInvalidArgument("AutoFocus: region {}x{} at ({}, {}) is not inside the {}x{} view",
                           options.region->width, options.region->height, options.region->x,
                           options.region->y, camera.width(), camera.height());
    view = CropCamera(camera, r);  // only the region is rendered
  }
  AutoFocusResult out;
  out.planes = planes;
  RenderSettings settings;
  settings.aperture = options.aperture;
  settings.vignetting = options.vignetting;
  settings.excluded = options.excluded;
  std::optional<Progress> progress;
  if (options.show_progress) progress.emplace("auto-focus", static_cast<int64_t>(planes.size()));
  for (size_t k = 0; k < planes.size(); ++k) {
    settings.focal = planes.planes[k];
    const RenderOutput r = RenderRayTraced(lf, view, settings);
    out.energy.push_back(GradientEnergy(r.color, std::nullopt, &r.weight));
    if (progress) progress->Advance();
  }
  if (progress) progress->Finish();
  const int n = static_cast<int>(planes.size());
  out.best =
      static_cast<int>(std::max_element(out.energy.begin(), out.energy.end()) - out.energy.begin());
  // Chapter 10: the n best planes for a multi-focal render are the peaks of the energy curve.
  std::vector<int> peaks, rest;
  for (int k = 0; k < n; ++k) {
    const bool left = k == 0 || out.energy[k] > out.energy[k - 1];
    const bool right = k == n - 1 || out.energy[k] >= out.energy[k + 1];
    (left && right ? peaks : rest).push_back(k);
  }
  auto by_energy = [&](int a, int b) { return out.energy[a] > out.energy[b]; };
  std::stable_sort(peaks.begin(), peaks.end(), by_energy);
  std::stable_sort(rest.begin(), rest.end(), by_energy);
  peaks.insert(peaks.end(), rest.begin(), rest.end());
  peaks.resize(std::min<size_t>(peaks.size(), std::max(0, options.n_best)));
  out.n_best = peaks;
  return out;
}

ClickFocus ClickToFocus(const LightField& lf, const DesiredCamera& camera, double x, double y,
                        const PlaneStack& planes, const ClickFocusOptions& options) {
  if (planes.size() < 3) ThrowInvalidArgument("ClickToFocus: need >= 3 planes");
  kClickFocusWindowSpec.Check(options.window_radius);
  if (!(x >= -0.5 && y >= -0.5 && x <= camera.width() - 0.5 && y <= camera.height() - 0.5))
    ThrowInvalidArgument("ClickToFocus: pixel ({}, {}) is outside the {}x{} view", x, y,
                         camera.width(), camera.height());
  const int px = static_cast<int>(std::lround(x)), py = static_cast<int>(std::lround(y));
  const int r = std::max(0, options.window_radius);
  const PixelRegion window =
      ClipRegion({px - r, py - r, 2 * r + 1, 2 * r + 1}, camera.width(), camera.height());
  // The score volume of the window alone (Section 4.3's scores along the clicked ray).
  const ScoreVolume v = ComputeScores(lf, CropCamera(camera, window), planes, options.scores);
  ClickFocus out;
  const int n = static_cast<int>(planes.size());
  for (int k = 0; k < n; ++k) {
    double sum = 0;
    int count = 0;
    for (int j = 0; j < window.height; ++j)
      for (int i = 0; i < window.width; ++i) {
        const float c = v.cost[k].at(i, j, 0);
        if (std::isfinite(c)) {
          sum += c;
          ++count;
        }
      }
    out.cost.push_back(count ? sum / count : std::numeric_limits<double>::quiet_NaN());
  }
  int best = -1;
  for (int k = 0; k < n; ++k)
    if (std::isfinite(out.cost[k]) && (best < 0 || out.cost[k] < out.cost[best])) best = k;
  if (best < 0) return out;
  out.found = true;
  out.plane = best;
  double q = planes.inverse_depths[best];
  if (best > 0 && best < n - 1 && std::isfinite(out.cost[best - 1]) &&
      std::isfinite(out.cost[best + 1])) {
    // Parabola through the neighbours; the planes are uniform in q, so refine in q.
    const double cm = out.cost[best - 1], c0 = out.cost[best], cp = out.cost[best + 1];
    const double curvature = cm - 2 * c0 + cp;
    const double step = 0.5 * (planes.inverse_depths[best + 1] - planes.inverse_depths[best - 1]);
    if (curvature > 0) q += step * std::clamp(0.5 * (cm - cp) / curvature, -0.5, 0.5);
  }
  out.inverse_depth = q;
  out.disparity = lf.disparity_model().DisparityFromInverseDistance(q);
  out.depth = q == 0 ? std::numeric_limits<double>::infinity() : 1.0 / q;
  out.focal_plane = PlanesByInverseDepth(lf, {q}).planes[0];
  if (const auto hit = out.focal_plane.Intersect(camera.projection().RayThrough(x, y));
      hit && hit->w() != 0)
    out.p_world = hit->head<3>() / hit->w();
  return out;
}

}  // namespace drlf
