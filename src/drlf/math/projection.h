#pragma once
// A pinhole projection P = pixel_from_world (3x4), with the derived quantities of thesis Ch. 3.

#include "drlf/math/math.h"

#include <optional>

namespace drlf {

class Projection {
 public:
  Projection() = default;
  // Throws std::invalid_argument when the left 3x3 block M of P is singular (not a pinhole).
  explicit Projection(const Mat34& pixel_from_world);

  // From intrinsics K and the OpenCV extrinsics x_cam = R x_world + t.
  static Projection FromKRt(const Mat3& K, const Mat3& R, const Vec3& t);

  const Mat34& pixel_from_world() const { return P_; }
  // Centre of projection: the null space of P.
  const Vec3& centre() const { return centre_; }
  // Unit viewing direction (the principal axis, towards positive depth).
  Vec3 forward() const { return forward_; }

  // Projects a homogeneous world point to a pixel; nullopt when it lies on the camera's principal
  // plane (w = 0). The sign of w is ignored, so homogeneous points at infinity project correctly.
  std::optional<Vec2> Project(const Vec4& x_world) const {
    const Eigen::Vector3d h = P_ * x_world;
    if (h.z() == 0.0) return std::nullopt;
    return Vec2(h.x() / h.z(), h.y() / h.z());
  }
  std::optional<Vec2> Project(const Vec3& p_world) const { return Project(Homogeneous(p_world)); }

  // Depth of a world point along the principal axis, in world units: P's third row applied to it,
  // divided by |m3|. Positive in front for P = K [R | t] with K33 > 0, in either handedness.
  double Depth(const Vec3& p_world) const {
    return depth_sign_ * (P_.row(2).dot(Homogeneous(p_world)));
  }

  // The ray from the centre through pixel (x, y); its direction d has Depth(o + d) = 1, so the ray
  // parameter is depth along the principal axis.
  Ray RayThrough(double x, double y) const {
    return {centre_, world_direction_from_pixel_ * Vec3(x, y, 1.0)};
  }

  // The linear map D from homogeneous pixels (x, y, 1) to ray directions: RayThrough(x, y).d is
  // exactly D (x, y, 1). D = |m3| M^-1, so that each direction has one unit of depth.
  const Mat3& world_direction_from_pixel() const { return world_direction_from_pixel_; }

  // Back-projection onto a plane (4x3): X p is the homogeneous world point where the line of the
  // ray through homogeneous pixel p meets the plane, HPlane::Intersect of that ray:
  // (pi . [D p; 0]) C - (pi . C) [D p; 0], linear in p (Hartley and Zisserman, Sec. 13.1). Closed
  // form for every plane: for the plane at infinity X p is the ray's direction as a point at
  // infinity. X p is zero for a pixel whose ray lies in the plane, and every pixel maps to the
  // centre when the plane passes through it.
  Mat43 world_from_pixel(const HPlane& plane) const {
    const Vec4 c = Homogeneous(centre_);
    Mat43 X = c * (plane.pi.head<3>().transpose() * world_direction_from_pixel_);
    X.topRows<3>() -= plane.pi.dot(c) * world_direction_from_pixel_;
    return X;
  }

  // World point seen at pixel (x, y) with depth z along the principal axis.
  Vec3 Unproject(double x, double y, double depth) const {
    const Ray r = RayThrough(x, y);
    return r.At(depth);
  }

  // Decomposes P = K [R | t] with K upper triangular, positive diagonal, K33 = 1 (RQ); R is a
  // reflection (det -1) for a left-handed source.
  void Decompose(Mat3* K, Mat3* R, Vec3* t) const;

 private:
  Mat34 P_ = Mat34::Zero();
  Mat3 world_direction_from_pixel_ = Mat3::Identity();  // |m3| M^-1
  Vec3 centre_ = Vec3::Zero();
  Vec3 forward_ = Vec3::UnitZ();
  double depth_sign_ = 1.0;  // 1 / |m3|
};

// Look-at rotation (OpenCV camera frame: x right, y down, z forward) from eye, target and up.
Mat3 CameraRotationLookAt(const Vec3& eye, const Vec3& target, const Vec3& up);

}  // namespace drlf
