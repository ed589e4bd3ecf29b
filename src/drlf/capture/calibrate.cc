#include "drlf/capture/calibrate.h"

#include <Eigen/SVD>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "drlf/capture/capture_internal.h"
#include "drlf/image/color.h"
#include "drlf/util/error.h"

namespace drlf {
namespace capture_internal {

cv::Mat GreyU8(const Image& image) {
  cv::Mat g(image.height(), image.width(), CV_8UC1);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const float e = EncodedLuminance(image.LinearRgbAt(x, y));
      g.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(e * 255.0f + 0.5f);
    }
  return g;
}

}  // namespace capture_internal
namespace {

using capture_internal::GreyU8;

// Hartley normalisation: translate to the centroid, scale to mean distance sqrt(dim).
template <int N>
Eigen::Matrix<double, N + 1, N + 1> Normaliser(const std::vector<Eigen::Matrix<double, N, 1>>& p) {
  Eigen::Matrix<double, N, 1> mean = Eigen::Matrix<double, N, 1>::Zero();
  for (const auto& v : p) mean += v;
  mean /= static_cast<double>(p.size());
  double d = 0;
  for (const auto& v : p) d += (v - mean).norm();
  d /= static_cast<double>(p.size());
  const double s = d > 0 ? std::sqrt(static_cast<double>(N)) / d : 1.0;
  Eigen::Matrix<double, N + 1, N + 1> T = Eigen::Matrix<double, N + 1, N + 1>::Identity();
  T.template topLeftCorner<N, N>() *= s;
  T.template topRightCorner<N, 1>() = -s * mean;
  return T;
}

Mat3 FromCv3(const cv::Mat& m) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m.at<double>(i, j);
  return r;
}

int Flags(const CalibrationOptions& o) {
  int flags = cv::CALIB_FIX_K3;
  if (!o.distortion) flags |= cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_ZERO_TANGENT_DIST;
  if (o.square_pixels) flags |= cv::CALIB_FIX_ASPECT_RATIO;
  return flags;
}

CameraCalibration RunCalibrateCamera(const std::vector<std::vector<cv::Point3f>>& object,
                                     const std::vector<std::vector<cv::Point2f>>& image, int width,
                                     int height, cv::Mat K, int flags) {
  cv::Mat dist = cv::Mat::zeros(5, 1, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  const double rms =
      cv::calibrateCamera(object, image, cv::Size(width, height), K, dist, rvecs, tvecs, flags);
  CameraCalibration c;
  c.width = width;
  c.height = height;
  c.K = FromCv3(K);
  for (int i = 0; i < 5; ++i) c.distortion[i] = dist.at<double>(i);
  for (size_t v = 0; v < rvecs.size(); ++v) {
    cv::Mat R;
    cv::Rodrigues(rvecs[v], R);
    c.R.push_back(FromCv3(R));
    c.t.emplace_back(tvecs[v].at<double>(0), tvecs[v].at<double>(1), tvecs[v].at<double>(2));
  }
  c.rms_px = rms;
  return c;
}

}  // namespace

