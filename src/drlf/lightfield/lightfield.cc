#include "drlf/lightfield/lightfield.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <limits>

#include <fmt/format.h>

#include "drlf/math/format.h"
#include "drlf/util/error.h"

namespace drlf {

std::string ToString(Origin origin) {
  switch (origin) {
    case Origin::kUnknown: return "not stated";
    case Origin::kFileNames: return "file names";
    case Origin::kConfig: return "config file";
    case Origin::kManifest: return "manifest";
    case Origin::kHdf5: return "HDF5 attributes";
    case Origin::kGiven: return "given";
    case Origin::kGuessed: return "guessed";
  }
  return "?";
}

CameraSurface::CameraSurface(const Vec3& origin, const Vec3& s_axis, const Vec3& t_axis)
    : origin_(origin), s_axis_(s_axis), t_axis_(t_axis) {
  const Vec3 n = s_axis.cross(t_axis);
  if (!origin.allFinite() || !s_axis.allFinite() || !t_axis.allFinite() ||
      !(n.norm() > 1e-12 * s_axis.norm() * t_axis.norm()) || s_axis.norm() == 0)
    ThrowInvalidArgument("camera surface axes are degenerate");
  normal_ = n.normalized();
  Mat3 A;
  A << s_axis_, t_axis_, normal_;
  solve_ = A.inverse();
}

void CameraSurface::OrientNormalToward(const Vec3& direction) {
  if (normal_.dot(direction) >= 0) return;
  normal_ = -normal_;
  Mat3 A;
  A << s_axis_, t_axis_, normal_;
  solve_ = A.inverse();
}

Vec2 CameraSurface::st_from_world(const Vec3& p) const {
  const Vec3 c = solve_ * (p - origin_);
  return c.head<2>();
}

std::optional<Vec2> CameraSurface::Intersect(const Ray& ray, double* lambda) const {
  const double denom = normal_.dot(ray.d);
  if (std::abs(denom) < 1e-15 * ray.d.norm()) return std::nullopt;
  const double l = normal_.dot(origin_ - ray.o) / denom;
  if (lambda) *lambda = l;
  return st_from_world(ray.At(l));
}

HPlane CameraSurface::ParallelPlaneAtInverseDistance(double q) const {
  // Points X with n.(X - O) = 1/q, multiplied through by q: q n.X - q n.O - 1 = 0.
  return {Vec4(q * normal_.x(), q * normal_.y(), q * normal_.z(), -q * normal_.dot(origin_) - 1.0)};
}

double CameraSurface::MedianSpacing(const std::vector<Vec3>& centres) {
  const size_t n = centres.size();
  if (n < 2) return 1.0;
  std::vector<double> nn;
  for (size_t i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < n; ++j)
      if (i != j) best = std::min(best, (centres[i] - centres[j]).norm());
    nn.push_back(best);
  }
  std::nth_element(nn.begin(), nn.begin() + nn.size() / 2, nn.end());
  return nn[nn.size() / 2] > 0 ? nn[nn.size() / 2] : 1.0;
}

