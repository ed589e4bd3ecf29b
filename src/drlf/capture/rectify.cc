#include "drlf/capture/rectify.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <unordered_map>

#include "drlf/capture/capture_internal.h"
#include "drlf/image/metrics.h"
#include "drlf/math/rotation.h"
#include "drlf/render/render.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"
#include "drlf/util/parallel.h"
#include "drlf/util/progress.h"

namespace drlf {
namespace {

struct ViewFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

// Ratio-tested nearest neighbours from a to b among b's keypoints within radius of each of a's
// (neighbouring views differ by a disparity and a small rotation, so a window suffices and
// keeps matching linear in the number of features): best[i] is the index in b, or -1.
std::vector<int> RatioMatches(const ViewFeatures& a, const ViewFeatures& b, double ratio,
                              double radius) {
  std::vector<int> best(a.keypoints.size(), -1);
  if (a.keypoints.empty() || b.keypoints.size() < 2) return best;
  // Buckets of b's keypoints on a grid of cells of the radius.
  const double cell = std::max(radius, 1.0);
  std::unordered_map<int64_t, std::vector<int>> buckets;
  auto key = [](int cx, int cy) { return (static_cast<int64_t>(cx) << 32) ^ (cy & 0xffffffff); };
  for (size_t j = 0; j < b.keypoints.size(); ++j) {
    const auto& p = b.keypoints[j].pt;
    buckets[key(static_cast<int>(std::floor(p.x / cell)), static_cast<int>(std::floor(p.y / cell)))]
        .push_back(static_cast<int>(j));
  }
  const int dims = a.descriptors.cols;
  for (size_t i = 0; i < a.keypoints.size(); ++i) {
    const auto& p = a.keypoints[i].pt;
    const int cx = static_cast<int>(std::floor(p.x / cell)),
              cy = static_cast<int>(std::floor(p.y / cell));
    const float* da = a.descriptors.ptr<float>(static_cast<int>(i));
    double d1 = 1e300, d2 = 1e300;
    int j1 = -1;
    for (int oy = -1; oy <= 1; ++oy)
      for (int ox = -1; ox <= 1; ++ox) {
        const auto it = buckets.find(key(cx + ox, cy + oy));
        if (it == buckets.end()) continue;
        for (int j : it->second) {
          const auto& q = b.keypoints[j].pt;
          if ((q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y) > radius * radius) continue;
          const float* db = b.descriptors.ptr<float>(j);
          double d = 0;
          for (int k = 0; k < dims; ++k) d += (da[k] - db[k]) * (da[k] - db[k]);
          if (d < d1) {
            d2 = d1;
            d1 = d;
            j1 = j;
          } else if (d < d2) {
            d2 = d;
          }
        }
      }
    // Lowe's test on distances (the squared ones compare with the ratio squared).
    if (j1 >= 0 && d1 < ratio * ratio * d2) best[i] = j1;
  }
  return best;
}

NeighbourMatches MatchPair(const ViewFeatures& fa, const ViewFeatures& fb, int a, int b,
                           bool horizontal, double radius, const MatchOptions& o) {
  NeighbourMatches nm;
  nm.a = a;
  nm.b = b;
  nm.horizontal = horizontal;
  const std::vector<int> ab = RatioMatches(fa, fb, o.ratio, radius);
  const std::vector<int> ba = RatioMatches(fb, fa, o.ratio, radius);
  std::vector<cv::Point2f> pa, pb;
  for (size_t i = 0; i < ab.size(); ++i)
    if (ab[i] >= 0 && ba[ab[i]] == static_cast<int>(i)) {
      pa.push_back(fa.keypoints[i].pt);
      pb.push_back(fb.keypoints[ab[i]].pt);
    }
  if (pa.size() < 8) return nm;
  // Geometric check suited to a rig aligned within a few degrees: the off-axis disparity (dy of
  // horizontal neighbours, dx of vertical ones) is what the small rotation between the views
  // makes, to first order a quadratic polynomial in the pixel position, whatever the depth. A
  // general fundamental matrix is not used: a dominant plane (a back wall) lets RANSAC settle on
  // a degenerate one and throw away exactly the off-plane matches that carry the epipoles.
  const int n = static_cast<int>(pa.size());
  const int axis = horizontal ? 1 : 0;
  const double s = 1.0 / 256.0;  // conditioning of the monomials
  auto row = [&](int k) {
    const double x = pa[k].x * s, y = pa[k].y * s;
    Eigen::Matrix<double, 6, 1> m;
    m << 1, x, y, x * x, x * y, y * y;
    return m;
  };
  auto off_axis = [&](int k) {
    return axis == 1 ? double(pb[k].y - pa[k].y) : double(pb[k].x - pa[k].x);
  };
  auto fit = [&](const std::vector<int>& idx) {
    Eigen::MatrixXd A(idx.size(), 6);
    Eigen::VectorXd b(idx.size());
    for (size_t i = 0; i < idx.size(); ++i) {
      A.row(i) = row(idx[i]).transpose();
      b(i) = off_axis(idx[i]);
    }
    return Eigen::Matrix<double, 6, 1>(A.colPivHouseholderQr().solve(b));
  };
  auto inliers_of = [&](const Eigen::Matrix<double, 6, 1>& c) {
    std::vector<int> in;
    for (int k = 0; k < n; ++k)
      if (std::abs(row(k).dot(c) - off_axis(k)) < o.inlier_px) in.push_back(k);
    return in;
  };
  // Seeded per pair, so the result does not depend on the thread count.
  std::mt19937 rng(static_cast<uint32_t>(a * 7919 + b));
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<int> best;
  for (int it = 0; it < 300; ++it) {
    std::vector<int> sample;
    while (sample.size() < 6) {
      const int k = pick(rng);
      if (std::find(sample.begin(), sample.end(), k) == sample.end()) sample.push_back(k);
    }
    std::vector<int> in = inliers_of(fit(sample));
    if (in.size() > best.size()) best = std::move(in);
  }
  if (best.size() < 8) return nm;
  best = inliers_of(fit(best));
  if (best.size() < 8) return nm;
  for (int k : best) {
    nm.pa.emplace_back(pa[k].x, pa[k].y);
    nm.pb.emplace_back(pb[k].x, pb[k].y);
  }
  return nm;
}

Vec2 Apply(const Mat3& H, const Vec2& p) {
  const Vec3 q = H * p.homogeneous();
  return q.hnormalized();
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2 == 1) return v[mid];
  const double hi = v[mid];
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + mid));
}

