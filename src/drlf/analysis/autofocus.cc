#include "drlf/analysis/autofocus.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "drlf/util/error.h"
#include "drlf/util/parallel.h"
#include "drlf/util/progress.h"

namespace drlf {

namespace {

// The tiles of a subsample over a w x h view: tiles_x x tiles_y squares spread evenly (the whole
// view when it is smaller than the lattice).
std::vector<PixelRegion> SubsampleTiles(int tiles_x, int tiles_y, int tile, int w, int h) {
  if (tiles_x * tile >= w || tiles_y * tile >= h) return {PixelRegion{0, 0, w, h}};
  std::vector<PixelRegion> tiles;
  for (int j = 0; j < tiles_y; ++j)
    for (int i = 0; i < tiles_x; ++i) {
      // Tile centres at (i + 0.5) / tiles_x of the view.
      const int x = static_cast<int>(std::lround((i + 0.5) * w / tiles_x - 0.5 * tile));
      const int y = static_cast<int>(std::lround((j + 0.5) * h / tiles_y - 0.5 * tile));
      tiles.push_back(ClipRegion({x, y, tile, tile}, w, h));
    }
  return tiles;
}

void CheckSubsample(const AutoFocusSubsample& s) {
  if (s.tiles_x < 1 || s.tiles_y < 1 || s.tile < 3 || s.coarse_step < 1 || s.refine_tiles_x < 1 ||
      s.refine_tiles_y < 1 || s.refine_tile < 3 || s.refine_radius < 0)
    ThrowInvalidArgument(
        "AutoFocus: a subsample needs >= 1 tile each way, tiles of >= 3 pixels, a coarse step "
        ">= 1 and a refine radius >= 0");
}

// Chapter 10: the n best planes for a multi-focal render are the peaks of the energy curve (over
// the scored planes, in order), then the other scored planes by energy.
std::vector<int> BestPlanes(const std::vector<double>& energy, int n_best) {
  std::vector<int> scored;
  for (int k = 0; k < static_cast<int>(energy.size()); ++k)
    if (std::isfinite(energy[k])) scored.push_back(k);
  const int n = static_cast<int>(scored.size());
  std::vector<int> peaks, rest;
  for (int j = 0; j < n; ++j) {
    const double e = energy[scored[j]];
    const bool left = j == 0 || e > energy[scored[j - 1]];
    const bool right = j == n - 1 || e >= energy[scored[j + 1]];
    (left && right ? peaks : rest).push_back(scored[j]);
  }
  auto by_energy = [&](int a, int b) { return energy[a] > energy[b]; };
  std::stable_sort(peaks.begin(), peaks.end(), by_energy);
  std::stable_sort(rest.begin(), rest.end(), by_energy);
  peaks.insert(peaks.end(), rest.begin(), rest.end());
  peaks.resize(std::min<size_t>(peaks.size(), std::max(0, n_best)));
  return peaks;
}

}  // namespace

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
  // The views rendered: the whole (region of the) view, or the subsample's tiles (its coarse
  // lattice; refine: the denser one, none when the coarse lattice is the whole view).
  std::vector<DesiredCamera> views, refine;
  const std::optional<AutoFocusSubsample>& sub = options.subsample;
  if (sub) {
    CheckSubsample(*sub);
    for (const PixelRegion& t :
         SubsampleTiles(sub->tiles_x, sub->tiles_y, sub->tile, view.width(), view.height()))
      views.push_back(CropCamera(view, t));
    if (views.size() > 1)
      for (const PixelRegion& t : SubsampleTiles(sub->refine_tiles_x, sub->refine_tiles_y,
                                                 sub->refine_tile, view.width(), view.height()))
        refine.push_back(CropCamera(view, t));
  } else {
    views.push_back(view);
  }
  const int n = static_cast<int>(planes.size());
  AutoFocusResult out;
  out.planes = planes;
  out.energy.assign(n, std::numeric_limits<double>::quiet_NaN());
  RenderSettings settings;
  settings.aperture = options.aperture;
  settings.vignetting = options.vignetting;
  settings.excluded = options.excluded;
  std::optional<Progress> progress;
  if (options.show_progress) progress.emplace("auto-focus", static_cast<int64_t>(n));
  // Per plane, the energy summed over a lattice's pixels and their count: the coarse lattice's
  // (or the whole view's) and the refining one's.
  struct Sum {
    bool done = false;
    double energy = 0;
    int64_t pixels = 0;
  };
  std::vector<Sum> coarse(n), fine(n);
  auto render = [&](const std::vector<DesiredCamera>& tiles, int k, Sum* sum) {
    if (sum->done) return;
    settings.focal = planes.planes[k];
    // The tiles side by side (each small), their energies summed in order.
    std::vector<double> energy(tiles.size());
    ParallelFor(0, static_cast<int64_t>(tiles.size()), [&](int64_t i) {
      const RenderOutput r = RenderRayTraced(lf, tiles[i], settings);
      energy[i] = GradientEnergy(r.color, std::nullopt, &r.weight);
    });
    for (size_t i = 0; i < tiles.size(); ++i) {
      const int64_t p = static_cast<int64_t>(tiles[i].width()) * tiles[i].height();
      sum->energy += p * energy[i];
      sum->pixels += p;
    }
    sum->done = true;
  };
  auto score = [&](int k) {  // the coarse lattice (or the whole view)
    if (coarse[k].done) return;
    render(views, k, &coarse[k]);
    out.energy[k] = coarse[k].energy / std::max<int64_t>(1, coarse[k].pixels);
    if (progress) progress->Advance();
  };
  auto refined = [&](int k) {  // both lattices together
    score(k);
    render(refine, k, &fine[k]);
    out.energy[k] = (coarse[k].energy + fine[k].energy) /
                    std::max<int64_t>(1, coarse[k].pixels + fine[k].pixels);
    return out.energy[k];
  };
  if (!sub) {
    for (int k = 0; k < n; ++k) score(k);
    for (int k = 0; k < n; ++k)
      if (out.best < 0 || out.energy[k] > out.energy[out.best]) out.best = k;
  } else {
    // Coarse: every step-th plane and the last.
    for (int k = 0; k < n; k += sub->coarse_step) score(k);
    score(n - 1);
    int c = 0;
    for (int k = 0; k < n; ++k)
      if (std::isfinite(out.energy[k]) && !(out.energy[k] <= out.energy[c])) c = k;
    // Refine within the radius, then outwards, every second plane, while the best is at an end
    // of what is refined; last, the best plane's neighbours.
    int lo = std::max(0, c - sub->refine_radius), hi = std::min(n - 1, c + sub->refine_radius);
    for (int k = lo; k <= hi; ++k) refined(k);
    auto best_refined = [&] {
      out.best = -1;
      for (int k = lo; k <= hi; ++k)
        if (fine[k].done && (out.best < 0 || out.energy[k] > out.energy[out.best])) out.best = k;
    };
    for (best_refined();; best_refined()) {
      if (out.best == lo && lo > 0)
        refined(lo = std::max(0, lo - 2));
      else if (out.best == hi && hi < n - 1)
        refined(hi = std::min(n - 1, hi + 2));
      else
        break;
    }
    for (const int k : {out.best - 1, out.best + 1})
      if (k >= lo && k <= hi) refined(k);
    best_refined();
  }
  if (progress) progress->Finish();
  out.n_best = BestPlanes(out.energy, options.n_best);
  // The best plane first (a subsample's coarse-only planes carry another estimate).
  if (out.n_best.empty() || out.n_best[0] != out.best) {
    std::erase(out.n_best, out.best);
    out.n_best.insert(out.n_best.begin(), out.best);
    out.n_best.resize(std::min<size_t>(out.n_best.size(), options.n_best));
  }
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
