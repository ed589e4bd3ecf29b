// drlf synth -o DIR: the built-in sample light field, ray cast from a procedural scene.

#include <chrono>
#include <cstdint>
#include <memory>

#include "cli_common.h"
#include "drlf/synth/synthetic.h"
#include "drlf/util/log.h"

namespace drlf::cli {
namespace {

struct SynthOptions {
  std::string output, rows = "16", cols = "16", size = "320x240", supersample = "3", fov = "50",
                      layout = "grid", seed = "1";
  bool list_objects = false;
};

// One object per line, tab-separated, points as "x,y,z" so that scripts can pass them straight to
// --focus-plane.
void ListObjects() {
  const SyntheticScene scene = SyntheticScene::Default();
  fmt::print("# built-in scene: depths {:.4g} .. {:.4g} from the camera plane z = 0\n",
             scene.min_depth(), scene.max_depth());
  fmt::print("# id\tkind\tname\tpoint\tnormal\n");
  // Adding +0.0 turns -0 into 0.
  auto xyz = [](const Vec3& v) {
    return fmt::format("{:g},{:g},{:g}", v.x() + 0.0, v.y() + 0.0, v.z() + 0.0);
  };
  for (const auto& o : scene.objects())
    fmt::print("{}\t{}\t{}\t{}\t{}\n", o.id, ToString(o.kind), o.name, xyz(o.point), xyz(o.normal));
}

void RunSynth(SynthOptions& opt) {
  if (opt.list_objects) {
    ListObjects();
    return;
  }
  if (opt.output.empty()) ThrowUsageError("-o,--output is required (or pass --list-objects)");
  SyntheticOptions s;
  const auto layout = kCameraLayoutNames.Find(opt.layout);
  if (!layout)
    ThrowUsageError("--layout: expected {}, got '{}'", kCameraLayoutNames.Choices(), opt.layout);
  s.layout = *layout;
  s.seed = static_cast<uint32_t>(ParseInt("--seed", opt.seed, 0, 1 << 30));
  s.rows = ParseInt("--rows", opt.rows, 1, 64);
  s.cols = ParseInt("--cols", opt.cols, 1, 64);
  const auto [w, h] = ParseSize("--size", opt.size, 4096);
  s.width = w;
  s.height = h;
  s.supersample = ParseInt("--supersample", opt.supersample, 1, 8);
  const double fov = ParseNumber("--fov", opt.fov);
  if (!(fov > 0 && fov < 180))
    ThrowUsageError("--fov: expected degrees strictly between 0 and 180, got '{}'", opt.fov);
  s.fov_deg = fov;
  s.show_progress = !Globals().quiet;
  // Views (3 bytes) plus depth and id maps (4 bytes each) per pixel are held in memory.
  const double bytes = 11.0 * s.rows * s.cols * static_cast<double>(s.width) * s.height;
  if (bytes > 4e9)
    ThrowUsageError("--rows/--cols/--size: {}x{} views of {}x{} need {:.1f} GB; at most 4 GB",
                    s.rows, s.cols, s.width, s.height, bytes / 1e9);
  CheckOutputFolder(opt.output, OutputFolderPolicy());

  const auto start = std::chrono::steady_clock::now();
  const SyntheticLightField sample = MakeSyntheticLightField(s);
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  DRLF_LOG_INFO("ray cast {}x{} views of {}x{} ({}x supersampling) in {:.2f} s", s.rows, s.cols,
                s.width, s.height, s.supersample, secs);
  StagedFolder staged(opt.output, OutputFolderPolicy());
  WriteSyntheticLightField(sample, staged.path(), /*overwrite=*/false);
  staged.Commit();
  if (s.layout == CameraLayout::kGrid)
    DRLF_LOG_INFO(
        "wrote the sample light field (lightfield.json, views/, depth/, scene.json) to {}",
        opt.output);
  else
    DRLF_LOG_INFO(
        "wrote a {} posed capture (images/, poses_bounds.npy, sparse/0/*.txt, depth/, scene.json) "
        "to {}; it opens as LLFF (or as COLMAP with --format colmap)",
        opt.layout, opt.output);
}

}  // namespace

Command AddSynthCommand(CLI::App& parent) {
  auto [app, opt] = NewSubcommand<SynthOptions>(
      parent, "synth",
      "Write the built-in sample: a deep procedural scene seen by a grid of cameras");
  app->add_option("-o,--output", opt->output, "Output folder (must not exist, unless --force)")
      ->type_name("DIR");
  AddValueOption(app, "--layout", &opt->layout,
                 "Where the cameras stand: grid (the sample), jittered (a hand-placed rig), "
                 "handheld (a phone swept in an arc) or flight (a drone's survey passes)",
                 "NAME");
  AddValueOption(app, "--seed", &opt->seed, "Random seed of the posed layouts' offsets", "N");
  AddValueOption(app, "--rows", &opt->rows, "Camera rows (1..64; flight: passes)", "N");
  AddValueOption(app, "--cols", &opt->cols, "Camera columns (1..64)", "N");
  AddValueOption(app, "--size", &opt->size, "View size WxH in pixels", "WxH");
  AddValueOption(app, "--supersample", &opt->supersample,
                 "Ray-cast samples per pixel along each axis (1..8)", "N");
  AddValueOption(app, "--fov", &opt->fov, "Horizontal field of view of every camera, degrees",
                 "DEG");
  app->add_flag(
      "--list-objects", opt->list_objects,
      "Print the scene's objects (id, kind, name, point, normal; tab-separated) and exit");
  app->footer(
      R"(The cameras sit on the plane z = 0 one unit apart, looking down +z (x right, y down); one world
unit is one camera spacing. The folder holds lightfield.json, views/, depth/depth_RR_CC.pfm
(ground-truth camera-space depth) and scene.json.

The posed layouts (jittered, handheld, flight) move and turn each camera off the grid (offsets of
a few tenths of a unit and a few degrees; handheld bends the grid onto an arc looking at the
scene's middle depth) and are written as a capture is: images/view_NNN.png, LLFF's
poses_bounds.npy, a COLMAP text model in sparse/0 (points from the depth maps) and
depth/view_NNN.pfm, scene.json with each camera's pose. Same scene, exact truth.

Examples:
  drlf synth -o sample                                   # 16x16 views of 320x240
  drlf synth -o tiny --rows 4 --cols 4 --size 80x60      # seconds; what the tests use
  drlf synth -o arc --layout handheld --rows 5 --cols 7 # a hand-held sweep, as LLFF + COLMAP
  drlf synth --list-objects                              # planes to pass to --focus-plane)");
  return {app, [opt = opt] { RunSynth(*opt); }};
}

}  // namespace drlf::cli
