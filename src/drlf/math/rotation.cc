#include "drlf/math/rotation.h"

namespace drlf {

Vec3 RotationVector(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Mat3 RotationFromVector(const Vec3& w) {
  const double angle = w.norm();
  if (angle < 1e-15) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

Mat3 SlerpRotation(const Mat3& a, const Mat3& b, double f) {
  Mat3 flip = Mat3::Identity();
  if (a.determinant() < 0) flip(2, 2) = -1;
  const Eigen::Quaterniond qa(Mat3(flip * a)), qb(Mat3(flip * b));
  return flip * qa.slerp(f, qb).toRotationMatrix();
}

}  // namespace drlf
