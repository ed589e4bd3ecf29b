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

namespace {

// A one-channel float copy of a map (any pixel format, read as linear values).
Image FloatMap(Image map) {
  if (map.empty()) ThrowInvalidArgument("depth map is empty");
  if (map.format() == PixelFormat::kF32 && map.channels() == 1) return map;
  Image d(map.width(), map.height(), 1);
  for (int y = 0; y < d.height(); ++y)
    for (int x = 0; x < d.width(); ++x) d.at(x, y, 0) = map.LinearAt(x, y, 0);
  return d;
}

}  // namespace

DepthMapSurface::DepthMapSurface(const Projection& reference, Image depth)
    : reference_(reference), q_(FloatMap(std::move(depth))) {
  float* p = q_.data<float>();
  for (size_t i = 0; i < q_.num_values(); ++i)
    p[i] = std::isfinite(p[i]) && p[i] > 0 ? 1.0f / p[i] : std::numeric_limits<float>::quiet_NaN();
  Finish("depth map has no valid (finite, positive) depth");
}

DepthMapSurface::DepthMapSurface(const Projection& reference, Image inverse_depth, int)
    : reference_(reference), q_(std::move(inverse_depth)) {
  Finish("disparity map has no finite disparity");
}

void DepthMapSurface::Finish(const char* empty_message) {
  std::vector<float> valid;
  valid.reserve(q_.num_values());
  const float* p = q_.data<float>();
  for (size_t i = 0; i < q_.num_values(); ++i)
    if (std::isfinite(p[i])) valid.push_back(p[i]);
  if (valid.empty()) ThrowInvalidArgument("{}", empty_message);
  const auto [lo, hi] = std::minmax_element(valid.begin(), valid.end());
  min_q_ = *lo;
  max_q_ = *hi;
  std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
  median_q_ = valid[valid.size() / 2];
}

DepthMapSurface DepthMapSurface::FromDisparity(const LightField& lf, const Projection& reference,
                                               const Image& disparity) {
  Image q = FloatMap(disparity);
  const DisparityModel& m = lf.disparity_model();
  // Inverse distances from C along its normal; for the reference cameras of a rectified set
  // (principal axis along the normal, centre on C) that is camera-space 1/z. Every finite
  // disparity is kept, signed: q <= 0 is the plane at infinity or beyond it.
  float* p = q.data<float>();
  for (size_t i = 0; i < q.num_values(); ++i)
    p[i] = std::isfinite(p[i]) ? static_cast<float>(m.InverseDistanceFromDisparity(p[i]))
                               : std::numeric_limits<float>::quiet_NaN();
  return DepthMapSurface(reference, std::move(q), 0);
}

Image DepthMapSurface::depth() const {
  Image z(q_.width(), q_.height(), 1);
  const float* p = q_.data<float>();
  float* o = z.data<float>();
  for (size_t i = 0; i < q_.num_values(); ++i)
    o[i] = p[i] > 0 ? 1.0f / p[i] : std::numeric_limits<float>::quiet_NaN();
  return z;
}

