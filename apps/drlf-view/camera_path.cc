#include "camera_path.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace drlf::viewer {

KeyView InterpolateKeys(const KeyView& a, const KeyView& b, double f) {
  f = std::clamp(f, 0.0, 1.0);
  KeyView k;
  k.camera = NavCamera::Interpolate(a.camera, b.camera, f);
  k.view = f < 1 ? a.view : b.view;
  const auto* da = std::get_if<FocusDisparity>(&a.view.focus);
  const auto* db = std::get_if<FocusDisparity>(&b.view.focus);
  if (da && db) k.view.focus = FocusDisparity{(1 - f) * da->disparity + f * db->disparity};
  const ViewAperture &pa = a.view.aperture, &pb = b.view.aperture;
  if (pa.shape == pb.shape && pa.vignetting == pb.vignetting && pa.image == pb.image &&
      pa.shrink_at_edge == pb.shrink_at_edge)
    k.view.aperture.size = (1 - f) * pa.size + f * pb.size;
  return k;
}

double PathDuration(size_t keys, double seconds_per_key) {
  return keys < 2 ? 0.0 : static_cast<double>(keys - 1) * seconds_per_key;
}

int PathFrameCount(size_t keys, double seconds_per_key, double fps) {
  return static_cast<int>(std::lround(PathDuration(keys, seconds_per_key) * fps)) + 1;
}

KeyView PathAt(const std::vector<KeyView>& keys, double seconds_per_key, double t) {
  if (keys.empty()) throw std::invalid_argument("PathAt: the path has no key views");
  if (!(seconds_per_key > 0))
    throw std::invalid_argument("PathAt: seconds_per_key must be positive");
  if (keys.size() == 1) return keys[0];
  const double u = std::clamp(t / seconds_per_key, 0.0, static_cast<double>(keys.size() - 1));
  const size_t i = std::min(static_cast<size_t>(std::floor(u)), keys.size() - 2);
  return InterpolateKeys(keys[i], keys[i + 1], u - static_cast<double>(i));
}

}  // namespace drlf::viewer
