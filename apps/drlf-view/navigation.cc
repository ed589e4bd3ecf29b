#include "navigation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drlf/math/rotation.h"

namespace drlf::viewer {
namespace {
double Radians(double deg) { return deg * M_PI / 180.0; }
double Degrees(double rad) { return rad * 180.0 / M_PI; }
}  // namespace

NavCamera::NavCamera(const DesiredCamera& camera) {
  Mat3 K;
  Vec3 t;
  camera.projection().Decompose(&K, &R_, &t);
  centre_ = camera.projection().centre();
  const double w = camera.width(), h = camera.height();
  fov_deg_ = Degrees(2 * std::atan(0.5 * w / K(0, 0)));
  aspect_ = K(1, 1) / K(0, 0);
  ppx_frac_ = (K(0, 2) + 0.5) / w;
  ppy_offset_ = (K(1, 2) + 0.5 - 0.5 * h) / w;
}

NavCamera NavCamera::Interpolate(const NavCamera& a, const NavCamera& b, double f) {
  NavCamera c = a;
  c.centre_ = (1 - f) * a.centre_ + f * b.centre_;
  c.fov_deg_ = (1 - f) * a.fov_deg_ + f * b.fov_deg_;
  c.aspect_ = (1 - f) * a.aspect_ + f * b.aspect_;
  c.ppx_frac_ = (1 - f) * a.ppx_frac_ + f * b.ppx_frac_;
  c.ppy_offset_ = (1 - f) * a.ppy_offset_ + f * b.ppy_offset_;
  // Slerp the rotations (a reflection is split off as a flip of the camera's z axis).
  c.R_ = SlerpRotation(a.R_, b.R_, f);
  return c;
}

DesiredCamera NavCamera::At(int width, int height) const {
  Mat3 K = Mat3::Identity();
  K(0, 0) = 0.5 * width / std::tan(Radians(fov_deg_) / 2);
  K(1, 1) = K(0, 0) * aspect_;
  K(0, 2) = ppx_frac_ * width - 0.5;
  K(1, 2) = 0.5 * height + ppy_offset_ * width - 0.5;
  return DesiredCamera(Projection::FromKRt(K, R_, -R_ * centre_), width, height);
}

void NavCamera::MoveInCameraFrame(const Vec3& d_cam, double spacing) {
  // R_ is orthogonal (a rotation, or a reflection for left-handed sets): world_from_cam = R_^T.
  centre_ += spacing * (R_.transpose() * d_cam);
}

void NavCamera::Rotate(double yaw_deg, double pitch_deg) {
  const double y = Radians(yaw_deg), p = Radians(pitch_deg);
  // Camera frame x right, y down, z forward: R_y(y) swings z towards +x (right) for y > 0, and
  // R_x(p) swings it towards -y (up) for p > 0.
  Mat3 yaw;
  yaw << std::cos(y), 0, std::sin(y), 0, 1, 0, -std::sin(y), 0, std::cos(y);
  Mat3 pitch;
  pitch << 1, 0, 0, 0, std::cos(p), -std::sin(p), 0, std::sin(p), std::cos(p);
  // world_from_cam' = world_from_cam * yaw * pitch, so cam'_from_world = (yaw pitch)^T R_.
  R_ = (yaw * pitch).transpose() * R_;
}

void NavCamera::RotateAbout(const Vec3& pivot_world, double yaw_deg, double pitch_deg) {
  const Mat3 before = R_;
  Rotate(yaw_deg, pitch_deg);
  // The world-space turn Q = world_from_cam' cam_from_world: a proper rotation even when R_ is a
  // reflection. Moving the centre by it keeps the pivot's camera coordinates: R' (p - c') =
  // R (p - c).
  const Mat3 Q = R_.transpose() * before;
  centre_ = pivot_world + Q * (centre_ - pivot_world);
}

namespace {

Mat3 EulerYxz(const Vec3& ypr_deg) {
  const double y = Radians(ypr_deg.x()), p = Radians(ypr_deg.y()), r = Radians(ypr_deg.z());
  Mat3 ry, rx, rz;
  ry << std::cos(y), 0, std::sin(y), 0, 1, 0, -std::sin(y), 0, std::cos(y);
  rx << 1, 0, 0, 0, std::cos(p), -std::sin(p), 0, std::sin(p), std::cos(p);
  rz << std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r), 0, 0, 0, 1;
  return ry * rx * rz;
}

}  // namespace

