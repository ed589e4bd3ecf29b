#include "drlf/analysis/multifocal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {

FocalSurfaceSet::FocalSurfaceSet(ScoreVolume volume) : volume_(std::move(volume)) {
  if (volume_.size() == 0) ThrowInvalidArgument("FocalSurfaceSet: the score volume is empty");
  if (volume_.score.size() != volume_.size())
    ThrowInvalidArgument("FocalSurfaceSet: {} planes but {} score textures", volume_.size(),
                         volume_.score.size());
  for (const FocalPlane& p : volume_.planes) surfaces_.push_back(p);
}

FocalSurfaceSet FocalSurfaceSet::Unscored(std::vector<FocalPlane> planes) {
  if (planes.empty()) ThrowInvalidArgument("FocalSurfaceSet: no planes");
  ScoreVolume v;
  v.planes = std::move(planes);
  v.score.resize(v.planes.size());
  FocalSurfaceSet set(std::move(v));
  set.scored_ = false;
  return set;
}

float FocalSurfaceSet::ScoreAt(size_t k, const Vec4& x_world) const {
  if (!scored_) return 1.0f;
  const Vec3 h = volume_.reference.pixel_from_world() * x_world;
  // Behind the reference camera (depth sign against its third row) there is no texture.
  if (h.z() == 0 || volume_.reference.Depth(x_world.head<3>() / x_world.w()) <= 0) return 0.0f;
  Vec3f s;
  if (!volume_.score[k].Bilerp(h.x() / h.z(), h.y() / h.z(), &s)) return 0.0f;
  return s.x();
}

int FocalSurfaceSet::BestFor(const Ray& ray) const {
  int best = -1;
  float best_score = 0;
  for (size_t k = 0; k < surfaces_.size(); ++k) {
    const auto x_focal = Intersect(surfaces_[k], ray);
    if (!x_focal) continue;
    const float s = ScoreAt(k, *x_focal);
    if (best < 0 || s > best_score) {
      best = static_cast<int>(k);
      best_score = s;
    }
  }
  return best;
}

namespace {

// The populated rectangle of the camera surface (st of the cameras that are not excluded).
struct StBounds {
  Vec2 lo, hi;
};

StBounds PopulatedBounds(const LightField& lf, const std::vector<uint8_t>& excluded) {
  StBounds b{Vec2::Constant(std::numeric_limits<double>::infinity()),
             Vec2::Constant(-std::numeric_limits<double>::infinity())};
  for (size_t i = 0; i < lf.size(); ++i) {
    if (!excluded.empty() && excluded[i]) continue;
    b.lo = b.lo.cwiseMin(lf.camera(i).st);
    b.hi = b.hi.cwiseMax(lf.camera(i).st);
  }
  return b;
}

Aperture Resized(const Aperture& a, double size) {
  // Image apertures keep their filter: only analytic shapes are resized.
  if (a.shape() == ApertureShape::kImage || size == a.size()) return a;
  return Aperture(a.shape(), size);
}

}  // namespace