double DepthMapSurface::InverseDepthAt(double x, double y) const {
  const int w = q_.width(), h = q_.height();
  if (!(x >= -0.5 && y >= -0.5 && x <= w - 0.5 && y <= h - 0.5)) return std::nan("");
  const double cx = std::clamp(x, 0.0, w - 1.0), cy = std::clamp(y, 0.0, h - 1.0);
  const int x0 = std::min(static_cast<int>(cx), w - 1), y0 = std::min(static_cast<int>(cy), h - 1);
  const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
  const double fx = cx - x0, fy = cy - y0;
  const double taps[4] = {q_.at(x0, y0, 0), q_.at(x1, y0, 0), q_.at(x0, y1, 0), q_.at(x1, y1, 0)};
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

// The homogeneous point at inverse depth q on the reference ray through pixel (x, y): c + D p / q
// scaled by q, so that q = 0 is the point at infinity and q < 0 a point beyond it.
Vec4 DepthMapSurface::PointAt(double x, double y, double q) const {
  const Vec3 d = reference_.world_direction_from_pixel() * Vec3(x, y, 1.0);
  Vec4 X;
  X << q * reference_.centre() + d, q;
  return X;
}

Vec4 DepthMapSurface::world_from_fg(double f, double g) const {
  double q = InverseDepthAt(f, g);
  if (!std::isfinite(q)) q = median_q_;
  return PointAt(f, g, q);
}

std::optional<Vec4> DepthMapSurface::Intersect(const Ray& ray) const {
  // A ray from the reference centre: a lookup at the pixel it passes through.
  const double scale = std::max(1.0, (ray.o - reference_.centre()).norm() + ray.d.norm());
  if ((ray.o - reference_.centre()).norm() < 1e-9 * scale) {
    const auto px = reference_.Project(Homogeneous(ray.o + ray.d));
    if (!px) return std::nullopt;
    return world_from_fg(px->x(), px->y());
  }
  // The ray's points by their inverse depth q along the reference axis: X(q) = q r o + (1 - q d_o)
  // d (homogeneous, r = the depth change per unit of the ray's parameter, d_o the origin's depth).
  // X(1/z) is the point at depth z, X(0) the ray's point at infinity, and X(q < 0) lies beyond it;
  // the reference sees X(q) at a pixel that moves linearly with q. March from the nearest inverse
  // depth of the map to the farthest, in steps of about half a reference pixel, and refine the
  // first crossing by bisection.
  const double d_o = reference_.Depth(ray.o);
  const double rate = reference_.Depth(ray.o + ray.d) - d_o;
  if (std::abs(rate) < 1e-15) return std::nullopt;
  auto point = [&](double q) -> Vec4 {
    Vec4 X;
    X << q * rate * ray.o + (1 - q * d_o) * ray.d, q * rate;
    return X;
  };
  const Vec4 fallback = point(median_q_);
  const double margin = 1e-3 * std::max({std::abs(max_q_), std::abs(min_q_), 1e-12});
  double q0 = max_q_ + margin, q1 = min_q_ - margin;
  // A ray leaving in front of C (d_o > 0) does not reach the points between it and C.
  if (d_o > 0) q0 = std::min(q0, 1.0 / d_o);
  if (q0 <= q1) return fallback;
  auto residual = [&](double q, bool* ok) {
    const auto px = reference_.Project(point(q));
    if (!px) {
      *ok = false;
      return 0.0;
    }
    const double qm = InverseDepthAt(px->x(), px->y());
    *ok = std::isfinite(qm);
    return q - qm;  // > 0: in front of the surface
  };
  const auto p0 = reference_.Project(point(q0)), p1 = reference_.Project(point(q1));
  if (!p0 || !p1) return fallback;
  const double pixels = std::min(4.0 * (q_.width() + q_.height()), (*p1 - *p0).norm());
  const int steps = std::max(2, static_cast<int>(std::ceil(2.0 * pixels)));
  bool ok_prev = false;
  double r_prev = residual(q0, &ok_prev), q_prev = q0;
  for (int i = 1; i <= steps; ++i) {
    const double q = q0 + (q1 - q0) * i / steps;
    bool ok = false;
    const double r = residual(q, &ok);
    if (ok && ok_prev && r_prev > 0 && r <= 0) {
      // The crossing in [a, b] (r(a) > 0 >= r(b)) by regula falsi with the Illinois rule (the
      // residual is piecewise quadratic along the ray: a few steps reach what 30 halvings of the
      // bracket did), halving instead where the secant step leaves the bracket or a sample
      // falls in a hole.
      double a = q_prev, b = q, ra = r_prev, rb = r;
      const double tol = 1e-9 * std::abs(b - a);
      int side = 0;
      for (int k = 0; k < 60 && std::abs(b - a) > tol; ++k) {
        double m = rb < ra ? (a * rb - b * ra) / (rb - ra) : 0.5 * (a + b);
        if (!(std::min(a, b) < m && m < std::max(a, b))) m = 0.5 * (a + b);
        bool okm = false;
        const double rm = residual(m, &okm);
        if (!okm) {
          // As the halving treats a hole: the crossing is before it (rb 0: the next step halves).
          b = m;
          rb = 0;
          side = 0;
        } else if (rm > 0) {
          a = m;
          ra = rm;
          if (side == 1) rb *= 0.5;  // Illinois: the other end has stayed twice
          side = 1;
        } else {
          b = m;
          rb = rm;
          if (rm == 0) return point(m);
          if (side == -1) ra *= 0.5;
          side = -1;
        }
      }
      return point(0.5 * (a + b));
    }
    ok_prev = ok;
    r_prev = r;
    q_prev = q;
  }
  return fallback;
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