Mat34 ProjectionFromCorrespondences(const std::vector<Vec3>& p_world,
                                    const std::vector<Vec2>& p_pixel) {
  if (p_world.size() != p_pixel.size())
    ThrowInvalidArgument("ProjectionFromCorrespondences: {} world points, {} pixels",
                         p_world.size(), p_pixel.size());
  if (p_world.size() < 6)
    ThrowInvalidArgument("ProjectionFromCorrespondences: need >= 6 pairs, got {}", p_world.size());
  const Eigen::Matrix4d Tw = Normaliser<3>(p_world);
  const Eigen::Matrix3d Ti = Normaliser<2>(p_pixel);
  Eigen::MatrixXd A(2 * p_world.size(), 12);
  for (size_t k = 0; k < p_world.size(); ++k) {
    const Eigen::Vector4d X = Tw * p_world[k].homogeneous();
    const Eigen::Vector3d u = Ti * p_pixel[k].homogeneous();
    A.row(2 * k) << X.transpose(), Eigen::RowVector4d::Zero(), -u.x() * X.transpose();
    A.row(2 * k + 1) << Eigen::RowVector4d::Zero(), X.transpose(), -u.y() * X.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  if (s(10) <= 1e-9 * s(0))
    ThrowInvalidArgument("ProjectionFromCorrespondences: degenerate points (coplanar?)");
  Eigen::VectorXd p = svd.matrixV().col(11);
  Mat34 Pn;
  Pn << p.segment<4>(0).transpose(), p.segment<4>(4).transpose(), p.segment<4>(8).transpose();
  Mat34 P = Ti.inverse() * Pn * Tw;
  // Points in front: positive depth for the first point.
  if ((P * p_world[0].homogeneous()).z() < 0) P = -P;
  return P;
}

CameraCalibration CalibrateFromCorrespondences(const std::vector<Vec3>& p_world,
                                               const std::vector<Vec2>& p_pixel, int width,
                                               int height, const CalibrationOptions& options) {
  const Projection dlt(ProjectionFromCorrespondences(p_world, p_pixel));
  Mat3 K0, R0;
  Vec3 t0;
  dlt.Decompose(&K0, &R0, &t0);
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  K.at<double>(0, 0) = K0(0, 0);
  K.at<double>(1, 1) = K0(1, 1);
  K.at<double>(0, 2) = K0(0, 2);
  K.at<double>(1, 2) = K0(1, 2);
  if (options.square_pixels) K.at<double>(1, 1) = K0(0, 0);
  std::vector<std::vector<cv::Point3f>> object(1);
  std::vector<std::vector<cv::Point2f>> image(1);
  for (size_t k = 0; k < p_world.size(); ++k) {
    object[0].emplace_back(p_world[k].x(), p_world[k].y(), p_world[k].z());
    image[0].emplace_back(p_pixel[k].x(), p_pixel[k].y());
  }
  // Non-planar rigs need an intrinsic guess in cv::calibrateCamera: the DLT gives it.
  return RunCalibrateCamera(object, image, width, height, K,
                            Flags(options) | cv::CALIB_USE_INTRINSIC_GUESS);
}

std::optional<std::vector<Vec2>> FindCheckerboard(const Image& image, int cols, int rows) {
  const cv::Mat grey = GreyU8(image);
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCorners(grey, cv::Size(cols, rows), corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return std::nullopt;
  cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  std::vector<Vec2> out;
  for (const auto& c : corners) out.emplace_back(c.x, c.y);
  return out;
}

CameraCalibration CalibrateFromCheckerboards(const std::vector<Image>& images, int cols, int rows,
                                             double square, const CalibrationOptions& options,
                                             std::vector<uint8_t>* found) {
  if (images.empty()) ThrowInvalidArgument("CalibrateFromCheckerboards: no images");
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  if (found) found->assign(images.size(), 0);
  std::vector<cv::Point3f> board;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i)
      board.emplace_back(static_cast<float>(i * square), static_cast<float>(j * square), 0.0f);
  for (size_t v = 0; v < images.size(); ++v) {
    if (images[v].width() != images[0].width() || images[v].height() != images[0].height())
      ThrowInvalidArgument("CalibrateFromCheckerboards: image {} differs in size", v);
    const auto corners = FindCheckerboard(images[v], cols, rows);
    if (!corners) continue;
    if (found) (*found)[v] = 1;
    object.push_back(board);
    std::vector<cv::Point2f> pts;
    for (const auto& c : *corners) pts.emplace_back(c.x(), c.y());
    image.push_back(std::move(pts));
  }
  if (object.size() < 3)
    ThrowInputError("checkerboard {}x{} found in {} of {} images; need at least 3", cols, rows,
                    object.size(), images.size());
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  return RunCalibrateCamera(object, image, images[0].width(), images[0].height(), K,
                            Flags(options));
}

}  // namespace drlf