// Least-squares common point of the lines through each match (pa, pb) of the pairs with the
// given orientation: the epipole of that motion (Section 9.2). Coordinates are centred on c and
// scaled by s for conditioning; the result is returned in pixels (homogeneous, unit norm).
Vec3 EstimateEpipole(const std::vector<NeighbourMatches>& matches, bool horizontal, const Vec2& c,
                     double s) {
  Mat3 A = Mat3::Zero();
  for (const auto& m : matches) {
    if (m.horizontal != horizontal) continue;
    for (size_t k = 0; k < m.pa.size(); ++k) {
      if ((m.pb[k] - m.pa[k]).norm() < 1.0) continue;  // direction undetermined
      const Vec3 a(((m.pa[k] - c) / s).x(), ((m.pa[k] - c) / s).y(), 1.0);
      const Vec3 b(((m.pb[k] - c) / s).x(), ((m.pb[k] - c) / s).y(), 1.0);
      // Unnormalised, so a match weighs with its displacement squared: the direction of a short
      // displacement is mostly localisation noise.
      const Vec3 l = a.cross(b);
      A += l * l.transpose();
    }
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(A);
  const Vec3 e_norm = eig.eigenvectors().col(0);
  // Back to pixels: x_pixel = s x_norm + c.
  Mat3 T = Mat3::Identity();
  T(0, 0) = T(1, 1) = s;
  T(0, 2) = c.x();
  T(1, 2) = c.y();
  return (T * e_norm).normalized();
}

// The off-axis rectified coordinate of one match end: y (horizontal pairs) or x (vertical
// pairs) relative to the principal point, f * v_axis / v_z with v = R (p - c, f). Also its
// derivatives by a left rotation perturbation of R and by f.
struct Projected {
  double g = 0;
  Eigen::RowVector3d d_rot;
  double d_f = 0;
};
Projected OffAxis(const Mat3& R, const Vec2& p, const Vec2& c, double f, int axis) {
  const Vec3 a(p.x() - c.x(), p.y() - c.y(), f);
  const Vec3 v = R * a;
  Projected out;
  out.g = f * v(axis) / v.z();
  Eigen::RowVector3d dg_dv = Eigen::RowVector3d::Zero();
  dg_dv(axis) = f / v.z();
  dg_dv(2) = -f * v(axis) / (v.z() * v.z());
  // d(exp([w]) v)/dw at w = 0 is -[v]_x.
  Mat3 minus_skew;
  minus_skew << 0, v.z(), -v.y(), -v.z(), 0, v.x(), v.y(), -v.x(), 0;
  out.d_rot = dg_dv * minus_skew;
  const Vec3 dv_df = R.col(2);
  out.d_f = v(axis) / v.z() + dg_dv.dot(dv_df);
  return out;
}

struct Solution {
  std::vector<Mat3> R;  // rect_from_camera per view
  double f = 0;
  double cost = 0;
  double f_sd = 0;  // standard deviation of f from the normal equations
};

double HuberCost(double r, double h) {
  const double a = std::abs(r);
  return a <= h ? 0.5 * r * r : h * (a - 0.5 * h);
}

// Levenberg-Marquardt on the robust (Huber) off-axis disparities: per-view (or one common)
// rotation and, optionally, the focal length.
Solution Refine(const std::vector<NeighbourMatches>& matches, int num_views, Solution s,
                const Vec2& c, const RectifyOptions& o, Progress* progress) {
  const int nrot = o.per_view ? num_views : 1;
  const bool with_f = o.estimate_focal && !o.focal_px;
  const int n = 3 * nrot + (with_f ? 1 : 0);
  auto block = [&](int view) { return o.per_view ? 3 * view : 0; };
  auto evaluate = [&](const Solution& sol, Eigen::MatrixXd* H, Eigen::VectorXd* g) {
    if (H) {
      H->setZero(n, n);
      g->setZero(n);
    }
    double cost = 0;
    for (const auto& m : matches) {
      const int axis = m.horizontal ? 1 : 0;
      const Mat3& Ra = sol.R[m.a];
      const Mat3& Rb = sol.R[m.b];
      for (size_t k = 0; k < m.pa.size(); ++k) {
        const Projected pa = OffAxis(Ra, m.pa[k], c, sol.f, axis);
        const Projected pb = OffAxis(Rb, m.pb[k], c, sol.f, axis);
        const double r = pb.g - pa.g;
        cost += HuberCost(r, o.huber_px);
        if (!H) continue;
        const double w = std::abs(r) <= o.huber_px ? 1.0 : o.huber_px / std::abs(r);
        // Sparse Jacobian row: -d_rot at a's block, +d_rot at b's block, d_f.
        int idx[7];
        double val[7];
        int nz = 0;
        for (int j = 0; j < 3; ++j) {
          idx[nz] = block(m.a) + j;
          val[nz++] = -pa.d_rot(j);
        }
        for (int j = 0; j < 3; ++j) {
          idx[nz] = block(m.b) + j;
          val[nz++] = pb.d_rot(j);
        }
        if (with_f) {
          idx[nz] = n - 1;
          val[nz++] = pb.d_f - pa.d_f;
        }
        for (int i = 0; i < nz; ++i) {
          (*g)(idx[i]) += w * val[i] * r;
          for (int j = 0; j < nz; ++j) (*H)(idx[i], idx[j]) += w * val[i] * val[j];
        }
      }
    }
    return cost;
  };
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  s.cost = evaluate(s, &H, &g);
  double lambda = 1e-4;
  for (int it = 0; it < o.iterations; ++it) {
    Eigen::MatrixXd A = H;
    // Marquardt scaling plus a floor: common pitch and yaw are only weakly seen (second order in
    // the field angle), so the floor keeps the step bounded where the data say little.
    const double floor = 1e-9 * H.diagonal().maxCoeff() + 1e-12;
    for (int i = 0; i < n; ++i) A(i, i) += lambda * H(i, i) + floor;
    const Eigen::VectorXd step = -A.ldlt().solve(g);
    Solution trial = s;
    for (int v = 0; v < num_views; ++v) {
      const Vec3 w = step.segment<3>(block(v));
      trial.R[v] = RotationFromVector(w) * s.R[v];
    }
    if (with_f) trial.f = s.f + step(n - 1);
    if (progress) progress->Advance();
    if (!(trial.f > 0)) {
      lambda *= 10;
      continue;
    }
    Eigen::MatrixXd Ht;
    Eigen::VectorXd gt;
    const double cost = evaluate(trial, &Ht, &gt);
    if (cost < s.cost) {
      const double gain = (s.cost - cost) / std::max(s.cost, 1e-30);
      s = trial;
      s.cost = cost;
      H = std::move(Ht);
      g = std::move(gt);
      lambda = std::max(lambda * 0.3, 1e-9);
      if (gain < 1e-10 && step.norm() < 1e-10) break;
    } else {
      lambda *= 10;
      if (lambda > 1e8) break;
    }
  }
  if (with_f) {
    // Covariance of f: sigma^2 (H^-1)_ff, sigma^2 from the residual cost.
    int count = 0;
    for (const auto& m : matches) count += static_cast<int>(m.pa.size());
    const double sigma2 = 2.0 * s.cost / std::max(1, count - n);
    Eigen::MatrixXd A = H;
    for (int i = 0; i < n; ++i) A(i, i) += 1e-12 * H.diagonal().maxCoeff() + 1e-15;
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, n - 1);
    const double var = A.ldlt().solve(e)(n - 1) * sigma2;
    s.f_sd = var > 0 ? std::sqrt(var) : 0;
  }
  if (progress) progress->Advance(o.iterations - progress->done());
  return s;
}

