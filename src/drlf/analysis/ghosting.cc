#include "drlf/analysis/ghosting.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "drlf/image/color.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// One-channel luminance in a plain array, for sampling.
struct Luma {
  int w = 0, h = 0;
  std::vector<float> v;
  float At(int x, int y) const { return v[static_cast<size_t>(y) * w + x]; }
  // Bilinear at (x, y), which the caller keeps within the pixel centres [0, w-1] x [0, h-1].
  float Sample(double x, double y) const {
    const int x0 = std::clamp(static_cast<int>(std::floor(x)), 0, w - 1);
    const int y0 = std::clamp(static_cast<int>(std::floor(y)), 0, h - 1);
    const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
    const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
    return (1 - fy) * ((1 - fx) * At(x0, y0) + fx * At(x1, y0)) +
           fy * ((1 - fx) * At(x0, y1) + fx * At(x1, y1));
  }
  bool Inside(double x, double y) const { return x >= 0 && y >= 0 && x <= w - 1 && y <= h - 1; }
};

// Ripple and change of the luminance at pixel (x, y) along the copy displacement (tx, ty):
// *ripple = I - the box of that length (the mean of samples at most half a pixel apart, midpoint
// rule), *change = I(p + t/2) - I(p - t/2). False when a box end leaves the image or a sample is
// not finite.
bool AlongCopies(const Luma& l, int x, int y, double tx, double ty, double* ripple,
                 double* change) {
  if (!l.Inside(x - 0.5 * tx, y - 0.5 * ty) || !l.Inside(x + 0.5 * tx, y + 0.5 * ty)) return false;
  const double length = std::hypot(tx, ty);
  const int n = std::max(2, static_cast<int>(std::ceil(2.0 * length)));
  double box = 0;
  for (int k = 0; k < n; ++k) {
    const double u = -0.5 + (k + 0.5) / n;
    box += l.Sample(x + u * tx, y + u * ty);
  }
  box /= n;
  *ripple = l.At(x, y) - box;
  *change = l.Sample(x + 0.5 * tx, y + 0.5 * ty) - l.Sample(x - 0.5 * tx, y - 0.5 * ty);
  return std::isfinite(*ripple) && std::isfinite(*change);
}

// Whether the copies one displacement before and after pixel (x, y) along axis lie as far apart as
// its own (within kDefocusAgreement): not so where the box reaches across a depth edge, and not
// on a defocused object narrower than its copies' spacing, which the background seen around it
// covers (the ray sees the object; the image shows the background's copies).
constexpr double kDefocusAgreement = 0.25;
bool SameDefocusAround(const Image& d, int x, int y, int axis, double length) {
  const double tx = d.at(x, y, 2 * axis), ty = d.at(x, y, 2 * axis + 1);
  for (const int sign : {-1, 1}) {
    const int u = static_cast<int>(std::lround(x + sign * tx));
    const int v = static_cast<int>(std::lround(y + sign * ty));
    if (u < 0 || v < 0 || u >= d.width() || v >= d.height()) return false;
    const double other = std::hypot(d.at(u, v, 2 * axis), d.at(u, v, 2 * axis + 1));
    if (!(std::abs(other - length) <= kDefocusAgreement * length)) return false;
  }
  return true;
}

// Inverse distance from C along its normal of a homogeneous world point.
double InverseDistance(const CameraSurface& c, const Vec4& x) {
  return x.w() / (c.normal().dot(x.head<3>()) - x.w() * c.normal().dot(c.origin()));
}

}  // namespace

void ValidateGhostingOptions(const GhostingOptions& options) {
  kGhostThresholdSpec.Check(options.threshold);
}

