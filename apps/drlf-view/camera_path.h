#pragma once
// Camera paths for drlf-view: key views recorded by the user, interpolated for playback and for
// export as frames or an MP4 (docs/viewer.md, "Camera paths"). Pure functions, no window.

#include <atomic>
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

// Exporting a path: its frames at width x height (PathFrameCount at fps), each rendered with
// the view's CPU renderer (coherent for the gl ones, which need a window's context).
struct PathExportOptions {
  double seconds_per_key = 2, fps = 25;
  int width = 0, height = 0;
  bool overwrite = false;                     // replace an existing target
  std::atomic<int>* done = nullptr;           // frames rendered so far (a progress bar)
  const std::atomic<bool>* cancel = nullptr;  // set: stop after the current frame
};

// Renders the frames into a temporary folder beside target, then moves the folder into place
// (frame_NNNN.png, each with its view file frame_NNNN.json) or, for a target ending in .mp4,
// encodes it with ffmpeg (H.264, yuv420p, padded to even sizes). On any failure (a render, a
// write, ffmpeg, a cancel) nothing is left behind and an existing target is untouched; it is
// replaced only with overwrite. Returns the frame count. InputError naming target otherwise
// (OutputExistsError when it exists without overwrite).
// Throws unless the path can be exported to target (a folder of frames, or an .mp4):
// OutputExistsError when it exists and overwrite is false, InputError naming it when its folder
// does not exist or an .mp4 target is a folder.
void CheckExportTarget(const std::filesystem::path& target, bool overwrite);
// The frames are rendered through one ViewSession (a plane set is scored once for the path).
int ExportCameraPath(std::shared_ptr<const LightField> lf, const std::vector<KeyView>& keys,
                     const std::filesystem::path& target, const PathExportOptions& options);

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
