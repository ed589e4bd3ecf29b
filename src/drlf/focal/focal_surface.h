#pragma once
// Focal surfaces F (thesis Ch. 3, 4.2): the mapping T_F = world_from_fg and ray intersection.
// A closed family in a std::variant, so the hot loop dispatches without virtual calls and the same
// math can be mirrored in GLSL. Intersections are homogeneous world points (Vec4), which lets a
// plane at infinity (disparity 0 in a shift-only set) work like any other plane.

#include <memory>
#include <optional>
#include <utility>
#include <variant>
#include <vector>

#include "drlf/image/image.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/util/overloaded.h"

namespace drlf {

// A focal plane with (f, g) coordinates: world_from_fg(f, g) = origin + f f_axis + g g_axis.
class FocalPlane {
 public:
  FocalPlane() = default;
  // The plane through point with the given normal; (f, g) axes are any orthonormal pair in it.
  static FocalPlane ThroughPoint(const Vec3& point, const Vec3& normal);
  // The plane through three points (InputError-free: throws std::invalid_argument if collinear).
  static FocalPlane ThroughPoints(const Vec3& a, const Vec3& b, const Vec3& c);
  // The plane parallel to the camera surface at distance z from it along its normal, (f, g)
  // along C's s and t axes. z may be infinite (the plane at infinity).
  static FocalPlane ParallelToSurface(const CameraSurface& surface, double z);
  // The plane parallel to the camera surface that has disparity d (pixels per unit camera spacing,
  // HCI sign) in the light field's reference view.
  static FocalPlane AtDisparity(const LightField& lf, double d);
  // A plane given homogeneously (used for the plane at infinity).
  explicit FocalPlane(const HPlane& plane);

  const HPlane& plane() const { return plane_; }
  // T_F; for the plane at infinity, the homogeneous direction (f, g, 1, 0) of the surface axes.
  Vec4 world_from_fg(double f, double g) const;
  // Homogeneous intersection of the ray's line with the plane (any ray parameter); nullopt when
  // the ray lies in the plane or is parallel to it (a point at infinity is still returned).
  std::optional<Vec4> Intersect(const Ray& ray) const {
    const Vec4 x = plane_.Intersect(ray);
    if (x.squaredNorm() == 0.0) return std::nullopt;
    return x;
  }

 private:
  HPlane plane_;
  Vec3 origin_ = Vec3::Zero(), f_axis_ = Vec3::UnitX(), g_axis_ = Vec3::UnitY();
};

// A focal surface from a depth map seen by a reference camera (the lumigraph's depth correction):
// (f, g) are the reference camera's pixel coordinates, world_from_fg = the point at the map's
// depth along that pixel's ray. Rays from other centres are intersected by marching across the
// map and refining by bisection.
class DepthMapSurface {
 public:
  // depth: one-channel float image of depth along the reference camera's principal axis (camera
  // space z), the size of the reference view. Non-finite or non-positive values are holes.
  // Throws std::invalid_argument when no valid depth remains.
  DepthMapSurface(const Projection& reference, Image depth);
  // From disparity in pixels per unit camera spacing (HCI sign) of the light field's cameras,
  // converted to inverse depth with lf's disparity model. Every finite disparity is kept, negative
  // ones too (a plane beyond the model's plane at infinity: the disparity model's depths are a
  // guess in a set without calibration, but its disparities are not). Throws
  // std::invalid_argument when no finite disparity remains.
  static DepthMapSurface FromDisparity(const LightField& lf, const Projection& reference,
                                       const Image& disparity);

  const Projection& reference() const { return reference_; }
  int width() const { return q_.width(); }
  int height() const { return q_.height(); }
  // The map as inverse depth q = 1/z along the reference axis (NaN: a hole; q <= 0: at infinity
  // or beyond it), and its range and median over the valid pixels.
  const Image& inverse_depth() const { return q_; }
  double min_inverse_depth() const { return min_q_; }
  double max_inverse_depth() const { return max_q_; }
  double median_inverse_depth() const { return median_q_; }
  // The map as depth (NaN where q <= 0 or a hole).
  Image depth() const;

  Vec4 world_from_fg(double f, double g) const;
  // The homogeneous point at inverse depth q on the reference ray through pixel (x, y) (q = 0: the
  // ray's point at infinity; q < 0: beyond it).
  Vec4 PointAt(double x, double y, double q) const;
  // Nearest intersection along the ray (nearest by inverse depth, so beyond the plane at infinity
  // last); for a ray from the reference centre this is a lookup. Where the ray misses the map,
  // the point at the map's median inverse depth on the ray.
  std::optional<Vec4> Intersect(const Ray& ray) const;

