#include "drlf/math/projection.h"

#include <Eigen/LU>

#include "drlf/util/error.h"

namespace drlf {

Projection::Projection(const Mat34& P) : P_(P) {
  if (!P.allFinite()) ThrowInvalidArgument("projection has non-finite entries");
  const Mat3 M = P.leftCols<3>();
  const double det = M.determinant();
  const double scale = M.norm();
  if (!(std::abs(det) > 1e-12 * scale * scale * scale))
    ThrowInvalidArgument("projection is singular: its left 3x3 block has determinant {}", det);
  const Mat3 M_inv = M.inverse();
  centre_ = -M_inv * P.col(3);
  // Depth is P's third row as written, divided by |m3|: sources write P = K [R | t] with K33 > 0
  // whatever their handedness (a left-handed frame only makes det M negative), so the sign of
  // the third row, not det M, says which side is in front.
  const double m3 = M.row(2).norm();
  depth_sign_ = 1.0 / m3;
  // m3 . (M^-1 p) = 1 for p = (x, y, 1); scaled by |m3| so one unit of a ray's parameter is one
  // unit of depth.
  world_direction_from_pixel_ = M_inv * m3;
  forward_ = M.row(2).transpose().normalized();
}

Projection Projection::FromKRt(const Mat3& K, const Mat3& R, const Vec3& t) {
  Mat34 Rt;
  Rt << R, t;
  return Projection(K * Rt);
}

void Projection::Decompose(Mat3* K, Mat3* R, Vec3* t) const {
  // RQ decomposition of M via QR of the row-reversed transpose.
  Mat3 M = P_.leftCols<3>();
  const Mat3 J = Mat3::Identity().rowwise().reverse();
  Eigen::HouseholderQR<Mat3> qr((J * M).transpose());
  Mat3 Q = qr.householderQ();
  Mat3 Rr = qr.matrixQR().triangularView<Eigen::Upper>();
  Mat3 Kk = J * Rr.transpose() * J;
  Mat3 Rot = J * Q.transpose();
  // Make K's diagonal positive.
  for (int i = 0; i < 3; ++i) {
    if (Kk(i, i) < 0) {
      Kk.col(i) *= -1;
      Rot.row(i) *= -1;
    }
  }
  const double s = Kk(2, 2);
  const Mat3 Kinv = Kk.inverse();
  // P = Kk Rot [I | -c]; K normalised to K33 = 1, so t = K^-1 p4 / K33 with P's own sign.
  if (K) *K = Kk / s;
  if (R) *R = Rot;
  if (t) *t = Kinv * P_.col(3);
}

Mat3 CameraRotationLookAt(const Vec3& eye, const Vec3& target, const Vec3& up) {
  const Vec3 z = (target - eye).normalized();
  Vec3 x = z.cross(up);  // right-handed camera frame with image y pointing opposite to up
  if (x.squaredNorm() < 1e-20) ThrowInvalidArgument("look-at: up vector is parallel to the view");
  x.normalize();
  const Vec3 y = z.cross(x);
  Mat3 R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  return R;
}

}  // namespace drlf
