#pragma once
// The range of disparities a light field's scene covers, estimated from the data when the data set
// does not state it: sparse matches of textured points of the centre view in the outermost views
// of its row and column.

#include <optional>

#include "drlf/lightfield/lightfield.h"

namespace drlf {

struct DisparityRangeEstimate {
  // Disparities (HCI sign, pixels per unit camera spacing) of the matched points: the 2nd and
  // 98th percentiles, near first (the larger disparity when nearer planes have larger ones).
  double near_disparity = 0, far_disparity = 0;
  int points = 0;      // textured points whose matches in the outer views agree
  int candidates = 0;  // textured points tried
};

// Estimates the disparity range of the scene seen by camera `reference` (-1: the centre camera):
// about one textured point (largest least eigenvalue of the 7x7 structure tensor of luminance) per
// cell of a regular grid (at least 2% of the 90th percentile of the cells' best) is matched along
// its epipolar line (the points at each candidate disparity, exactly projected) in the cameras with
// the smallest and largest s and t, by zero-mean normalised cross-correlation of 9x9 patches at
// half-pixel steps of motion (up to a quarter of the image size) refined by a parabola. A point
// counts when its best correlation is at least 0.8, at least 0.05 above any other peak, and at
// least two of the outer views agree. Returns nullopt when fewer than 8 points count, or the light
// field has fewer than 2 cameras or views under 24 pixels. Parallel over points; the result does
// not depend on the thread count.
std::optional<DisparityRangeEstimate> EstimateDisparityRange(const LightField& lf,
                                                             int reference = -1);

}  // namespace drlf
