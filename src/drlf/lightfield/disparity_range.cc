#include "drlf/lightfield/disparity_range.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace {

// Luminance (Rec. 709 on linear light) as a float image.
struct Gray {
  int width = 0, height = 0;
  std::vector<float> v;
  explicit Gray(const Image& img) : width(img.width()), height(img.height()) {
    v.resize(static_cast<size_t>(width) * height);
    const bool rgb = img.channels() >= 3;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        v[static_cast<size_t>(y) * width + x] = rgb ? 0.2126f * img.LinearAt(x, y, 0) +
                                                          0.7152f * img.LinearAt(x, y, 1) +
                                                          0.0722f * img.LinearAt(x, y, 2)
                                                    : img.LinearAt(x, y, 0);
  }
  float at(int x, int y) const { return v[static_cast<size_t>(y) * width + x]; }
  // Bilinear; false outside [0, w-1] x [0, h-1].
  bool Bilerp(double x, double y, float* out) const {
    if (!(x >= 0 && y >= 0 && x <= width - 1 && y <= height - 1)) return false;
    const int x0 = std::min(static_cast<int>(x), width - 2),
              y0 = std::min(static_cast<int>(y), height - 2);
    const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
    const float* a = &v[static_cast<size_t>(y0) * width + x0];
    const float top = a[0] + fx * (a[1] - a[0]), bottom = a[width] + fx * (a[width + 1] - a[width]);
    *out = top + fy * (bottom - top);
    return true;
  }
};

constexpr int kPatch = 4;  // 9x9 patches
constexpr int kPatchSize = (2 * kPatch + 1) * (2 * kPatch + 1);

// Zero-mean, unit-norm patch; false when it is flat.
bool Normalise(std::array<float, kPatchSize>* p) {
  double mean = 0;
  for (float v : *p) mean += v;
  mean /= kPatchSize;
  double norm = 0;
  for (float& v : *p) {
    v = static_cast<float>(v - mean);
    norm += static_cast<double>(v) * v;
  }
  if (!(norm > 1e-12)) return false;
  const float inv = static_cast<float>(1.0 / std::sqrt(norm));
  for (float& v : *p) v *= inv;
  return true;
}

}  // namespace

namespace {

// The outer cameras: smallest and largest s, smallest and largest t (distinct from ref).
std::vector<int> OuterCameras(const LightField& lf, int ref) {
  const DataCamera& rc = lf.camera(ref);
  std::vector<int> outer;
  for (int axis = 0; axis < 2; ++axis) {
    int lo = ref, hi = ref;
    for (size_t i = 0; i < lf.size(); ++i) {
      const Vec2 d = lf.camera(i).st - rc.st;
      const Vec2 dl = lf.camera(lo).st - rc.st, dh = lf.camera(hi).st - rc.st;
      // Prefer cameras on the reference's row (column): the other coordinate close to it.
      const double off = std::abs(d[1 - axis]);
      if (off > 0.5) continue;
      if (d[axis] < dl[axis]) lo = static_cast<int>(i);
      if (d[axis] > dh[axis]) hi = static_cast<int>(i);
    }
    for (int c : {lo, hi})
      if (c != ref && std::find(outer.begin(), outer.end(), c) == outer.end()) outer.push_back(c);
  }
  return outer;
}

struct Point {
  int x, y;
  float strength;
};

// Textured points: per cell, the pixel with the largest least eigenvalue of the structure
// tensor (Shi and Tomasi), the strongest of each cell.
std::vector<Point> CellPoints(const Gray& g, int W, int H) {
  const int margin = kPatch + 4;
  const int cell = std::max(12, std::min(W, H) / 20);
  std::vector<Point> cells;
  for (int cy = margin; cy + cell <= H - margin; cy += cell)
    for (int cx = margin; cx + cell <= W - margin; cx += cell) {
      Point best{0, 0, -1};
      for (int y = cy; y < cy + cell; y += 2)
        for (int x = cx; x < cx + cell; x += 2) {
          double sxx = 0, syy = 0, sxy = 0;
          for (int v = -3; v <= 3; ++v)
            for (int u = -3; u <= 3; ++u) {
              const double gx = 0.5 * (g.at(x + u + 1, y + v) - g.at(x + u - 1, y + v));
              const double gy = 0.5 * (g.at(x + u, y + v + 1) - g.at(x + u, y + v - 1));
              sxx += gx * gx;
              syy += gy * gy;
              sxy += gx * gy;
            }
          const double tr = 0.5 * (sxx + syy);
          const double lmin = tr - std::sqrt(std::max(0.0, tr * tr - (sxx * syy - sxy * sxy)));
          if (lmin > best.strength) best = {x, y, static_cast<float>(lmin)};
        }
      if (best.strength > 0) cells.push_back(best);
    }
  return cells;
}

}  // namespace

