// drlf integral-view PRINT --eye X,Y,Z -o SEEN.png: what an eye sees through the lens array
// (thesis Ch. 8's paraxial model), with zoning, optional blockers and a sideways walk animation.

#include <memory>

#include "drlf/image/image_io.h"
#include "drlf/integral/integral.h"
#include "drlf/integral/simulate.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/log.h"
#include "flags_output.h"
#include "integral_flags.h"

namespace drlf::cli {
namespace {

struct ViewCliOptions {
  std::string print, output, eye = "0,0,300", eye_world, scale = "4", animate, sweep = "60",
                             frames = "24";
  LensFlags lens;
  bool blockers = false;
};

void RunView(ViewCliOptions& opt) {
  RequireExists(opt.print, "the print");
  CheckImageOutput("-o", opt.output);
  if (!opt.animate.empty()) {
    if (fs::path(opt.animate).extension() != ".gif")
      ThrowUsageError("--animate {}: expected a .gif file", opt.animate);
    CheckWritable(opt.animate, Globals().force);
  }
  const double scale = ParsePositive("--scale", opt.scale, 100);
  const double sweep = ParsePositive("--sweep", opt.sweep, 1e5);
  const int frames = ParseInt("--frames", opt.frames, 2, 500);

  // The lens array: from --lens, else from the sidecar drlf integral wrote.
  std::optional<PrintInfo> info;
  if (fs::exists(PrintInfoPath(opt.print))) info = ReadPrintInfo(PrintInfoPath(opt.print));
  LensArray array;
  if (opt.lens.given()) {
    array = opt.lens.Make();
  } else if (info) {
    array = LensArray(info->lens);
  } else {
    ThrowUsageError("{}: no {} beside it; give the lens array with --lens", opt.print,
                    PrintInfoPath(opt.print).filename().string());
  }
  const Image print = ReadImage(opt.print);
  if (const auto dpi = ReadImageDpi(opt.print); dpi && std::abs(*dpi - array.spec().dpi) > 0.5)
    DRLF_LOG_WARN("{} says {:g} dpi but the lens array is printed at {:g} dpi", opt.print, *dpi,
                  array.spec().dpi);
  Vec3 eye = ParseVec3("--eye", opt.eye, 1e7);
  if (!opt.eye_world.empty()) {
    if (!info)
      ThrowUsageError("--eye-world needs the print's placement ({})",
                      PrintInfoPath(opt.print).string());
    eye = info->placement.SheetFromWorld(ParseVec3("--eye-world", opt.eye_world, 1e9));
  }
  if (!(eye.z() > 0))
    ThrowUsageError("--eye: the eye must be in front of the sheet (Z > 0 mm), got {}", opt.eye);
  DRLF_LOG_INFO("lens array {}", array.Describe());

  SimulateOptions so;
  so.blockers = opt.blockers;
  const LensletView view = SimulateView(print, array, Eye::At(eye), so);
  int zoned = 0;
  for (uint8_t z : view.zoned) zoned += z;
  DRLF_LOG_INFO("eye at ({:.4g}, {:.4g}, {:.4g}) mm: {} of {} lenslets zoned{}", eye.x(), eye.y(),
                eye.z(), zoned, array.size(), opt.blockers ? " (blocked)" : "");
  const Image seen = PaintLensletView(view, array, scale);
  WriteOptions w = OutputImageOptions();
  WriteImagesAtomically({{opt.output, &seen, w}});

  if (!opt.animate.empty()) {
    // The eye walks sideways from -sweep/2 to +sweep/2 mm at the same height and distance.
    std::vector<Image> movie;
    for (int f = 0; f < frames; ++f) {
      const Vec3 e = eye + Vec3(sweep * (static_cast<double>(f) / (frames - 1) - 0.5), 0, 0);
      movie.push_back(PaintLensletView(SimulateView(print, array, Eye::At(e), so), array, scale));
    }
    WriteAnimatedGif(opt.animate, movie, 12, Globals().force);
  }
  DRLF_LOG_INFO("wrote {}{}", opt.output, opt.animate.empty() ? "" : " and " + opt.animate);
}

}  // namespace

Command AddIntegralViewCommand(CLI::App& parent) {
  auto [app, opt] = NewSubcommand<ViewCliOptions>(
      parent, "integral-view", "Simulate what an eye sees through a lens array laid on a print");
  app->add_option("PRINT", opt->print, "The print (drlf integral's output or any image)")
      ->required();
  AddOutputOption(app, &opt->output, "The view: the sheet seen straight on", "SEEN")
      ->group("Output");
  app->add_option("--eye", opt->eye,
                  "Eye position in mm from the sheet centre: x right, y down, z towards the "
                  "viewer (default 0,0,300)")
      ->type_name("X,Y,Z")
      ->group("Eye");
  app->add_option("--eye-world", opt->eye_world,
                  "Eye position in the light field's world units (needs PRINT.json)")
      ->type_name("X,Y,Z")
      ->group("Eye");
  app->add_flag("--blockers", opt->blockers,
                "Blockers between lenslets: past the viewing range lenslets go black instead of "
                "zoning")
      ->group("Eye");
  app->add_option("--scale", opt->scale, "Output pixels per mm of sheet (default 4)")
      ->group("Output");
  app->add_option("--animate", opt->animate, "Also write a GIF of the eye walking sideways")
      ->type_name("GIF")
      ->group("Output");
  app->add_option("--sweep", opt->sweep, "Width of the walk in mm (default 60)")->group("Output");
  app->add_option("--frames", opt->frames, "Frames of the walk (default 24)")->group("Output");
  opt->lens.Add(app, "");
  app->footer(
      R"(Each lenslet shows, as a whole, the print pixel where the line through its principal point,
parallel to the eye's direction, meets the print. Past the viewing range that pixel lies under
the next lenslet and the picture repeats ("zoning"); --blockers blacks it out instead.

Examples:
  drlf integral sample -o print.png --lens hex300 --focus-depth 40
  drlf integral-view print.png -o seen.png                     # lens from print.png.json
  drlf integral-view print.png -o left.png --eye -40,0,300 --blockers
  drlf integral-view print.png -o seen.png --eye-world 1,0,0    # from data camera position x=1
  drlf integral-view print.png -o seen.png --animate walk.gif --sweep 80 --frames 30
  drlf integral-view scan.png --lens hex300 --dpi 300 -o seen.png)");
  return {app, [opt = opt] { RunView(*opt); }};
}

}  // namespace drlf::cli
