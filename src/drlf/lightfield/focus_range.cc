#include "drlf/lightfield/focus_range.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "drlf/lightfield/disparity_range.h"

namespace drlf {

FocusRange SuggestFocusRange(const LightField& lf) {
  FocusRange r;
  const DisparityModel& dm = lf.disparity_model();
  // A depth range counts only where depths mean something (DisparityModel::depth_known).
  if (dm.depth_known() && lf.depth_range && std::isfinite(lf.depth_range->first) &&
      lf.depth_range->first > 0) {
    r.depths = lf.depth_range;
    r.near_disparity = dm.DisparityFromDepth(lf.depth_range->first);
    r.far_disparity = dm.DisparityFromDepth(lf.depth_range->second);
    r.source = "data set";
    r.explanation =
        "the data set gives its scene's depth range; focusing between these depths (uniformly in "
        "disparity) sweeps through the scene";
    return r;
  }
  // No stated range: estimate one from sparse matches between the outermost views.
  if (const auto e = EstimateDisparityRange(lf)) {
    r.near_disparity = e->near_disparity;
    r.far_disparity = e->far_disparity;
    r.source = "estimated";
    r.explanation = fmt::format(
        "the data set states no depth range; this is the 2nd to 98th percentile of the "
        "disparities of {} of {} textured points of the centre view matched in the outermost "
        "views of its row and column",
        e->points, e->candidates);
    return r;
  }
  // No scene knowledge: a point at disparity d moves d * span pixels between the outermost views
  // in s; +-width/8 of such motion is the widest range worth looking at with a small aperture.
  double span = 0;
  if (lf.grid() && lf.grid()->cols > 1) {
    span = lf.grid()->cols - 1;
  } else if (lf.size() > 0) {
    double lo = lf.camera(0).st.x(), hi = lo;
    for (const auto& c : lf.cameras()) {
      lo = std::min(lo, c.st.x());
      hi = std::max(hi, c.st.x());
    }
    span = hi - lo;
  }
  if (!(span >= 1)) span = 1;
  const double dmax = lf.width() / (8.0 * span);
  // Nearer planes have larger disparity when alpha > 0 (the usual case).
  const bool nearer_is_larger = dm.alpha >= 0;
  r.near_disparity = nearer_is_larger ? dmax : -dmax;
  r.far_disparity = -r.near_disparity;
  r.source = "image size";
  r.explanation = fmt::format(
      "the scene's depth is unknown; this is +-width/(8*{:g}) px, the disparity at which a point "
      "moves by 1/8 of the image width between the outermost views; a focal sweep over it finds "
      "where the scene is",
      span);
  return r;
}

}  // namespace drlf