// Robust scale of the off-axis residuals of a solution: 1.4826 * median |r|.
double RobustSigma(const std::vector<NeighbourMatches>& matches, const Solution& s, const Vec2& c) {
  std::vector<double> a;
  for (const auto& m : matches) {
    const int axis = m.horizontal ? 1 : 0;
    for (size_t k = 0; k < m.pa.size(); ++k)
      a.push_back(std::abs(OffAxis(s.R[m.b], m.pb[k], c, s.f, axis).g -
                           OffAxis(s.R[m.a], m.pa[k], c, s.f, axis).g));
  }
  return 1.4826 * Median(a);
}

// Refine, then refine again twice with the Huber threshold at 1.345 robust sigmas of the
// residuals: feature positions have heavy tails (a few tenths of a pixel RMS around a median of
// a few hundredths), and a loose threshold lets the tail pull the weakly seen common rotation.
Solution RefineRobust(const std::vector<NeighbourMatches>& matches, int num_views, Solution s,
                      const Vec2& c, RectifyOptions o, Progress* progress) {
  s = Refine(matches, num_views, s, c, o, progress);
  for (int round = 0; round < 2; ++round) {
    o.huber_px = std::max(0.02, 1.345 * RobustSigma(matches, s, c));
    s = Refine(matches, num_views, s, c, o, nullptr);
  }
  return s;
}

}  // namespace