CameraSurface CameraSurface::Fit(const std::vector<Vec3>& centres,
                                 const std::vector<std::optional<GridIndex>>& grid) {
  const size_t n = centres.size();
  if (n == 0) ThrowInvalidArgument("CameraSurface::Fit: no cameras");
  Vec3 mean = Vec3::Zero();
  for (const auto& c : centres) mean += c;
  mean /= static_cast<double>(n);
  const bool have_grid =
      std::all_of(grid.begin(), grid.end(), [](const auto& g) { return g.has_value(); });
  if (have_grid && n >= 2) {
    // centre = O + col * S + row * T, least squares in (O, S, T).
    Eigen::MatrixXd A(n, 3);
    Eigen::MatrixXd B(n, 3);
    for (size_t i = 0; i < n; ++i) {
      A(i, 0) = 1;
      A(i, 1) = grid[i]->col;
      A(i, 2) = grid[i]->row;
      B.row(i) = centres[i].transpose();
    }
    const Eigen::MatrixXd X = A.colPivHouseholderQr().solve(B);
    Vec3 O = X.row(0).transpose(), S = X.row(1).transpose(), T = X.row(2).transpose();
    double mc = 0, mr = 0;
    for (const auto& g : grid) {
      mc += g->col;
      mr += g->row;
    }
    mc /= n;
    mr /= n;
    // Single row or column: the missing axis is perpendicular to the other and to the views'
    // common direction is unknown here, so pick any perpendicular of the same length.
    if (S.norm() < 1e-12 && T.norm() < 1e-12) ThrowInvalidArgument("camera centres coincide");
    if (S.norm() < 1e-12 || T.norm() < 1e-12 || S.cross(T).norm() < 1e-9 * S.norm() * T.norm()) {
      const Vec3 a = T.norm() > 1e-12 ? T : S;
      Vec3 p = a.unitOrthogonal() * a.norm();
      if (T.norm() > 1e-12 && S.norm() < 1e-12)
        S = p;
      else
        T = p;
    }
    return CameraSurface(O + mc * S + mr * T, S, T);
  }
  // PCA plane through the centres.
  Mat3 cov = Mat3::Zero();
  for (const auto& c : centres) cov += (c - mean) * (c - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
  const double spacing = MedianSpacing(centres);
  return CameraSurface(mean, es.eigenvectors().col(2) * spacing,
                       es.eigenvectors().col(1) * spacing);
}

LightField::LightField(std::vector<DataCamera> cameras, std::optional<GridShape> grid,
                       std::optional<CameraSurface> surface)
    : cameras_(std::move(cameras)), grid_(grid) {
  Finish(surface);
}

int LightField::CameraAt(int row, int col) const {
  if (!grid_ || row < 0 || col < 0 || row >= grid_->rows || col >= grid_->cols) return -1;
  return grid_lookup_[static_cast<size_t>(row) * grid_->cols + col];
}

void LightField::Finish(std::optional<CameraSurface> surface) {
  if (cameras_.empty()) ThrowInputError("light field has no views");
  width_ = cameras_[0].image.width();
  height_ = cameras_[0].image.height();
  for (const auto& c : cameras_)
    if (c.image.width() != width_ || c.image.height() != height_)
      ThrowInputError("{}: image is {}x{}, but {} is {}x{}: all views must have the same size",
                      c.name, c.image.width(), c.image.height(), cameras_[0].name, width_, height_);
  if (grid_) {
    if (grid_->rows <= 0 || grid_->cols <= 0)
      ThrowInputError("grid shape {}x{} is not positive", grid_->rows, grid_->cols);
    grid_lookup_.assign(static_cast<size_t>(grid_->rows) * grid_->cols, -1);
    for (size_t i = 0; i < cameras_.size(); ++i) {
      const auto& g = cameras_[i].grid;
      if (!g)
        ThrowInputError("{}: camera has no grid index in a grid light field", cameras_[i].name);
      if (g->row < 0 || g->col < 0 || g->row >= grid_->rows || g->col >= grid_->cols)
        ThrowInputError("{}: grid index ({}, {}) outside the {}x{} grid", cameras_[i].name, g->row,
                        g->col, grid_->rows, grid_->cols);
      int& slot = grid_lookup_[static_cast<size_t>(g->row) * grid_->cols + g->col];
      if (slot >= 0)
        ThrowInputError("{}: grid index ({}, {}) repeats {}", cameras_[i].name, g->row, g->col,
                        cameras_[slot].name);
      slot = static_cast<int>(i);
    }
  }
  std::vector<Vec3> centres;
  std::vector<std::optional<GridIndex>> gi;
  for (const auto& c : cameras_) {
    centres.push_back(c.centre());
    gi.push_back(grid_ ? c.grid : std::nullopt);
  }
  surface_ = surface ? *surface : CameraSurface::Fit(centres, gi);
  // Orient C so that its normal points to the scene, the side the cameras look at.
  Vec3 forward = Vec3::Zero();
  for (const auto& c : cameras_) forward += c.projection.forward();
  surface_.OrientNormalToward(forward);
  for (auto& c : cameras_) c.st = surface_.st_from_world(c.centre());

  // Affine map grid index -> st (least squares), for walking the lattice.
  if (grid_ && cameras_.size() >= 3) {
    Eigen::MatrixXd A(cameras_.size(), 3), B(cameras_.size(), 2);
    for (size_t i = 0; i < cameras_.size(); ++i) {
      A(i, 0) = 1;
      A(i, 1) = cameras_[i].grid->col;
      A(i, 2) = cameras_[i].grid->row;
      B.row(i) = cameras_[i].st.transpose();
    }
    const Eigen::MatrixXd X = A.colPivHouseholderQr().solve(B);
    grid_origin_ = X.row(0).transpose();
    grid_col_ = X.row(1).transpose();
    grid_row_ = X.row(2).transpose();
    Eigen::Matrix2d G;
    G << grid_col_, grid_row_;
    if (std::abs(G.determinant()) < 1e-9) {
      // A single row or column: complete the lattice with the perpendicular unit step.
      if (grid_col_.norm() < 1e-9) grid_col_ = Vec2(grid_row_.y(), -grid_row_.x());
      if (grid_row_.norm() < 1e-9) grid_row_ = Vec2(-grid_col_.y(), grid_col_.x());
      G << grid_col_, grid_row_;
    }
    grid_inv_ = G.inverse();
  } else if (grid_) {
    grid_origin_ = cameras_[0].st - Vec2(cameras_[0].grid->col, cameras_[0].grid->row);
    grid_col_ = Vec2::UnitX();
    grid_row_ = Vec2::UnitY();
    grid_inv_.setIdentity();
  }

  // Reference view: the camera nearest the middle of the st extent.
  Vec2 lo = cameras_[0].st, hi = lo;
  for (const auto& c : cameras_) {
    lo = lo.cwiseMin(c.st);
    hi = hi.cwiseMax(c.st);
  }
  const Vec2 mid = 0.5 * (lo + hi);
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < cameras_.size(); ++i) {
    const double d = (cameras_[i].st - mid).squaredNorm();
    if (d < best - 1e-12) {
      best = d;
      centre_camera_ = static_cast<int>(i);
    }
  }

  // Disparity model: a point on the reference camera's principal ray at distance z from C, seen
  // from the reference camera and from the camera farthest from it in s; d = -dx / ds.
  const DataCamera& ref = cameras_[centre_camera_];
  int other = -1;
  double best_ds = 0;
  for (size_t i = 0; i < cameras_.size(); ++i) {
    const double ds = cameras_[i].st.x() - ref.st.x();
    if (std::abs(ds) > std::abs(best_ds) + 1e-9) {
      best_ds = ds;
      other = static_cast<int>(i);
    }
  }
  if (other >= 0) {
    const Ray axis = ref.projection.RayThrough(0.5 * (width_ - 1), 0.5 * (height_ - 1));
    auto disparity_at_q = [&](double q) {
      const HPlane plane = surface_.ParallelPlaneAtInverseDistance(q);
      const Vec4 x = plane.Intersect(axis);
      const auto a = ref.projection.Project(x);
      const auto b = cameras_[other].projection.Project(x);
      if (!a || !b) return 0.0;
      return -(b->x() - a->x()) / best_ds;
    };
    // Inverse distances of 0 and of 1/(ten camera spacings in world units).
    const double q1 = 1.0 / (10.0 * surface_.s_axis().norm());
    const double d0 = disparity_at_q(0.0);
    const double d1 = disparity_at_q(q1);
    if (std::abs(d1 - d0) > 1e-12) {
      disparity_.alpha = (d1 - d0) / q1;
      disparity_.beta = d0;
    }
  }
}

