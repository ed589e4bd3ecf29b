#pragma once
// Desired cameras in JSON: {"P": 3x4 rows, "width": W, "height": H}, or "K", "R", "t" (x_cam = R
// x_world + t) instead of "P". The camera files of `drlf render --camera` and the "camera" object
// of view files (view/view_file.h) are read by the same function.

#include <filesystem>
#include <string>
#include <vector>

#include "drlf/lightfield/json_reader.h"
#include "drlf/render/desired_camera.h"

namespace drlf {

// The camera in object (at JSON path where); InputError naming in's file and the path for a bad
// projection or size (1..kMaxImageSide pixels a side). Keys other than P, K, R, t, width, height
// and those in also_known are warned about.
DesiredCamera ReadDesiredCamera(const JsonReader& in, const Json& object, const std::string& where,
                                const std::vector<std::string>& also_known = {});
// A whole camera file.
DesiredCamera ReadCameraFile(const std::filesystem::path& file);
// {"P": ..., "width": W, "height": H}: P exactly, so reading it back gives the same camera.
Json DesiredCameraToJson(const DesiredCamera& camera);

}  // namespace drlf