std::vector<NeighbourMatches> MatchNeighbours(const std::vector<Image>& views, GridShape grid,
                                              const MatchOptions& options) {
  if (grid.rows < 1 || grid.cols < 1 || static_cast<size_t>(grid.rows) * grid.cols != views.size())
    ThrowInvalidArgument("MatchNeighbours: {} views for a {}x{} grid", views.size(), grid.rows,
                         grid.cols);
  std::vector<ViewFeatures> features(views.size());
  {
    std::optional<Progress> progress;
    if (options.show_progress)
      progress.emplace("finding features", static_cast<int64_t>(views.size()));
    ParallelFor(0, static_cast<int64_t>(views.size()), [&](int64_t i) {
      const cv::Ptr<cv::SIFT> sift = cv::SIFT::create(options.max_features, 3, options.contrast);
      sift->detectAndCompute(capture_internal::GreyU8(views[i]), cv::noArray(),
                             features[i].keypoints, features[i].descriptors);
      if (progress) progress->Advance();
    });
  }
  struct PairRef {
    int a, b;
    bool horizontal;
  };
  std::vector<PairRef> pairs;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      const int i = r * grid.cols + c;
      if (c + 1 < grid.cols) pairs.push_back({i, i + 1, true});
      if (r + 1 < grid.rows) pairs.push_back({i, i + grid.cols, false});
    }
  const double radius = options.search_px > 0
                            ? options.search_px
                            : 0.15 * std::max(views[0].width(), views[0].height());
  std::vector<NeighbourMatches> out(pairs.size());
  std::optional<Progress> progress;
  if (options.show_progress)
    progress.emplace("matching neighbours", static_cast<int64_t>(pairs.size()));
  ParallelFor(0, static_cast<int64_t>(pairs.size()), [&](int64_t k) {
    const PairRef& p = pairs[k];
    out[k] = MatchPair(features[p.a], features[p.b], p.a, p.b, p.horizontal, radius, options);
    if (progress) progress->Advance();
  });
  return out;
}