MultiFocalOutput RenderMultiFocal(const LightField& lf, const DesiredCamera& camera,
                                  const FocalSurfaceSet& set, const MultiFocalSettings& settings) {
  if (settings.n_best < 1) ThrowInvalidArgument("RenderMultiFocal: n_best must be >= 1");
  if (!settings.excluded.empty() && settings.excluded.size() != lf.size())
    ThrowInvalidArgument("RenderMultiFocal: excluded mask has {} entries for {} cameras",
                         settings.excluded.size(), lf.size());
  const int w = camera.width(), h = camera.height();
  const bool per_pixel = !settings.aperture_scale.empty();
  if (per_pixel && (settings.aperture_scale.width() != w || settings.aperture_scale.height() != h))
    ThrowInvalidArgument("RenderMultiFocal: aperture_scale is {}x{}, the camera {}x{}",
                         settings.aperture_scale.width(), settings.aperture_scale.height(), w, h);
  const StBounds bounds = PopulatedBounds(lf, settings.excluded);
  const int n = static_cast<int>(set.size());
  const int n_best = std::min(settings.n_best, n);

  // Apertures are made once per distinct size: sizes are quantised down to 1/8 camera spacing
  // when they vary per pixel (so a shrunk support never grows past the edge).
  constexpr double kQuantum = 0.125;
  const bool varies = per_pixel || settings.shrink_at_edge;
  auto aperture_size = [&](int x, int y, const Vec2& st0) {
    double size = settings.aperture.size();
    if (per_pixel) size *= std::max(0.0f, settings.aperture_scale.at(x, y, 0));
    if (settings.shrink_at_edge) {
      const double m = std::min({st0.x() - bounds.lo.x(), bounds.hi.x() - st0.x(),
                                 st0.y() - bounds.lo.y(), bounds.hi.y() - st0.y()});
      if (m >= 0) size = std::min(size, 2.0 * m + 1.0);
    }
    if (varies) size = std::max(kQuantum, std::floor(size / kQuantum) * kQuantum);
    return size;
  };
  const int max_steps =
      static_cast<int>(
          std::ceil(settings.aperture.size() *
                    (per_pixel ? std::max(1.0, static_cast<double>(*std::max_element(
                                                   settings.aperture_scale.data<float>(),
                                                   settings.aperture_scale.data<float>() +
                                                       settings.aperture_scale.num_values())))
                               : 1.0) /
                    kQuantum)) +
      1;
  std::vector<Aperture> apertures;
  if (varies)
    for (int i = 1; i <= max_steps; ++i)
      apertures.push_back(Resized(settings.aperture, i * kQuantum));
  auto aperture_for = [&](double size) -> const Aperture& {
    if (!varies) return settings.aperture;
    const int i = std::clamp(static_cast<int>(std::lround(size / kQuantum)) - 1, 0,
                             static_cast<int>(apertures.size()) - 1);
    return apertures[i];
  };

  MultiFocalOutput out;
  out.render.color = MakeRgbImage(w, h);
  out.render.weight = Image(w, h, 1);
  out.surface_index = Image(w, h, 1);
  out.aperture_size = Image(w, h, 1);
  ParallelFor(0, h, [&](int64_t yy) {
    const int y = static_cast<int>(yy);
    std::vector<std::pair<float, int>> ranked(n);
    for (int x = 0; x < w; ++x) {
      const Ray ray = camera.RayThroughPixel(x, y);
      out.surface_index.at(x, y, 0) = -1;
      const auto st0 = lf.surface().Intersect(ray);
      if (!st0) continue;
      // Section 4.3: intersect every surface, look up its score, keep the best (n best).
      for (int k = 0; k < n; ++k) {
        const auto x_focal = Intersect(set.surface(k), ray);
        ranked[k] = {x_focal ? set.ScoreAt(k, *x_focal) : -1.0f, k};
      }
      // Ties (e.g. all zero where no texture tells the planes apart) go to the lower index.
      std::partial_sort(ranked.begin(), ranked.begin() + n_best, ranked.end(),
                        [](const auto& a, const auto& b) {
                          return a.first > b.first || (a.first == b.first && a.second < b.second);
                        });
      const double size = aperture_size(x, y, *st0);
      const Aperture& aperture = aperture_for(size);
      out.aperture_size.at(x, y, 0) = static_cast<float>(varies ? size : aperture.size());
      Eigen::Vector3d acc = Eigen::Vector3d::Zero();
      double weight_total = 0, coverage = 0;
      for (int j = 0; j < n_best; ++j) {
        if (ranked[j].first < 0) break;
        Vec3f rgb;
        float weight_sum = 0;
        if (!ReconstructRay(lf, ray, set.surface(ranked[j].second), aperture, settings.vignetting,
                            settings.excluded, &rgb, &weight_sum))
          continue;
        // Blend weights proportional to the scores; a floor keeps all-zero scores usable.
        const double wj = std::max(1e-6, static_cast<double>(ranked[j].first));
        acc += wj * rgb.cast<double>();
        coverage += wj * weight_sum;
        weight_total += wj;
        if (out.surface_index.at(x, y, 0) < 0) out.surface_index.at(x, y, 0) = ranked[j].second;
      }
      if (weight_total <= 0) continue;
      const Vec3f c = (acc / weight_total).cast<float>();
      for (int ch = 0; ch < 3; ++ch) out.render.color.at(x, y, ch) = c[ch];
      out.render.weight.at(x, y, 0) = static_cast<float>(coverage / weight_total);
    }
  });
  return out;
}

MultiFocalRenderer::MultiFocalRenderer(std::shared_ptr<const FocalSurfaceSet> set,
                                       MultiFocalSettings options)
    : set_(std::move(set)), options_(std::move(options)) {
  if (!set_) ThrowInvalidArgument("MultiFocalRenderer: no focal-surface set");
}

RenderOutput MultiFocalRenderer::Render(const LightField& lf, const DesiredCamera& camera,
                                        const RenderSettings& settings) const {
  MultiFocalSettings s = options_;
  s.aperture = settings.aperture;
  s.vignetting = settings.vignetting;
  s.excluded = settings.excluded;
  return RenderMultiFocal(lf, camera, *set_, s).render;
}

}  // namespace drlf
