#pragma once
// Two-axis rectification of a grid capture (thesis Section 9.2). A camera on an X-Y platform,
// aligned to within a few degrees, moves along two translation axes. Feature matches between
// horizontal neighbours give the epipole of the horizontal motion, those between vertical
// neighbours the epipole of the vertical motion; a rotation sends both to infinity (rows of
// horizontal neighbours then line up, and columns of vertical ones). drlf first finds the
// common rotation from the two epipoles, as the thesis does, then refines one rotation per view
// (and the focal length) by Gauss-Newton on the residual off-axis disparities, so a rig whose
// views each tilt on their own is rectified too. The principal point is the image centre and the
// camera spacing is the unit of length (the light field is defined up to scale).

#include <optional>
#include <string>
#include <vector>

#include "drlf/image/image.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/math/rotation.h"  // RotationVector, RotationFromVector: once declared here

namespace drlf {

// Matched features between two neighbouring views a and b (indices into the row-major views).
struct NeighbourMatches {
  int a = 0, b = 0;
  bool horizontal = true;    // b is a's right neighbour (else the one below)
  std::vector<Vec2> pa, pb;  // pixel positions, pa[k] in a matches pb[k] in b
};

struct MatchOptions {
  int max_features = 3000;  // SIFT keypoints per view
  double contrast =
      0.01;  // SIFT contrast threshold (OpenCV default 0.04 finds few on smooth textures)
  double search_px = 0;    // largest displacement between neighbours (0: 15% of the size)
  double ratio = 0.75;     // Lowe's ratio test
  double inlier_px = 2.0;  // off-axis distance of inliers from the pair's rotation model
  bool show_progress = true;
};

// Detects SIFT features (OpenCV features2d) in every view and matches each view with its right
// and lower neighbours within search_px: ratio test, mutual best match, then RANSAC on the off-axis
// disparity a small rotation between the two views makes (a quadratic polynomial of the pixel
// position). views are row-major over grid; throws std::invalid_argument when the counts disagree.
std::vector<NeighbourMatches> MatchNeighbours(const std::vector<Image>& views, GridShape grid,
                                              const MatchOptions& options = {});

// Off-axis disparity of matches after rectification: for horizontal neighbours the vertical
// disparity y_b - y_a, for vertical neighbours the horizontal one x_b - x_a.
struct ResidualStats {
  int pairs = 0;
  int matches = 0;
  double rms_px = 0;            // over all matches
  double median_abs_px = 0;     // median of |d| over all matches
  double mean_pair_abs_px = 0;  // mean over pairs of |median of d in the pair|: the systematic part
  double max_pair_abs_px = 0;   // largest such pair value
};

struct RectifyOptions {
  std::optional<double> focal_px;  // known focal length in pixels; estimated otherwise
  bool per_view = true;            // refine one rotation per view (else one common rotation)
  bool estimate_focal = true;      // refine the focal length with the rotations
  int iterations = 30;             // Gauss-Newton iterations at most
  double huber_px = 1.0;           // robust loss threshold on the residual disparity
  bool show_progress = true;
};

struct Rectification {
  GridShape grid;
  int width = 0, height = 0;
  double focal_px = 0;            // the focal length used (given, estimated, or the default)
  std::string focal_source;       // "given", "estimated", "epipoles", "default (max(W, H))"
  Vec2 principal = Vec2::Zero();  // ((W-1)/2, (H-1)/2)
  // Epipoles (homogeneous, unit norm) of the horizontal and vertical motion in the unrectified
  // views, from all matches as one common motion (the thesis' two-axis method).
  Vec3 epipole_h = Vec3::UnitX(), epipole_v = Vec3::UnitY();
  // Per view, row-major: the rotation from the camera's frame to the rectified frame, whose x
  // axis is the horizontal motion and y axis the vertical motion (x right, y down, z forward).
  std::vector<Mat3> rect_from_camera;
  // +1 when increasing column moves the camera along +x of the rectified frame, -1 otherwise;
  // the same for rows and y.
  int col_sign = 1, row_sign = 1;
  double max_disparity_px = 0;  // 95th percentile of |along-axis disparity| after rectification
  ResidualStats horizontal_before, horizontal_after;  // vertical disparity, horizontal pairs
  ResidualStats vertical_before, vertical_after;      // horizontal disparity, vertical pairs

  Mat3 K() const;
  // Homography from view i's pixels to its rectified pixels: K rect_from_camera[i] K^-1.
  Mat3 rectified_from_pixel(int i) const;
  // The camera of view i: centre (col_sign (col - c0), row_sign (row - r0), 0) in camera
  // spacings, P = K [R | -R c] with R = rect_from_camera[i]^T.
  Projection projection(int i) const;
};

// Off-axis disparities of the matches with each view mapped by its homography (identity when
// homographies is empty): the "before" and "after" report.
void MeasureResiduals(const std::vector<NeighbourMatches>& matches,
                      const std::vector<Mat3>& homographies, ResidualStats* horizontal,
                      ResidualStats* vertical);

// The rectification from neighbour matches. Throws InputError when there are too few matches
// (fewer than 8 in every horizontal or every vertical pair).
Rectification EstimateRectification(const std::vector<NeighbourMatches>& matches, GridShape grid,
                                    int width, int height, const RectifyOptions& options = {});

// Matches and estimates in one call (views row-major over grid).
Rectification RectifyGrid(const std::vector<Image>& views, GridShape grid,
                          const RectifyOptions& options = {}, const MatchOptions& match = {});

// A calibrated light field from the original views and the rectification: one P per camera,
// unit camera spacing (write it with WriteManifestFolder). The images are not resampled; the
// renderers use each view's P. views are moved in.
LightField RectifiedLightField(std::vector<Image> views, const Rectification& r);

// View i resampled into its rectified frame (bilinear, linear light; pixels seen by no source
// pixel are black): for looking at the result, or for tools that want shift-only views.
Image WarpToRectified(const Image& view, const Rectification& r, int i);

// A focus sweep of wide-aperture refocuses, as a check of how well a light field's cameras
// agree: rendered from DesiredCamera::Default with a disc aperture of the given diameter (camera
// spacings) on planes parallel to the camera surface at each disparity.
struct FocusSweep {
  // Per disparity: the refocus' GradientEnergy (image/metrics.h, central differences) over the
  // inner 80% of the image (the border, where apertures thin out, left out).
  std::vector<double> disparities, energies;
  double best_disparity = 0, best_energy = 0;
  Image best;  // the sharpest refocus (linear RGB)
};
// Sweeps disparities in [-max_disparity, max_disparity] (coarse steps, then finer ones around
// the sharpest). Throws std::invalid_argument for non-positive arguments.
FocusSweep SweepRefocus(const LightField& lf, double max_disparity, double aperture,
                        int coarse_steps = 21, bool show_progress = true);

}  // namespace drlf