void MeasureResiduals(const std::vector<NeighbourMatches>& matches,
                      const std::vector<Mat3>& homographies, ResidualStats* horizontal,
                      ResidualStats* vertical) {
  for (int pass = 0; pass < 2; ++pass) {
    const bool want_h = pass == 0;
    ResidualStats* out = want_h ? horizontal : vertical;
    if (!out) continue;
    *out = {};
    std::vector<double> all_abs, pair_abs;
    double sq = 0;
    for (const auto& m : matches) {
      if (m.horizontal != want_h || m.pa.empty()) continue;
      const Mat3 Ha = homographies.empty() ? Mat3::Identity() : homographies[m.a];
      const Mat3 Hb = homographies.empty() ? Mat3::Identity() : homographies[m.b];
      const int axis = want_h ? 1 : 0;
      std::vector<double> d;
      for (size_t k = 0; k < m.pa.size(); ++k) {
        const double r = Apply(Hb, m.pb[k])(axis) - Apply(Ha, m.pa[k])(axis);
        d.push_back(r);
        all_abs.push_back(std::abs(r));
        sq += r * r;
      }
      pair_abs.push_back(std::abs(Median(d)));
    }
    out->pairs = static_cast<int>(pair_abs.size());
    out->matches = static_cast<int>(all_abs.size());
    if (all_abs.empty()) continue;
    out->rms_px = std::sqrt(sq / all_abs.size());
    out->median_abs_px = Median(all_abs);
    double s = 0;
    for (double v : pair_abs) s += v;
    out->mean_pair_abs_px = s / pair_abs.size();
    out->max_pair_abs_px = *std::max_element(pair_abs.begin(), pair_abs.end());
  }
}

Mat3 Rectification::K() const {
  Mat3 k = Mat3::Identity();
  k(0, 0) = k(1, 1) = focal_px;
  k(0, 2) = principal.x();
  k(1, 2) = principal.y();
  return k;
}

Mat3 Rectification::rectified_from_pixel(int i) const {
  const Mat3 k = K();
  return k * rect_from_camera.at(i) * k.inverse();
}

