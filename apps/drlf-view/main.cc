// drlf-view: the interactive viewer (thesis Fig. 9-1). Parses the command line and runs the window.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "drlf/util/log.h"
#include "drlf/view/schema.h"
#include "drlf/view/view.h"
#include "keymap.h"
#include "viewer.h"

namespace {

// A number checked by its library spec (util/parameter.h): the message every front end gives.
CLI::Validator SpecValidator(const drlf::ParameterSpec& spec) {
  return CLI::Validator(
      [&spec](std::string& text) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0') return "expected a number, got '" + text + "'";
        return spec.Accepts(v) ? std::string() : spec.Refusal(v);
      },
      spec.RangeText());
}

// The footer of --help: what the viewer opens, its keys and mouse (the key map's lines), scripted
// mode and examples.
constexpr const char* kOpens =
    R"(Opens any light field drlf reads (a folder of any format drlf knows, a lightfield.json, an
HDF5 or quilt file, a .drlfcache, or the folder holding one), on a worker thread with a progress
bar; anything drlf's loaders refuse shows as a message in the window. Drop a folder or file on the
window, or type its path in the panel, to open another; drop a view .json to apply it.

Keys and mouse (F1 or H shows them in the window), in camera spacings of the data set (thesis
Section 9.3):
)";
constexpr const char* kScriptsAndExamples = R"(docs/viewer.md has the details.

Scripted mode (tests, figures): --script actions.json runs a list of actions through the same
input handlers as the mouse and keyboard, e.g.
  [{"drag": [[200, 150], [250, 130]]}, {"drag": [[10, 300], [10, 260]], "mods": ["shift"]},
   {"click": [160, 120]}, {"drag": [[20, 20], [60, 50]], "mods": ["ctrl"]},
   {"scroll": 2}, {"key": "W"}, {"action": "forward"}, {"drop": "some/folder"},
   {"hover": [100, 80]}, {"wait": 200}, {"wait": "exact"}]
and sets the panel's widgets and the view's fields, e.g.
  {"action": "tilt_angles", "value": [20, -10]}, {"set": "aperture.size", "value": 4}
then waits for the exact frame and writes --screenshot, --save-view and --save-status.

Examples:
  drlf synth -o sample && drlf-view sample
  drlf-view ../shared/data/stanford-lego-knights-17x17 --focus-disparity 1 --aperture disc \
      --aperture-size 5.8
  drlf-view sample --view v.json                      # opens where v.json looks
  drlf-view sample --script a.json --screenshot s.png --save-view v.json --exit --no-ui
  drlf-view sample --camera-path p.json --export-path fly.mp4 --exit   # a saved path as MP4
  drlf render sample --view v.json -o same.png        # the same frame from the command line
  drlf-view ../shared/data/stanford-lego-knights-17x17 --bench --focus-disparity 1)";

}  // namespace

