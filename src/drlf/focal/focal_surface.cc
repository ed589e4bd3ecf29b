#include "drlf/focal/focal_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "drlf/util/error.h"

namespace drlf {

FocalPlane::FocalPlane(const HPlane& plane) : plane_(plane) {
  if (!plane.IsAtInfinity()) {
    const Vec3 n = plane.pi.head<3>();
    origin_ = -plane.pi.w() * n / n.squaredNorm();
    f_axis_ = n.unitOrthogonal();
    g_axis_ = n.normalized().cross(f_axis_);
  }
}

FocalPlane FocalPlane::ThroughPoint(const Vec3& point, const Vec3& normal) {
  if (!point.allFinite() || !normal.allFinite() || normal.norm() == 0)
    ThrowInvalidArgument("focal plane needs a finite point and a non-zero normal");
  FocalPlane p(HPlane::FromPointNormal(point, normal.normalized()));
  p.origin_ = point;
  return p;
}

FocalPlane FocalPlane::ThroughPoints(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  if (!(n.norm() > 1e-12 * (b - a).norm() * (c - a).norm()) || !n.allFinite())
    ThrowInvalidArgument("focal plane through three points: the points are collinear");
  FocalPlane p = ThroughPoint(a, n);
  p.f_axis_ = (b - a).normalized();
  p.g_axis_ = n.normalized().cross(p.f_axis_);
  return p;
}

FocalPlane FocalPlane::ParallelToSurface(const CameraSurface& surface, double z) {
  if (std::isnan(z)) ThrowInvalidArgument("focal depth is NaN");
  FocalPlane p(std::isinf(z) ? HPlane::AtInfinity()
                             : surface.ParallelPlaneAtInverseDistance(1.0 / z));
  if (std::isfinite(z)) p.origin_ = surface.origin() + z * surface.normal();
  p.f_axis_ = surface.s_axis();
  p.g_axis_ = surface.t_axis();
  return p;
}

FocalPlane FocalPlane::AtDisparity(const LightField& lf, double d) {
  if (!std::isfinite(d)) ThrowInvalidArgument("focal disparity must be finite");
  const double q = lf.disparity_model().InverseDistanceFromDisparity(d);
  FocalPlane p(lf.surface().ParallelPlaneAtInverseDistance(q));
  if (q != 0) p.origin_ = lf.surface().origin() + (1.0 / q) * lf.surface().normal();
  p.f_axis_ = lf.surface().s_axis();
  p.g_axis_ = lf.surface().t_axis();
  return p;
}

Vec4 FocalPlane::world_from_fg(double f, double g) const {
  if (plane_.IsAtInfinity()) return Direction4(f * f_axis_ + g * g_axis_ + f_axis_.cross(g_axis_));
  return Homogeneous(origin_ + f * f_axis_ + g * g_axis_);
}

DepthMapSurface::DepthMapSurface(const Projection& reference, Image depth)
    : reference_(reference), depth_(std::move(depth)) {
  if (depth_.empty()) ThrowInvalidArgument("depth map is empty");
  if (depth_.format() != PixelFormat::kF32 || depth_.channels() != 1) {
    Image d(depth_.width(), depth_.height(), 1);
    for (int y = 0; y < d.height(); ++y)
      for (int x = 0; x < d.width(); ++x) d.at(x, y, 0) = depth_.LinearAt(x, y, 0);
    depth_ = std::move(d);
  }
  std::vector<float> valid;
  valid.reserve(static_cast<size_t>(depth_.width()) * depth_.height());
  float* p = depth_.data<float>();
  for (size_t i = 0; i < depth_.num_values(); ++i) {
    if (std::isfinite(p[i]) && p[i] > 0) {
      valid.push_back(p[i]);
    } else {
      p[i] = std::numeric_limits<float>::quiet_NaN();  // a hole
    }
  }
  if (valid.empty()) ThrowInvalidArgument("depth map has no valid (finite, positive) depth");
  const auto [lo, hi] = std::minmax_element(valid.begin(), valid.end());
  min_depth_ = *lo;
  max_depth_ = *hi;
  std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
  median_depth_ = valid[valid.size() / 2];
}

DepthMapSurface DepthMapSurface::FromDisparity(const LightField& lf, const Projection& reference,
                                               const Image& disparity) {
  Image depth(disparity.width(), disparity.height(), 1);
  const DisparityModel& m = lf.disparity_model();
  // Distances from C along its normal; for the reference cameras of a rectified set (principal
  // axis along the normal, centre on C) that is camera-space z.
  for (int y = 0; y < depth.height(); ++y)
    for (int x = 0; x < depth.width(); ++x) {
      const double q = m.InverseDistanceFromDisparity(disparity.LinearAt(x, y, 0));
      depth.at(x, y, 0) =
          q > 0 ? static_cast<float>(1.0 / q) : std::numeric_limits<float>::quiet_NaN();
    }
  return DepthMapSurface(reference, std::move(depth));
}

double DepthMapSurface::DepthAt(double x, double y) const {
  const int w = depth_.width(), h = depth_.height();
  if (!(x >= -0.5 && y >= -0.5 && x <= w - 0.5 && y <= h - 0.5)) return std::nan("");
  const double cx = std::clamp(x, 0.0, w - 1.0), cy = std::clamp(y, 0.0, h - 1.0);
  const int x0 = std::min(static_cast<int>(cx), w - 1), y0 = std::min(static_cast<int>(cy), h - 1);
  const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
  const double fx = cx - x0, fy = cy - y0;
  const double taps[4] = {depth_.at(x0, y0, 0), depth_.at(x1, y0, 0), depth_.at(x0, y1, 0),
                          depth_.at(x1, y1, 0)};
  const double wts[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
  double sum = 0, wsum = 0;
  for (int i = 0; i < 4; ++i)
    if (std::isfinite(taps[i]) && wts[i] > 0) {
      sum += wts[i] * taps[i];
      wsum += wts[i];
    }
  // Holes are skipped rather than averaged in.
  return wsum > 0 ? sum / wsum : std::nan("");
}

Vec4 DepthMapSurface::world_from_fg(double f, double g) const {
  double z = DepthAt(f, g);
  if (!std::isfinite(z)) z = median_depth_;
  return Homogeneous(reference_.Unproject(f, g, z));
}

std::optional<Vec4> DepthMapSurface::Intersect(const Ray& ray) const {
  // A ray from the reference centre: a lookup at the pixel it passes through.
  const double scale = std::max(1.0, (ray.o - reference_.centre()).norm() + ray.d.norm());
  if ((ray.o - reference_.centre()).norm() < 1e-9 * scale) {
    const auto px = reference_.Project(Homogeneous(ray.o + ray.d));
    if (!px) return std::nullopt;
    double z = DepthAt(px->x(), px->y());
    if (!std::isfinite(z)) z = median_depth_;
    return Homogeneous(reference_.Unproject(px->x(), px->y(), z));
  }
  // March from the point at min depth to max depth (depths along the reference axis), in steps
  // of about half a reference pixel, and refine the first crossing by bisection.
  const double d_o = reference_.Depth(ray.o);
  const double d_rate = reference_.Depth(ray.o + ray.d) - d_o;  // depth change per unit lambda
  auto fallback = [&]() -> std::optional<Vec4> {
    if (std::abs(d_rate) < 1e-15) return std::nullopt;
    return Homogeneous(ray.At((median_depth_ - d_o) / d_rate));
  };
  if (std::abs(d_rate) < 1e-15) return std::nullopt;
  double l0 = (min_depth_ * 0.999 - d_o) / d_rate;
  double l1 = (max_depth_ * 1.001 - d_o) / d_rate;
  if (l0 > l1) std::swap(l0, l1);
  l0 = std::max(l0, 0.0);
  if (l1 <= l0) return fallback();
  auto residual = [&](double l, bool* ok) {
    const Vec3 p = ray.At(l);
    const auto px = reference_.Project(p);
    if (!px) {
      *ok = false;
      return 0.0;
    }
    const double z = DepthAt(px->x(), px->y());
    *ok = std::isfinite(z);
    return reference_.Depth(p) - z;  // < 0: in front of the surface
  };
  const auto p0 = reference_.Project(ray.At(l0)), p1 = reference_.Project(ray.At(l1));
  if (!p0 || !p1) return fallback();
  const double pixels = std::min(4.0 * (depth_.width() + depth_.height()), (*p1 - *p0).norm());
  const int steps = std::max(2, static_cast<int>(std::ceil(2.0 * pixels)));
  bool ok_prev = false;
  double r_prev = residual(l0, &ok_prev), l_prev = l0;
  for (int i = 1; i <= steps; ++i) {
    const double l = l0 + (l1 - l0) * i / steps;
    bool ok = false;
    const double r = residual(l, &ok);
    if (ok && ok_prev && r_prev < 0 && r >= 0) {
      double a = l_prev, b = l;
      for (int k = 0; k < 30; ++k) {
        const double m = 0.5 * (a + b);
        bool okm = false;
        const double rm = residual(m, &okm);
        if (okm && rm < 0)
          a = m;
        else
          b = m;
      }
      return Homogeneous(ray.At(0.5 * (a + b)));
    }
    ok_prev = ok;
    r_prev = r;
    l_prev = l;
  }
  return fallback();
}

// ---- FocalSurfaceSet (Section 4.3).

FocalSurfaceSet::FocalSurfaceSet(std::vector<FocalPlane> planes, const Projection& reference,
                                 std::vector<Image> scores)
    : planes_(std::move(planes)), reference_(reference), scores_(std::move(scores)) {
  if (planes_.empty()) ThrowInvalidArgument("FocalSurfaceSet: no planes");
  if (scores_.size() != planes_.size())
    ThrowInvalidArgument("FocalSurfaceSet: {} planes but {} score textures", planes_.size(),
                         scores_.size());
  for (size_t k = 0; k < scores_.size(); ++k) {
    const Image& t = scores_[k];
    if (t.empty() || t.channels() != 1 || t.width() != scores_[0].width() ||
        t.height() != scores_[0].height())
      ThrowInvalidArgument(
          "FocalSurfaceSet: score texture {} is {}x{} with {} channels; expected {}x{} with one", k,
          t.width(), t.height(), t.channels(), scores_[0].width(), scores_[0].height());
  }
}

FocalSurfaceSet FocalSurfaceSet::Unscored(std::vector<FocalPlane> planes) {
  if (planes.empty()) ThrowInvalidArgument("FocalSurfaceSet: no planes");
  FocalSurfaceSet set;
  set.scores_.resize(planes.size());
  set.planes_ = std::move(planes);
  set.scored_ = false;
  return set;
}

float FocalSurfaceSet::ScoreAt(size_t k, const Vec4& x_world) const {
  if (!scored_) return 1.0f;
  const Vec3 h = reference_.pixel_from_world() * x_world;
  // Behind the reference camera (depth sign against its third row) there is no texture.
  if (h.z() == 0 || reference_.Depth(x_world.head<3>() / x_world.w()) <= 0) return 0.0f;
  Vec3f s;
  if (!scores_[k].Bilerp(h.x() / h.z(), h.y() / h.z(), &s)) return 0.0f;
  return s.x();
}

void FocalSurfaceSet::Rank(const Ray& ray, int n,
                           std::vector<std::pair<float, int>>* ranked) const {
  const int m = static_cast<int>(planes_.size());
  ranked->resize(m);
  // Section 4.3: intersect every surface, look up its score, keep the best (n best).
  for (int k = 0; k < m; ++k) {
    const auto x_focal = planes_[k].Intersect(ray);
    (*ranked)[k] = {x_focal ? ScoreAt(k, *x_focal) : -1.0f, k};
  }
  std::partial_sort(ranked->begin(), ranked->begin() + std::clamp(n, 0, m), ranked->end(),
                    [](const auto& a, const auto& b) {
                      return a.first > b.first || (a.first == b.first && a.second < b.second);
                    });
}

int FocalSurfaceSet::BestFor(const Ray& ray) const {
  int best = -1;
  float best_score = 0;
  for (size_t k = 0; k < planes_.size(); ++k) {
    const auto x_focal = planes_[k].Intersect(ray);
    if (!x_focal) continue;
    const float s = ScoreAt(k, *x_focal);
    if (best < 0 || s > best_score) {
      best = static_cast<int>(k);
      best_score = s;
    }
  }
  return best;
}

std::optional<Vec4> FocalSurfaceSet::Intersect(const Ray& ray) const {
  const int k = BestFor(ray);
  if (k < 0) return std::nullopt;
  return planes_[k].Intersect(ray);
}

}  // namespace drlf