Projection Rectification::projection(int i) const {
  const int row = i / grid.cols, col = i % grid.cols;
  const Vec3 centre(col_sign * (col - 0.5 * (grid.cols - 1)),
                    row_sign * (row - 0.5 * (grid.rows - 1)), 0.0);
  const Mat3 R = rect_from_camera.at(i).transpose();
  return Projection::FromKRt(K(), R, -R * centre);
}

Rectification EstimateRectification(const std::vector<NeighbourMatches>& matches, GridShape grid,
                                    int width, int height, const RectifyOptions& o) {
  const int num_views = grid.rows * grid.cols;
  if (num_views < 2) ThrowInvalidArgument("EstimateRectification: need at least two views");
  if (o.focal_px && !(*o.focal_px > 0))
    ThrowInvalidArgument("EstimateRectification: focal length must be positive");
  for (const auto& m : matches)
    if (m.a < 0 || m.b < 0 || m.a >= num_views || m.b >= num_views)
      ThrowInvalidArgument("EstimateRectification: match between views {} and {} of {}", m.a, m.b,
                           num_views);
  int usable_h = 0, usable_v = 0;
  for (const auto& m : matches)
    if (m.pa.size() >= 8) ++(m.horizontal ? usable_h : usable_v);
  if (grid.cols > 1 && usable_h == 0)
    ThrowInputError("rectify: no pair of horizontal neighbours has 8 feature matches");
  if (grid.rows > 1 && usable_v == 0)
    ThrowInputError("rectify: no pair of vertical neighbours has 8 feature matches");

  Rectification r;
  r.grid = grid;
  r.width = width;
  r.height = height;
  r.principal = Vec2(0.5 * (width - 1), 0.5 * (height - 1));  // Section 9.2: the image centre
  const double scale = std::max(width, height);

  // The thesis' two-axis method: one epipole per motion, from all pairs at once.
  r.epipole_h = EstimateEpipole(matches, true, r.principal, scale);
  r.epipole_v = EstimateEpipole(matches, false, r.principal, scale);
  const Vec3 eh(r.epipole_h.x() - r.principal.x() * r.epipole_h.z(),
                r.epipole_h.y() - r.principal.y() * r.epipole_h.z(), r.epipole_h.z());
  const Vec3 ev(r.epipole_v.x() - r.principal.x() * r.epipole_v.z(),
                r.epipole_v.y() - r.principal.y() * r.epipole_v.z(), r.epipole_v.z());
  // Perpendicular platform axes: (K^-1 e_h) . (K^-1 e_v) = 0 fixes f when the epipoles are
  // finite enough.
  double f = scale;
  r.focal_source = "default (max(W, H))";
  if (o.focal_px) {
    f = *o.focal_px;
    r.focal_source = "given";
  } else if (grid.rows > 1 && grid.cols > 1) {
    const double f2 = -(eh.x() * ev.x() + eh.y() * ev.y()) / (eh.z() * ev.z());
    if (std::isfinite(f2) && f2 > 0 && std::sqrt(f2) > 0.25 * scale && std::sqrt(f2) < 4 * scale) {
      f = std::sqrt(f2);
      r.focal_source = "epipoles";
    }
  }
  // The rotation sending both epipoles to infinity: x along the horizontal motion, y along the
  // vertical motion made orthogonal, z = x cross y (signs keep the frame near the camera's).
  Vec3 x_axis(eh.x() / f, eh.y() / f, eh.z());
  Vec3 y_axis(ev.x() / f, ev.y() / f, ev.z());
  if (grid.cols == 1) x_axis = Vec3::UnitX();
  if (grid.rows == 1) y_axis = Vec3::UnitY();
  x_axis.normalize();
  if (x_axis.x() < 0) x_axis = -x_axis;
  if (y_axis.y() < 0) y_axis = -y_axis;
  y_axis = (y_axis - y_axis.dot(x_axis) * x_axis).normalized();
  Mat3 camera_from_rect;
  camera_from_rect << x_axis, y_axis, x_axis.cross(y_axis);
  Solution s;
  s.R.assign(num_views, camera_from_rect.transpose());
  s.f = f;
  {
    // Views that each tilt on their own have no common epipole; start from no rotation when the
    // epipole rotation fits worse (or turns more than the few degrees Section 9.2 assumes).
    RectifyOptions probe = o;
    probe.iterations = 0;
    probe.estimate_focal = false;
    Solution identity = s;
    identity.R.assign(num_views, Mat3::Identity());
    const double c_epi = Refine(matches, num_views, s, r.principal, probe, nullptr).cost;
    const double c_id = Refine(matches, num_views, identity, r.principal, probe, nullptr).cost;
    const double angle = RotationVector(camera_from_rect).norm();
    DRLF_LOG_DEBUG("rectify: epipole rotation {:.3f} deg, cost {:.4g} (no rotation: {:.4g})",
                   angle * 180 / M_PI, c_epi, c_id);
    if (!(c_epi < c_id) || angle > 15 * M_PI / 180) s = identity;
  }

  RectifyOptions ro = o;
  std::optional<Progress> progress;
  if (o.show_progress) progress.emplace("rectifying", ro.iterations);
  Progress* bar = progress ? &*progress : nullptr;
  if (!o.focal_px && o.estimate_focal) {
    Solution with_f = RefineRobust(matches, num_views, s, r.principal, ro, bar);
    // Keep the estimate only where the matches determine it: small rotations see f in second
    // order only.
    if (with_f.f_sd < 0.05 * with_f.f && with_f.f > 0.2 * scale && with_f.f < 5 * scale) {
      s = with_f;
      r.focal_source = fmt::format("estimated (+-{:.1f} px)", with_f.f_sd);
    } else {
      DRLF_LOG_WARN(
          "rectify: the matches do not determine the focal length ({:.0f} +- {:.0f} px); "
          "using {:.0f} px ({}); give the focal length in pixels if it is known",
          with_f.f, with_f.f_sd, f, r.focal_source);
      ro.estimate_focal = false;
      ro.focal_px = f;
      s = RefineRobust(matches, num_views, s, r.principal, ro, nullptr);
    }
  } else {
    ro.estimate_focal = false;
    ro.focal_px = f;
    s = RefineRobust(matches, num_views, s, r.principal, ro, bar);
  }
  progress.reset();
  r.focal_px = s.f;
  r.rect_from_camera = s.R;

  // Which way the camera moves: scene points move against it.
  std::vector<double> dx, dy;
  for (const auto& m : matches)
    for (size_t k = 0; k < m.pa.size(); ++k) {
      const Vec2 d =
          Apply(r.rectified_from_pixel(m.b), m.pb[k]) - Apply(r.rectified_from_pixel(m.a), m.pa[k]);
      (m.horizontal ? dx : dy).push_back(m.horizontal ? d.x() : d.y());
    }
  r.col_sign = Median(dx) > 0 ? -1 : 1;
  r.row_sign = Median(dy) > 0 ? -1 : 1;
  std::vector<double> along;
  for (double v : dx) along.push_back(std::abs(v));
  for (double v : dy) along.push_back(std::abs(v));
  if (!along.empty()) {
    const size_t k = std::min(along.size() - 1, along.size() * 95 / 100);
    std::nth_element(along.begin(), along.begin() + k, along.end());
    r.max_disparity_px = along[k];
  }

  MeasureResiduals(matches, {}, &r.horizontal_before, &r.vertical_before);
  std::vector<Mat3> H(num_views);
  for (int i = 0; i < num_views; ++i) H[i] = r.rectified_from_pixel(i);
  MeasureResiduals(matches, H, &r.horizontal_after, &r.vertical_after);
  return r;
}

