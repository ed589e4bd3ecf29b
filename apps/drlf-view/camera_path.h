#pragma once
// Camera paths for drlf-view: key views recorded by the user, interpolated for playback and for
// export as frames or an MP4 (docs/viewer.md, "Camera paths"). Pure functions, no window.

#include <filesystem>
#include <vector>

#include "drlf/view/view.h"
#include "navigation.h"

namespace drlf::viewer {

// One key view: the navigation camera (independent of the frame size) and the rest of the view
// (focus, aperture, renderer, excluded cameras).
struct KeyView {
  NavCamera camera;
  View view;
};

// The view a fraction f in [0, 1] of the way from key a to key b: the camera by
// NavCamera::Interpolate; a focus by disparity (a plane parallel to C) and an aperture of the
// same shape, vignetting and image interpolated linearly in disparity and size; anything else (a
// tilted plane, a plane set, another shape) is a's until f reaches 1, then b's.
KeyView InterpolateKeys(const KeyView& a, const KeyView& b, double f);

// The path at time t seconds, seconds_per_key seconds per segment between consecutive keys
// (clamped to [0, its duration]). Throws std::invalid_argument for no keys or a non-positive
// seconds_per_key.
KeyView PathAt(const std::vector<KeyView>& keys, double seconds_per_key, double t);

// The path's duration, (keys - 1) * seconds_per_key, and its exported frames at fps frames per
// second: one at t = 0 and one every 1 / fps seconds up to and including the last key, that is
// round(duration * fps) + 1 (time of frame k: k / fps).
double PathDuration(size_t keys, double seconds_per_key);
int PathFrameCount(size_t keys, double seconds_per_key, double fps);

// A camera path file (docs/viewer.md, "Camera paths"):
//   {"drlf_camera_path": 1, "seconds_per_key": 2, "keys": [VIEW, VIEW, ...]}
// each VIEW a view file's content with its camera explicit at width x height. Written
// atomically; OutputExistsError when the file exists and overwrite is false.
void WriteCameraPath(const std::filesystem::path& file, const std::vector<KeyView>& keys,
                     double seconds_per_key, int width, int height, bool overwrite);
// Reads one for lf (each key's camera resolved for it). InputError naming the file and the key
// ("p.json: keys[1]: camera.fov_deg: ...") for anything malformed or fewer than one key.
std::vector<KeyView> ReadCameraPath(const std::filesystem::path& file, const LightField& lf,
                                    double* seconds_per_key);

}  // namespace drlf::viewer
