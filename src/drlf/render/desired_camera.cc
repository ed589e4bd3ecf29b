#include "drlf/render/desired_camera.h"

#include <Eigen/SVD>

#include <cmath>

#include "drlf/math/format.h"
#include "drlf/util/error.h"

namespace drlf {

DesiredCamera::DesiredCamera(const Projection& projection, int width, int height)
    : projection_(projection), width_(width), height_(height) {
  if (width <= 0 || height <= 0)
    ThrowInvalidArgument("desired camera size must be positive, got {}x{}", width, height);
}

DesiredCamera DesiredCamera::OfDataCamera(const LightField& lf, int i) {
  if (i < 0 || i >= static_cast<int>(lf.size()))
    ThrowInvalidArgument("no data camera {} (the light field has {})", i, lf.size());
  const DataCamera& c = lf.camera(i);
  return DesiredCamera(c.projection, c.image.width(), c.image.height());
}

namespace {

// P = K [R | -R c] for a centre c.
Projection Compose(const Mat3& K, const Mat3& R, const Vec3& c) {
  return Projection::FromKRt(K, R, -R * c);
}

}  // namespace

DesiredCamera DesiredCamera::Default(const LightField& lf) {
  const DataCamera& ref = lf.camera(lf.CentreCamera());
  Mat3 K, R;
  Vec3 t;
  ref.projection.Decompose(&K, &R, &t);
  if (!lf.grid()) {
    // Posed cameras: the mean pose, the mean of the centres and the rotation nearest the mean of
    // the rotations (the chordal L2 mean: the sum's orthogonal factor, Hartley et al. 2013).
    Vec3 centre = Vec3::Zero();
    Mat3 sum = Mat3::Zero();
    for (const auto& c : lf.cameras()) {
      Mat3 Kc, Rc;
      Vec3 tc;
      c.projection.Decompose(&Kc, &Rc, &tc);
      centre += c.projection.centre();
      sum += Rc;
    }
    centre /= static_cast<double>(lf.size());
    const Eigen::JacobiSVD<Mat3> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 mean = svd.matrixU() * svd.matrixV().transpose();
    if (mean.determinant() * R.determinant() < 0) mean = R;  // mixed handedness: keep the centre's
    return DesiredCamera(Compose(K, mean, centre), ref.image.width(), ref.image.height());
  }
  // The centre of the camera surface: the middle of the cameras' st extent.
  Vec2 lo = lf.camera(0).st, hi = lo;
  for (const auto& c : lf.cameras()) {
    lo = lo.cwiseMin(c.st);
    hi = hi.cwiseMax(c.st);
  }
  const Vec3 centre = lf.surface().world_from_st(0.5 * (lo + hi));
  // For odd grids the reference camera sits at the centre and this is exactly its pose.
  return DesiredCamera(Compose(K, R, centre), ref.image.width(), ref.image.height());
}

void ValidateDesiredCameraEdit(const DesiredCameraEdit& edit) {
  if (edit.size) {
    const auto [w, h] = *edit.size;
    if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide)
      ThrowParameterError("size", "{}x{} is not a valid image size (1..{} pixels each)", w, h,
                          kMaxImageSide);
    if (static_cast<int64_t>(w) * h > kMaxImagePixels)
      ThrowParameterError("size", "{}x{} is too large (at most {} megapixels)", w, h,
                          kMaxImagePixels >> 20);
  }
  if (edit.fov_deg && edit.focal_px)
    ThrowParameterError("fov_deg", "the field of view and the focal length exclude each other");
  if (edit.fov_deg) kFovSpec.Check(*edit.fov_deg, "fov_deg");
  if (edit.focal_px) kFocalLengthSpec.Check(*edit.focal_px, "focal_px");
  if (edit.principal_point && !edit.principal_point->allFinite())
    ThrowParameterError("principal_point", "must be finite");
  const auto check_vector = [](const std::optional<Vec3>& v, const ParameterSpec& spec,
                               const char* name) {
    if (v && !(spec.Accepts(v->x()) && spec.Accepts(v->y()) && spec.Accepts(v->z())))
      ThrowParameterError(name, "{}, got {}", spec.Expected(), FormatVec(*v));
  };
  check_vector(edit.position_stz, kPositionSpec, "position_stz");
  check_vector(edit.rotate_deg, kRotateSpec, "rotate_deg");
  check_vector(edit.look_at, kLookAtSpec, "look_at");
}

bool DesiredCameraEdit::empty() const {
  return !size && !fov_deg && !focal_px && !principal_point && !position_stz && !rotate_deg &&
         !look_at;
}

DesiredCamera MakeDesiredCamera(const LightField& lf, const DesiredCamera& base,
                                const DesiredCameraEdit& edit) {
  ValidateDesiredCameraEdit(edit);
  Mat3 K, R;
  Vec3 t;
  base.projection().Decompose(&K, &R, &t);
  Vec3 centre = base.projection().centre();
  int width = base.width(), height = base.height();

  if (edit.size) {
    const auto [w, h] = *edit.size;
    // Scale the intrinsics with the image (pixel centres at integers: x' = (x + 0.5) s - 0.5).
    const double sx = static_cast<double>(w) / width, sy = static_cast<double>(h) / height;
    K(0, 0) *= sx;
    K(0, 1) *= sx;
    K(1, 1) *= sy;
    K(0, 2) = (K(0, 2) + 0.5) * sx - 0.5;
    K(1, 2) = (K(1, 2) + 0.5) * sy - 0.5;
    width = w;
    height = h;
  }
  if (edit.fov_deg) {
    const double f = 0.5 * width / std::tan(Radians(*edit.fov_deg) / 2);
    const double aspect = K(1, 1) / K(0, 0);
    K(0, 0) = f;
    K(1, 1) = f * aspect;
  }
  if (edit.focal_px) {
    const double f = *edit.focal_px;
    const double aspect = K(1, 1) / K(0, 0);
    K(0, 0) = f;
    K(1, 1) = f * aspect;
  }
  if (edit.principal_point) {
    K(0, 2) = edit.principal_point->x();
    K(1, 2) = edit.principal_point->y();
  }
  if (edit.position_stz) {
    const Vec3& p = *edit.position_stz;
    // z along the normal in world units of camera spacing (|s_axis|).
    centre = lf.surface().world_from_st(p.head<2>()) +
             p.z() * lf.surface().s_axis().norm() * lf.surface().normal();
  }
  if (edit.rotate_deg) {
    const Vec3& a = *edit.rotate_deg;
    // Yaw about the camera's y axis, pitch about x, roll about z, applied in the camera frame.
    const Mat3 Rc = (Eigen::AngleAxisd(Radians(a.x()), Vec3::UnitY()) *
                     Eigen::AngleAxisd(Radians(a.y()), Vec3::UnitX()) *
                     Eigen::AngleAxisd(Radians(a.z()), Vec3::UnitZ()))
                        .toRotationMatrix();
    R = Rc.transpose() * R;
  }
  if (edit.look_at) {
    if ((*edit.look_at - centre).norm() < 1e-12)
      ThrowParameterError("look_at", "the point is the camera centre");
    // Up is opposite to the current image y axis.
    const Vec3 up = -R.row(1).transpose();
    R = CameraRotationLookAt(centre, *edit.look_at, up);
  }
  return DesiredCamera(Compose(K, R, centre), width, height);
}

}  // namespace drlf