Rectification RectifyGrid(const std::vector<Image>& views, GridShape grid,
                          const RectifyOptions& options, const MatchOptions& match) {
  if (views.empty()) ThrowInvalidArgument("RectifyGrid: no views");
  const auto matches = MatchNeighbours(views, grid, match);
  return EstimateRectification(matches, grid, views[0].width(), views[0].height(), options);
}

LightField RectifiedLightField(std::vector<Image> views, const Rectification& r) {
  if (views.size() != r.rect_from_camera.size())
    ThrowInvalidArgument("RectifiedLightField: {} views for {} rotations", views.size(),
                         r.rect_from_camera.size());
  std::vector<DataCamera> cameras(views.size());
  for (size_t i = 0; i < views.size(); ++i) {
    DataCamera& c = cameras[i];
    c.image = std::move(views[i]);
    c.grid = GridIndex{static_cast<int>(i) / r.grid.cols, static_cast<int>(i) % r.grid.cols};
    c.projection = r.projection(static_cast<int>(i));
    c.name = fmt::format("rectified {:02d}_{:02d}", c.grid->row, c.grid->col);
  }
  LightField lf(std::move(cameras), r.grid);
  lf.set_calibrated(true);
  lf.set_source_format("rectified");
  return lf;
}

Image WarpToRectified(const Image& view, const Rectification& r, int i) {
  const Image src = view.ToLinearFloat();
  const int type = CV_32FC(src.channels());
  const cv::Mat in(src.height(), src.width(), type, const_cast<void*>(src.raw()));
  const Mat3 H = r.rectified_from_pixel(i);
  cv::Mat h(3, 3, CV_64F);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) h.at<double>(a, b) = H(a, b);
  Image out(src.width(), src.height(), src.channels());
  cv::Mat dst(out.height(), out.width(), type, out.raw());
  cv::warpPerspective(in, dst, h, dst.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

namespace {

// Sharpness of a refocus: the central-difference gradient energy over the inner 80% of the image
// (the border, where apertures thin out, left out).
double RefocusSharpness(const Image& image) {
  const int w = image.width(), h = image.height();
  if (w < 3 || h < 3) ThrowInvalidArgument("GradientEnergy: image smaller than 3x3");
  // Pixels x0..x1, y0..y1 are measured: the interior of the region one pixel wider around them.
  const int x0 = std::max(1, w / 10), x1 = std::min(w - 2, w - 1 - w / 10);
  const int y0 = std::max(1, h / 10), y1 = std::min(h - 2, h - 1 - h / 10);
  return GradientEnergy(image, PixelRegion{x0 - 1, y0 - 1, x1 - x0 + 3, y1 - y0 + 3}, nullptr,
                        GradientStencil::kCentralDifference);
}

}  // namespace

FocusSweep SweepRefocus(const LightField& lf, double max_disparity, double aperture,
                        int coarse_steps, bool show_progress) {
  if (!(max_disparity > 0) || !(aperture > 0) || coarse_steps < 2)
    ThrowInvalidArgument("SweepRefocus: need positive disparity range, aperture and steps");
  const DesiredCamera camera = DesiredCamera::Default(lf);
  RenderSettings settings;
  settings.aperture = Aperture(ApertureShape::kDisc, aperture);
  constexpr int kFine = 10;
  std::optional<Progress> progress;
  if (show_progress) progress.emplace("focus sweep", coarse_steps + kFine);
  FocusSweep out;
  auto render = [&](double d) {
    settings.focal = FocalPlane::AtDisparity(lf, d);
    RenderOutput r = RenderRayTraced(lf, camera, settings);
    const double e = RefocusSharpness(r.color);
    out.disparities.push_back(d);
    out.energies.push_back(e);
    if (out.disparities.size() == 1 || e > out.best_energy) {
      out.best_energy = e;
      out.best_disparity = d;
      out.best = std::move(r.color);
    }
    if (progress) progress->Advance();
  };
  const double step = 2 * max_disparity / (coarse_steps - 1);
  for (int i = 0; i < coarse_steps; ++i) render(-max_disparity + i * step);
  const double centre = out.best_disparity;
  for (int i = 0; i < kFine; ++i) {
    const double d = centre - step + (i + 0.5) * 2 * step / kFine;
    render(d);
  }
  return out;
}

}  // namespace drlf
