// drlf sweep LF -o DIR: a focal stack over a range of depths or disparities, with sweep.json and an
// animated GIF and MP4 made by ffmpeg when it is installed.

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>

#include "cli_common.h"
#include "drlf/util/log.h"
#include "drlf/util/progress.h"
#include "flags_output.h"
#include "flags_view.h"

extern char** environ;

namespace drlf::cli {
namespace {

struct SweepOptions {
  std::string input, output, depths, disparities, fps = "8";
  bool no_movie = false;
  LoaderFlags loader;
  ViewFlags view;
  OutputFlags out;
};

struct Frame {
  double depth = 0, disparity = 0;
  ViewFocus focus;  // the plane parallel to C at that depth or disparity
};

std::vector<std::string> SplitColon(const std::string& s) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t p = s.find(':', start);
    parts.push_back(s.substr(start, p == std::string::npos ? std::string::npos : p - start));
    if (p == std::string::npos) return parts;
    start = p + 1;
  }
}

// t in [0, 1] for frame i of n.
double Fraction(int i, int n) { return n == 1 ? 0.0 : static_cast<double>(i) / (n - 1); }

std::vector<Frame> PlanFrames(const SweepOptions& opt, const LightField& lf, std::string* mode) {
  std::vector<Frame> frames;
  if (!opt.depths.empty()) {
    const auto parts = SplitColon(opt.depths);
    if (parts.size() != 3)
      ThrowUsageError("--depths: expected NEAR:FAR:COUNT, got '{}'", opt.depths);
    const double near = ParsePositive("--depths", parts[0], 1e12);
    double far = std::numeric_limits<double>::infinity();
    if (parts[1] != "inf") far = ParsePositive("--depths", parts[1], 1e12);
    const int n = ParseInt("--depths", parts[2], 1, 10000);
    // Uniform in inverse depth, which is uniform in disparity (Section 4.2).
    const double qn = 1.0 / near, qf = std::isinf(far) ? 0.0 : 1.0 / far;
    for (int i = 0; i < n; ++i) {
      const double q = qn + (qf - qn) * Fraction(i, n);
      const double z = q == 0 ? std::numeric_limits<double>::infinity() : 1.0 / q;
      frames.push_back({z, lf.disparity_model().DisparityFromDepth(z), FocusDepth{z}});
    }
    *mode = "depths";
    return frames;
  }
  double a, b;
  int n = 16;
  if (!opt.disparities.empty()) {
    const auto parts = SplitColon(opt.disparities);
    if (parts.size() != 3)
      ThrowUsageError("--disparities: expected A:B:COUNT, got '{}'", opt.disparities);
    a = ParseNumber("--disparities", parts[0]);
    b = ParseNumber("--disparities", parts[1]);
    if (std::abs(a) > 1e6 || std::abs(b) > 1e6)
      ThrowUsageError("--disparities: '{}' is out of range", opt.disparities);
    n = ParseInt("--disparities", parts[2], 1, 10000);
  } else {
    const FocusRange r = SuggestFocusRange(lf);
    a = r.near_disparity;
    b = r.far_disparity;
    DRLF_LOG_INFO("sweeping the suggested focus range, disparities {:.4g} .. {:.4g} in {} frames",
                  a, b, n);
  }
  for (int i = 0; i < n; ++i) {
    const double d = a + (b - a) * Fraction(i, n);
    frames.push_back({lf.disparity_model().DepthFromDisparity(d), d, FocusDisparity{d}});
  }
  *mode = "disparities";
  return frames;
}

