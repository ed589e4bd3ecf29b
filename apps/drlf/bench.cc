// drlf bench LF: frame times of a renderer, one JSON line per configuration on stdout.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>

#include "cli_common.h"
#include "drlf/benchsuite/bench_suite.h"
#include "drlf/render/coherent.h"
#include "drlf/util/log.h"
#include "flags_view.h"

namespace drlf::cli {
namespace {

struct BenchOptions {
  std::string input;
  std::string frames = "20";
  std::string suite = "standard";
  LoaderFlags loader;
  ViewFlags view;
  CLI::App* app = nullptr;
};

// Peak and current resident set size of this process in bytes (Linux /proc; 0 elsewhere).
std::pair<double, double> ResidentBytes() {
  std::ifstream in("/proc/self/status");
  std::string key;
  double peak = 0, now = 0;
  while (in >> key) {
    double kb = 0;
    if (key == "VmHWM:" && in >> kb) peak = kb * 1024;
    if (key == "VmRSS:" && in >> kb) now = kb * 1024;
  }
  return {peak, now};
}

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Median milliseconds per frame over n frames, after one warm-up frame, into one output as a
// viewer's frame loop renders: the session's renderer drawing an already resolved view, so that
// resolving it is not timed.
double TimeFrames(CliViewSession& session, const BenchConfig& c, int n) {
  ResolvedView view;
  view.camera = c.camera;
  view.settings = c.settings;
  RenderOutput out;
  session.RenderInto(view, &out);
  std::vector<double> ms;
  for (int i = 0; i < n; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    session.RenderInto(view, &out);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
}

void Print(const nlohmann::json& j) {
  std::printf("%s\n", j.dump().c_str());
  std::fflush(stdout);
}

nlohmann::json Line(const BenchConfig& c, const RendererFlags& renderer, const LightField& lf,
                    double ms, int frames) {
  nlohmann::json j = {{"config", c.name},
                      {"renderer", ToString(renderer.kind())},
                      {"ms_per_frame", std::round(ms * 1000) / 1000},
                      {"frames", frames},
                      {"cameras", c.cameras_in_aperture},
                      {"size", fmt::format("{}x{}", c.camera.width(), c.camera.height())}};
  if (renderer.kind() == RendererKind::kCoherent)
    j["path"] = ToString(CoherentPathFor(lf, c.camera, c.settings));
  // OpenGL frames include reading the result back (glReadPixels waits for the frame to finish).
  if (renderer.kind() == RendererKind::kGl)
    j["method"] = renderer.gl_accumulate() ? "accum" : "single";
  return j;
}

// Least-squares line ms = a + b n through (cameras, ms) points, and its R^2.
nlohmann::json LinearFit(const std::vector<std::pair<double, double>>& pts) {
  const double n = static_cast<double>(pts.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [x, y] : pts) {
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = (sy - b * sx) / n;
  double ss_res = 0, ss_tot = 0;
  for (const auto& [x, y] : pts) {
    ss_res += (y - a - b * x) * (y - a - b * x);
    ss_tot += (y - sy / n) * (y - sy / n);
  }
  return {{"config", "fit: ms_per_frame = intercept + slope * cameras"},
          {"slope_ms_per_camera", std::round(b * 1e5) / 1e5},
          {"intercept_ms", std::round(a * 1e3) / 1e3},
          {"r2", ss_tot > 0 ? std::round((1 - ss_res / ss_tot) * 1e5) / 1e5 : 1.0},
          {"points", pts.size()}};
}

// Whether any flag that describes a frame (focus, aperture, desired camera, views) was given.
bool CustomFrame(const CLI::App& app) {
  static const std::set<std::string> groups = {"View", "Focus", "Aperture", "Desired camera",
                                               "Views"};
  for (const CLI::Option* o : app.get_options())
    if (groups.count(o->get_group()) && o->count() > 0) return true;
  return false;
}

// Issue 29's suite: at each of the viewer's bench frames, the planar frame and the per-ray focal
// surfaces and apertures of the same size and aperture, each with its ratio to the planar frame.
void RunPerRaySuite(BenchOptions& opt, CliViewSession& session, int frames) {
  const LightField& lf = session.light_field();
  const View base = opt.view.ViewFor(lf);
  const std::shared_ptr<const Image> map = BenchDisparityMap(lf);
  struct Case {
    BenchFrame frame;
    PerRayBenchView view;
    ResolvedView resolved;
  };
  std::vector<Case> cases;
  for (const BenchFrame& frame : ViewerBenchFrames()) {
    View planar = base;
    planar.camera.edit.size = std::pair{frame.w, frame.h};
    planar.aperture.shape = ApertureShape::kDisc;
    planar.aperture.size = frame.diameter;
    for (PerRayBenchView& v : PerRayBenchViews(lf, planar, map))
      cases.push_back({frame, std::move(v), {}});
  }
  // Resolved plane sets first: the session keeps one focal surface, so the set is scored once
  // (for every frame and n_best), as the viewer scores it once per set.
  const auto is_set = [](const Case& c) {
    return std::holds_alternative<FocusPlaneSet>(c.view.view.focus);
  };
  for (bool sets : {true, false})
    for (Case& c : cases)
      if (is_set(c) == sets) c.resolved = session.Resolve(c.view.view);
  double planar_ms = 0;
  for (Case& c : cases) {
    BenchConfig config;
    config.name =
        fmt::format("{}x{}-disc{:g}-{}", c.frame.w, c.frame.h, c.frame.diameter, c.view.name);
    config.camera = c.resolved.camera;
    config.settings = c.resolved.settings;
    config.cameras_in_aperture = CamerasInAperture(lf, config.camera, config.settings);
    const double ms = TimeFrames(session, config, frames);
    if (c.view.name == "planar") planar_ms = ms;
    nlohmann::json j = Line(config, opt.view.renderer, lf, ms, frames);
    j["focus"] = c.resolved.focus_description;
    j["ratio_to_planar"] = std::round(ms / planar_ms * 1000) / 1000;
    Print(j);
  }
}

void RunBench(BenchOptions& opt) {
  opt.view.Validate();
  const int frames = ParseInt("--frames", opt.frames, 1, 100000);
  if (opt.suite != "standard" && opt.suite != "per-ray")
    ThrowUsageError("--suite {}: expected standard or per-ray", opt.suite);
  const double rss0 = ResidentBytes().second;
  const auto t_load = std::chrono::steady_clock::now();
  CliViewSession session(opt.view,
                         std::make_shared<const LightField>(opt.view.Load(opt.input, opt.loader)));
  const LightField& lf = session.light_field();
  const double load_ms = MsSince(t_load);
  // A memory-mapped cache opens lazily: reading every byte once makes the figure comparable
  // with decoding, which also leaves every view in memory.
  const auto t_touch = std::chrono::steady_clock::now();
  uint64_t sum = 0;
  for (const auto& cam : lf.cameras()) {
    const auto* p = static_cast<const uint8_t*>(cam.image.raw());
    for (size_t i = 0; i < cam.image.size_bytes(); i += 64) sum += p[i];
  }
  Print({{"config", "open"},
         {"cache", !lf.cameras().empty() && lf.camera(0).image.is_view()},
         {"open_ms", std::round(load_ms * 1000) / 1000},
         {"open_and_read_ms", std::round((load_ms + MsSince(t_touch)) * 1000) / 1000},
         {"checksum", sum % 997}});
  const RendererFlags& renderer = opt.view.renderer;
  session.renderer();  // make the renderer (an OpenGL context) before timing
  // Decoding's temporaries are gone: restart the peak so it measures rendering (Linux >= 4.0).
  const double rss_loaded = ResidentBytes().second;
  { std::ofstream("/proc/self/clear_refs") << "5"; }

  std::vector<BenchConfig> suite, scaling;
  if (opt.suite == "per-ray") {
    RunPerRaySuite(opt, session, frames);
  } else if (CustomFrame(*opt.app)) {
    // The frame drlf render draws for the same flags.
    ResolvedView view = session.Resolve();
    BenchConfig c;
    c.camera = view.camera;
    c.settings = std::move(view.settings);
    c.cameras_in_aperture = CamerasInAperture(lf, c.camera, c.settings);
    c.name = fmt::format("custom: {}, {}", view.focus_description, view.aperture_description);
    suite.push_back(std::move(c));
  } else {
    const double d = SuggestFocusRange(lf).MiddleDisparity();
    DRLF_LOG_INFO("standard suite, focus at disparity {:.3f} (the middle of the suggested range)",
                  d);
    suite = StandardBenchSuite(lf, d);
    scaling = ApertureScalingSuite(lf, d);
  }
  size_t output_bytes = 0;
  for (const auto& c : suite) {
    Print(Line(c, renderer, lf, TimeFrames(session, c, frames), frames));
    output_bytes = std::max(output_bytes, static_cast<size_t>(c.camera.width()) *
                                              c.camera.height() * 4 * sizeof(float));
  }
  std::vector<std::pair<double, double>> pts;
  for (const auto& c : scaling) {
    const double ms = TimeFrames(session, c, frames);
    Print(Line(c, renderer, lf, ms, frames));
    pts.emplace_back(c.cameras_in_aperture, ms);
  }
  if (pts.size() >= 3) Print(LinearFit(pts));
  const double peak = ResidentBytes().first;
  const double base = static_cast<double>(lf.MemoryBytes() + output_bytes);
  const auto mb = [](double b) { return std::round(b / 1e4) / 100; };
  // The process's own footprint before loading (code, libraries) is not the light field's.
  Print({{"config", "memory"},
         {"lightfield_mb", mb(static_cast<double>(lf.MemoryBytes()))},
         {"output_mb", mb(static_cast<double>(output_bytes))},
         {"rss_at_start_mb", mb(rss0)},
         {"rss_loaded_mb", mb(rss_loaded)},
         {"peak_rss_rendering_mb", mb(peak)},
         {"ratio", std::round((peak - rss0) / base * 1000) / 1000}});
}

}  // namespace

Command AddBenchCommand(CLI::App& parent) {
  auto [app, opt] = NewSubcommand<BenchOptions>(
      parent, "bench", "Time a renderer on a light field: one JSON line per configuration");
  opt->app = app;
  app->add_option("LF", opt->input, "Light field folder, lightfield.json or .drlfcache")
      ->required();
  app->add_option("--frames", opt->frames, "Frames timed per configuration (the median is shown)")
      ->type_name("N")
      ->default_str("20");
  app->add_option("--suite", opt->suite,
                  "standard (the renderer's paths) or per-ray (focal surfaces and apertures chosen "
                  "per ray against the planar frame)")
      ->type_name("NAME")
      ->default_str("standard");
  opt->view.Add(app);
  opt->loader.Add(app);
  app->footer(
      R"(Without focus, aperture or camera flags, runs the standard suite (docs/performance.md):
  shift-full     desired camera on the camera plane, parallel focal plane, every camera (box)
  shift-disc13   the same with a disc of diameter 4.2 (13 cameras)
  general-tent5  desired camera 2 spacings behind the plane and rotated, focal plane tilted 25
                 degrees, 5x5 tent, 512x512 output
  shift-boxK     box apertures of width K = 1, 3, 5, ...: frame time against cameras, and a
                 least-squares line through them ("fit")
then a "memory" line: peak resident memory against the 8-bit light field plus the output.
--suite per-ray times, at 510x510 and 1024x768 with discs of 5.8 and 14.5 spacings, the planar
frame (the flags' focus, else the default) and the same frame with focus on a disparity map (the
best of 16 scored planes per pixel of the centre camera), on the 16 planes squashed to 4 with
n_best 1 and 2, and with the aperture shrinking at the edge; each line has "ratio_to_planar".
With render flags, times just that frame. Each line:
  {"config": ..., "renderer": ..., "ms_per_frame": median, "frames": n, "cameras": ..., ...}

Examples:
  drlf bench sample
  drlf bench ../shared/data/stanford-lego-knights-17x17 --renderer gl
  drlf bench sample --renderer gl-accum              # OpenGL, accumulation-buffer method
  drlf bench sample --focus-disparity 0.75 --aperture disc --aperture-size 4 --frames 50
  drlf bench ../shared/data/stanford-lego-knights-17x17 --suite per-ray --focus-disparity 1
  drlf --threads 1 bench sample --renderer raytrace --frames 3)");
  return {app, [opt = opt] { RunBench(*opt); }};
}

}  // namespace drlf::cli