GhostingResult MeasureGhosting(const Image& image, const Image& displacements,
                               const GhostingOptions& options) {
  ValidateGhostingOptions(options);
  if (image.empty()) ThrowInputError("image: empty");
  const int w = image.width(), h = image.height();
  if (displacements.width() != w || displacements.height() != h || displacements.channels() != 4 ||
      displacements.format() != PixelFormat::kF32)
    ThrowInputError(
        "displacements: expected a 4-channel float image of {}x{} (the image's size), got {} "
        "channels of {}x{}",
        w, h, displacements.channels(), displacements.width(), displacements.height());
  Luma l;
  l.w = w;
  l.h = h;
  l.v.resize(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      l.v[static_cast<size_t>(y) * w + x] = Luminance(image.LinearRgbAt(x, y));

  GhostingResult result;
  result.map = Image(w, h, 1);
  // Per-row sums, added in row order: the result does not depend on the thread count.
  std::vector<double> ripple_sum(h, 0.0), denominator_sum(h, 0.0);
  std::vector<size_t> count(h, 0);
  ParallelFor(0, h, [&](int64_t row) {
    const int y = static_cast<int>(row);
    for (int x = 0; x < w; ++x) {
      float& out = result.map.at(x, y, 0);
      out = kNaN;
      double r2 = 0, d2 = 0;
      bool measured = false, ok = std::isfinite(l.At(x, y));
      for (int axis = 0; axis < 2 && ok; ++axis) {
        const double tx = displacements.at(x, y, 2 * axis);
        const double ty = displacements.at(x, y, 2 * axis + 1);
        const double length = std::hypot(tx, ty);
        if (!std::isfinite(length)) ok = false;
        if (!ok || length < options.threshold) continue;  // an axis whose copies merge
        double ripple = 0, change = 0;
        ok = SameDefocusAround(displacements, x, y, axis, length) &&
             AlongCopies(l, x, y, tx, ty, &ripple, &change);
        r2 += ripple * ripple;
        d2 += change * change;
        measured = true;
      }
      if (!ok || !measured) continue;
      out = static_cast<float>(r2);
      ripple_sum[y] += r2;
      denominator_sum[y] += r2 + d2 / 12.0;
      ++count[y];
    }
  });
  double ripple = 0, denominator = 0;
  for (int y = 0; y < h; ++y) {
    ripple += ripple_sum[y];
    denominator += denominator_sum[y];
    result.pixels += count[y];
  }
  result.fraction = static_cast<double>(result.pixels) / (static_cast<double>(w) * h);
  result.energy = denominator > 0 ? ripple / denominator : 0.0;
  const double mean = result.pixels > 0 ? denominator / result.pixels : 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float& m = result.map.at(x, y, 0);
      if (std::isfinite(m)) m = mean > 0 ? static_cast<float>(m / mean) : 0.0f;
    }
  return result;
}

Image CopyDisplacements(const LightField& lf, const DesiredCamera& camera,
                        const FocalSurface& focal, const FocalSurface& scene) {
  const CameraSurface& c = lf.surface();
  // The axes the cameras span: a line of cameras makes copies along one only.
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const DataCamera& cam : lf.cameras()) {
    const Vec2 st = c.st_from_world(cam.centre());
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], st[a]);
      hi[a] = std::max(hi[a], st[a]);
    }
  }
  const Mat34& P = camera.projection().pixel_from_world();
  const Eigen::Matrix3d M = P.leftCols<3>();
  const double m3 = M.row(2).norm();
  Vec2 step[2];
  for (int a = 0; a < 2; ++a) {
    const Vec3 axis = a == 0 ? c.s_axis() : c.t_axis();
    const bool spanned = hi[a] - lo[a] > 0.5;
    step[a] = spanned ? Vec2((M * axis).head<2>() / m3) : Vec2::Zero();
  }
  Image out(camera.width(), camera.height(), 4);
  ParallelFor2D(camera.width(), camera.height(), [&](int x, int y) {
    const Ray ray = camera.RayThroughPixel(x, y);
    const std::optional<Vec4> f = Intersect(focal, ray);
    const std::optional<Vec4> s = Intersect(scene, ray);
    double dq = f && s ? InverseDistance(c, *s) - InverseDistance(c, *f) : NAN;
    if (!std::isfinite(dq)) dq = NAN;
    for (int a = 0; a < 2; ++a) {
      out.at(x, y, 2 * a) = static_cast<float>(dq * step[a].x());
      out.at(x, y, 2 * a + 1) = static_cast<float>(dq * step[a].y());
    }
  });
  return out;
}

int NearestDataCamera(const LightField& lf, const DesiredCamera& camera) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < lf.size(); ++i) {
    const double d = (lf.camera(i).centre() - camera.projection().centre()).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::shared_ptr<const DepthMapSurface> GhostingSceneSurface(const LightField& lf,
                                                            const DesiredCamera& camera,
                                                            const Image* disparity,
                                                            DepthOptions options) {
  const int view = NearestDataCamera(lf, camera);
  const Projection& reference = lf.camera(view).projection;
  if (disparity) {
    if (disparity->width() != lf.width() || disparity->height() != lf.height() ||
        disparity->format() != PixelFormat::kF32)
      ThrowInputError("disparity: expected a float map of {}x{} (the size of view {}), got {}x{}{}",
                      lf.width(), lf.height(), lf.camera(view).name, disparity->width(),
                      disparity->height(),
                      disparity->format() == PixelFormat::kF32 ? "" : " of integers");
    return std::make_shared<const DepthMapSurface>(
        DepthMapSurface::FromDisparity(lf, reference, *disparity));
  }
  options.view = view;
  if (!options.disparity_range) options.disparity_range = SuggestedDepthSweep(lf);
  const DepthMap m = DepthFromFocus(lf, options);
  return std::make_shared<const DepthMapSurface>(
      DepthMapSurface::FromDisparity(lf, reference, m.disparity));
}

}  // namespace drlf