// The ffmpeg on PATH, or empty.
std::string FindFfmpeg() {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::string p = path;
  size_t start = 0;
  while (start <= p.size()) {
    const size_t end = p.find(':', start);
    std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/ffmpeg";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return {};
}

// Runs a program without a shell, stdin and stdout on /dev/null; returns its exit status, or -1
// when it could not be started or was killed.
int RunProgram(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Makes sweep.gif (forth and back, looping) and sweep.mp4 from the frames; warns and goes on when
// ffmpeg is missing or fails. Returns the files made.
std::vector<std::string> MakeMovies(const fs::path& dir, const std::string& pattern, int fps,
                                    int frames) {
  std::vector<std::string> made;
  const std::string ffmpeg = FindFfmpeg();
  if (ffmpeg.empty()) {
    DRLF_LOG_WARN(
        "ffmpeg not found on PATH: skipping sweep.gif and sweep.mp4 (apt-get install ffmpeg)");
    return made;
  }
  const std::string input = (dir / pattern).string();
  const std::string rate = std::to_string(fps);
  const std::vector<std::string> common = {ffmpeg,  "-nostdin", "-hide_banner", "-loglevel",
                                           "error", "-y",       "-framerate",   rate,
                                           "-i",    input};
  // Forth and back so the loop has no jump; one palette for the whole animation.
  const std::string gif_filter =
      frames > 2 ? "[0:v]split[f][r0];[r0]reverse,trim=start_frame=1,setpts=PTS-STARTPTS[r];"
                   "[f][r]concat=n=2:v=1[c];[c]split[a][b];[a]palettegen=stats_mode=diff[p];"
                   "[b][p]paletteuse=dither=bayer:bayer_scale=3"
                 : "[0:v]split[a][b];[a]palettegen[p];[b][p]paletteuse";
  std::vector<std::string> gif = common;
  for (const char* a : {"-filter_complex", gif_filter.c_str(), "-loop", "0"}) gif.emplace_back(a);
  gif.push_back((dir / "sweep.gif").string());
  if (RunProgram(gif) == 0)
    made.push_back("sweep.gif");
  else
    DRLF_LOG_WARN("ffmpeg could not make sweep.gif; the frames are still written");

  std::vector<std::string> mp4 = common;
  for (const char* a : {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt",
                        "yuv420p", "-crf", "20", "-movflags", "+faststart"})
    mp4.emplace_back(a);
  mp4.push_back((dir / "sweep.mp4").string());
  if (RunProgram(mp4) == 0)
    made.push_back("sweep.mp4");
  else
    DRLF_LOG_WARN("ffmpeg could not make sweep.mp4; the frames are still written");
  return made;
}

nlohmann::json JsonNumber(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

void RunSweep(SweepOptions& opt) {
  CatchInterrupts();
  opt.view.Validate();
  opt.out.Validate();
  if (!opt.depths.empty() && !opt.disparities.empty())
    ThrowUsageError("--depths and --disparities exclude each other: give one range");
  const int fps = ParseInt("--fps", opt.fps, 1, 120);
  CheckOutputFolder(opt.output, OutputFolderPolicy());

  // One session for the frames: the renderer (an OpenGL context) is made once.
  CliViewSession session(opt.view,
                         std::make_shared<const LightField>(opt.view.Load(opt.input, opt.loader)));
  const LightField& lf = session.light_field();
  std::string mode;
  const std::vector<Frame> frames = PlanFrames(opt, lf, &mode);
  // Frame i is the command line's view with the sweep's plane i as its focus.
  const View view = opt.view.ViewFor(lf);
  auto frame_view = [&](size_t i) {
    View v = view;
    v.focus = frames[i].focus;
    return v;
  };
  // The first frame checks the view before anything is written; its camera and aperture are every
  // frame's.
  const ResolvedView first = session.Resolve(frame_view(0));
  const DesiredCamera& camera = first.camera;
  const RenderSettings& settings = first.settings;
  DRLF_LOG_INFO("aperture: {}", first.aperture_description);

  const int digits = std::max<int>(3, static_cast<int>(std::to_string(frames.size() - 1).size()));
  auto frame_name = [&](size_t i) { return fmt::format("frame_{:0{}d}.png", i, digits); };

  StagedFolder staged(opt.output, OutputFolderPolicy());
  const fs::path png_example = staged.path() / "frame.png";
  const WriteOptions write = opt.out.ForColor(lf, png_example);
  opt.out.WarnUnused(png_example);

  nlohmann::json list = nlohmann::json::array();
  const auto start = std::chrono::steady_clock::now();
  {
    Progress progress("rendering frames", static_cast<int64_t>(frames.size()));
    for (size_t i = 0; i < frames.size(); ++i) {
      // Stop between frames on Ctrl-C, so that the staged folder is removed (no partial output).
      if (Interrupted()) ThrowInputError("interrupted; {} left unchanged", opt.output);
      const RenderOutput result = session.Render(session.Resolve(frame_view(i)));
      WriteImage(staged.path() / frame_name(i), result.color, write);
      list.push_back({{"index", i},
                      {"file", frame_name(i)},
                      {"depth", JsonNumber(frames[i].depth)},
                      {"disparity", frames[i].disparity}});
      progress.Advance();
    }
    progress.Finish();
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  DRLF_LOG_INFO("rendered {} frames of {}x{} in {:.2f} s", frames.size(), camera.width(),
                camera.height(), secs);

  std::vector<std::string> movies;
  if (!opt.no_movie)
    movies = MakeMovies(staged.path(), fmt::format("frame_%0{}d.png", digits), fps, frames.size());

  nlohmann::json j;
  j["light_field"] = opt.input;
  j["range"] = mode;
  const ViewAperture& va = view.aperture;
  j["aperture"] = {
      {"shape", va.shape == ApertureShape::kImage ? va.image.string() : ToString(va.shape)},
      {"size", settings.aperture.size()},
      {"vignetting", ToString(settings.vignetting)}};
  const Mat34& P = camera.projection().pixel_from_world();
  j["camera"] = {{"width", camera.width()},
                 {"height", camera.height()},
                 {"P",
                  {{P(0, 0), P(0, 1), P(0, 2), P(0, 3)},
                   {P(1, 0), P(1, 1), P(1, 2), P(1, 3)},
                   {P(2, 0), P(2, 1), P(2, 2), P(2, 3)}}}};
  j["fps"] = fps;
  j["frames"] = list;
  j["movies"] = movies;
  {
    std::ofstream f(staged.path() / "sweep.json");
    f << j.dump(2) << "\n";
    f.close();
    if (!f) ThrowInputError("{}: cannot write sweep.json", opt.output);
  }
  staged.Commit();
  DRLF_LOG_INFO("wrote {} frames, sweep.json{} to {}", frames.size(),
                movies.empty() ? "" : ", " + fmt::format("{}", fmt::join(movies, ", ")),
                opt.output);
}

}  // namespace

Command AddSweepCommand(CLI::App& parent) {
  auto [app, opt] = NewLightFieldSubcommand<SweepOptions>(
      parent, "sweep",
      "Render a focal stack over a depth or disparity range, with a GIF and MP4 of it");
  app->add_option(
         "-o,--output", opt->output,
         "Output folder (created; holds frame_000.png ..., sweep.json, sweep.gif, sweep.mp4)")
      ->type_name("DIR")
      ->required()
      ->group("Output");
  app->add_option(
         "--depths", opt->depths,
         "Focus on COUNT planes from depth NEAR to FAR ('inf' allowed), spaced uniformly in "
         "inverse depth (= uniformly in disparity)")
      ->type_name("NEAR:FAR:COUNT")
      ->group("Focus");
  app->add_option("--disparities", opt->disparities,
                  "Focus on COUNT planes from disparity A to B, spaced uniformly")
      ->type_name("A:B:COUNT")
      ->group("Focus");
  app->add_option("--fps", opt->fps, "Frames per second of the GIF and MP4")
      ->type_name("N")
      ->default_str("8")
      ->group("Output");
  app->add_flag("--no-movie", opt->no_movie, "Do not call ffmpeg; write frames and sweep.json only")
      ->group("Output");
  opt->out.Add(app);
  ViewGroups groups;
  groups.focus = false;  // the sweep's own planes focus each frame
  opt->view.Add(app, groups);
  opt->loader.Add(app);
  app->footer(
      R"(Without --depths or --disparities the sweep covers the suggested focus range of `drlf info` in 16
frames. With --view, the view file's camera, aperture, excluded views and renderer are used and
its focus is replaced by the sweep's planes. The GIF and MP4 need ffmpeg; without it drlf warns and writes the frames only. The folder
appears complete or not at all.

Examples:
  drlf sweep sample -o stack --depths 14:110:24 --aperture disc --aperture-size 8
  drlf sweep sample -o stack --disparities 24:3:12 --fps 6
  drlf sweep sample -o stack --depths 20:inf:10 --position 0,0,-20 --size 640x480 --no-movie
  drlf sweep sample -o stack --depths 14:110:48 --aperture-size 8 --renderer gl   # on the GPU
  drlf sweep sample -o stack --view v.json --depths 14:110:24   # a view file's camera and aperture
  drlf sweep ../shared/data/hci-backgammon -o hci-stack --disparities 1:-2:16 \
      --aperture gaussian --aperture-size 6)");
  return {app, [opt = opt] { RunSweep(*opt); }};
}

}  // namespace drlf::cli