 private:
  DepthMapSurface(const Projection& reference, Image inverse_depth, int);
  void Finish(const char* empty_message);
  double InverseDepthAt(double x, double y) const;  // bilinear over valid neighbours, NaN if none

  Projection reference_;
  Image q_;  // inverse depth
  double min_q_ = 0, max_q_ = 0, median_q_ = 0;
};

// A scored set of focal planes (thesis Section 4.3, Fig. 4-9 to 4-15): every desired ray is
// intersected with each plane, the score sigma(f, g)_F of each intersection is looked up in the
// plane's score texture, and the ray is reconstructed with the best-scoring plane (or a
// score-weighted blend of the n best, RenderSettings::n_best). Score textures are indexed by the
// pixels of a reference camera: texel (x, y) of plane k scores the point where the reference
// camera's ray through (x, y) meets plane k (analysis/scores.h computes them).
class FocalSurfaceSet {
 public:
  // planes with one one-channel float texture each (sigma in [0, 1], all the same size) over the
  // pixels of reference. Throws std::invalid_argument for no planes, a count mismatch, or textures
  // of different sizes or with more than one channel.
  FocalSurfaceSet(std::vector<FocalPlane> planes, const Projection& reference,
                  std::vector<Image> scores);
  // A set without scores: every plane scores 1 everywhere (n_best then blends the first n).
  static FocalSurfaceSet Unscored(std::vector<FocalPlane> planes);

  size_t size() const { return planes_.size(); }
  const FocalPlane& plane(size_t k) const { return planes_[k]; }
  const std::vector<FocalPlane>& planes() const { return planes_; }
  const Image& score(size_t k) const { return scores_[k]; }
  const Projection& reference() const { return reference_; }
  bool scored() const { return scored_; }

  // Score of plane k at the homogeneous world point x: bilinear lookup in its texture at the
  // reference pixel the point projects to; 0 off the texture or behind the reference camera.
  float ScoreAt(size_t k, const Vec4& x_world) const;
  // Ranks the planes for one ray: (*ranked)[j] = (score, plane index) for j < n (n <= size()), best
  // first, ties to the lower index (e.g. all zero where no texture tells the planes apart);
  // planes the ray misses score -1. ranked is resized to size().
  void Rank(const Ray& ray, int n, std::vector<std::pair<float, int>>* ranked) const;
  // The plane that scores best where the ray meets it (ties to the lower index); -1 when the ray
  // meets none.
  int BestFor(const Ray& ray) const;
  // The ray's intersection with its best-scoring plane.
  std::optional<Vec4> Intersect(const Ray& ray) const;

 private:
  FocalSurfaceSet() = default;

  std::vector<FocalPlane> planes_;
  Projection reference_;
  std::vector<Image> scores_;
  bool scored_ = true;
};

// The closed family of focal surfaces: a plane, a depth map, or a scored set of planes.
using FocalSurface = std::variant<FocalPlane, std::shared_ptr<const DepthMapSurface>,
                                  std::shared_ptr<const FocalSurfaceSet>>;

// One-line dispatch over the closed family (every alternative handled: a new one is a compile
// error here).
inline std::optional<Vec4> Intersect(const FocalSurface& surface, const Ray& ray) {
  return std::visit(
      Overloaded{
          [&](const FocalPlane& p) { return p.Intersect(ray); },
          [&](const std::shared_ptr<const DepthMapSurface>& m) { return m->Intersect(ray); },
          [&](const std::shared_ptr<const FocalSurfaceSet>& s) { return s->Intersect(ray); }},
      surface);
}

// T_F; for a set, that of its first plane (a set has no single (f, g) parameterisation).
inline Vec4 WorldFromFg(const FocalSurface& surface, double f, double g) {
  return std::visit(Overloaded{[&](const FocalPlane& p) { return p.world_from_fg(f, g); },
                               [&](const std::shared_ptr<const DepthMapSurface>& m) {
                                 return m->world_from_fg(f, g);
                               },
                               [&](const std::shared_ptr<const FocalSurfaceSet>& s) {
                                 return s->plane(0).world_from_fg(f, g);
                               }},
                    surface);
}

// The set, or nullptr when the surface is a single plane or depth map.
inline const FocalSurfaceSet* AsSet(const FocalSurface& surface) {
  const auto* s = std::get_if<std::shared_ptr<const FocalSurfaceSet>>(&surface);
  return s ? s->get() : nullptr;
}

}  // namespace drlf
