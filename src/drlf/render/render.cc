#include "drlf/render/render.h"

#include "drlf/render/coherent.h"
#include "drlf/render/per_ray.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {

int CamerasInAperture(const LightField& lf, const DesiredCamera& camera,
                      const RenderSettings& settings) {
  const Ray ray = camera.RayThroughPixel(camera.width() / 2, camera.height() / 2);
  const auto st0 = lf.surface().Intersect(ray);
  if (!st0) return 0;
  int n = 0;
  ForEachApertureCamera(lf, *st0, settings.aperture, settings.excluded, [&](int, double) { ++n; });
  return n;
}

std::string ToString(RendererKind k) {
  switch (k) {
    case RendererKind::kRayTrace: return "raytrace";
    case RendererKind::kCoherent: return "coherent";
    case RendererKind::kGl: return "gl";
  }
  return "?";
}

namespace {

Aperture Resized(const Aperture& a, double size) {
  // Image apertures keep their filter: only analytic shapes are resized.
  if (a.shape() == ApertureShape::kImage || size == a.size()) return a;
  return Aperture(a.shape(), size).Elliptical(a.aspect(), a.angle_deg());
}

}  // namespace

PerRayApertures::PerRayApertures(const LightField& lf, const DesiredCamera& camera,
                                 const RenderSettings& settings)
    : settings_(&settings) {
  const int w = camera.width(), h = camera.height();
  per_pixel_ = !settings.aperture_scale.empty();
  if (per_pixel_ && (settings.aperture_scale.width() != w || settings.aperture_scale.height() != h))
    ThrowInvalidArgument("aperture_scale is {}x{}, the camera {}x{}",
                         settings.aperture_scale.width(), settings.aperture_scale.height(), w, h);
  // The populated rectangle of the camera surface (st of the cameras that are not excluded).
  lo_ = Vec2::Constant(std::numeric_limits<double>::infinity());
  hi_ = -lo_;
  for (size_t i = 0; i < lf.size(); ++i) {
    if (!settings.excluded.empty() && settings.excluded[i]) continue;
    lo_ = lo_.cwiseMin(lf.camera(i).st);
    hi_ = hi_.cwiseMax(lf.camera(i).st);
  }
  varies_ = per_pixel_ || settings.shrink_aperture;
  double max_scale = 1.0;
  if (per_pixel_) {
    const float* v = settings.aperture_scale.data<float>();
    max_scale = std::max(
        1.0, static_cast<double>(*std::max_element(v, v + settings.aperture_scale.num_values())));
  }
  max_size_ = settings.aperture.size() * max_scale;
  if (varies_) {
    const size_t steps = static_cast<size_t>(std::ceil(max_size_ / kQuantum)) + 1;
    apertures_.resize(steps);
    made_ = std::make_unique<std::once_flag[]>(steps);
  }
}

double PerRayApertures::SizeAt(int x, int y, const Vec2& st0) const {
  double size = settings_->aperture.size();
  if (per_pixel_) size *= std::max(0.0f, settings_->aperture_scale.at(x, y, 0));
  if (settings_->shrink_aperture) {
    const double m =
        std::min({st0.x() - lo_.x(), hi_.x() - st0.x(), st0.y() - lo_.y(), hi_.y() - st0.y()});
    if (m >= 0) size = std::min(size, 2.0 * m + 1.0);
  }
  if (varies_) size = std::max(kQuantum, std::floor(size / kQuantum) * kQuantum);
  return size;
}

const Aperture& PerRayApertures::For(double size) const {
  if (!varies_) return settings_->aperture;
  const int i = std::clamp(static_cast<int>(std::lround(size / kQuantum)) - 1, 0,
                           static_cast<int>(apertures_.size()) - 1);
  std::call_once(made_[i],
                 [&] { apertures_[i] = Resized(settings_->aperture, (i + 1) * kQuantum); });
  return *apertures_[i];
}

