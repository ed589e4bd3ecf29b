#include "cli_errors.h"

#include <map>

namespace drlf::cli {

std::string FlagForParameter(const std::string& parameter) {
  // View fields (view/view.h, the keys of view.json) and library parameters, by the flag that
  // sets them.
  static const std::map<std::string, std::string> kFlags = {
      {"camera.size", "--size"},
      {"camera.fov_deg", "--fov"},
      {"camera.focal_px", "--focal-length"},
      {"camera.principal_point", "--principal-point"},
      {"camera.position_stz", "--position"},
      {"camera.rotate_deg", "--rotate"},
      {"camera.look_at", "--look-at"},
      {"camera.of", "--camera-of"},
      {"exclude", "--exclude"},
      {"focus.depth", "--focus-depth"},
      {"focus.disparity", "--focus-disparity"},
      {"focus.point", "--focus-plane"},
      {"focus.normal", "--focus-plane"},
      {"focus.points", "--focus-points"},
      {"focus.file", "--focus-depthmap"},
      {"focus.camera", "--depthmap-camera"},
      {"focus.depths", "--focus-planes"},
      {"focus.disparities", "--focus-planes"},
      {"focus.count", "--focus-planes"},
      {"focus.squash_to", "--squash-to"},
      {"focus.squash_function", "--squash-function"},
      {"focus.cost", "--cost"},
      {"focus.keep", "--keep"},
      {"focus.tolerance", "--tolerance"},
      {"focus.scores_camera", "--scores-camera"},
      {"focus.n_best", "--n-best"},
      {"aperture.size", "--aperture-size"},
      {"aperture.image", "--aperture"},
      {"renderer", "--renderer"},
      {"data_cameras.focal_scale", "--data-focal-scale"},
      {"grid", "--grid"},
  };
  const auto it = kFlags.find(parameter);
  return it == kFlags.end() ? std::string() : it->second;
}

std::string InFlagTerms(const ParameterError& e) {
  const std::string flag = FlagForParameter(e.parameter());
  if (flag.empty()) return e.what();
  return flag + ": " + e.message();
}

}  // namespace drlf::cli