std::string DepthNote(const DisparityModel& model, double d) {
  if (!model.depth_known()) return "";
  return fmt::format(" (depth {})", FormatDepth(model.DepthFromDisparity(d)));
}

HPlane LightField::PlaneAtDisparity(double d) const {
  return surface_.ParallelPlaneAtInverseDistance(disparity_.InverseDistanceFromDisparity(d));
}

HPlane LightField::PlaneAtDepth(double z) const {
  if (!std::isfinite(z)) return HPlane::AtInfinity();
  if (z == 0) ThrowInvalidArgument("focal plane at depth 0 lies on the camera surface");
  return surface_.ParallelPlaneAtInverseDistance(1.0 / z);
}

size_t LightField::MemoryBytes() const {
  size_t b = 0;
  for (const auto& c : cameras_) b += c.image.size_bytes();
  return b;
}

Projection ShiftOnlyProjection(int row, int col, const GridShape& grid, int width, int height) {
  const double f = std::max(width, height);
  Mat3 K;
  K << f, 0, 0.5 * (width - 1), 0, f, 0.5 * (height - 1), 0, 0, 1;
  const Vec3 centre(col - 0.5 * (grid.cols - 1), row - 0.5 * (grid.rows - 1), 0.0);
  return Projection::FromKRt(K, Mat3::Identity(), -centre);
}