namespace {

// Section 4.3: a focal surface (of a set) and an aperture chosen per ray, then Section 7.1's
// reconstruction of the ray with them.
RenderOutput RenderPerRay(const LightField& lf, const DesiredCamera& camera,
                          const RenderSettings& settings) {
  if (settings.n_best < 1) ThrowInvalidArgument("n_best must be >= 1, got {}", settings.n_best);
  const int w = camera.width(), h = camera.height();
  const PerRayApertures apertures(lf, camera, settings);
  const FocalSurfaceSet* set = AsSet(settings.focal);
  const int n = set ? static_cast<int>(set->size()) : 1;
  const int n_best = std::min(settings.n_best, n);
  const bool varies = apertures.varies();

  RenderOutput out{MakeRgbImage(w, h), Image(w, h, 1), Image(w, h, 1), Image(w, h, 1), Image()};
  ParallelFor(0, h, [&](int64_t yy) {
    const int y = static_cast<int>(yy);
    std::vector<std::pair<float, int>> ranked(n, {1.0f, 0});
    for (int x = 0; x < w; ++x) {
      const Ray ray = camera.RayThroughPixel(x, y);
      out.surface_index.at(x, y, 0) = -1;
      const auto st0 = lf.surface().Intersect(ray);
      if (!st0) continue;
      if (set) set->Rank(ray, n_best, &ranked);
      const double size = apertures.SizeAt(x, y, *st0);
      const Aperture& aperture = apertures.For(size);
      out.aperture_size.at(x, y, 0) = static_cast<float>(varies ? size : aperture.size());
      Eigen::Vector3d acc = Eigen::Vector3d::Zero();
      double weight_total = 0, coverage = 0;
      for (int j = 0; j < n_best; ++j) {
        if (ranked[j].first < 0) break;
        Vec3f rgb;
        float weight_sum = 0;
        const bool found =
            set ? ReconstructRay(lf, ray, FocalSurface(set->plane(ranked[j].second)), aperture,
                                 settings.vignetting, settings.excluded, &rgb, &weight_sum)
                : ReconstructRay(lf, ray, settings.focal, aperture, settings.vignetting,
                                 settings.excluded, &rgb, &weight_sum);
        if (!found) continue;
        // Blend weights proportional to the scores; a floor keeps all-zero scores usable.
        const double wj = std::max(1e-6, static_cast<double>(ranked[j].first));
        acc += wj * rgb.cast<double>();
        coverage += wj * weight_sum;
        weight_total += wj;
        if (out.surface_index.at(x, y, 0) < 0) out.surface_index.at(x, y, 0) = ranked[j].second;
      }
      if (weight_total <= 0) continue;
      const Vec3f c = (acc / weight_total).cast<float>();
      for (int ch = 0; ch < 3; ++ch) out.color.at(x, y, ch) = c[ch];
      out.weight.at(x, y, 0) = static_cast<float>(coverage / weight_total);
    }
  });
  return out;
}

}  // namespace

RenderOutput RenderRayTraced(const LightField& lf, const DesiredCamera& camera,
                             const RenderSettings& settings) {
  if (!settings.excluded.empty() && settings.excluded.size() != lf.size())
    ThrowInvalidArgument("excluded mask has {} entries for {} cameras", settings.excluded.size(),
                         lf.size());
  if (settings.sampling.active()) return RenderSampledAperture(lf, camera, settings);
  if (ChoosesPerRay(settings)) return RenderPerRay(lf, camera, settings);
  if (settings.n_best < 1) ThrowInvalidArgument("n_best must be >= 1, got {}", settings.n_best);
  RenderOutput out;
  out.color = MakeRgbImage(camera.width(), camera.height());
  out.weight = Image(camera.width(), camera.height(), 1);
  // Section 7.1: for each pixel, the ray through o and (x, y), reconstructed from the cameras in
  // its aperture. Each pixel writes only its own output, so threads cannot change the result.
  ParallelFor2D(camera.width(), camera.height(), [&](int x, int y) {
    const Ray ray = camera.RayThroughPixel(x, y);
    Vec3f rgb;
    float weight = 0;
    if (!ReconstructRay(lf, ray, settings.focal, settings.aperture, settings.vignetting,
                        settings.excluded, &rgb, &weight))
      return;
    for (int c = 0; c < 3; ++c) out.color.at(x, y, c) = rgb[c];
    out.weight.at(x, y, 0) = weight;
  });
  return out;
}

namespace {

class RayTraceRenderer final : public Renderer {
 public:
  RendererKind kind() const override { return RendererKind::kRayTrace; }
  RenderOutput Render(const LightField& lf, const DesiredCamera& camera,
                      const RenderSettings& settings) const override {
    return RenderRayTraced(lf, camera, settings);
  }
};

class CoherentRenderer final : public Renderer {
 public:
  RendererKind kind() const override { return RendererKind::kCoherent; }
  RenderOutput Render(const LightField& lf, const DesiredCamera& camera,
                      const RenderSettings& settings) const override {
    return RenderCoherent(lf, camera, settings);
  }
  void RenderInto(const LightField& lf, const DesiredCamera& camera, const RenderSettings& settings,
                  RenderOutput* out) const override {
    RenderCoherent(lf, camera, settings, out);
  }
};

}  // namespace

std::unique_ptr<Renderer> MakeRenderer(RendererKind kind) {
  switch (kind) {
    case RendererKind::kRayTrace: return std::make_unique<RayTraceRenderer>();
    case RendererKind::kCoherent: return std::make_unique<CoherentRenderer>();
    case RendererKind::kGl:
      ThrowInvalidArgument("the OpenGL renderer is in drlf::render_gl: call drlf::MakeGlRenderer");
  }
  ThrowInvalidArgument("unknown renderer");
}

}  // namespace drlf
