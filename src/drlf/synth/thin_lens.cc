// SyntheticScene::RenderThinLens: the image a synthetic aperture approximates, with the aperture
// sampled densely instead of at the data cameras (thesis Section 4.1: the synthetic aperture is
// a lens whose pupil lies on the camera surface). Ground truth for the renders' focal blur: where
// the data cameras sample the aperture too sparsely for the defocus, the exact refocus shows
// repeated copies (ghosts) that this image does not.

#include <cmath>

#include "drlf/synth/synthetic.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace {

// The k-th of n points of the base-2 and base-3 radical inverses (Halton), in [0, 1)^2: a
// low-discrepancy pixel offset for each lens stratum, so pixel and lens are sampled together.
Vec2 Halton(int k) {
  const auto radical = [](int i, int base) {
    double f = 1, r = 0;
    for (; i > 0; i /= base) {
      f /= base;
      r += f * (i % base);
    }
    return r;
  };
  return Vec2(radical(k + 1, 2), radical(k + 1, 3));
}

}  // namespace

Image SyntheticScene::RenderThinLens(const Projection& camera, int width, int height,
                                     const ThinLens& lens) const {
  if (width <= 0 || height <= 0)
    ThrowInvalidArgument("RenderThinLens: image size must be positive, got {}x{}", width, height);
  if (lens.samples <= 0 || !(lens.half_width > 0) || !lens.weight)
    ThrowInvalidArgument("RenderThinLens: needs samples, a positive half width and a weight");
  const CameraSurface& C = lens.surface;
  const HPlane surface_plane = HPlane::FromPointNormal(C.origin(), C.normal());
  const int n = lens.samples;
  // Lens strata over the filter's square support, in camera spacings, with their weights.
  struct Sample {
    Vec2 st;
    double w;
    Vec2 pixel;
  };
  std::vector<Sample> samples;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2 st(lens.half_width * (2.0 * (i + 0.5) / n - 1.0),
                    lens.half_width * (2.0 * (j + 0.5) / n - 1.0));
      const double w = lens.weight(st.x(), st.y());
      if (w > 0) samples.push_back({st, w, Halton(j * n + i) - Vec2(0.5, 0.5)});
    }
  if (samples.empty()) ThrowInvalidArgument("RenderThinLens: the weight is zero on its support");
  Image rgb(width, height, 3);
  ParallelFor(0, height, [&](int64_t yy) {
    const int y = static_cast<int>(yy);
    for (int x = 0; x < width; ++x) {
      Vec3 sum = Vec3::Zero();
      double wsum = 0;
      for (const Sample& s : samples) {
        // The desired ray through this sample's point of the pixel, its focal point on F, and
        // the aperture centre where it crosses the camera surface.
        const Ray r = camera.RayThrough(x + s.pixel.x(), y + s.pixel.y());
        const Vec4 f = lens.focus.Intersect(r), c = surface_plane.Intersect(r);
        if (std::abs(c.w()) < 1e-300) continue;
        const Vec3 centre = c.head<3>() / c.w();
        const Vec2 st0 = C.st_from_world(centre);
        const Vec3 o = C.world_from_st(st0 + s.st);
        // Towards the focal point; from it where it lies behind the surface (a plane beyond
        // infinity in disparity); along its direction where it is at infinity.
        Vec3 d = f.head<3>();
        if (std::abs(f.w()) > 1e-12 * f.head<3>().norm()) {
          const Vec3 X = f.head<3>() / f.w();
          d = C.Distance(X) > 0 ? Vec3(X - o) : Vec3(o - X);
        }
        if (d.dot(C.normal()) < 0) d = -d;
        Vec3f c_rgb;
        Trace(Ray{o, d.normalized()}, &c_rgb, nullptr, nullptr);
        sum += s.w * c_rgb.cast<double>();
        wsum += s.w;
      }
      for (int k = 0; k < 3; ++k)
        rgb.at(x, y, k) = wsum > 0 ? static_cast<float>(sum[k] / wsum) : 0.0f;
    }
  });
  return rgb;
}

}  // namespace drlf
