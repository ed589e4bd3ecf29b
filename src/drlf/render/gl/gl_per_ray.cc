#include "drlf/render/gl/gl_per_ray.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>

#include "drlf/render/per_ray.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf::gl {
namespace {

// The parallax of the homogeneous point X on the ray (o, d): X = alpha (o, 1) + beta (d, 0), so
// alpha = X.w and beta d = X.xyz - X.w o; nullopt when X is the centre itself.
std::optional<float> RayParallax(const Ray& ray, const Vec4& X) {
  const double beta = (X.head<3>() - X.w() * ray.o).dot(ray.d) / ray.d.squaredNorm();
  if (beta == 0.0) return std::nullopt;
  return static_cast<float>(X.w() / beta);
}

PerRayAperture Parameters(const Aperture& a) {
  const double sigma = a.size() / 6.0;
  PerRayAperture p;
  p.half = static_cast<float>(a.half_width());
  p.neg_inv_two_var = static_cast<float>(-1.0 / (2 * sigma * sigma));
  p.reach = static_cast<float>(a.reach());
  p.integral = static_cast<float>(a.Integral());
  p.degenerate = a.degenerate() ? 1.0f : 0.0f;
  p.elliptical = a.elliptical() ? 1.0f : 0.0f;
  return p;
}

// Keeps the cache's entries only when they were made for this base aperture.
void Reset(const Aperture& a, size_t steps, PerRayApertureCache* cache) {
  const void* filter = a.filter_image();
  if (cache->shape != static_cast<int>(a.shape()) || cache->size != a.size() ||
      cache->aspect != a.aspect() || cache->angle != a.angle_deg() || cache->filter != filter) {
    cache->entries.clear();
    cache->made.clear();
    cache->shape = static_cast<int>(a.shape());
    cache->size = a.size();
    cache->aspect = a.aspect();
    cache->angle = a.angle_deg();
    cache->filter = filter;
  }
  if (cache->entries.size() < steps) {
    cache->entries.resize(steps);
    cache->made.resize(steps, 0);
  }
}

}  // namespace

void PreparePerRay(const LightField& lf, const DesiredCamera& camera,
                   const RenderSettings& settings, PerRayApertureCache* cache, PerRayFrame* f) {
  if (settings.n_best < 1) ThrowInvalidArgument("n_best must be >= 1, got {}", settings.n_best);
  const int w = camera.width(), h = camera.height();
  const PerRayApertures apertures(lf, camera, settings);
  const FocalSurfaceSet* set = AsSet(settings.focal);
  f->width = w;
  f->height = h;
  f->set = set != nullptr;
  f->n_focal = set ? std::min(settings.n_best, static_cast<int>(set->size())) : 1;
  f->varies = apertures.varies();
  const size_t npx = static_cast<size_t>(w) * h;
  const int n_focal = f->n_focal;
  f->rays.assign(npx * 4 * n_focal, 0.0f);
  f->plane.assign(npx * n_focal, -1);
  f->size.assign(npx, 0.0f);
  // Sizes step by kQuantum when they vary: index k is size (k + 1) kQuantum (PerRayApertures::For).
  const size_t steps =
      f->varies
          ? static_cast<size_t>(std::ceil(apertures.max_size() / PerRayApertures::kQuantum)) + 1
          : 1;
  auto used = std::make_unique<std::atomic<uint8_t>[]>(steps);
  ParallelFor(0, h, [&](int64_t yy) {
    const int y = static_cast<int>(yy);
    std::vector<std::pair<float, int>> ranked(set ? set->size() : 1, {1.0f, 0});
    for (int x = 0; x < w; ++x) {
      const size_t p = static_cast<size_t>(y) * w + x;
      float* ray0 = f->rays.data() + 4 * p;
      ray0[2] = -1.0f;
      const Ray ray = camera.RayThroughPixel(x, y);
      const auto st0 = lf.surface().Intersect(ray);
      if (!st0) continue;
      const double size = apertures.SizeAt(x, y, *st0);
      f->size[p] = static_cast<float>(size);
      size_t k = 0;
      if (f->varies)
        k = static_cast<size_t>(std::clamp<long>(std::lround(size / PerRayApertures::kQuantum) - 1,
                                                 0, static_cast<long>(steps) - 1));
      used[k].store(1, std::memory_order_relaxed);
      ray0[2] = static_cast<float>(k);
      if (set) set->Rank(ray, n_focal, &ranked);
      for (int j = 0; j < n_focal; ++j) {
        if (ranked[j].first < 0) break;
        const auto X =
            set ? set->plane(ranked[j].second).Intersect(ray) : Intersect(settings.focal, ray);
        if (!X) continue;
        const auto q = RayParallax(ray, *X);
        if (!q) continue;
        float* r = f->rays.data() + 4 * (j * npx + p);
        r[0] = *q;
        // Blend weights proportional to the scores; a floor keeps all-zero scores usable.
        r[1] = std::max(1e-6f, ranked[j].first);
        f->plane[j * npx + p] = static_cast<int16_t>(ranked[j].second);
      }
    }
  });
  // The table holds the sizes the frame uses, in order; pixels get their entry's position.
  f->apertures.clear();
  f->one_size.reset();
  if (!f->varies) {
    f->apertures.push_back(Parameters(settings.aperture));
    return;
  }
  Reset(settings.aperture, steps, cache);
  std::vector<float> position(steps, -1.0f);
  for (size_t k = 0; k < steps; ++k) {
    if (!used[k].load(std::memory_order_relaxed)) continue;
    if (!cache->made[k]) {
      cache->entries[k] = Parameters(apertures.For((k + 1) * PerRayApertures::kQuantum));
      cache->made[k] = 1;
    }
    position[k] = static_cast<float>(f->apertures.size());
    f->apertures.push_back(cache->entries[k]);
    if (f->apertures.size() == 1) f->one_size = apertures.For((k + 1) * PerRayApertures::kQuantum);
  }
  if (f->apertures.size() != 1) f->one_size.reset();
  ParallelFor(0, h, [&](int64_t y) {
    for (size_t p = static_cast<size_t>(y) * w, end = p + w; p < end; ++p) {
      float& k = f->rays[4 * p + 2];
      if (k >= 0) k = position[static_cast<size_t>(k)];
    }
  });
}

}  // namespace drlf::gl