Projection ScaleFocalLength(const Projection& p, double scale) {
  Mat3 K, R;
  Vec3 t;
  p.Decompose(&K, &R, &t);
  Mat3 S;
  S << scale, 0, (1 - scale) * K(0, 2), 0, scale, (1 - scale) * K(1, 2), 0, 0, 1;
  return Projection(S * p.pixel_from_world());
}

namespace {

void CheckFocalScale(double scale) { kDataFocalScaleSpec.Check(scale, "focal_scale"); }

// A light field over `cameras` with lf's surface, grid and metadata, and a provenance note.
LightField Rebuilt(const LightField& lf, std::vector<DataCamera> cameras, double scale) {
  LightField out(std::move(cameras), lf.grid(), lf.surface());
  out.set_calibrated(lf.calibrated());
  out.set_source_format(lf.source_format());
  out.depth_range = lf.depth_range;
  out.default_focus_depth = lf.default_focus_depth;
  out.default_aperture_diameter = lf.default_aperture_diameter;
  out.provenance = lf.provenance;
  out.provenance.intrinsics.detail +=
      fmt::format("{}data cameras' focal length scaled by {:g}",
                  out.provenance.intrinsics.detail.empty() ? "" : "; ", scale);
  return out;
}

}  // namespace

LightField ScaleDataFocalLengths(LightField lf, double scale) {
  CheckFocalScale(scale);
  if (scale == 1) return lf;
  std::vector<DataCamera> cameras = std::move(lf.mutable_cameras());
  for (DataCamera& c : cameras) c.projection = ScaleFocalLength(c.projection, scale);
  // The moved-from light field still holds its metadata; Rebuilt reads only that.
  return Rebuilt(lf, std::move(cameras), scale);
}

std::shared_ptr<const LightField> ScaleDataFocalLengths(std::shared_ptr<const LightField> lf,
                                                        double scale) {
  CheckFocalScale(scale);
  if (scale == 1) return lf;
  std::vector<DataCamera> cameras;
  cameras.reserve(lf->size());
  for (const DataCamera& c : lf->cameras()) {
    DataCamera d;
    const Image& im = c.image;
    // The pixels stay lf's; the view keeps lf alive.
    d.image = Image::View(im.width(), im.height(), im.channels(), im.format(), im.encoding(),
                          std::shared_ptr<void>(lf, nullptr), const_cast<void*>(im.raw()));
    d.grid = c.grid;
    d.name = c.name;
    d.projection = ScaleFocalLength(c.projection, scale);
    cameras.push_back(std::move(d));
  }
  return std::make_shared<const LightField>(Rebuilt(*lf, std::move(cameras), scale));
}

}  // namespace drlf