int main(int argc, char** argv) {
  drlf::viewer::ViewerOptions o;
  CLI::App app("drlf-view: the interactive dynamically reparameterized light field viewer",
               "drlf-view");
  app.add_option("LF", o.input,
                 "Light field to open (folder, lightfield.json, .h5, quilt, .drlfcache)");
  app.add_option("--view", o.view_file,
                 "View file to open at (docs/view.md); the window takes its frame size")
      ->type_name("FILE");
  std::string size;
  app.add_option("--size", size, "Window (and frame) size, default 1024x768 or the view file's")
      ->type_name("WxH");
  app.add_option("--renderer", o.renderer,
                 "coherent (CPU), gl or gl-accum (OpenGL in the window); default: gl on a GPU, "
                 "coherent on a software rasteriser such as llvmpipe")
      ->type_name("NAME");
  double disparity = 0, aperture_size = 0;
  auto* fd = app.add_option("--focus-disparity", disparity,
                            "Focal plane's disparity, px per camera spacing")
                 ->type_name("D")
                 ->check(SpecValidator(drlf::kFocusDisparitySpec));
  // The aperture's flags as drlf's: names, ranges and messages from the schema (view/schema.h).
  app.add_option("--aperture", o.aperture_shape,
                 std::string(drlf::Field(drlf::Schema::kView, "aperture.shape").help))
      ->type_name("SHAPE|FILE")
      ->check(CLI::Validator(
          [](std::string& name) {
            std::error_code ec;
            if (drlf::NamedApertureShape(name) || std::filesystem::is_regular_file(name, ec))
              return std::string();
            return drlf::ApertureShapeRefusal(name);
          },
          "SHAPE|FILE"));
  auto* as = app.add_option("--aperture-size", aperture_size,
                            std::string(drlf::Field(drlf::Schema::kView, "aperture.size").help))
                 ->type_name("S")
                 ->check(SpecValidator(drlf::kApertureSizeSpec));
  app.add_flag("--no-ui", o.hide_ui, "Start with the panels hidden (Tab shows them)");
  app.add_option("--preview-ms", o.preview_ms,
                 "While you drag, render previews (fewer pixels, fewer cameras) aimed at this many "
                 "milliseconds when exact frames take longer")
      ->check(CLI::Range(0.001, 10000.0))
      ->type_name("MS");
  app.add_option("--script", o.script, "Run these actions (JSON list) through the input handlers")
      ->type_name("FILE")
      ->group("Scripted mode");
  app.add_option("--screenshot", o.screenshot, "After the script, the window's exact frame as PNG")
      ->type_name("PNG")
      ->group("Scripted mode");
  app.add_option("--save-view", o.save_view, "After the script, the view file of that frame")
      ->type_name("FILE")
      ->group("Scripted mode");
  app.add_option("--save-status", o.save_status,
                 "After the script, a JSON summary: the messages shown, focus results")
      ->type_name("FILE")
      ->group("Scripted mode");
  app.add_option("--save-epi", o.save_epi,
                 "After the script, the look-inside panel's EPI sheared by the focus (as drlf epi "
                 "--sheared writes it; a float format such as .pfm keeps it linear)")
      ->type_name("FILE")
      ->group("Scripted mode");
  app.add_option(
         "--export-path", o.export_path,
         "After the script, the camera path (the script's key views, B, or --camera-path's) "
         "as PNG frames with their "
         "view files in this folder, or as an MP4 when it ends in .mp4 (ffmpeg)")
      ->type_name("OUT")
      ->group("Scripted mode");
  app.add_option("--camera-path", o.camera_path,
                 "Start with the key views of this camera path file (saved with the panel or "
                 "--save-camera-path)")
      ->type_name("FILE")
      ->check(CLI::ExistingFile);
  app.add_option("--save-camera-path", o.save_camera_path,
                 "After the script, its key views (B) as a camera path file")
      ->type_name("FILE")
      ->group("Scripted mode");
  app.add_option("--path-fps", o.path_fps, "Frames per second of the exported camera path")
      ->check(CLI::Range(0.1, 240.0))
      ->group("Scripted mode");
  double seconds_per_key = 2;
  auto* spk = app.add_option("--seconds-per-key", seconds_per_key,
                             "Seconds from one key view to the next on the camera path")
                  ->check(CLI::Range(0.01, 3600.0))
                  ->group("Scripted mode");
  app.add_flag("--exit", o.exit,
               "Close after the script and its outputs (or once the light field is shown)")
      ->group("Scripted mode");
  app.add_flag("--force", o.force, "Overwrite existing outputs")->group("Scripted mode");
  app.add_flag(
         "--bench", o.bench,
         "Time whole frames (render + UI + present) at 510x510 and 1024x768 with disc "
         "apertures of 5.8 and 14.5 spacings, each also focused on a disparity map, a 16-to-4 "
         "plane set (n_best 1, 2) and with a shrinking aperture; one JSON line each on "
         "stdout")
      ->group("Benchmark");
  app.add_option("--frames", o.bench_frames, "Frames timed per configuration (median)")
      ->check(CLI::Range(1, 10000))
      ->group("Benchmark");
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet, "Warnings and errors only");
  app.add_flag("-v,--verbose", verbose, "Debug output");
  app.footer(std::string(kOpens) + drlf::viewer::KeyHelpText() + kScriptsAndExamples);
  try {
    app.parse(argc, argv);
    if (!size.empty()) {
      int w = 0, h = 0;
      char x = 0, extra = 0;
      if (std::sscanf(size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 ||
          (x != 'x' && x != 'X') || w < 16 || h < 16 || w > 8192 || h > 8192)
        throw CLI::ValidationError("--size",
                                   "expected WxH with 16..8192 pixels a side, got '" + size + "'");
      o.width = w;
      o.height = h;
    }
    if (!o.renderer.empty() && !drlf::ViewRendererFromString(o.renderer))
      throw CLI::ValidationError("--renderer", "expected " + drlf::kViewRendererNames.Choices() +
                                                   ", got '" + o.renderer + "'");
    if (!o.renderer.empty() &&
        *drlf::ViewRendererFromString(o.renderer) == drlf::ViewRenderer::kRayTrace)
      throw CLI::ValidationError("--renderer",
                                 "raytrace is too slow for a window; use coherent, gl or gl-accum");
    if (*fd) o.focus_disparity = disparity;
    if (*as) o.aperture_size = aperture_size;
    if (*spk) o.seconds_per_key = seconds_per_key;
    if (o.bench && o.input.empty()) throw CLI::ValidationError("--bench", "needs a light field LF");
    if ((!o.screenshot.empty() || !o.save_view.empty() || !o.save_status.empty() ||
         !o.save_epi.empty() || !o.export_path.empty() || !o.save_camera_path.empty()) &&
        o.script.empty() && !o.exit)
      throw CLI::ValidationError("--screenshot",
                                 "the outputs are written after --script (or with --exit)");
  } catch (const CLI::ParseError& e) {
    // --help exits 0; a command line it cannot use exits 2, as drlf's.
    return app.exit(e) == 0 ? 0 : 2;
  }
  drlf::SetLogLevel(quiet     ? drlf::LogLevel::kQuiet
                    : verbose ? drlf::LogLevel::kVerbose
                              : drlf::LogLevel::kNormal);
  return drlf::viewer::RunViewer(o);
}
