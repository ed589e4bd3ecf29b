// The (New) Stanford Light Field Archive: rectified views named out_RR_CC_<y>_<x>[_].{png,jpg}
// (FORMATS.md). Cameras are shift-only (identity rotation, shared intrinsics), placed at the
// gantry positions carried by the names.

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "drlf/lightfield/loaders.h"
#include "drlf/lightfield/loaders_internal.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"

namespace drlf {
namespace fs = std::filesystem;
namespace {

struct StanfordView {
  fs::path path;
  internal::StanfordName name;
};

// Least-squares slope of v against u; 0 when u does not vary.
double Slope(const std::vector<double>& u, const std::vector<double>& v) {
  const double n = static_cast<double>(u.size());
  double mu = 0, mv = 0;
  for (size_t i = 0; i < u.size(); ++i) {
    mu += u[i];
    mv += v[i];
  }
  mu /= n;
  mv /= n;
  double suv = 0, suu = 0;
  for (size_t i = 0; i < u.size(); ++i) {
    suv += (u[i] - mu) * (v[i] - mv);
    suu += (u[i] - mu) * (u[i] - mu);
  }
  return suu > 0 ? suv / suu : 0.0;
}

// Some sets were captured in lawnmower order, so on every other row the column index runs against
// the gantry's x (FORMATS.md: humvee-tree). Reverse the indices of rows whose x runs the other way
// from most rows, so the grid index follows the position.
void UnreverseLawnmowerRows(std::vector<StanfordView>& views, int rows, int cols,
                            const fs::path& folder) {
  if (rows < 2 || cols < 3) return;
  std::vector<double> slopes(rows, 0.0);
  for (int r = 0; r < rows; ++r) {
    std::vector<double> c, x;
    for (const auto& v : views)
      if (v.name.row == r) {
        c.push_back(v.name.col);
        x.push_back(v.name.x);
      }
    slopes[r] = Slope(c, x);
  }
  int positive = 0, negative = 0;
  for (double s : slopes) {
    if (s > 0) ++positive;
    if (s < 0) ++negative;
  }
  const double majority = positive >= negative ? 1.0 : -1.0;
  std::vector<double> magnitudes;
  for (double s : slopes) magnitudes.push_back(std::abs(s));
  std::nth_element(magnitudes.begin(), magnitudes.begin() + rows / 2, magnitudes.end());
  const double typical = magnitudes[rows / 2];
  if (!(typical > 0)) return;
  int flipped = 0;
  for (int r = 0; r < rows; ++r) {
    // Only a clear reversal (a slope of the typical size, opposite sign), never jitter.
    if (slopes[r] * majority < -0.5 * typical) {
      for (auto& v : views)
        if (v.name.row == r) v.name.col = cols - 1 - v.name.col;
      ++flipped;
    }
  }
  if (flipped > 0)
    DRLF_LOG_INFO(
        "{}: {} rows run against the gantry's x (lawnmower order); reversed their columns",
        folder.string(), flipped);
}

}  // namespace

LightField LoadStanford(const fs::path& folder, const LoadOptions& options) {
  internal::RequireFolder(folder, "Stanford light field");
  std::vector<StanfordView> views;
  std::vector<fs::path> others;
  for (const auto& path : internal::ListImageFiles(folder)) {
    StanfordView v{path, {}};
    if (internal::ParseStanfordName(path, &v.name))
      views.push_back(v);
    else
      others.push_back(path);
  }
  if (views.empty())
    ThrowInputError("{}: no Stanford views (out_RR_CC_<y>_<x>.png) found", folder.string());
  if (!others.empty())
    DRLF_LOG_WARN("{}: ignoring {} image(s) not named out_RR_CC_<y>_<x>, e.g. {}", folder.string(),
                  others.size(), others[0].filename().string());

  // Regular subsets (every k-th row or column, a crop) load as the smaller grid; the cells of it
  // that no name gives are absent cameras.
  const internal::GridPlacement placement = internal::PlaceViewsOnGrid(views, folder);
  const int rows = placement.grid.rows, cols = placement.grid.cols;
  const GridShape grid = placement.grid;

  UnreverseLawnmowerRows(views, rows, cols, folder);
  std::sort(views.begin(), views.end(), [](const StanfordView& a, const StanfordView& b) {
    return std::pair(a.name.row, a.name.col) < std::pair(b.name.row, b.name.col);
  });

  // Gantry positions are known only up to scale and translation (FORMATS.md). Fit
  // (x, y) = O + col S + row T, then centre them on the grid's middle, scale one step of the
  // names' grid to one unit (a set of every k-th view then has cameras k units apart, as in the
  // full set), and orient them so X grows with the column and Y with the row (image rows grow
  // downwards). One scale for both axes, because the gantry units are the same in x and y.
  const size_t n = views.size();
  Eigen::MatrixXd A(n, 3), B(n, 2);
  Vec2 mean = Vec2::Zero();
  for (size_t i = 0; i < n; ++i) {
    A.row(i) << 1.0, views[i].name.col, views[i].name.row;
    B.row(i) << views[i].name.x, views[i].name.y;
    mean += Vec2(views[i].name.x, views[i].name.y);
  }
  mean /= static_cast<double>(n);
  double step_x = 0, step_y = 0, scale = 0;
  if (n >= 2) {
    const Eigen::MatrixXd X = A.colPivHouseholderQr().solve(B);
    step_x = cols > 1 ? X(1, 0) : 0.0;
    step_y = rows > 1 ? X(2, 1) : 0.0;
    scale = (std::abs(step_x) / placement.col_step + std::abs(step_y) / placement.row_step) /
            ((cols > 1) + (rows > 1));
    // The middle of the grid, not the mean of the cameras, which absent ones would bias.
    if ((cols > 1) + (rows > 1) == 2)
      mean = Vec2(X(0, 0) + 0.5 * (cols - 1) * X(1, 0) + 0.5 * (rows - 1) * X(2, 0),
                  X(0, 1) + 0.5 * (cols - 1) * X(1, 1) + 0.5 * (rows - 1) * X(2, 1));
  }
  const double magnitude = std::max({1.0, std::abs(mean.x()), std::abs(mean.y())});
  const bool use_names = scale > 1e-9 * magnitude;
  if (n >= 2 && !use_names)
    DRLF_LOG_WARN("{}: camera positions in the names do not vary; placing cameras on the grid",
                  folder.string());
  const double sign_x = step_x < 0 ? -1.0 : 1.0;
  const double sign_y = step_y < 0 ? -1.0 : 1.0;

  std::vector<fs::path> paths;
  for (const auto& v : views) paths.push_back(v.path);
  std::vector<Image> images = internal::DecodeViews(paths, options);
  const int width = images[0].width(), height = images[0].height();
  const Mat3 K = internal::ShiftOnlyIntrinsics(width, height);

  std::vector<DataCamera> cameras(n);
  for (size_t i = 0; i < n; ++i) {
    const auto& name = views[i].name;
    const Vec3 centre = use_names ? Vec3(sign_x * (name.x - mean.x()) / scale,
                                         sign_y * (name.y - mean.y()) / scale, 0)
                                  : Vec3(placement.col_step * (name.col - 0.5 * (cols - 1)),
                                         placement.row_step * (name.row - 0.5 * (rows - 1)), 0);
    cameras[i] = internal::GridCamera(std::move(images[i]), {name.row, name.col}, K, centre,
                                      views[i].path.string());
  }
  LightField lf(std::move(cameras), grid);
  lf.set_calibrated(false);
  lf.set_source_format("stanford");
  LightFieldProvenance& p = lf.provenance;
  p.grid = {Origin::kFileNames, "out_RR_CC: " + internal::DescribePlacement(placement)};
  p.positions =
      use_names ? Provenance{Origin::kFileNames,
                             "gantry (y, x) in the names, up to scale: one unit is one step of "
                             "the names' grid"}
                : Provenance{Origin::kGuessed, "on the grid (the names' positions do not vary)"};
  p.intrinsics = {Origin::kGuessed, fmt::format("shift-only, f = max(width, height) = {} px",
                                                std::max(width, height))};
  p.notes.push_back("rectified views; the gantry positions carry no metric scale");
  return lf;
}

}  // namespace drlf
