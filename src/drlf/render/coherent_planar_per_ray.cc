// Frames that choose per ray (Section 4.3) but reduce to planar frames, for the coherent renderer.
//
// The plane-set path (CoherentPath::kPlaneSet): a scored set of focal planes
// (thesis Section 4.3) with one aperture for every ray. Each ray's plane (or its n best, with
// their blend weights) is known before any camera is read: the set ranks the planes where the ray
// meets them, exactly as the reference ray tracer does (FocalSurfaceSet::Rank). So the frame is
// rendered band by band: in each band of rows, every plane that some pixel of the band chose is
// rendered by the planar paths (shift-and-add, scaled shift-and-add or the homography kernel) on
// that band alone (the desired camera cropped to it), and each pixel takes its planes' results
// with the reference's score weights. A plane no pixel of a band chose costs nothing there.
//
// A shrinking aperture seen from a desired camera on C: every ray crosses C at the desired centre,
// so every ray has the same aperture size, and the frame is the planar frame with the aperture
// resized (and the per-ray outputs filled in).

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <vector>

#include "drlf/render/coherent.h"
#include "drlf/render/coherent_jobs.h"
#include "drlf/render/per_ray.h"
#include "drlf/util/parallel.h"

namespace drlf::coherent {
namespace {

constexpr int kBandRows = 64;

// The desired camera's rows [y0, y0 + rows): the same rays, its pixel (x, y) being (x, y0 + y).
DesiredCamera Band(const DesiredCamera& camera, int y0, int rows) {
  Mat3 T = Mat3::Identity();
  T(1, 2) = -y0;
  return DesiredCamera(Projection(T * camera.projection().pixel_from_world()), camera.width(),
                       rows);
}

// Resized apertures by (shape, size, aspect, angle), made once: making a disc or a Gaussian
// integrates it numerically, which costs more than a small frame.
const Aperture& ResizedCached(const Aperture& a, double size) {
  static std::mutex mutex;
  static std::map<std::tuple<int, double, double, double>, std::unique_ptr<Aperture>> cache;
  const std::lock_guard lock(mutex);
  auto& slot = cache[{static_cast<int>(a.shape()), size, a.aspect(), a.angle_deg()}];
  if (!slot) {
    if (cache.size() > 256) cache.clear();  // sizes are quantised: this hardly happens
    slot =
        std::make_unique<Aperture>(Aperture(a.shape(), size).Elliptical(a.aspect(), a.angle_deg()));
  }
  return *slot;
}

}  // namespace

std::optional<double> SharedApertureSize(const LightField& lf, const DesiredCamera& camera,
                                         const RenderSettings& settings) {
  if (!settings.shrink_aperture || !settings.aperture_scale.empty() || settings.sampling.active() ||
      !std::holds_alternative<FocalPlane>(settings.focal) ||
      settings.aperture.shape() == ApertureShape::kImage || settings.n_best < 1)
    return std::nullopt;
  const Vec3& o = camera.projection().centre();
  if (!IsOnSurface(lf.surface(), o)) return std::nullopt;
  const PerRayApertures apertures(lf, camera, settings);
  return apertures.SizeAt(0, 0, lf.surface().st_from_world(o));
}

RenderSettings WithSharedAperture(const RenderSettings& settings, double size) {
  RenderSettings s = settings;
  s.shrink_aperture = false;
  if (size != settings.aperture.size()) s.aperture = ResizedCached(settings.aperture, size);
  return s;
}

void FillSharedApertureOutputs(const LightField& lf, const DesiredCamera& camera, double size,
                               RenderOutput* out) {
  const int w = camera.width(), h = camera.height();
  out->surface_index = Image(w, h, 1);
  out->aperture_size = Image(w, h, 1);
  ParallelFor(0, h, [&](int64_t yy) {
    const int y = static_cast<int>(yy);
    for (int x = 0; x < w; ++x) {
      const bool on_c = lf.surface().Intersect(camera.RayThroughPixel(x, y)).has_value();
      out->surface_index.at(x, y, 0) = out->weight.at(x, y, 0) > 0 ? 0.0f : -1.0f;
      out->aperture_size.at(x, y, 0) = on_c ? static_cast<float>(size) : 0.0f;
    }
  });
}

void RenderPlaneSetCoherent(const LightField& lf, const DesiredCamera& camera,
                            const RenderSettings& settings, RenderOutput* out) {
  const FocalSurfaceSet& set = *AsSet(settings.focal);
  const int planes = static_cast<int>(set.size());
  const int n_best = std::min(settings.n_best, planes);
  const int w = camera.width(), h = camera.height();
  // Every ray's n best planes (-1: none) and their blend weights, and whether it meets C.
  std::vector<int16_t> chosen(static_cast<size_t>(w) * h * n_best, -1);
  std::vector<float> blend(chosen.size(), 0.0f);
  std::vector<uint8_t> on_c(static_cast<size_t>(w) * h, 0);
  ParallelFor(0, h, [&](int64_t yy) {
    const int y = static_cast<int>(yy);
    std::vector<std::pair<float, int>> ranked;
    for (int x = 0; x < w; ++x) {
      const size_t p = static_cast<size_t>(y) * w + x;
      const Ray ray = camera.RayThroughPixel(x, y);
      if (!lf.surface().Intersect(ray)) continue;
      on_c[p] = 1;
      set.Rank(ray, n_best, &ranked);
      for (int j = 0; j < n_best; ++j) {
        if (ranked[j].first < 0) break;
        chosen[p * n_best + j] = static_cast<int16_t>(ranked[j].second);
        // Blend weights proportional to the scores; a floor keeps all-zero scores usable.
        blend[p * n_best + j] = std::max(1e-6f, ranked[j].first);
      }
    }
  });

  const auto fits = [&](const Image& im, int channels) {
    return im.width() == w && im.height() == h && im.channels() == channels &&
           im.format() == PixelFormat::kF32 && im.encoding() == ColorEncoding::kLinear;
  };
  if (!fits(out->color, 3)) out->color = MakeRgbImage(w, h);
  if (!fits(out->weight, 1)) out->weight = Image(w, h, 1);
  if (!fits(out->surface_index, 1)) out->surface_index = Image(w, h, 1);
  if (!fits(out->aperture_size, 1)) out->aperture_size = Image(w, h, 1);
  // One planar frame per plane and band, reused from band to band and frame to frame.
  // (Named by reference: inside the parallel loops below the thread_local's name would be each
  // worker thread's own.)
  thread_local std::vector<RenderOutput> scratch;
  std::vector<RenderOutput>& plane_out = scratch;
  if (plane_out.size() < static_cast<size_t>(planes)) plane_out.resize(planes);
  RenderSettings planar = settings;
  planar.n_best = 1;
  std::vector<uint8_t> used(planes);
  for (int y0 = 0; y0 < h; y0 += kBandRows) {
    const int rows = std::min(kBandRows, h - y0);
    const size_t p0 = static_cast<size_t>(y0) * w, p1 = p0 + static_cast<size_t>(rows) * w;
    std::fill(used.begin(), used.end(), 0);
    for (size_t i = p0 * n_best; i < p1 * n_best; ++i)
      if (chosen[i] >= 0) used[chosen[i]] = 1;
    const DesiredCamera band = Band(camera, y0, rows);
    for (int k = 0; k < planes; ++k) {
      if (!used[k]) continue;
      planar.focal = set.plane(k);
      RenderCoherent(lf, band, planar, &plane_out[k]);
    }
    // Section 4.3's blend of the reconstructions with the n best planes, as RenderPerRay.
    ParallelFor(0, rows, [&](int64_t r) {
      for (int x = 0; x < w; ++x) {
        const size_t p = p0 + static_cast<size_t>(r) * w + x;
        double acc[3] = {0, 0, 0}, total = 0, coverage = 0;
        float index = -1;
        for (int j = 0; j < n_best; ++j) {
          const int k = chosen[p * n_best + j];
          if (k < 0) break;
          const float weight = plane_out[k].weight.at(x, static_cast<int>(r), 0);
          if (!(weight > 0)) continue;  // no sample: ReconstructRay found none
          const double wj = blend[p * n_best + j];
          const float* rgb = &plane_out[k].color.at(x, static_cast<int>(r), 0);
          for (int c = 0; c < 3; ++c) acc[c] += wj * rgb[c];
          coverage += wj * weight;
          total += wj;
          if (index < 0) index = static_cast<float>(k);
        }
        float* rgb = out->color.data<float>() + 3 * p;
        for (int c = 0; c < 3; ++c) rgb[c] = total > 0 ? static_cast<float>(acc[c] / total) : 0.0f;
        out->weight.data<float>()[p] = total > 0 ? static_cast<float>(coverage / total) : 0.0f;
        out->surface_index.data<float>()[p] = index;
        out->aperture_size.data<float>()[p] =
            on_c[p] ? static_cast<float>(settings.aperture.size()) : 0.0f;
      }
    });
  }
}

}  // namespace drlf::coherent
