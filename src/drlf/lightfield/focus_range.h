#pragma once
// The range of focus worth offering for a light field (thesis Section 4.2: focal planes parallel
// to the camera surface, uniform in disparity and so in inverse depth), and where it came from.

#include <optional>
#include <string>
#include <utility>

#include "drlf/lightfield/lightfield.h"

namespace drlf {

struct FocusRange {
  // Disparities at the near and far end, pixels per unit camera spacing (HCI sign).
  double near_disparity = 0, far_disparity = 0;
  // Depths from the camera surface when the light field knows its scene's depth range (never for
  // a set without calibration: DisparityModel::depth_known).
  std::optional<std::pair<double, double>> depths;
  std::string source;       // "data set", "estimated" (EstimateDisparityRange) or "image size"
  std::string explanation;  // one sentence saying how the range was chosen
  double MiddleDisparity() const { return 0.5 * (near_disparity + far_disparity); }
};

// The scene's depth range when the light field knows it (lf.depth_range); otherwise +-width/(8
// span) px of disparity, span the extent of the camera surface in camera spacings: the disparity
// at which a point moves by 1/8 of the image width between the outermost views.
FocusRange SuggestFocusRange(const LightField& lf);

}  // namespace drlf
