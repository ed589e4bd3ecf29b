#pragma once
// drlf-view: the interactive viewer of thesis Fig. 9-1 (GLFW window, Dear ImGui panels, OpenGL
// through libepoxy). One UI thread owns the window and the GL context; light fields load, frames
// render (the memory-coherent CPU renderer) and focus searches run on worker threads, so neither
// ever blocks the UI. docs/viewer.md describes the controls.

#include <optional>
#include <string>

namespace drlf::viewer {

struct ViewerOptions {
  std::string input;          // light field to open (empty: start with the path field)
  std::string view_file;      // --view: where it opens
  int width = 0, height = 0;  // window (and frame) size; 0: the view file's camera, else 1024x768
  std::string renderer;       // "" (the view's), coherent, gl, gl-accum
  std::optional<double> focus_disparity;
  std::optional<double> aperture_size;
  std::string aperture_shape;  // "" (the view's), box, tent, gaussian, disc, or an image file
  bool hide_ui = false;
  double preview_ms = 30;  // previews while dragging aim at frames of this many milliseconds

  // Scripted mode.
  std::string script;       // actions.json
  std::string screenshot;   // PNG of the window after the script's final exact frame
  std::string save_view;    // the view file of that frame
  std::string save_status;  // a JSON summary: messages shown, focus results
  std::string save_epi;     // the look-inside panel's sheared EPI (float, linear light)
  // After the script: the camera path of the key views recorded (B) exported as PNG frames (a
  // folder, each frame with its view file) or an MP4 (a path ending in .mp4, through ffmpeg).
  std::string export_path;
  std::string camera_path;       // key views to start with (a camera path file)
  std::string save_camera_path;  // after the script: the key views as a camera path file
  double path_fps = 25;
  std::optional<double> seconds_per_key;  // default: the camera path file's, else 2
  bool exit = false;                      // close when the script (and the final frame) is done
  bool force = false;                     // overwrite the outputs

  // Benchmark mode: whole frames (render + UI + present) per configuration, JSON lines on stdout.
  bool bench = false;
  int bench_frames = 20;
};

// Runs the viewer until the window closes (or the script or benchmark ends). Returns the process
// exit status: 0, or 1 when the window or an output cannot be made (the reason is printed).
int RunViewer(const ViewerOptions& options);

}  // namespace drlf::viewer
