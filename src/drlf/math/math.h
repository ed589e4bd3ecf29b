#pragma once
// Eigen aliases and the conventions every layer above relies on (also in docs/conventions.md):
//  - World space is any right- or left-handed frame the data comes in; nothing assumes one.
//    A camera is a 3x4 projection P (pixel_from_world). Its centre is the null space of P, and the
//    depth of a point is P's third row applied to it, normalised (sign(det M) / |m3|) so points in
//    front of the camera have positive depth whatever the source's handedness.
//  - Pixel centres are at integer coordinates: (0, 0) is the centre of the top-left pixel, x grows
//    to the right and y downwards. A W x H image covers [-0.5, W-0.5] x [-0.5, H-0.5].
//  - The camera surface C has coordinates (s, t) in units of the camera spacing (thesis Ch. 3):
//    neighbouring grid cameras are one unit apart.
//  - Pixel values are linear light in memory while blending; sRGB is decoded on load and encoded
//    on output.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace drlf {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec3f = Eigen::Vector3f;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat34 = Eigen::Matrix<double, 3, 4>;
using Mat43 = Eigen::Matrix<double, 4, 3>;

inline constexpr double kPi = 3.14159265358979323846;

inline double Radians(double degrees) { return degrees * kPi / 180.0; }
inline double Degrees(double radians) { return radians * 180.0 / kPi; }

// Homogeneous helpers.
inline Vec4 Homogeneous(const Vec3& p) { return Vec4(p.x(), p.y(), p.z(), 1.0); }
inline Vec4 Direction4(const Vec3& d) { return Vec4(d.x(), d.y(), d.z(), 0.0); }

// A ray o + lambda d in world space (d need not be unit length).
struct Ray {
  Vec3 o;
  Vec3 d;
  Vec3 At(double lambda) const { return o + lambda * d; }
};

// A plane as a homogeneous 4-vector pi = (n, -n.p): a point X lies on it when pi . (X, 1) = 0.
// The plane at infinity is (0, 0, 0, 1). Working homogeneously lets a focus at disparity 0 (depth
// infinity) and focal planes behind the cameras use the same code as any other plane.
struct HPlane {
  Vec4 pi = Vec4(0, 0, 1, 0);

  static HPlane FromPointNormal(const Vec3& p, const Vec3& n) {
    return {Vec4(n.x(), n.y(), n.z(), -n.dot(p))};
  }
  static HPlane AtInfinity() { return {Vec4(0, 0, 0, 1)}; }
  bool IsAtInfinity() const { return pi.head<3>().squaredNorm() == 0.0; }

  // Homogeneous intersection of the line through ray with this plane: (pi.d) o - (pi.o) d.
  // Defined for every plane, also the plane at infinity; the zero vector when the ray lies in the
  // plane. Its w component has the sign of lambda's denominator, so callers that need the point in
  // front use Lambda().
  Vec4 Intersect(const Ray& ray) const {
    const Vec4 o = Homogeneous(ray.o);
    const Vec4 d = Direction4(ray.d);
    return pi.dot(d) * o - pi.dot(o) * d;
  }
  // Ray parameter of the intersection; +-inf for a parallel ray.
  double Lambda(const Ray& ray) const {
    return -pi.dot(Homogeneous(ray.o)) / pi.dot(Direction4(ray.d));
  }
};

}  // namespace drlf