std::optional<DisparityRangeEstimate> EstimateDisparityRange(const LightField& lf, int reference) {
  if (lf.size() < 2) return std::nullopt;
  const int ref = reference < 0 ? lf.CentreCamera() : reference;
  if (ref >= static_cast<int>(lf.size()))
    ThrowInvalidArgument("EstimateDisparityRange: no camera {}", ref);
  const DataCamera& rc = lf.camera(ref);
  const int W = rc.image.width(), H = rc.image.height();
  if (W < 24 || H < 24) return std::nullopt;

  const std::vector<int> outer = OuterCameras(lf, ref);
  if (outer.empty()) return std::nullopt;

  const Gray g(rc.image);
  std::vector<Gray> views;
  for (int c : outer) {
    if (lf.camera(c).image.width() < 24 || lf.camera(c).image.height() < 24) return std::nullopt;
    views.emplace_back(lf.camera(c).image);
  }

  // Textured points, kept when at least 2% of the 90th percentile over cells.
  const std::vector<Point> cells = CellPoints(g, W, H);
  if (cells.empty()) return std::nullopt;
  std::vector<float> strengths;
  for (const Point& p : cells) strengths.push_back(p.strength);
  std::nth_element(strengths.begin(), strengths.begin() + strengths.size() * 9 / 10,
                   strengths.end());
  const float threshold = 0.02f * strengths[strengths.size() * 9 / 10];
  std::vector<Point> points;
  for (const Point& p : cells)
    if (p.strength >= threshold && p.strength > 1e-10) points.push_back(p);

  // Candidate disparities: half-pixel steps of motion in the outer view that moves most per unit
  // of disparity, up to a quarter of the image size either way.
  const HPlane p0 = lf.PlaneAtDisparity(0.0), p1 = lf.PlaneAtDisparity(1.0);
  const Ray centre_ray = rc.projection.RayThrough(0.5 * (W - 1), 0.5 * (H - 1));
  double motion = 0;  // pixels per unit of disparity
  for (int c : outer) {
    const auto a = lf.camera(c).projection.Project(p0.Intersect(centre_ray));
    const auto b = lf.camera(c).projection.Project(p1.Intersect(centre_ray));
    if (a && b) motion = std::max(motion, (*b - *a).norm());
  }
  if (!(motion > 1e-6)) return std::nullopt;
  const double step = 0.5 / motion, dmax = 0.25 * std::min(W, H) / motion;
  const int steps = static_cast<int>(std::ceil(dmax / step));
  std::vector<double> candidates;
  std::vector<HPlane> planes;
  for (int k = -steps; k <= steps; ++k) {
    candidates.push_back(k * step);
    planes.push_back(lf.PlaneAtDisparity(k * step));
  }

  std::vector<double> found(points.size(), std::numeric_limits<double>::quiet_NaN());
  ParallelFor(0, static_cast<int64_t>(points.size()), [&](int64_t pi) {
    const Point& pt = points[pi];
    std::array<float, kPatchSize> ref_patch;
    for (int v = -kPatch, i = 0; v <= kPatch; ++v)
      for (int u = -kPatch; u <= kPatch; ++u) ref_patch[i++] = g.at(pt.x + u, pt.y + v);
    if (!Normalise(&ref_patch)) return;
    std::vector<double> estimates;
    std::vector<float> score(candidates.size());
    for (size_t vi = 0; vi < outer.size(); ++vi) {
      const Projection& P = lf.camera(outer[vi]).projection;
      const Ray ray = rc.projection.RayThrough(pt.x, pt.y);
      // The point's image at disparity d moves along a line; patches are compared shifted whole
      // (the 9x9 neighbourhood moves with its centre, as under a plane parallel to C).
      for (size_t k = 0; k < candidates.size(); ++k) {
        score[k] = -2;
        const auto q = P.Project(planes[k].Intersect(ray));
        if (!q) continue;
        std::array<float, kPatchSize> patch;
        bool inside = true;
        for (int v = -kPatch, i = 0; v <= kPatch && inside; ++v)
          for (int u = -kPatch; u <= kPatch && inside; ++u)
            inside = views[vi].Bilerp(q->x() + u, q->y() + v, &patch[i++]);
        if (!inside || !Normalise(&patch)) continue;
        float dot = 0;
        for (int i = 0; i < kPatchSize; ++i) dot += patch[i] * ref_patch[i];
        score[k] = dot;
      }
      const size_t best = std::max_element(score.begin(), score.end()) - score.begin();
      if (score[best] < 0.8f) continue;
      // Unique: every other peak (3 or more half-pixel steps away) clearly lower.
      float other = -2;
      for (size_t k = 0; k < score.size(); ++k)
        if (k + 3 <= best || k >= best + 3) other = std::max(other, score[k]);
      if (other > score[best] - 0.05f) continue;
      double d = candidates[best];
      if (best > 0 && best + 1 < score.size() && score[best - 1] > -2 && score[best + 1] > -2) {
        const double sm = score[best - 1], s0 = score[best], sp = score[best + 1];
        const double curvature = sm - 2 * s0 + sp;
        if (curvature < 0) d += step * std::clamp(0.5 * (sm - sp) / curvature, -0.5, 0.5);
      }
      estimates.push_back(d);
    }
    if (estimates.size() < 2) return;
    std::sort(estimates.begin(), estimates.end());
    // At least two outer views within two half-pixel steps of each other: their mean.
    for (size_t i = 0; i + 1 < estimates.size(); ++i)
      if (estimates[i + 1] - estimates[i] <= 2 * step) {
        found[pi] = 0.5 * (estimates[i] + estimates[i + 1]);
        return;
      }
  });
  std::vector<double> good;
  for (double d : found)
    if (std::isfinite(d)) good.push_back(d);
  if (good.size() < 8) return std::nullopt;
  std::sort(good.begin(), good.end());
  // The 2nd and 98th percentiles (with fewer than 50 points, the extremes).
  const double lo = good[good.size() * 2 / 100], hi = good[(good.size() - 1) * 98 / 100];
  DisparityRangeEstimate e;
  const bool nearer_is_larger = lf.disparity_model().alpha >= 0;
  e.near_disparity = nearer_is_larger ? hi : lo;
  e.far_disparity = nearer_is_larger ? lo : hi;
  e.points = static_cast<int>(good.size());
  e.candidates = static_cast<int>(points.size());
  return e;
}

}  // namespace drlf