Vec3 NavCamera::YawPitchRoll(const Mat3& reference) const {
  // A = reference R^T = R_y R_x R_z: A(1,2) = -sin(pitch), A(0,2) / A(2,2) = tan(yaw),
  // A(1,0) / A(1,1) = tan(roll).
  const Mat3 A = reference * R_.transpose();
  return Vec3(Degrees(std::atan2(A(0, 2), A(2, 2))),
              Degrees(std::asin(std::clamp(-A(1, 2), -1.0, 1.0))),
              Degrees(std::atan2(A(1, 0), A(1, 1))));
}

void NavCamera::SetYawPitchRoll(const Mat3& reference, const Vec3& ypr_deg) {
  R_ = EulerYxz(ypr_deg).transpose() * reference;
}

void NavCamera::Pan(double dx, double dy, double spacing) {
  MoveInCameraFrame(Vec3(-kPanSpacingsPerPixel * dx, -kPanSpacingsPerPixel * dy, 0), spacing);
}

void NavCamera::Dolly(double dy, double spacings_per_pixel, double spacing) {
  MoveInCameraFrame(Vec3(0, 0, -spacings_per_pixel * dy), spacing);
}

void NavCamera::RotateByDrag(double dx, double dy) {
  Rotate(-kRotateDegreesPerPixel * dx, kRotateDegreesPerPixel * dy);
}

void NavCamera::RotateAboutByDrag(const Vec3& pivot_world, double dx, double dy,
                                  double degrees_per_pixel) {
  RotateAbout(pivot_world, -degrees_per_pixel * dx, degrees_per_pixel * dy);
}

void NavCamera::set_fov_deg(double fov) { fov_deg_ = std::clamp(fov, 1.0, 170.0); }

double CameraSpacing(const LightField& lf) { return lf.surface().s_axis().norm(); }

double GridExtent(const LightField& lf) {
  if (lf.size() == 0) return 1;
  Vec2 lo = lf.camera(0).st, hi = lo;
  for (const DataCamera& c : lf.cameras()) {
    lo = lo.cwiseMin(c.st);
    hi = hi.cwiseMax(c.st);
  }
  return std::max(1.0, (hi - lo).maxCoeff());
}

double OrbitDegreesPerPixel(double distance, double extent, int width) {
  // The chord the camera sweeps is 2 d sin(a / 2) for a turn of a about a pivot d away.
  const double d = std::max(std::abs(distance), 0.5 * extent);
  return Degrees(2 * std::asin(std::min(1.0, 0.5 * extent / d))) / std::max(1, width);
}

double DollySpacingsPerPixel(double focus_distance, double extent, int height) {
  const double d = std::isfinite(focus_distance)
                       ? std::clamp(std::abs(focus_distance), extent, 100 * extent)
                       : 10 * extent;
  return kDollyFocusFractionPerWindow * d / std::max(1, height);
}

double KeyDollySpacings(double focus_distance, double extent) {
  return std::max(kKeyStepSpacings,
                  DollySpacingsPerPixel(focus_distance, extent, 1) / kKeyDollyPressesPerWindow);
}

Vec3 PositionStz(const LightField& lf, const Vec3& centre) {
  const Vec2 st = lf.surface().st_from_world(centre);
  return Vec3(st.x(), st.y(), lf.surface().Distance(centre) / CameraSpacing(lf));
}

Vec3 WorldFromStz(const LightField& lf, const Vec3& stz) {
  return lf.surface().world_from_st(stz.head<2>()) +
         stz.z() * CameraSpacing(lf) * lf.surface().normal();
}

int NearestDataCamera(const LightField& lf, const Vec2& st) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < lf.size(); ++i) {
    const double d = (lf.camera(i).st - st).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace drlf::viewer
