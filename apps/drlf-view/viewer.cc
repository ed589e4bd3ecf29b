// drlf-view's window: GLFW events, ImGui panels, the render and load workers, the frame loop.

#include "viewer.h"

#include <epoxy/gl.h>
// GLFW after epoxy, which provides the GL declarations.
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <fmt/format.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>
#include <variant>
#include <vector>

#include "camera_path.h"
#include "drlf/analysis/autofocus.h"
#include "drlf/analysis/depth_from_focus.h"
#include "drlf/analysis/multifocal.h"
#include "drlf/analysis/radiance.h"
#include "drlf/analysis/scores.h"
#include "drlf/analysis/visualize.h"
#include "drlf/image/color.h"
#include "drlf/image/image_io.h"
#include "drlf/lightfield/cache.h"
#include "drlf/lightfield/focus_range.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/rayspace/epi.h"
#include "drlf/render/coherent.h"
#include "drlf/render/gl/gl_context.h"
#include "drlf/render/gl/gl_renderer.h"
#include "drlf/render/render.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"
#include "drlf/util/parallel.h"
#include "drlf/util/progress.h"
#include "drlf/view/view.h"
#include "drlf/view/view_file.h"
#include "look_inside.h"
#include "navigation.h"
#include "script.h"

namespace drlf::viewer {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// ---- Load progress, from drlf's progress bars (util/progress.h) on the loader's threads.
std::atomic<int64_t> g_progress_done{0}, g_progress_total{0};
void OnProgress(const std::string&, int64_t done, int64_t total) {
  g_progress_done = done;
  g_progress_total = total;
}

// Click-to-focus and auto-focus sweep this many planes over the suggested focus range, uniform in
// disparity (docs/viewer.md).
constexpr int kFocusPlanes = 32;
// Previews with fewer cameras keep every second camera of the grid in s and t (a quarter of them)
// when the aperture holds at least this many, with renormalised vignetting (raw weights would
// darken by the cameras left out).
constexpr int kFewerCamerasMin = 32;
// Input counts as active this long after the last event.
constexpr double kInputSettleMs = 150.0;

// ---- Display: a linear-light texture drawn full-window, encoded to sRGB in the shader
// (docs/conventions.md: blend linear, encode on output).
const char* kDisplayVs = R"(#version 410 core
out vec2 uv;
void main() {
  vec2 p = vec2((gl_VertexID & 1) != 0 ? 1.0 : -1.0, (gl_VertexID & 2) != 0 ? 1.0 : -1.0);
  uv = vec2(0.5 * p.x + 0.5, 0.5 - 0.5 * p.y);  // image row 0 at the top of the window
  gl_Position = vec4(p, 0.0, 1.0);
})";
const char* kDisplayFs = R"(#version 410 core
in vec2 uv;
out vec4 color;
uniform sampler2D frame;
uniform bool encode;  // linear light (the gl renderers' frames); else sRGB codes already
float Encode(float c) {
  c = clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}
void main() {
  vec3 c = texture(frame, uv).rgb;
  color = encode ? vec4(Encode(c.r), Encode(c.g), Encode(c.b), 1.0) : vec4(c, 1.0);
})";

GLuint CompileProgram(const char* vs, const char* fs) {
  auto compile = [](GLenum type, const char* src) {
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[1024];
      glGetShaderInfoLog(s, sizeof log, nullptr, log);
      throw GlError(std::string("display shader: ") + log);
    }
    return s;
  };
  GLuint p = glCreateProgram();
  GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  return p;
}

// Linear light to 8-bit sRGB codes through a table over 2^16 steps of [0, 1]: below the steepest
// part of the curve (12.92 codes per unit near 0) a step moves the code by under 0.05.
const uint8_t* SrgbEncodeTable() {
  static const std::vector<uint8_t> table = [] {
    std::vector<uint8_t> t(65536);
    for (int i = 0; i < 65536; ++i)
      t[i] = static_cast<uint8_t>(EncodeToCode(i / 65535.0f, ColorEncoding::kSRGB, 255));
    return t;
  }();
  return table.data();
}

// The frame as RGBA8 sRGB codes (what the window shows; a quarter of the float upload).
void EncodeFrame(const Image& color, std::vector<uint8_t>* rgba) {
  const int w = color.width(), h = color.height();
  rgba->resize(static_cast<size_t>(w) * h * 4);
  const uint8_t* lut = SrgbEncodeTable();
  ParallelFor(0, h, [&](int64_t y) {
    const float* src = color.data<float>() + static_cast<size_t>(y) * w * 3;
    uint8_t* dst = rgba->data() + static_cast<size_t>(y) * w * 4;
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        const float v = std::clamp(src[3 * x + c], 0.0f, 1.0f);
        dst[4 * x + c] = lut[static_cast<int>(v * 65535.0f + 0.5f)];
      }
      dst[4 * x + 3] = 255;
    }
  });
}

const char* kShapeNames[] = {"box", "tent", "gaussian", "disc"};
const ApertureShape kShapes[] = {ApertureShape::kBox, ApertureShape::kTent,
                                 ApertureShape::kGaussian, ApertureShape::kDisc};
// The centre data camera's focal length and horizontal field of view (Section 9.2's panel).
struct DataFocal {
  double px = 0, fov_deg = 0;
};
DataFocal CentreDataFocal(const LightField& lf) {
  Mat3 K, R;
  Vec3 t;
  lf.camera(lf.CentreCamera()).projection.Decompose(&K, &R, &t);
  return {K(0, 0), 2 * std::atan(0.5 * lf.width() / K(0, 0)) * 180 / M_PI};
}

const ViewRenderer kRenderers[] = {ViewRenderer::kCoherent, ViewRenderer::kGl,
                                   ViewRenderer::kGlAccumulate};

// ---- The render worker: one thread, one pending request (the newest wins), one finished frame.
struct RenderRequest {
  std::shared_ptr<const LightField> lf;
  View view;  // its camera given explicitly (the frame's camera, possibly reduced)
  uint64_t generation = 0;
  uint64_t focus_serial = 0;
  double scale = 1;
  int camera_stride = 1;  // a preview with every camera_stride-th camera of the grid in s and t
};

struct RenderResult {
  RenderOutput out;
  std::vector<uint8_t> rgba;  // out.color as sRGB codes
  uint64_t generation = 0;
  double scale = 1;
  int camera_stride = 1;
  int cameras = 0;  // cameras in the aperture at the frame's central pixel
  double ms = 0;
  std::string error;
  std::string path;  // the coherent path taken
  // A plane set's scores (Section 4.3), when the view's focus is one: the same set while the
  // focus is unchanged.
  std::shared_ptr<const ScoredPlaneSet> scores;
  std::shared_ptr<const FocalSurface> focal;  // the frame's focal surface
};

class RenderWorker {
 public:
  RenderWorker() : thread_([this] { Loop(); }) {}
  ~RenderWorker() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  void Submit(RenderRequest r) {
    {
      std::lock_guard lock(mutex_);
      pending_ = std::move(r);
    }
    cv_.notify_all();
  }
  bool busy() const {
    std::lock_guard lock(mutex_);
    return pending_.has_value() || working_;
  }
  // Takes the finished frame, if any, swapping buffers with *into (whose images are reused).
  bool Take(RenderResult* into) {
    std::lock_guard lock(mutex_);
    if (!done_) return false;
    std::swap(*into, ready_);
    done_ = false;
    return true;
  }
  // Blocks until no request is pending or rendering (the benchmark's frame loop).
  void Wait() {
    std::unique_lock lock(mutex_);
    idle_cv_.wait(lock, [&] { return !pending_ && !working_; });
  }

 private:
  void Loop() {
    RenderResult work;
    std::shared_ptr<const FocalSurface> focal;
    std::shared_ptr<const ScoredPlaneSet> scores;
    uint64_t focal_serial = ~uint64_t{0};
    const LightField* focal_lf = nullptr;
    for (;;) {
      RenderRequest req;
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [&] { return stop_ || pending_; });
        if (stop_) return;
        req = std::move(*pending_);
        pending_.reset();
        working_ = true;
      }
      const auto t0 = Clock::now();
      work.error.clear();
      try {
        ValidateView(req.view);
        const DesiredCamera camera = ResolveViewCamera(*req.lf, req.view.camera);
        RenderSettings settings;
        settings.excluded = ResolveViewExcluded(*req.lf, req.view);
        // A plane set is scored once per focus, not once per frame; a depth map seen by the
        // desired camera follows the camera.
        const auto* map = std::get_if<FocusMap>(&req.view.focus);
        if (!focal || focal_serial != req.focus_serial || focal_lf != req.lf.get() ||
            (map && !map->camera)) {
          std::string description;
          std::optional<ScoredPlaneSet> set;
          focal = std::make_shared<const FocalSurface>(ResolveViewFocus(
              *req.lf, camera, req.view.focus, settings.excluded, &description, &set));
          scores = set ? std::make_shared<const ScoredPlaneSet>(std::move(*set)) : nullptr;
          focal_serial = req.focus_serial;
          focal_lf = req.lf.get();
        }
        settings.focal = *focal;
        if (req.camera_stride > 1) {
          // Fewer cameras (after the focal surface, which a plane set scores with them all):
          // keep the grid's cameras on the stride's lattice through the camera nearest the
          // aperture centre, so the centre of the aperture keeps its camera.
          const Ray ray = camera.RayThroughPixel(camera.width() / 2, camera.height() / 2);
          const auto st = req.lf->surface().Intersect(ray);
          const int anchor = NearestDataCamera(*req.lf, st ? *st : Vec2::Zero());
          const auto& a = req.lf->camera(anchor).grid;
          if (settings.excluded.empty()) settings.excluded.assign(req.lf->size(), 0);
          for (size_t i = 0; i < req.lf->size(); ++i) {
            const auto& g = req.lf->camera(i).grid;
            if (a && g &&
                ((g->row - a->row) % req.camera_stride != 0 ||
                 (g->col - a->col) % req.camera_stride != 0))
              settings.excluded[i] = 1;
          }
        }
        work.scores = scores;
        work.focal = focal;
        settings.aperture = ResolveViewAperture(req.view.aperture);
        settings.vignetting = req.view.aperture.vignetting;
        settings.shrink_aperture = req.view.aperture.shrink_at_edge;
        if (const auto* set = std::get_if<FocusPlaneSet>(&req.view.focus))
          settings.n_best = set->n_best;
        work.path = ToString(CoherentPathFor(*req.lf, camera, settings));
        work.cameras = CamerasInAperture(*req.lf, camera, settings);
        RenderCoherent(*req.lf, camera, settings, &work.out);
        EncodeFrame(work.out.color, &work.rgba);
      } catch (const std::exception& e) {
        work.error = e.what();
        focal.reset();
        scores.reset();
        work.scores.reset();
        work.focal.reset();
      }
      work.generation = req.generation;
      work.scale = req.scale;
      work.camera_stride = req.camera_stride;
      work.ms = MsSince(t0);
      {
        std::lock_guard lock(mutex_);
        std::swap(work, ready_);
        done_ = true;
        working_ = false;
      }
      idle_cv_.notify_all();
      glfwPostEmptyEvent();  // wake the UI thread (GLFW allows this from any thread)
    }
  }

  mutable std::mutex mutex_;
  std::condition_variable cv_, idle_cv_;
  std::optional<RenderRequest> pending_;
  RenderResult ready_;
  bool done_ = false, working_ = false, stop_ = false;
  std::thread thread_;
};

// A job on its own thread whose result the UI thread polls (loading, focus searches).
template <typename T>
class Job {
 public:
  ~Job() {
    if (thread_.joinable()) thread_.join();
  }
  bool running() const { return running_; }
  void Join() {
    if (thread_.joinable()) thread_.join();
  }
  void Start(std::function<T()> fn) {
    if (thread_.joinable()) thread_.join();
    running_ = true;
    ready_ = false;
    thread_ = std::thread([this, fn = std::move(fn)] {
      T result;
      std::string error;
      try {
        result = fn();
      } catch (const std::exception& e) {
        error = e.what();
      }
      std::lock_guard lock(mutex_);
      result_ = std::move(result);
      error_ = std::move(error);
      ready_ = true;
      glfwPostEmptyEvent();
    });
  }
  // The finished result, once: true with *result or *error set.
  bool Poll(T* result, std::string* error) {
    std::lock_guard lock(mutex_);
    if (!ready_) return false;
    ready_ = false;
    running_ = false;
    *result = std::move(result_);
    *error = std::move(error_);
    return true;
  }

 private:
  std::thread thread_;
  std::mutex mutex_;
  std::atomic<bool> running_{false};
  bool ready_ = false;
  T result_{};
  std::string error_;
};

struct FocusResult {
  std::string kind;  // "click" or "region"
  bool found = false;
  double disparity = 0, depth = 0;
  Vec3 p_world = Vec3::Zero();
  double x = 0, y = 0;              // click
  PixelRegion region;               // region
  double plane_step_disparity = 0;  // spacing of the swept planes
};

enum class DragMode { kNone, kPan, kDolly, kRotate, kRegion };

// What the focus controls set (docs/viewer.md, "Focus"): a plane parallel to C at the slider's
// disparity (tilted by two angles when tilted_), the plane through three clicked points
// (Fig. 4-7), a scored plane set (multi-focal, Section 4.3), a depth or disparity map, or a view
// file's focal surface that the controls cannot express (kept until the focus changes).
enum class FocusMode { kPlane, kPoints, kPlaneSet, kMap, kFile };

// The name of a view's focus type, as view.json writes it.
const char* FocusTypeName(const ViewFocus& f) {
  static const char* kNames[] = {"default", "depth",     "disparity", "plane",
                                 "points",  "depth_map", "plane_set"};
  if (const auto* m = std::get_if<FocusMap>(&f))
    return m->disparity ? "disparity_map" : "depth_map";
  return kNames[f.index()];
}

class App {
 public:
  explicit App(const ViewerOptions& o) : opt_(o) {}
  ~App();
  int Run();

  // The input handlers, called by the GLFW callbacks (after ImGui has had its say) and by the
  // script with the same arguments. Positions are in framebuffer pixels.
  void OnMouseButton(int button, int action, int mods, double x, double y);
  // over_ui: the cursor is over a panel (it then moves no look-inside ray).
  void OnCursor(double x, double y, bool over_ui = false);
  void OnScroll(double steps, int mods);
  void OnKey(int key, int action, int mods);
  void OnDrop(const std::vector<std::string>& paths);

  GLFWwindow* window() const { return window_; }

 private:
  bool InitWindow();
  void StartLoad(const std::string& path);
  void PollJobs();
  void ApplyLoaded(std::shared_ptr<LightField> lf);
  void SetDefaultView();
  void AdoptView(const View& view);
  void Changed(bool focus_changed = false);
  void RequestFrame(bool force = false);
  void DrawFrame();
  void DrawUi();
  void DrawHelp();
  void UploadFrame(const RenderResult& r);
  bool RenderGl(double scale);
  bool ExactOnScreen() const;
  bool Busy() const;
  DesiredCamera FrameCamera(double scale = 1) const;
  View ViewOfFrame(double scale = 1) const;
  void SetStatus(const std::string& s, bool error = false);
  // The view's excluded cameras as a mask into *excluded; false (the reason on screen) when the
  // view names a camera the light field lacks.
  bool ExcludedOrReport(std::vector<uint8_t>* excluded);
  void Screenshot(const fs::path& path, bool overwrite);
  void SaveView(const fs::path& path, bool overwrite);
  void LoadViewFile(const fs::path& path);
  void SaveStatus(const fs::path& path);
  void FocusAtPixel(double x, double y);
  void RegionFocus(PixelRegion region);
  void FocusStep(double notches);
  void SnapTo(int camera);
  void SetFocusDisparity(double d);
  void SetFocusMode(FocusMode mode);
  void UpdateFocusFromUi();
  void UpdateScoreTextures();
  void DrawScores();
  void StartPickingPoints();
  void PickedPoint(const FocusResult& f, bool finite);
  void FocusOnMap(FocusMap map);
  void FocusOnMapFile(const fs::path& file);
  void StartDepthFromFocus();
  void UpdateLookInside();
  void SetImageAperture(const fs::path& file, bool quiet = false);
  // Section 9.2: the data cameras' focal lengths times `scale` (the loaded set's, base_lf_'s).
  void SetDataFocalScale(double scale);
  void UseDataCameras(const ViewDataCameras& d);
  struct ApertureCamera {
    int index = 0;
    double weight = 0;  // normalised as the render normalises (raw or renormalised)
  };
  // The cameras the aperture uses for the inset's ray (the look-inside ray, else the frame's
  // central pixel) and where that ray crosses C; false when it does not cross C.
  bool ApertureCameras(Vec2* st0, std::vector<ApertureCamera>* cameras) const;
  void DrawApertureInset();
  // The view's aperture filter, resolved once per frame generation (an image aperture is read
  // from its file only when the view changes).
  const Aperture& InsetAperture() const;
  mutable uint64_t inset_aperture_gen_ = 0;
  mutable Aperture inset_aperture_;
  void SaveEpi(const fs::path& path);
  void AddKeyView();
  void LoadCameraPath(const fs::path& file);
  void SaveCameraPath(const fs::path& file, bool overwrite);
  void ApplyKey(const KeyView& k);
  void StepPlayback();
  bool StartExport(const fs::path& target, bool overwrite);
  void DrawLookInside();
  bool StepScript();
  int RunBench();

  ViewerOptions opt_;
  GLFWwindow* window_ = nullptr;
  bool gl43_ = false;
  int fb_w_ = 0, fb_h_ = 0;

  // The light field and the view.
  std::shared_ptr<const LightField> lf_;
  // The light field as loaded; lf_ is it with the view's data cameras (ScaleDataFocalLengths),
  // sharing its pixels, scaled by lf_scale_.
  std::shared_ptr<const LightField> base_lf_;
  double lf_scale_ = 1.0;
  DataFocal data_focal_;  // lf_'s centre camera, for the panel
  std::string lf_path_;
  Job<std::shared_ptr<LightField>> load_;
  std::string loading_path_;
  std::optional<View> pending_view_;  // --view: applied to the first light field loaded
  View view_;
  NavCamera nav_;
  FocusRange range_;
  bool tilted_ = false;
  double focus_disparity_ = 0, tilt_s_deg_ = 0, tilt_t_deg_ = 0;
  FocusMode focus_mode_ = FocusMode::kPlane;
  std::array<Vec3, 3> points_;     // kPoints: the plane's three points
  std::vector<Vec3> picking_;      // three-point mode: the points clicked so far
  bool picking_points_ = false;    // the next clicks pick the plane's points
  FocusPlaneSet plane_set_ = [] {  // kPlaneSet: the multi-focal parameters
    FocusPlaneSet s;
    s.count = 16;
    s.squash_to = 4;  // Fig. 4-13: 16 planes squashed to 4
    // Section 4.3's score, the radiance variance: its sweep runs in SIMD lanes (a 16-plane set of
    // 81 views of 512x512 in about 0.1 s); the trimmed cost about the median (the view file's
    // default) takes seconds per set.
    s.cost = ColorCost::kVariance;
    return s;
  }();
  FocusMap map_;  // kMap
  // The map panel: a file, what it holds, and the data camera that sees it (empty: the desired
  // camera); the default camera is the centre camera, which `drlf depth` estimates by default.
  char map_field_[1024] = "";
  char map_camera_field_[64] = "";
  bool map_is_disparity_ = true;
  Job<std::shared_ptr<const Image>> depth_job_;  // depth from focus
  uint64_t generation_ = 1, focus_serial_ = 1;

  // Frames.
  std::unique_ptr<RenderWorker> worker_;
  RenderResult frame_;
  uint64_t submitted_gen_ = 0;
  double submitted_scale_ = 0;
  int submitted_stride_ = 0, shown_stride_ = 1;
  int cameras_full_ = 0;  // cameras in the aperture of the last exact frame
  // Every kind of preview shown: (scale, camera stride, cameras in the aperture).
  std::vector<std::array<double, 3>> previews_;
  uint64_t shown_gen_ = 0;
  double shown_scale_ = 0;
  double last_exact_ms_ = 0, last_render_ms_ = 0, frame_ms_ = 0;
  std::string render_path_;
  bool render_error_ = false;
  GLuint texture_ = 0, program_ = 0, vao_ = 0;
  int tex_w_ = 0, tex_h_ = 0;
  std::unique_ptr<GlRenderer> gl_;
  const LightField* gl_lf_ = nullptr;
  GLuint gl_texture_ = 0;  // the GL renderer's frame (owned by it)

  // The score view: a plane set's score textures (white: likely), and the best plane per pixel.
  std::shared_ptr<const ScoredPlaneSet> scores_;
  std::vector<GLuint> score_textures_;  // one per plane, then the best-plane map
  int score_w_ = 0, score_h_ = 0;
  int score_plane_ = -1;  // shown: a plane, or -1 for the best plane per pixel
  bool show_scores_ = true;
  std::shared_ptr<const FocalSurface> focal_;  // the exact frame's focal surface

  // Look inside (I): the ray under the cursor. Its radiance image and colour cube (Fig. 4-12),
  // and the EPI of the row of cameras nearest the desired camera at the image row where the ray's
  // focal point lies in the row's nearest camera, raw and sheared by the focus there (Ch. 5).
  // The camera path: key views, playback, export (a job: frames rendered off the UI thread).
  std::vector<KeyView> keys_;
  float seconds_per_key_ = 2, path_fps_ = 25;
  bool playing_ = false;
  Clock::time_point play_start_;
  char export_field_[1024] = "path.mp4";
  char camera_path_field_[1024] = "camera_path.json";
  bool camera_path_loaded_ = false;  // --camera-path, once
  bool export_force_ = false;
  Job<std::string> export_job_;
  std::shared_ptr<std::atomic<int>> export_done_ = std::make_shared<std::atomic<int>>(0);
  // Set when the window closes: the export stops after its current frame and leaves nothing.
  std::shared_ptr<std::atomic<bool>> export_cancel_ = std::make_shared<std::atomic<bool>>(false);
  int export_total_ = 0;
  bool export_started_ = false;  // scripted mode: --export-path started
  bool show_inset_ = false;      // K: the camera surface with the aperture's cameras
  char aperture_field_[1024] = "";
  bool look_inside_ = false;
  double hover_x_ = -1, hover_y_ = -1;
  uint64_t look_gen_ = 0;  // the frame the look-inside pictures are of
  double look_x_ = -1, look_y_ = -1;
  LookInside look_;
  GLuint look_textures_[4] = {0, 0, 0, 0};  // radiance cells, colour cube, EPI, sheared EPI
  int look_sizes_[4][2] = {};

  // Input.
  DragMode drag_ = DragMode::kNone;
  double press_x_ = 0, press_y_ = 0, last_x_ = 0, last_y_ = 0;
  bool moved_ = false;
  Clock::time_point last_input_ = Clock::now() - std::chrono::seconds(10);
  bool show_ui_ = true, show_help_ = false;
  bool rotate_about_point_ = false;  // right-drag orbits pivot_ (Fig. 9-1's "Rotate About...")
  std::optional<Vec3> pivot_;        // where the last click-to-focus met the scene

  // Focus searches.
  Job<FocusResult> focus_job_;
  std::vector<FocusResult> focus_results_;

  // Messages.
  std::string status_;
  bool status_error_ = false;
  std::vector<std::string> messages_;
  char path_field_[1024] = "";
  char view_field_[1024] = "view.json";

  // Script.
  std::vector<ScriptEvent> script_;
  size_t script_pos_ = 0;
  Clock::time_point wait_until_ = Clock::now();
  bool script_done_ = false;
};

App* AppOf(GLFWwindow* w) { return static_cast<App*>(glfwGetWindowUserPointer(w)); }

// Window pixels to framebuffer pixels (they differ on HiDPI screens).
void ToFramebuffer(GLFWwindow* w, double* x, double* y) {
  int ww, wh, fw, fh;
  glfwGetWindowSize(w, &ww, &wh);
  glfwGetFramebufferSize(w, &fw, &fh);
  if (ww > 0 && wh > 0) {
    *x *= static_cast<double>(fw) / ww;
    *y *= static_cast<double>(fh) / wh;
  }
}

void MouseButtonCallback(GLFWwindow* w, int button, int action, int mods) {
  ImGui_ImplGlfw_MouseButtonCallback(w, button, action, mods);
  // A press over a panel belongs to ImGui; a release always reaches the app (ending its drag).
  if (action == GLFW_PRESS && ImGui::GetIO().WantCaptureMouse) return;
  double x, y;
  glfwGetCursorPos(w, &x, &y);
  ToFramebuffer(w, &x, &y);
  AppOf(w)->OnMouseButton(button, action, mods, x, y);
}
void CursorCallback(GLFWwindow* w, double x, double y) {
  ToFramebuffer(w, &x, &y);
  AppOf(w)->OnCursor(x, y, ImGui::GetIO().WantCaptureMouse);
}
void ScrollCallback(GLFWwindow* w, double dx, double dy) {
  ImGui_ImplGlfw_ScrollCallback(w, dx, dy);
  if (ImGui::GetIO().WantCaptureMouse) return;
  int mods = 0;
  if (glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) || glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT))
    mods |= GLFW_MOD_SHIFT;
  if (glfwGetKey(w, GLFW_KEY_LEFT_CONTROL) || glfwGetKey(w, GLFW_KEY_RIGHT_CONTROL))
    mods |= GLFW_MOD_CONTROL;
  AppOf(w)->OnScroll(dy, mods);
}
void KeyCallback(GLFWwindow* w, int key, int scancode, int action, int mods) {
  ImGui_ImplGlfw_KeyCallback(w, key, scancode, action, mods);
  if (ImGui::GetIO().WantCaptureKeyboard) return;
  AppOf(w)->OnKey(key, action, mods);
}
void CharCallback(GLFWwindow* w, unsigned int c) { ImGui_ImplGlfw_CharCallback(w, c); }
void DropCallback(GLFWwindow* w, int count, const char** paths) {
  AppOf(w)->OnDrop(std::vector<std::string>(paths, paths + count));
}
void FocusCallback(GLFWwindow* w, int focused) { ImGui_ImplGlfw_WindowFocusCallback(w, focused); }
void EnterCallback(GLFWwindow* w, int entered) { ImGui_ImplGlfw_CursorEnterCallback(w, entered); }

// ---- App.

App::~App() {
  worker_.reset();
  // Jobs still running (a load, a focus search) finish before GLFW goes; they post to it.
  load_.Join();
  focus_job_.Join();
  depth_job_.Join();
  *export_cancel_ = true;
  export_job_.Join();
  if (window_) {
    glfwMakeContextCurrent(window_);
    gl_.reset();
    if (texture_) glDeleteTextures(1, &texture_);
    if (!score_textures_.empty())
      glDeleteTextures(static_cast<GLsizei>(score_textures_.size()), score_textures_.data());
    if (look_textures_[0]) glDeleteTextures(4, look_textures_);
    if (program_) glDeleteProgram(program_);
    if (vao_) glDeleteVertexArrays(1, &vao_);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window_);
  }
  glfwTerminate();
}

bool App::InitWindow() {
  glfwSetErrorCallback([](int code, const char* what) {
    std::fprintf(stderr, "drlf-view: GLFW error %d: %s\n", code, what);
  });
  if (!glfwInit()) {
    std::fprintf(stderr,
                 "drlf-view: error: cannot open a window (no display? run it under xvfb-run)\n");
    return false;
  }
  int w = opt_.width > 0 ? opt_.width : 1024, h = opt_.height > 0 ? opt_.height : 768;
  if (!opt_.view_file.empty() && opt_.width == 0) {
    // Open at the view file's frame size when it names one, so the frame is the file's.
    try {
      const View v = ReadViewFile(opt_.view_file);
      if (v.camera.given) {
        w = v.camera.given->width();
        h = v.camera.given->height();
      } else if (v.camera.edit.size) {
        std::tie(w, h) = *v.camera.edit.size;
      }
    } catch (const std::exception&) {
      // Reported when the view is applied.
    }
  }
  glfwWindowHint(GLFW_VISIBLE, GLFW_TRUE);
  glfwWindowHint(GLFW_RESIZABLE, opt_.bench ? GLFW_FALSE : GLFW_TRUE);
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_FALSE);
  // OpenGL 4.3 core lets the gl renderers draw in this context; 4.1 core is enough otherwise.
  for (const auto& [major, minor] : {std::pair{4, 3}, std::pair{4, 1}}) {
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, major);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, minor);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(w, h, "drlf-view", nullptr, nullptr);
    if (window_) {
      gl43_ = major == 4 && minor == 3;
      break;
    }
  }
  if (!window_) {
    std::fprintf(stderr, "drlf-view: error: cannot create an OpenGL 4.1 core window\n");
    return false;
  }
  glfwSetWindowUserPointer(window_, this);
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(opt_.bench || !opt_.script.empty() ? 0 : 1);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // leave no imgui.ini behind
  ImGui::StyleColorsDark();
  ImGui::GetStyle().Alpha = 0.92f;
  ImGui_ImplGlfw_InitForOpenGL(window_, /*install_callbacks=*/false);
  ImGui_ImplOpenGL3_Init("#version 410");
  glfwSetMouseButtonCallback(window_, MouseButtonCallback);
  glfwSetCursorPosCallback(window_, CursorCallback);
  glfwSetScrollCallback(window_, ScrollCallback);
  glfwSetKeyCallback(window_, KeyCallback);
  glfwSetCharCallback(window_, CharCallback);
  glfwSetDropCallback(window_, DropCallback);
  glfwSetWindowFocusCallback(window_, FocusCallback);
  glfwSetCursorEnterCallback(window_, EnterCallback);

  program_ = CompileProgram(kDisplayVs, kDisplayFs);
  glGenVertexArrays(1, &vao_);
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  worker_ = std::make_unique<RenderWorker>();
  return true;
}

bool App::ExcludedOrReport(std::vector<uint8_t>* excluded) {
  try {
    *excluded = ResolveViewExcluded(*lf_, view_);
    return true;
  } catch (const std::exception& e) {
    SetStatus(e.what(), true);
    return false;
  }
}

void App::SetStatus(const std::string& s, bool error) {
  status_ = s;
  status_error_ = error;
  messages_.push_back(s);
  if (error) std::fprintf(stderr, "drlf-view: %s\n", s.c_str());
}

void App::StartLoad(const std::string& path) {
  if (load_.running()) {
    SetStatus("still loading " + loading_path_ + "; try again when it is done", true);
    return;
  }
  loading_path_ = path;
  std::snprintf(path_field_, sizeof path_field_, "%s", path.c_str());
  g_progress_done = 0;
  g_progress_total = 0;
  SetStatus("loading " + path);
  load_.Start([path] {
    std::error_code ec;
    if (!fs::exists(path, ec)) ThrowInputError("{}: no such file or folder", path);
    LoadOptions o;
    o.show_progress = true;  // feeds the window's bar through Progress::SetObserver
    return std::make_shared<LightField>(LoadLightField(path, o));
  });
}

void App::PollJobs() {
  std::shared_ptr<LightField> lf;
  std::string error;
  if (load_.Poll(&lf, &error)) {
    if (!error.empty() || !lf) {
      SetStatus(fmt::format("cannot open {}: {}", loading_path_,
                            error.empty() ? "not a light field" : error),
                true);
      if (lf_) std::snprintf(path_field_, sizeof path_field_, "%s", lf_path_.c_str());
    } else {
      const auto previous = lf_;
      const std::string previous_path = lf_path_;
      try {
        lf_path_ = loading_path_;
        ApplyLoaded(std::move(lf));
      } catch (const std::exception& e) {  // a light field the viewer cannot show
        lf_ = previous;
        lf_path_ = previous_path;
        if (lf_) range_ = SuggestFocusRange(*lf_);
        SetStatus(fmt::format("cannot show {}: {}", loading_path_, e.what()), true);
      }
    }
  }
  std::shared_ptr<const Image> map;
  if (depth_job_.Poll(&map, &error)) {
    if (!error.empty() || !map) {
      SetStatus("depth from focus: " + (error.empty() ? std::string("no map") : error), true);
    } else {
      FocusMap m;
      m.image = map;
      m.disparity = true;
      m.camera = CameraRef::AtIndex(lf_->CentreCamera());
      FocusOnMap(m);
      if (focus_mode_ == FocusMode::kMap)
        SetStatus(fmt::format("depth from focus: focused on the disparity map of camera {}",
                              lf_->camera(lf_->CentreCamera()).name));
    }
  }
  std::string exported;
  if (export_job_.Poll(&exported, &error)) {
    if (!error.empty())
      SetStatus("export: " + error, true);
    else
      SetStatus(exported);
  }
  FocusResult f;
  if (focus_job_.Poll(&f, &error)) {
    if (!error.empty()) {
      SetStatus("focus: " + error, true);
    } else if (!f.found) {
      SetStatus("focus: no camera sees that part of the view", true);
    } else {
      focus_results_.push_back(f);
      const bool finite = std::isfinite(f.depth) && f.p_world.allFinite();
      if (f.kind == "click" && finite) pivot_ = f.p_world;
      if (f.kind == "click" && picking_points_) {
        PickedPoint(f, finite);
      } else {
        SetFocusDisparity(f.disparity);
        SetStatus(fmt::format("{}: focus at disparity {:.4g} (depth {:.4g})",
                              f.kind == "click" ? "click-to-focus" : "auto-focus", f.disparity,
                              f.depth));
      }
    }
  }
}

void App::ApplyLoaded(std::shared_ptr<LightField> lf) {
  lf_ = base_lf_ = std::move(lf);
  lf_scale_ = 1.0;
  data_focal_ = CentreDataFocal(*lf_);
  range_ = SuggestFocusRange(*lf_);
  gl_.reset();
  const DataCamera& centre = lf_->camera(lf_->CentreCamera());
  std::snprintf(map_camera_field_, sizeof map_camera_field_, "%s",
                (centre.grid ? CameraRef::AtGrid(centre.grid->row, centre.grid->col)
                             : CameraRef::AtIndex(lf_->CentreCamera()))
                    .ToString()
                    .c_str());
  // The message first: what the view's settings refuse (an aperture image, a view file's
  // field) then stays on screen after it.
  SetStatus(fmt::format("opened {}: {} views of {}x{} ({})", lf_path_, lf_->size(), lf_->width(),
                        lf_->height(), lf_->source_format()));
  SetDefaultView();
  if (pending_view_) {
    AdoptView(*pending_view_);
    pending_view_.reset();
  }
  if (!opt_.camera_path.empty() && !camera_path_loaded_) {
    camera_path_loaded_ = true;
    LoadCameraPath(opt_.camera_path);
  }
}

void App::UseDataCameras(const ViewDataCameras& d) {
  if (!base_lf_ || d.focal_scale == lf_scale_) return;
  lf_ = ApplyViewDataCameras(base_lf_, d);
  lf_scale_ = d.focal_scale;
  data_focal_ = CentreDataFocal(*lf_);
  // A stated depth range moves in disparity with the focal length; an estimated one is in pixels.
  if (range_.depths) range_ = SuggestFocusRange(*lf_);
}

void App::SetDataFocalScale(double scale) {
  if (!lf_) return;
  view_.data_cameras.focal_scale = std::clamp(scale, kMinDataFocalScale, kMaxDataFocalScale);
  UseDataCameras(view_.data_cameras);
  SetStatus(fmt::format("data cameras' focal length x{:.4g}: {:.1f} px, field of view {:.1f} deg",
                        view_.data_cameras.focal_scale, data_focal_.px, data_focal_.fov_deg));
  Changed(true);  // a plane set is scored again with the new cameras
}

void App::LoadCameraPath(const fs::path& file) {
  if (!lf_) return;
  try {
    double spk = seconds_per_key_;
    keys_ = ReadCameraPath(file, *lf_, &spk);
    seconds_per_key_ = static_cast<float>(spk);
    playing_ = false;
    SetStatus(fmt::format("camera path: {} key views from {}", keys_.size(), file.string()));
  } catch (const std::exception& e) {
    SetStatus(std::string("camera path: ") + e.what(), true);
  }
}

void App::SaveCameraPath(const fs::path& file, bool overwrite) {
  if (!lf_) return;
  if (keys_.empty()) {
    SetStatus("camera path: no key views to save (B adds one)", true);
    return;
  }
  try {
    WriteCameraPath(file, keys_, seconds_per_key_, fb_w_, fb_h_, overwrite);
    SetStatus(fmt::format("camera path: saved {} key views to {}", keys_.size(), file.string()));
  } catch (const std::exception& e) {
    SetStatus(std::string("camera path: ") + e.what(), true);
  }
}

void App::SetDefaultView() {
  view_ = View();
  UseDataCameras(view_.data_cameras);
  // The fastest renderer here (docs/viewer.md): gl on a GPU, the CPU's coherent renderer on a
  // software rasteriser or an unknown one; --renderer and a view file's renderer override it.
  if (const std::string gpu = CurrentGlRenderer(); !gpu.empty() && !IsSoftwareRasterizer(gpu))
    view_.renderer = ViewRenderer::kGl;
  if (lf_->default_aperture_diameter) {
    view_.aperture.shape = ApertureShape::kDisc;
    view_.aperture.size = *lf_->default_aperture_diameter;
  }
  nav_ = NavCamera(DesiredCamera::Default(*lf_));
  tilted_ = false;
  tilt_s_deg_ = tilt_t_deg_ = 0;
  focus_mode_ = FocusMode::kPlane;
  picking_points_ = false;
  picking_.clear();
  pivot_.reset();
  SetFocusDisparity(lf_->default_focus_depth
                        ? lf_->disparity_model().DisparityFromDepth(*lf_->default_focus_depth)
                        : range_.MiddleDisparity());
  if (!opt_.renderer.empty()) view_.renderer = *ViewRendererFromString(opt_.renderer);
  if (!opt_.aperture_shape.empty()) {
    bool shape = false;
    for (int i = 0; i < 4; ++i)
      if (opt_.aperture_shape == kShapeNames[i]) {
        view_.aperture.shape = kShapes[i];
        shape = true;
      }
    if (!shape) SetImageAperture(opt_.aperture_shape, /*quiet=*/true);
  }
  if (opt_.aperture_size) view_.aperture.size = *opt_.aperture_size;
  if (opt_.focus_disparity) SetFocusDisparity(*opt_.focus_disparity);
}

// Takes a view (a file's): its camera becomes the navigation camera, its focus the focus.
void App::AdoptView(const View& v) {
  try {
    ValidateView(v);
    UseDataCameras(v.data_cameras);  // a data camera's intrinsics are the scaled ones
    const DesiredCamera camera = ResolveViewCamera(*lf_, v.camera);
    view_ = v;
    nav_ = NavCamera(camera);
    // An image aperture's file is read once here, not by every frame's render.
    if (view_.aperture.shape == ApertureShape::kImage && !view_.aperture.filter)
      view_.aperture.filter = std::make_shared<const Image>(
          ReadImage(view_.aperture.image, ReadOptions{ColorEncoding::kLinear, false}));
    tilted_ = false;
    if (const auto* d = std::get_if<FocusDisparity>(&v.focus)) {
      SetFocusDisparity(d->disparity);
    } else if (const auto* z = std::get_if<FocusDepth>(&v.focus)) {
      SetFocusDisparity(lf_->disparity_model().DisparityFromDepth(z->depth));
    } else if (std::holds_alternative<FocusDefault>(v.focus)) {
      SetFocusDisparity(range_.MiddleDisparity());
    } else if (const auto* p = std::get_if<FocusPoints>(&v.focus)) {
      points_ = p->points;
      SetFocusMode(FocusMode::kPoints);
    } else if (const auto* set = std::get_if<FocusPlaneSet>(&v.focus)) {
      plane_set_ = *set;  // the panel's multi-focal controls start from the file's
      SetFocusMode(FocusMode::kPlaneSet);
      Changed(true);
    } else if (const auto* m = std::get_if<FocusMap>(&v.focus)) {
      map_ = *m;
      if (!m->file.empty()) std::snprintf(map_field_, sizeof map_field_, "%s", m->file.c_str());
      map_is_disparity_ = m->disparity;
      std::snprintf(map_camera_field_, sizeof map_camera_field_, "%s",
                    m->camera ? m->camera->ToString().c_str() : "");
      SetFocusMode(FocusMode::kMap);
    } else {
      focus_mode_ = FocusMode::kFile;  // a plane by point and normal: drawn as the file says
      Changed(true);
    }
    // Flags given with --view override its fields, as on the command line.
    if (!opt_.renderer.empty()) view_.renderer = *ViewRendererFromString(opt_.renderer);
    if (opt_.aperture_size) view_.aperture.size = *opt_.aperture_size;
    if (opt_.focus_disparity) SetFocusDisparity(*opt_.focus_disparity);
    Changed();
  } catch (const std::exception& e) {
    SetStatus(std::string("view: ") + e.what(), true);
  }
}

// The focus of the UI: a plane parallel to C at a disparity, or a tilted plane (Fig. 4-7) through
// the point at that plane's depth on C's normal above the desired camera, its normal turned from
// C's by two angles, about C's t axis (towards s) and about its s axis.
void App::UpdateFocusFromUi() {
  if (!lf_) return;
  switch (focus_mode_) {
    case FocusMode::kFile: Changed(true); return;  // view_.focus as the file gave it
    case FocusMode::kPoints:
      view_.focus = FocusPoints{points_};
      Changed(true);
      return;
    case FocusMode::kPlaneSet: {
      // Only n_best changed: the same scores, blended differently (no rescoring).
      const auto* old = std::get_if<FocusPlaneSet>(&view_.focus);
      const FocusPlaneSet& s = plane_set_;
      const bool same_scores =
          old && old->range == s.range && old->by_disparity == s.by_disparity &&
          old->count == s.count && old->squash_to == s.squash_to && old->lambda == s.lambda &&
          old->cost == s.cost && old->keep == s.keep && old->tolerance == s.tolerance &&
          old->scores_camera == s.scores_camera;
      view_.focus = plane_set_;
      Changed(!same_scores);
      return;
    }
    case FocusMode::kMap:
      view_.focus = map_;
      Changed(true);
      return;
    case FocusMode::kPlane: break;
  }
  if (!tilted_ || (tilt_s_deg_ == 0 && tilt_t_deg_ == 0)) {
    view_.focus = FocusDisparity{focus_disparity_};
  } else {
    const CameraSurface& c = lf_->surface();
    const double z = lf_->disparity_model().DepthFromDisparity(focus_disparity_);
    if (!std::isfinite(z) || z <= 0) {
      view_.focus = FocusDisparity{focus_disparity_};
      SetStatus("a tilted plane needs a finite depth in front of the cameras", true);
    } else {
      const Vec2 st = c.st_from_world(nav_.centre());
      const Vec3 point = c.world_from_st(st) + z * c.normal();
      const double a = tilt_t_deg_ * M_PI / 180, b = tilt_s_deg_ * M_PI / 180;
      const Vec3 s = c.s_axis().normalized(), t = c.normal().cross(s).normalized();
      const Vec3 n = (std::cos(a) * std::cos(b)) * c.normal() + std::sin(a) * s +
                     std::cos(a) * std::sin(b) * t;
      view_.focus = FocusPlane{point, n.normalized()};
    }
  }
  Changed(true);
}

void App::SetFocusDisparity(double d) {
  if (!std::isfinite(d)) return;
  focus_disparity_ = std::clamp(d, -1e6, 1e6);
  focus_mode_ = FocusMode::kPlane;  // a disparity is a plane (tilted when tilted_)
  UpdateFocusFromUi();
}

void App::SetFocusMode(FocusMode mode) {
  focus_mode_ = mode;
  UpdateFocusFromUi();
}

void App::FocusStep(double notches) {
  const double step = (range_.near_disparity - range_.far_disparity) / 64.0;
  SetFocusDisparity(focus_disparity_ + notches * (step == 0 ? 0.1 : step));
}

void App::Changed(bool focus_changed) {
  ++generation_;
  if (focus_changed) ++focus_serial_;
}

DesiredCamera App::FrameCamera(double scale) const {
  const int w = std::max(1, static_cast<int>(std::lround(fb_w_ * scale)));
  const int h = std::max(1, static_cast<int>(std::lround(fb_h_ * scale)));
  return nav_.At(w, h);
}

View App::ViewOfFrame(double scale) const { return WithCamera(view_, FrameCamera(scale)); }

bool App::Busy() const {
  return load_.running() || focus_job_.running() || depth_job_.running() || export_job_.running();
}

bool App::ExactOnScreen() const {
  return lf_ && shown_gen_ == generation_ && shown_scale_ == 1.0 && shown_stride_ == 1 &&
         !render_error_;
}

void App::RequestFrame(bool force) {
  if (!lf_ || fb_w_ <= 0 || fb_h_ <= 0) return;
  const bool interacting = drag_ != DragMode::kNone || MsSince(last_input_) < kInputSettleMs;
  // Progressive: while input is active, a reduced frame sized to arrive in ~opt_.preview_ms
  // (from the last exact frame's time): a quarter of the cameras when the aperture holds many
  // (the coherent renderer's time grows with them), then fewer pixels; the exact frame once
  // input stops.
  double scale = 1;
  int stride = 1;
  const double target = opt_.preview_ms;
  if (interacting && last_exact_ms_ > target) {
    double ms = last_exact_ms_;
    if (view_.renderer == ViewRenderer::kCoherent && lf_->grid() &&
        view_.aperture.vignetting == Vignetting::kRenormalize &&
        cameras_full_ >= kFewerCamerasMin) {
      stride = 2;
      ms /= 4;
    }
    if (ms > target) scale = std::clamp(std::sqrt(target / ms), 0.2, 1.0);
  }
  scale = scale > 0.95 ? 1.0 : std::round(scale * 20) / 20;
  if (view_.renderer != ViewRenderer::kCoherent) {
    if (gl43_ && (force || shown_gen_ != generation_ || shown_scale_ != scale)) {
      if (RenderGl(scale)) return;
    } else if (gl43_) {
      return;
    }
    if (!gl43_) {
      SetStatus("the gl renderers need OpenGL 4.3; using coherent", true);
      view_.renderer = ViewRenderer::kCoherent;
    } else {
      return;
    }
  }
  if (!force && submitted_gen_ == generation_ && submitted_scale_ == scale &&
      submitted_stride_ == stride)
    return;
  // The worker takes the newest request; one still pending is replaced.
  RenderRequest r;
  r.lf = lf_;
  r.view = ViewOfFrame(scale);
  r.generation = generation_;
  r.focus_serial = focus_serial_;
  r.scale = scale;
  r.camera_stride = stride;
  worker_->Submit(std::move(r));
  submitted_gen_ = generation_;
  submitted_scale_ = scale;
  submitted_stride_ = stride;
}

bool App::RenderGl(double scale) {
  const auto t0 = Clock::now();
  try {
    if (!gl_ || gl_lf_ != lf_.get()) {
      gl_ = std::make_unique<GlRenderer>(*lf_);
      gl_lf_ = lf_.get();
    }
    const ResolvedView r = ResolveView(*lf_, ViewOfFrame(scale));
    if (scale == 1) focal_ = std::make_shared<const FocalSurface>(r.settings.focal);
    const GlMethod method = view_.renderer == ViewRenderer::kGlAccumulate ? GlMethod::kAccumulate
                                                                          : GlMethod::kSinglePass;
    gl_texture_ = gl_->RenderToTexture(r.camera, r.settings, method);
    // RenderToTexture leaves its own framebuffer, viewport and program bound.
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    tex_w_ = r.camera.width();
    tex_h_ = r.camera.height();
    shown_gen_ = generation_;
    shown_scale_ = scale;
    shown_stride_ = 1;
    last_render_ms_ = MsSince(t0);
    if (scale == 1) last_exact_ms_ = last_render_ms_;
    render_path_ = ToString(method);
    render_error_ = false;
    return true;
  } catch (const std::exception& e) {
    gl_.reset();
    gl_texture_ = 0;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    SetStatus(fmt::format("{} renderer: {}; using coherent", ToString(view_.renderer), e.what()),
              true);
    view_.renderer = ViewRenderer::kCoherent;
    Changed();
    return false;
  }
}

void App::UploadFrame(const RenderResult& r) {
  last_render_ms_ = r.ms;
  if (!r.error.empty()) {
    render_error_ = true;
    shown_gen_ = r.generation;
    shown_scale_ = r.scale;
    shown_stride_ = r.camera_stride;
    SetStatus("render: " + r.error, true);
    return;
  }
  render_error_ = false;
  const bool exact = r.scale == 1 && r.camera_stride == 1;
  if (exact) {
    last_exact_ms_ = r.ms;
    cameras_full_ = r.cameras;
  } else {
    const std::array<double, 3> p = {r.scale, static_cast<double>(r.camera_stride),
                                     static_cast<double>(r.cameras)};
    if (std::find(previews_.begin(), previews_.end(), p) == previews_.end() &&
        previews_.size() < 64)
      previews_.push_back(p);
  }
  render_path_ = r.path;
  if (r.scale == 1) focal_ = r.focal;
  if (r.scores != scores_) {
    scores_ = r.scores;
    UpdateScoreTextures();
    if (scores_ && focus_mode_ == FocusMode::kPlaneSet)
      SetStatus("multi-focal: " + scores_->Describe());
  }
  const Image& c = r.out.color;
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  if (tex_w_ != c.width() || tex_h_ != c.height() || gl_texture_ != 0) {
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, c.width(), c.height(), 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 r.rgba.data());
    tex_w_ = c.width();
    tex_h_ = c.height();
  } else {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, c.width(), c.height(), GL_RGBA, GL_UNSIGNED_BYTE,
                    r.rgba.data());
  }
  gl_texture_ = 0;
  shown_gen_ = r.generation;
  shown_scale_ = r.scale;
  shown_stride_ = r.camera_stride;
}

// The score view's textures (8-bit sRGB codes, drawn by ImGui as they are): each plane's score
// texture in grey (white: likely, as Fig. 4-10 draws them), then the best-scoring plane per
// pixel through the turbo colour map (plane 0, the nearest: blue, the last: red; black where
// no plane has a score).
void App::UpdateScoreTextures() {
  if (!score_textures_.empty())
    glDeleteTextures(static_cast<GLsizei>(score_textures_.size()), score_textures_.data());
  score_textures_.clear();
  if (!scores_ || scores_->volume.size() == 0) return;
  const ScoreVolume& v = scores_->volume;
  score_w_ = v.width;
  score_h_ = v.height;
  std::vector<Image> pictures;
  for (const Image& score : v.score)
    pictures.push_back(ColorMapped(score, 0, 1, ColorMapKind::kGrey));
  Image best(v.width, v.height, 1, PixelFormat::kF32, ColorEncoding::kLinear);
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) {
      float top = 0;
      float k = std::numeric_limits<float>::quiet_NaN();
      for (size_t i = 0; i < v.size(); ++i) {
        const float sc = v.score[i].at(x, y, 0);
        if (sc > top) {
          top = sc;
          k = static_cast<float>(i);
        }
      }
      best.at(x, y, 0) = k;
    }
  pictures.push_back(ColorMapped(best, 0, std::max<double>(1, static_cast<double>(v.size()) - 1),
                                 ColorMapKind::kTurbo));
  score_textures_.resize(pictures.size());
  glGenTextures(static_cast<GLsizei>(score_textures_.size()), score_textures_.data());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (size_t i = 0; i < pictures.size(); ++i) {
    glBindTexture(GL_TEXTURE_2D, score_textures_[i]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, v.width, v.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 pictures[i].data<uint8_t>());
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  score_plane_ = std::clamp(score_plane_, -1, static_cast<int>(v.size()) - 1);
}

void App::SnapTo(int i) {
  if (!lf_ || i < 0 || i >= static_cast<int>(lf_->size())) return;
  nav_ = NavCamera(DesiredCamera::OfDataCamera(*lf_, i));
  const DataCamera& cam = lf_->camera(i);
  SetStatus(cam.grid ? fmt::format("at data camera {},{}", cam.grid->row, cam.grid->col)
                     : fmt::format("at data camera {}", i));
  Changed();
}

// ---- Input handlers.

void App::OnMouseButton(int button, int action, int mods, double x, double y) {
  last_input_ = Clock::now();
  if (action == GLFW_PRESS) {
    if (!lf_ || drag_ != DragMode::kNone) return;
    press_x_ = last_x_ = x;
    press_y_ = last_y_ = y;
    moved_ = false;
    if (button == GLFW_MOUSE_BUTTON_LEFT)
      drag_ = (mods & GLFW_MOD_CONTROL) ? DragMode::kRegion
              : (mods & GLFW_MOD_SHIFT) ? DragMode::kDolly
                                        : DragMode::kPan;
    else if (button == GLFW_MOUSE_BUTTON_RIGHT)
      drag_ = DragMode::kRotate;
    return;
  }
  if (action != GLFW_RELEASE || drag_ == DragMode::kNone) return;
  const DragMode mode = drag_;
  drag_ = DragMode::kNone;
  if (button != GLFW_MOUSE_BUTTON_LEFT && mode != DragMode::kRotate) return;
  if (!moved_ && button == GLFW_MOUSE_BUTTON_LEFT) {
    FocusAtPixel(x, y);  // Section 7.4: a click focuses where the pixel's ray meets the scene
  } else if (mode == DragMode::kRegion) {
    PixelRegion r;
    r.x = static_cast<int>(std::floor(std::min(press_x_, x)));
    r.y = static_cast<int>(std::floor(std::min(press_y_, y)));
    r.width = static_cast<int>(std::lround(std::abs(x - press_x_)));
    r.height = static_cast<int>(std::lround(std::abs(y - press_y_)));
    RegionFocus(r);
  }
}

void App::OnCursor(double x, double y, bool over_ui) {
  if (!over_ui || drag_ != DragMode::kNone) {
    hover_x_ = x;
    hover_y_ = y;
  }
  if (drag_ == DragMode::kNone || !lf_) return;
  last_input_ = Clock::now();
  const double dx = x - last_x_, dy = y - last_y_;
  if (std::abs(x - press_x_) + std::abs(y - press_y_) >= 3) moved_ = true;
  if (!moved_) return;
  const double spacing = CameraSpacing(*lf_);
  switch (drag_) {
    case DragMode::kPan: nav_.Pan(dx, dy, spacing); break;
    case DragMode::kDolly: nav_.Dolly(dy, spacing); break;
    case DragMode::kRotate:
      if (rotate_about_point_ && pivot_)
        nav_.RotateAboutByDrag(*pivot_, dx, dy);
      else
        nav_.RotateByDrag(dx, dy);
      break;
    default: break;
  }
  if (drag_ != DragMode::kRegion) Changed();
  // A tilted plane follows the camera.
  if (drag_ != DragMode::kRegion && tilted_ && focus_mode_ == FocusMode::kPlane)
    UpdateFocusFromUi();
  last_x_ = x;
  last_y_ = y;
}

void App::OnScroll(double steps, int mods) {
  if (!lf_) return;
  last_input_ = Clock::now();
  if (mods & GLFW_MOD_SHIFT) {
    view_.aperture.size = std::clamp(view_.aperture.size * std::pow(1.1, steps), 0.5, 1000.0);
    Changed();
  } else if (mods & GLFW_MOD_CONTROL) {
    nav_.set_fov_deg(nav_.fov_deg() - 2 * steps);
    Changed();
  } else {
    FocusStep(steps);  // away from the user: nearer
  }
}

void App::OnKey(int key, int action, int mods) {
  if (action == GLFW_RELEASE) return;
  last_input_ = Clock::now();
  const bool ctrl = mods & GLFW_MOD_CONTROL;
  if (ctrl && key == GLFW_KEY_Q) {
    glfwSetWindowShouldClose(window_, GLFW_TRUE);
    return;
  }
  if (key == GLFW_KEY_F1 || key == GLFW_KEY_H) {
    show_help_ = !show_help_;
    return;
  }
  if (key == GLFW_KEY_ESCAPE) {
    show_help_ = false;
    return;
  }
  if (key == GLFW_KEY_TAB) {
    show_ui_ = !show_ui_;
    return;
  }
  if (key == GLFW_KEY_F12 || key == GLFW_KEY_P) {
    char name[64];
    const std::time_t now = std::time(nullptr);
    std::strftime(name, sizeof name, "drlf-view-%Y%m%d-%H%M%S.png", std::localtime(&now));
    Screenshot(name, false);
    return;
  }
  if (ctrl && key == GLFW_KEY_S) {
    SaveView(view_field_, true);
    return;
  }
  if (ctrl && key == GLFW_KEY_O) {
    LoadViewFile(view_field_);
    return;
  }
  if (!lf_) return;
  const double spacing = CameraSpacing(*lf_), k = kKeyStepSpacings;
  bool moved = true;
  switch (key) {
    case GLFW_KEY_W: nav_.MoveInCameraFrame(Vec3(0, 0, k), spacing); break;
    case GLFW_KEY_S: nav_.MoveInCameraFrame(Vec3(0, 0, -k), spacing); break;
    case GLFW_KEY_A: nav_.MoveInCameraFrame(Vec3(-k, 0, 0), spacing); break;
    case GLFW_KEY_D: nav_.MoveInCameraFrame(Vec3(k, 0, 0), spacing); break;
    case GLFW_KEY_Q: nav_.MoveInCameraFrame(Vec3(0, k, 0), spacing); break;
    case GLFW_KEY_E: nav_.MoveInCameraFrame(Vec3(0, -k, 0), spacing); break;
    case GLFW_KEY_LEFT: nav_.Rotate(-kKeyStepDegrees, 0); break;
    case GLFW_KEY_RIGHT: nav_.Rotate(kKeyStepDegrees, 0); break;
    case GLFW_KEY_UP: nav_.Rotate(0, kKeyStepDegrees); break;
    case GLFW_KEY_DOWN: nav_.Rotate(0, -kKeyStepDegrees); break;
    default: moved = false;
  }
  if (moved) {
    if (tilted_ && focus_mode_ == FocusMode::kPlane) UpdateFocusFromUi();
    Changed();
    return;
  }
  switch (key) {
    case GLFW_KEY_R: {
      const double fov = NavCamera(DesiredCamera::Default(*lf_)).fov_deg();
      nav_ = NavCamera(DesiredCamera::Default(*lf_));
      nav_.set_fov_deg(fov);
      SetStatus("reset to the centre of the camera surface");
      Changed();
      break;
    }
    case GLFW_KEY_C:
      SnapTo(NearestDataCamera(*lf_, lf_->surface().st_from_world(nav_.centre())));
      break;
    case GLFW_KEY_LEFT_BRACKET:
    case GLFW_KEY_RIGHT_BRACKET: {
      const int i = NearestDataCamera(*lf_, lf_->surface().st_from_world(nav_.centre()));
      const int n = static_cast<int>(lf_->size());
      SnapTo((i + (key == GLFW_KEY_RIGHT_BRACKET ? 1 : n - 1)) % n);
      break;
    }
    case GLFW_KEY_COMMA:
    case GLFW_KEY_PERIOD:
      SetDataFocalScale(view_.data_cameras.focal_scale *
                        std::pow(kDataFocalStep, key == GLFW_KEY_PERIOD ? 1 : -1));
      break;
    case GLFW_KEY_PAGE_UP:
    case GLFW_KEY_EQUAL: FocusStep(1); break;
    case GLFW_KEY_PAGE_DOWN:
    case GLFW_KEY_MINUS: FocusStep(-1); break;
    case GLFW_KEY_1:
    case GLFW_KEY_2:
    case GLFW_KEY_3:
    case GLFW_KEY_4:
      view_.aperture.shape = kShapes[key - GLFW_KEY_1];
      Changed();
      break;
    case GLFW_KEY_Z:
    case GLFW_KEY_X:
      view_.aperture.size =
          std::clamp(view_.aperture.size * (key == GLFW_KEY_X ? 1.25 : 0.8), 0.5, 1000.0);
      Changed();
      break;
    case GLFW_KEY_V:
      view_.aperture.vignetting = view_.aperture.vignetting == Vignetting::kRaw
                                      ? Vignetting::kRenormalize
                                      : Vignetting::kRaw;
      Changed();
      break;
    case GLFW_KEY_O:
      rotate_about_point_ = !rotate_about_point_;
      SetStatus(rotate_about_point_ ? (pivot_ ? "right-drag rotates about the clicked point"
                                              : "right-drag rotates about the point you click")
                                    : "right-drag rotates about the eye");
      break;
    case GLFW_KEY_T:
      tilted_ = !tilted_;
      SetFocusMode(FocusMode::kPlane);
      break;
    case GLFW_KEY_M:
      SetFocusMode(focus_mode_ == FocusMode::kPlaneSet ? FocusMode::kPlane : FocusMode::kPlaneSet);
      SetStatus(focus_mode_ == FocusMode::kPlaneSet ? "multi-focal: scoring the planes..."
                                                    : "multi-focal off");
      break;
    case GLFW_KEY_N:
      plane_set_.n_best = plane_set_.n_best % 4 + 1;
      if (focus_mode_ != FocusMode::kPlaneSet) SetStatus("multi-focal: scoring the planes...");
      SetFocusMode(FocusMode::kPlaneSet);
      SetStatus(fmt::format("multi-focal: each ray blends its {} best plane{}", plane_set_.n_best,
                            plane_set_.n_best == 1 ? "" : "s"));
      break;
    case GLFW_KEY_L: StartPickingPoints(); break;
    case GLFW_KEY_J: StartDepthFromFocus(); break;
    case GLFW_KEY_K: show_inset_ = !show_inset_; break;
    case GLFW_KEY_B: AddKeyView(); break;
    case GLFW_KEY_SPACE:
      if (playing_) {
        playing_ = false;
        SetStatus("camera path: stopped");
      } else if (keys_.size() < 2) {
        SetStatus("camera path: add at least two key views (B) to play", true);
      } else {
        playing_ = true;
        play_start_ = Clock::now();
        SetStatus(fmt::format("camera path: playing {} key views", keys_.size()));
      }
      break;
    case GLFW_KEY_I:
      look_inside_ = !look_inside_;
      look_gen_ = 0;
      break;
    case GLFW_KEY_G: {
      int i = 0;
      while (kRenderers[i] != view_.renderer && i < 2) ++i;
      view_.renderer = kRenderers[(i + 1) % 3];
      Changed();
      break;
    }
    case GLFW_KEY_F: {
      PixelRegion r;
      r.width = fb_w_;
      r.height = fb_h_;
      RegionFocus(r);
      break;
    }
    default: break;
  }
}

void App::OnDrop(const std::vector<std::string>& paths) {
  last_input_ = Clock::now();
  if (paths.empty()) return;
  const fs::path p = paths[0];
  if (paths.size() > 1) SetStatus(fmt::format("{} files dropped: opening the first", paths.size()));
  // A PFM or EXR file is a map to focus on (as the panel's map settings say), a view file opens
  // as the view, anything else as a light field.
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (lf_ && (ext == ".pfm" || ext == ".exr")) {
    FocusOnMapFile(p);
    return;
  }
  if (p.extension() == ".json") {
    std::ifstream in(p);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && j.contains("drlf_view")) {
      LoadViewFile(p);
      return;
    }
  }
  StartLoad(p.string());
}

// ---- Focus searches (analysis/autofocus.h), on their own thread.

void App::FocusAtPixel(double x, double y) {
  if (!lf_ || focus_job_.running()) return;
  const DesiredCamera camera = FrameCamera();
  if (!(x >= 0 && y >= 0 && x <= camera.width() - 1 && y <= camera.height() - 1)) return;
  std::vector<uint8_t> excluded;
  if (!ExcludedOrReport(&excluded)) return;
  SetStatus(fmt::format("click-to-focus at ({:.0f}, {:.0f})...", x, y));
  focus_job_.Start([lf = lf_, camera, x, y, excluded, range = range_] {
    const PlaneStack stack =
        PlanesByDisparity(*lf, range.near_disparity, range.far_disparity, kFocusPlanes);
    ClickFocusOptions o;
    o.scores.excluded = excluded;
    const ClickFocus f = ClickToFocus(*lf, camera, x, y, stack, o);
    FocusResult r;
    r.kind = "click";
    r.found = f.found;
    r.disparity = f.disparity;
    r.depth = f.depth;
    r.p_world = f.p_world;
    r.x = x;
    r.y = y;
    r.plane_step_disparity =
        std::abs(range.far_disparity - range.near_disparity) / (kFocusPlanes - 1);
    return r;
  });
}

void App::RegionFocus(PixelRegion region) {
  if (!lf_ || focus_job_.running()) return;
  const DesiredCamera camera = FrameCamera();
  region = ClipRegion(region, camera.width(), camera.height());
  if (region.width < 3 || region.height < 3) {
    SetStatus("auto-focus: drag a rectangle of at least 3x3 pixels", true);
    return;
  }
  SetStatus(fmt::format("auto-focus on {}x{} at ({}, {})...", region.width, region.height, region.x,
                        region.y));
  std::vector<uint8_t> excluded;
  if (!ExcludedOrReport(&excluded)) return;
  const Vignetting vignetting = view_.aperture.vignetting;
  focus_job_.Start([lf = lf_, camera, region, excluded, vignetting, range = range_] {
    const PlaneStack stack =
        PlanesByDisparity(*lf, range.near_disparity, range.far_disparity, kFocusPlanes);
    AutoFocusOptions o;  // Ch. 10: a wide disc, so only structure near each plane is sharp
    o.vignetting = vignetting;
    o.excluded = excluded;
    o.region = region;
    const AutoFocusResult a = AutoFocus(*lf, camera, stack, o);
    FocusResult r;
    r.kind = "region";
    r.found = a.best >= 0;
    if (r.found) {
      r.disparity = stack.disparities[a.best];
      r.depth = stack.depth(a.best);
    }
    r.region = region;
    r.plane_step_disparity =
        std::abs(range.far_disparity - range.near_disparity) / (kFocusPlanes - 1);
    return r;
  });
}

// Three-point mode (Fig. 4-7): each click's ray meets the scene where click-to-focus finds it;
// the third point sets the plane through the three.
void App::StartPickingPoints() {
  picking_points_ = !picking_points_;
  picking_.clear();
  SetStatus(picking_points_ ? "tilted plane: click three points of the scene"
                            : "tilted plane by three points: cancelled");
}

void App::PickedPoint(const FocusResult& f, bool finite) {
  if (!finite) {
    SetStatus(fmt::format("tilted plane: the ray at ({:.0f}, {:.0f}) meets nothing in front of "
                          "the cameras; click another point",
                          f.x, f.y),
              true);
    return;
  }
  picking_.push_back(f.p_world);
  if (picking_.size() < 3) {
    SetFocusDisparity(f.disparity);  // focus on each point as it is picked
    SetStatus(fmt::format("tilted plane: point {} of 3 at ({:.4g}, {:.4g}, {:.4g})",
                          picking_.size(), f.p_world.x(), f.p_world.y(), f.p_world.z()));
    return;
  }
  const Vec3 n = (picking_[1] - picking_[0]).cross(picking_[2] - picking_[0]);
  const double scale = std::max({(picking_[1] - picking_[0]).squaredNorm(),
                                 (picking_[2] - picking_[0]).squaredNorm(),
                                 (picking_[2] - picking_[1]).squaredNorm()});
  if (!(n.squaredNorm() > 1e-12 * scale * scale)) {
    picking_.pop_back();
    SetStatus("tilted plane: the three points lie on a line; click another third point", true);
    return;
  }
  std::copy(picking_.begin(), picking_.end(), points_.begin());
  picking_points_ = false;
  picking_.clear();
  SetFocusMode(FocusMode::kPoints);
  SetStatus(
      fmt::format("tilted plane through ({:.4g}, {:.4g}, {:.4g}), ({:.4g}, {:.4g}, {:.4g}), "
                  "({:.4g}, {:.4g}, {:.4g})",
                  points_[0].x(), points_[0].y(), points_[0].z(), points_[1].x(), points_[1].y(),
                  points_[1].z(), points_[2].x(), points_[2].y(), points_[2].z()));
}

// ---- Depth and disparity maps (the lumigraph's depth correction as a focal surface).

// Focuses on a map once the library accepts it for this light field (read, sized to its camera).
void App::FocusOnMap(FocusMap map) {
  if (!lf_) return;
  try {
    std::string description;
    (void)ResolveViewFocus(*lf_, FrameCamera(), map, {}, &description);
    map_ = std::move(map);
    SetFocusMode(FocusMode::kMap);
    SetStatus("focus: " + description);
  } catch (const std::exception& e) {
    SetStatus(std::string("map focus: ") + e.what(), true);
  }
}

// A PFM or EXR file as the panel says: disparity or depth, seen by the panel's camera.
void App::FocusOnMapFile(const fs::path& file) {
  std::snprintf(map_field_, sizeof map_field_, "%s", file.c_str());
  FocusMap m;
  m.file = file;
  m.disparity = map_is_disparity_;
  const std::string camera = map_camera_field_;
  if (camera.find_first_not_of(' ') != std::string::npos) {
    m.camera = CameraRef::Parse(camera);
    if (!m.camera) {
      SetStatus(fmt::format("map focus: camera '{}': expected R,C or an index", camera), true);
      return;
    }
  }
  FocusOnMap(m);
}

// Depth from focus (Ch. 10, analysis/depth_from_focus.h) at the centre camera with the settings
// of `drlf depth` without options, so the map is the one that command writes; then focus on it.
void App::StartDepthFromFocus() {
  if (!lf_ || depth_job_.running()) return;
  std::vector<uint8_t> excluded;
  if (!ExcludedOrReport(&excluded)) return;
  SetStatus("depth from focus at the centre camera...");
  depth_job_.Start([lf = lf_, excluded, range = range_]() -> std::shared_ptr<const Image> {
    DepthOptions d;
    d.view = lf->CentreCamera();
    d.scores.excluded = excluded;
    // The suggested focus range widened by 10% of its span at both ends, as `drlf depth` sweeps.
    const double m = 0.1 * std::abs(range.near_disparity - range.far_disparity);
    const bool up = range.near_disparity > range.far_disparity;
    d.disparity_range =
        std::pair(range.near_disparity + (up ? m : -m), range.far_disparity - (up ? m : -m));
    return std::make_shared<const Image>(DepthFromFocus(*lf, d).disparity);
  });
}

// ---- Camera paths: key views, playback, export.

void App::AddKeyView() {
  if (!lf_) return;
  keys_.push_back({nav_, view_});
  SetStatus(fmt::format("camera path: key view {} added", keys_.size()));
}

// Shows a key view: its camera and view; a plane focus by disparity becomes the slider's.
void App::ApplyKey(const KeyView& k) {
  bool focus_changed = true;
  try {
    focus_changed = ViewToJson(k.view, {})["focus"] != ViewToJson(view_, {})["focus"];
  } catch (const std::exception&) {  // a map in memory: compare nothing, resolve again
  }
  nav_ = k.camera;
  view_ = k.view;
  // The panel follows the key's focus (view_.focus is already the key's).
  if (const auto* d = std::get_if<FocusDisparity>(&k.view.focus)) {
    focus_disparity_ = d->disparity;
    focus_mode_ = FocusMode::kPlane;
    tilted_ = false;
  } else if (const auto* p = std::get_if<FocusPoints>(&k.view.focus)) {
    points_ = p->points;
    focus_mode_ = FocusMode::kPoints;
  } else if (const auto* set = std::get_if<FocusPlaneSet>(&k.view.focus)) {
    plane_set_ = *set;
    focus_mode_ = FocusMode::kPlaneSet;
  } else if (const auto* m = std::get_if<FocusMap>(&k.view.focus)) {
    map_ = *m;
    focus_mode_ = FocusMode::kMap;
  } else {
    focus_mode_ = FocusMode::kFile;
  }
  Changed(focus_changed);
}

void App::StepPlayback() {
  if (!playing_ || keys_.size() < 2) return;
  const double t = MsSince(play_start_) / 1000;
  const double duration = PathDuration(keys_.size(), seconds_per_key_);
  ApplyKey(PathAt(keys_, seconds_per_key_, std::min(t, duration)));
  last_input_ = Clock::now();  // previews while it moves
  if (t >= duration) {
    playing_ = false;
    SetStatus("camera path: played");
  }
}

// Renders the path's frames at the window's frame size on a job thread (ExportCameraPath:
// nothing is left behind on a failure).
bool App::StartExport(const fs::path& target, bool overwrite) {
  if (!lf_ || export_job_.running()) return false;
  if (keys_.size() < 2) {
    SetStatus("export: add at least two key views (B) first", true);
    return false;
  }
  std::error_code ec;
  if (fs::exists(target, ec) && !overwrite) {
    SetStatus(fmt::format("export: {} exists; tick 'overwrite' to replace it", target.string()),
              true);
    return false;
  }
  if (target.extension() == ".mp4" && std::system("ffmpeg -version >/dev/null 2>&1") != 0) {
    SetStatus("export: ffmpeg is not installed (scripts/setup.sh installs it)", true);
    return false;
  }
  PathExportOptions o;
  o.seconds_per_key = seconds_per_key_;
  o.fps = path_fps_;
  o.width = fb_w_;
  o.height = fb_h_;
  o.overwrite = overwrite;
  const int frames = PathFrameCount(keys_.size(), o.seconds_per_key, o.fps);
  export_total_ = frames;
  *export_done_ = 0;
  SetStatus(fmt::format("export: rendering {} frames of {}x{}...", frames, o.width, o.height));
  export_job_.Start([lf = lf_, keys = keys_, o, target, done = export_done_,
                     cancel = export_cancel_]() mutable -> std::string {
    o.done = done.get();
    o.cancel = cancel.get();
    const int n = ExportCameraPath(*lf, keys, target, o);
    return fmt::format("exported {} frames to {}", n, target.string());
  });
  return true;
}

// ---- Aperture: image apertures and the camera-surface inset.

void App::SetImageAperture(const fs::path& file, bool quiet) {
  std::snprintf(aperture_field_, sizeof aperture_field_, "%s", file.c_str());
  ViewAperture a = view_.aperture;
  a.shape = ApertureShape::kImage;
  a.image = file;
  a.filter.reset();
  try {
    // Read once (a missing or unreadable file is a message), kept in memory for the renders;
    // the file name is what a saved view names.
    a.filter =
        std::make_shared<const Image>(ReadImage(file, ReadOptions{ColorEncoding::kLinear, false}));
    (void)ResolveViewAperture(a);  // an all-zero filter is refused here
    view_.aperture = a;
    if (!quiet) SetStatus("aperture: the image " + file.string());
    Changed();
  } catch (const std::exception& e) {
    SetStatus(std::string("aperture: ") + e.what(), true);
  }
}

const Aperture& App::InsetAperture() const {
  if (inset_aperture_gen_ != generation_) {
    inset_aperture_ = ResolveViewAperture(view_.aperture);
    inset_aperture_gen_ = generation_;
  }
  return inset_aperture_;
}

bool App::ApertureCameras(Vec2* st0, std::vector<ApertureCamera>* cameras) const {
  cameras->clear();
  if (!lf_) return false;
  const DesiredCamera camera = FrameCamera();
  const bool look = look_inside_ && look_.valid;
  const Ray ray = look ? camera.projection().RayThrough(look_x_, look_y_)
                       : camera.RayThroughPixel(camera.width() / 2, camera.height() / 2);
  const auto st = lf_->surface().Intersect(ray);
  if (!st) return false;
  *st0 = *st;
  Aperture aperture;
  std::vector<uint8_t> excluded;
  try {
    aperture = InsetAperture();
    excluded = ResolveViewExcluded(*lf_, view_);
  } catch (const std::exception&) {
    return false;
  }
  double sum = 0;
  const double norm = ForEachApertureCamera(*lf_, *st, aperture, excluded, [&](int i, double w) {
    cameras->push_back({i, w});
    sum += w;
  });
  // Section 4.1, Fig. 4-4: raw weights over the ideal lattice, or renormalised over those used.
  const double by = view_.aperture.vignetting == Vignetting::kRaw ? norm : sum;
  for (ApertureCamera& c : *cameras) c.weight = by > 0 ? c.weight / by : 0;
  return true;
}

// The camera surface (Fig. 4-1): every data camera as a dot at its (s, t), those in the aperture
// as squares whose brightness is their weight, the aperture's support around where the ray
// crosses C.
void App::DrawApertureInset() {
  // Top right, left of the score view when that is shown.
  const bool scores = focus_mode_ == FocusMode::kPlaneSet && show_scores_;
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(fb_w_) - (scores ? 300 : 8), 8),
                          ImGuiCond_Always, ImVec2(1, 0));
  ImGui::Begin("Camera surface (K)", &show_inset_, ImGuiWindowFlags_AlwaysAutoResize);
  Vec2 st0;
  std::vector<ApertureCamera> used;
  if (!ApertureCameras(&st0, &used)) {
    ImGui::TextUnformatted("the ray does not cross the camera surface");
    ImGui::End();
    return;
  }
  Vec2 lo = st0, hi = st0;
  for (const DataCamera& c : lf_->cameras()) {
    lo = lo.cwiseMin(c.st);
    hi = hi.cwiseMax(c.st);
  }
  const double h = InsetAperture().half_width();
  lo = lo.cwiseMin(st0 - Vec2(h, h)) - Vec2(0.5, 0.5);
  hi = hi.cwiseMax(st0 + Vec2(h, h)) + Vec2(0.5, 0.5);
  const float size = 220;
  const double scale = size / std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  auto at = [&](const Vec2& st) {
    return ImVec2(origin.x + static_cast<float>((st.x() - lo.x()) * scale),
                  origin.y + static_cast<float>((st.y() - lo.y()) * scale));
  };
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(origin, ImVec2(origin.x + size, origin.y + size), IM_COL32(20, 20, 24, 255));
  for (const DataCamera& c : lf_->cameras())
    dl->AddCircleFilled(at(c.st), 1.5f, IM_COL32(120, 120, 130, 255));
  double top = 0;
  for (const ApertureCamera& c : used) top = std::max(top, c.weight);
  const float cell = static_cast<float>(std::max(2.0, 0.42 * scale));
  for (const ApertureCamera& c : used) {
    const ImVec2 p = at(lf_->camera(c.index).st);
    const int v = static_cast<int>(std::lround(60 + 195 * (top > 0 ? c.weight / top : 0)));
    dl->AddRectFilled(ImVec2(p.x - cell, p.y - cell), ImVec2(p.x + cell, p.y + cell),
                      IM_COL32(v, v * 200 / 255, 40, 255));
  }
  const ImVec2 c0 = at(st0);
  const float r = static_cast<float>(h * scale);
  if (view_.aperture.shape == ApertureShape::kDisc && !InsetAperture().degenerate())
    dl->AddCircle(c0, r, IM_COL32(90, 200, 255, 255), 48, 1.5f);
  else
    dl->AddRect(ImVec2(c0.x - r, c0.y - r), ImVec2(c0.x + r, c0.y + r), IM_COL32(90, 200, 255, 255),
                0, 0, 1.5f);
  dl->AddLine(ImVec2(c0.x - 5, c0.y), ImVec2(c0.x + 5, c0.y), IM_COL32(255, 80, 80, 255), 1.5f);
  dl->AddLine(ImVec2(c0.x, c0.y - 5), ImVec2(c0.x, c0.y + 5), IM_COL32(255, 80, 80, 255), 1.5f);
  ImGui::Dummy(ImVec2(size, size));
  ImGui::Text("%zu cameras at (s, t) = (%.2f, %.2f); largest weight %.3g", used.size(), st0.x(),
              st0.y(), top);
  ImGui::TextUnformatted(look_inside_ && look_.valid ? "for the look-inside ray"
                                                     : "for the frame's central ray");
  ImGui::End();
}

// ---- Look inside.

namespace {
// 8-bit sRGB RGB codes of any image (linear float, or stored codes), for a GL texture.
std::vector<uint8_t> DisplayCodes(const Image& img) {
  const int w = img.width(), h = img.height(), n = img.channels();
  std::vector<uint8_t> out(static_cast<size_t>(w) * h * 3);
  const uint8_t* lut = SrgbEncodeTable();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const float v = std::clamp(img.LinearAt(x, y, std::min(c, n - 1)), 0.0f, 1.0f);
        out[(static_cast<size_t>(y) * w + x) * 3 + c] = lut[static_cast<int>(v * 65535.0f + 0.5f)];
      }
  return out;
}

void UploadRgb(GLuint texture, int w, int h, const uint8_t* rgb) {
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, w, h, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
}
}  // namespace

// The pictures of the ray under the cursor, for the exact frame on screen.
void App::UpdateLookInside() {
  if (!look_inside_ || !lf_ || !ExactOnScreen() || !focal_) return;
  if (look_gen_ == generation_ && look_x_ == hover_x_ && look_y_ == hover_y_) return;
  look_gen_ = generation_;
  look_x_ = hover_x_;
  look_y_ = hover_y_;
  std::vector<uint8_t> excluded;
  try {
    excluded = ResolveViewExcluded(*lf_, view_);
  } catch (const std::exception&) {  // reported by the render
  }
  // A plane parallel to C shears by its own disparity; other focal surfaces by the focal point's.
  LookInside l = ComputeLookInside(*lf_, FrameCamera(), *focal_, hover_x_, hover_y_, excluded,
                                   lf_->surface().st_from_world(nav_.centre()),
                                   focus_mode_ == FocusMode::kPlane && !tilted_
                                       ? std::optional<double>(focus_disparity_)
                                       : std::nullopt);
  look_ = std::move(l);
  if (!look_textures_[0]) glGenTextures(4, look_textures_);
  if (look_.valid) {
    const int cols = look_.radiance.image.width(), rows = look_.radiance.image.height();
    const int cell = std::max(1, 160 / std::max(cols, rows));
    const std::vector<Image> pictures = {
        EnlargeCells(look_.radiance.image, look_.radiance.valid, cell),
        ColorCubeScatter(look_.radiance.colors, 160)};
    for (int i = 0; i < 2; ++i) {
      look_sizes_[i][0] = pictures[i].width();
      look_sizes_[i][1] = pictures[i].height();
      UploadRgb(look_textures_[i], pictures[i].width(), pictures[i].height(),
                pictures[i].data<uint8_t>());
    }
  }
  if (look_.epi_valid) {
    const Image* epis[2] = {&look_.epi.image, &look_.sheared.image};
    for (int i = 0; i < 2; ++i) {
      look_sizes_[2 + i][0] = epis[i]->width();
      look_sizes_[2 + i][1] = epis[i]->height();
      UploadRgb(look_textures_[2 + i], epis[i]->width(), epis[i]->height(),
                DisplayCodes(*epis[i]).data());
    }
  }
}

void App::SaveEpi(const fs::path& path) {
  if (!look_inside_ || !look_.epi_valid) {
    std::fprintf(stderr, "drlf-view: error: %s: no EPI to save (look inside, I, shows one)\n",
                 path.c_str());
    return;
  }
  try {
    WriteOptions w;
    w.overwrite = opt_.force;
    WriteImage(path, look_.sheared.image, w);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drlf-view: error: %s\n", e.what());
  }
}

void App::DrawLookInside() {
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(fb_w_) - 8, static_cast<float>(fb_h_) - 40),
                          ImGuiCond_Always, ImVec2(1, 1));
  ImGui::Begin("Look inside (I)", &look_inside_, ImGuiWindowFlags_AlwaysAutoResize);
  if (!look_.valid) {
    ImGui::TextUnformatted(look_.error.empty() ? "waiting for the exact frame"
                                               : look_.error.c_str());
    ImGui::End();
    return;
  }
  auto image = [&](int i, float w, float h) {
    ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(look_textures_[i])),
                 ImVec2(w, h));
  };
  ImGui::Text("pixel (%.0f, %.0f): %d of %zu cameras see its focal point", look_x_, look_y_,
              look_.cameras_seen, look_.radiance.valid.size());
  ImGui::Text("colour spread (cost) %.4g, score %.3f", look_.radiance.cost, look_.radiance.score);
  image(0, static_cast<float>(look_sizes_[0][0]), static_cast<float>(look_sizes_[0][1]));
  ImGui::SameLine();
  image(1, static_cast<float>(look_sizes_[1][0]), static_cast<float>(look_sizes_[1][1]));
  if (look_.epi_valid) {
    const EpiSlice& sl = look_.epi.slice;
    ImGui::Text("EPI: camera row %d, image row %d (u %.1f marked)", sl.line, sl.pixel, look_.epi_u);
    // Each camera's row drawn 4 pixels tall, the width scaled to 320 pixels.
    const float w = 320, row_h = 4;
    for (int i = 2; i < 4; ++i) {
      const ImVec2 at = ImGui::GetCursorScreenPos();
      const float h = row_h * look_sizes_[i][1];
      image(i, w, h);
      const float u = at.x + w * static_cast<float>((look_.epi_u + 0.5) / look_sizes_[i][0]);
      ImGui::GetWindowDrawList()->AddLine(ImVec2(u, at.y - 2), ImVec2(u, at.y + h + 2),
                                          IM_COL32(255, 220, 0, 200), 1);
      if (i == 2)
        ImGui::TextUnformatted("raw: a feature of disparity d slopes by -d px per camera");
      else
        ImGui::Text("sheared by the focus there (disparity %.4g): in focus is vertical",
                    look_.epi_disparity);
    }
  } else {
    ImGui::TextUnformatted("EPI: the focal point is outside the row's nearest camera");
  }
  ImGui::End();
}

// ---- Outputs.

void App::Screenshot(const fs::path& path, bool overwrite) {
  // The back buffer as drawn this frame (call before the swap).
  Image img(fb_w_, fb_h_, 3, PixelFormat::kU8, ColorEncoding::kSRGB);
  std::vector<uint8_t> rows(static_cast<size_t>(fb_w_) * fb_h_ * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, fb_w_, fb_h_, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  const size_t stride = static_cast<size_t>(fb_w_) * 3;
  for (int y = 0; y < fb_h_; ++y)  // GL's row 0 is the bottom one
    std::copy_n(rows.data() + (fb_h_ - 1 - y) * stride, stride, img.data<uint8_t>() + y * stride);
  try {
    WriteOptions w;
    w.overwrite = overwrite;
    WriteImage(path, img, w);
    SetStatus("wrote " + path.string());
  } catch (const std::exception& e) {
    SetStatus(std::string("screenshot: ") + e.what(), true);
  }
}

void App::SaveView(const fs::path& path, bool overwrite) {
  if (!lf_) return;
  try {
    View v = ViewOfFrame();
    auto* map = std::get_if<FocusMap>(&v.focus);
    if (map && map->file.empty() && map->image) {
      // A map held in memory (depth from focus) is saved beside the view file as
      // <view>-disparity.pfm; both files appear, or neither.
      fs::path map_path = path;
      map_path.replace_filename(path.stem().string() +
                                (map->disparity ? "-disparity.pfm" : "-depth.pfm"));
      std::vector<AtomicFile> files;
      files.emplace_back(map_path, overwrite);
      files.emplace_back(path, overwrite);
      WriteOptions w;
      w.encoding = ColorEncoding::kLinear;
      WriteImage(files[0], *map->image, w);
      map->file = map_path;
      std::ofstream(files[1].temp_path()) << ViewToJson(v, path.parent_path()).dump(2) << "\n";
      CommitAll(files);
      map_.file = map_path;  // the view's map is that file from now on
      std::snprintf(map_field_, sizeof map_field_, "%s", map_path.c_str());
      SetStatus(
          fmt::format("saved the view to {} and its map to {}", path.string(), map_path.string()));
      return;
    }
    WriteViewFile(path, v, overwrite);
    SetStatus("saved the view to " + path.string());
  } catch (const std::exception& e) {
    SetStatus(std::string("save view: ") + e.what(), true);
  }
}

void App::LoadViewFile(const fs::path& path) {
  try {
    const View v = ReadViewFile(path);
    if (!lf_) {
      pending_view_ = v;
      SetStatus("the view applies when a light field is open");
      return;
    }
    AdoptView(v);
    SetStatus("loaded the view " + path.string());
  } catch (const std::exception& e) {
    SetStatus(std::string("view: ") + e.what(), true);
  }
}

void App::SaveStatus(const fs::path& path) {
  nlohmann::ordered_json j;
  j["status"] = status_;
  j["error"] = status_error_;
  j["messages"] = messages_;
  j["lightfield"] = lf_ ? lf_path_ : "";
  j["renderer"] = ToString(view_.renderer);
  j["focus_disparity"] = focus_disparity_;
  j["data_focal_scale"] = view_.data_cameras.focal_scale;
  j["focus_type"] = FocusTypeName(view_.focus);
  j["plane_set"] = scores_ && focus_mode_ == FocusMode::kPlaneSet ? scores_->Describe() : "";
  j["score_planes"] = scores_ && focus_mode_ == FocusMode::kPlaneSet ? scores_->volume.size() : 0;
  nlohmann::ordered_json picked = nlohmann::ordered_json::array();
  for (const Vec3& p : picking_) picked.push_back({p.x(), p.y(), p.z()});
  j["picked_points"] = picked;
  j["key_views"] = keys_.size();
  j["cameras_in_aperture"] = cameras_full_;
  nlohmann::ordered_json previews = nlohmann::ordered_json::array();
  for (const auto& p : previews_)
    previews.push_back({{"scale", p[0]},
                        {"camera_stride", static_cast<int>(p[1])},
                        {"cameras", static_cast<int>(p[2])}});
  j["previews"] = previews;
  if (show_inset_) {
    Vec2 st0;
    std::vector<ApertureCamera> used;
    nlohmann::ordered_json inset;
    if (ApertureCameras(&st0, &used)) {
      inset["st"] = {st0.x(), st0.y()};
      nlohmann::ordered_json cams = nlohmann::ordered_json::array();
      for (const ApertureCamera& c : used) {
        nlohmann::ordered_json k;
        k["index"] = c.index;
        if (const auto& g = lf_->camera(c.index).grid) k["grid"] = {g->row, g->col};
        k["weight"] = c.weight;
        cams.push_back(k);
      }
      inset["cameras"] = cams;
    }
    j["aperture_inset"] = inset;
  }
  if (look_inside_ && look_.valid) {
    nlohmann::ordered_json l;
    l["pixel"] = {look_x_, look_y_};
    l["cameras_seen"] = look_.cameras_seen;
    l["cost"] = look_.radiance.cost;
    l["score"] = look_.radiance.score;
    if (look_.epi_valid) {
      l["epi_camera_row"] = look_.epi.slice.line;
      l["epi_image_row"] = look_.epi.slice.pixel;
      l["epi_u"] = look_.epi_u;
      l["epi_disparity"] = look_.epi_disparity;
    }
    j["look_inside"] = l;
  }
  j["exact_frame_ms"] = last_exact_ms_;
  nlohmann::ordered_json focus = nlohmann::ordered_json::array();
  for (const FocusResult& f : focus_results_) {
    nlohmann::ordered_json r;
    r["kind"] = f.kind;
    r["disparity"] = f.disparity;
    r["depth"] = f.depth;
    r["plane_step_disparity"] = f.plane_step_disparity;
    if (f.kind == "click") {
      r["pixel"] = {f.x, f.y};
      r["point"] = {f.p_world.x(), f.p_world.y(), f.p_world.z()};
    } else {
      r["region"] = {f.region.x, f.region.y, f.region.width, f.region.height};
    }
    focus.push_back(r);
  }
  j["focus_results"] = focus;
  try {
    AtomicFile file(path, opt_.force);
    std::ofstream(file.temp_path()) << j.dump(2) << "\n";
    file.Commit();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drlf-view: error: %s\n", e.what());
  }
}

// ---- Drawing.

void App::DrawHelp() {
  ImGui::SetNextWindowPos(ImVec2(fb_w_ * 0.5f, fb_h_ * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::Begin("Help (F1 or H closes)", &show_help_,
               ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
  static const char* kLines[][2] = {
      {"left-drag", "move the camera perpendicular to the view (0.02 spacings/px)"},
      {"shift + vertical drag", "move into / out of the scene (0.05 spacings/px)"},
      {"right-drag", "rotate about the eye, or the clicked point (0.2 degrees/px)"},
      {"O", "rotate about the eye / about the last clicked point"},
      {"left click", "click-to-focus on that pixel (Section 7.4)"},
      {"ctrl + left-drag", "auto-focus on the rectangle (Ch. 10)"},
      {"wheel / PageUp PageDown / + -", "focus nearer / farther"},
      {"shift + wheel, Z X", "aperture smaller / larger"},
      {"ctrl + wheel", "field of view"},
      {", .", "data cameras' focal length shorter / longer (x2^(1/8), Section 9.2)"},
      {"W S / A D / Q E", "forward back / left right / down up (0.25 spacings)"},
      {"arrow keys", "turn left right up down (2 degrees)"},
      {"R", "reset to the centre of the camera surface"},
      {"C, [ ]", "snap to the nearest data camera, previous / next"},
      {"1 2 3 4", "aperture box, tent, gaussian, disc"},
      {"V", "vignetting raw / renormalise"},
      {"T", "tilted focal plane on / off (angles in the panel)"},
      {"L", "tilted plane through the next three clicked points (Fig. 4-7)"},
      {"M", "multi-focal on / off: a scored plane set (Section 4.3)"},
      {"N", "multi-focal: blend the 1, 2, 3, 4 best planes per ray"},
      {"J", "depth from focus at the centre camera, then focus on its map"},
      {"I", "look inside: radiance image, colour cube and EPI under the cursor"},
      {"K", "inset of the camera surface: the aperture's cameras and weights"},
      {"B / Space", "camera path: add a key view / play, stop (export in the panel)"},
      {"F", "auto-focus on the whole view"},
      {"G", "next renderer (coherent, gl, gl-accum)"},
      {"P or F12", "screenshot (PNG at window size)"},
      {"ctrl+S / ctrl+O", "save / load the view file"},
      {"Tab", "hide / show the panels"},
      {"F1 or H, Esc", "this help"},
      {"ctrl+Q", "quit"},
      {"drop a file", "open a light field (a view .json: the view; .pfm .exr: a focus map)"}};
  if (ImGui::BeginTable("keys", 2)) {
    for (const auto& l : kLines) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(l[0]);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(l[1]);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

void App::DrawUi() {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSizeConstraints(ImVec2(340, 0), ImVec2(340, 1e6f));
  ImGui::Begin("drlf-view", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::InputText("##path", path_field_, sizeof path_field_);
  ImGui::SameLine();
  if (ImGui::Button("Open")) StartLoad(path_field_);
  if (load_.running()) {
    const int64_t total = g_progress_total.load(), done = g_progress_done.load();
    ImGui::ProgressBar(total > 0 ? static_cast<float>(done) / total : 0.0f, ImVec2(-1, 0),
                       total > 0 ? fmt::format("{}/{} views", done, total).c_str() : "opening");
  }
  if (!status_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text,
                          status_error_ ? ImVec4(1, 0.45f, 0.4f, 1) : ImVec4(0.8f, 0.9f, 1, 1));
    ImGui::TextWrapped("%s", status_.c_str());
    ImGui::PopStyleColor();
  }
  if (lf_) {
    ImGui::Text("%zu views of %dx%d, %s", lf_->size(), lf_->width(), lf_->height(),
                lf_->source_format().c_str());
    int r = 0;
    while (kRenderers[r] != view_.renderer && r < 2) ++r;
    const char* names[] = {"coherent (CPU)", "gl", "gl-accum"};
    if (ImGui::Combo("renderer", &r, names, gl43_ ? 3 : 1)) {
      view_.renderer = kRenderers[r];
      Changed();
    }
    if (ImGui::CollapsingHeader("Camera", ImGuiTreeNodeFlags_DefaultOpen)) {
      const Vec3 stz = PositionStz(*lf_, nav_.centre());
      ImGui::Text("at s %.3f  t %.3f  z %.3f spacings", stz.x(), stz.y(), stz.z());
      float fov = static_cast<float>(nav_.fov_deg());
      if (ImGui::SliderFloat("fov (deg)", &fov, 5, 120, "%.1f")) {
        nav_.set_fov_deg(fov);
        Changed();
      }
      if (ImGui::Button("Reset (R)")) OnKey(GLFW_KEY_R, GLFW_PRESS, 0);
      ImGui::SameLine();
      if (ImGui::Button("Nearest camera (C)")) OnKey(GLFW_KEY_C, GLFW_PRESS, 0);
      ImGui::Checkbox("rotate about the clicked point (O)", &rotate_about_point_);
      if (rotate_about_point_ && pivot_)
        ImGui::Text("about (%.3g, %.3g, %.3g)", pivot_->x(), pivot_->y(), pivot_->z());
      // Section 9.2: on a set whose focal length is a guess, adjust it until the images look
      // undistorted (move into the scene, turn: straight lines stay straight, parallax right).
      float fs = static_cast<float>(view_.data_cameras.focal_scale);
      if (ImGui::SliderFloat("data f (x)", &fs, 0.25f, 4.0f, "%.3f", ImGuiSliderFlags_Logarithmic))
        SetDataFocalScale(fs);
      ImGui::Text("data cameras %.0f px, %.1f deg (%s)", data_focal_.px, data_focal_.fov_deg,
                  lf_->calibrated() ? "calibrated" : "guessed");
      if (lf_->grid()) {
        static int rc[2] = {0, 0};
        ImGui::InputInt2("row, col", rc);
        ImGui::SameLine();
        if (ImGui::Button("Snap")) SnapTo(lf_->CameraAt(rc[0], rc[1]));
      }
    }
    if (ImGui::CollapsingHeader("Focus", ImGuiTreeNodeFlags_DefaultOpen)) {
      if (focus_mode_ == FocusMode::kFile) ImGui::TextUnformatted("the view file's focal surface");
      float d = static_cast<float>(focus_disparity_);
      const float lo = static_cast<float>(std::min(range_.near_disparity, range_.far_disparity));
      const float hi = static_cast<float>(std::max(range_.near_disparity, range_.far_disparity));
      if (ImGui::SliderFloat("disparity", &d, lo, hi, "%.3f px")) SetFocusDisparity(d);
      const double z = lf_->disparity_model().DepthFromDisparity(focus_disparity_);
      ImGui::Text("depth %s", std::isfinite(z) ? fmt::format("{:.4g}", z).c_str() : "inf");
      if (ImGui::Checkbox("tilted plane (T)", &tilted_)) SetFocusMode(FocusMode::kPlane);
      if (tilted_ && focus_mode_ == FocusMode::kPlane) {
        float a = static_cast<float>(tilt_t_deg_), b = static_cast<float>(tilt_s_deg_);
        bool c = ImGui::SliderFloat("about t (deg)", &a, -80, 80, "%.1f");
        c |= ImGui::SliderFloat("about s (deg)", &b, -80, 80, "%.1f");
        if (c) {
          tilt_t_deg_ = a;
          tilt_s_deg_ = b;
          UpdateFocusFromUi();
        }
      }
      if (ImGui::Button("Auto-focus view (F)")) OnKey(GLFW_KEY_F, GLFW_PRESS, 0);
      ImGui::SameLine();
      if (ImGui::Button(picking_points_ ? "Cancel 3 points (L)" : "Plane by 3 clicks (L)"))
        StartPickingPoints();
      if (picking_points_)
        ImGui::Text("click point %zu of 3", picking_.size() + 1);
      else if (focus_mode_ == FocusMode::kPoints)
        ImGui::TextUnformatted("the plane through the three clicked points");
      if (focus_job_.running()) {
        ImGui::SameLine();
        ImGui::TextUnformatted("searching...");
      }
      // Section 4.3: many planes scored at the centre camera's pixels, squashed to a few, each
      // ray drawn with its best plane (or its n best blended by score).
      bool multi = focus_mode_ == FocusMode::kPlaneSet;
      if (ImGui::Checkbox("multi-focal (M)", &multi))
        SetFocusMode(multi ? FocusMode::kPlaneSet : FocusMode::kPlane);
      if (multi) {
        FocusPlaneSet s = plane_set_;
        bool c = ImGui::SliderInt("planes scored", &s.count, 2, 64);
        s.squash_to = std::min(s.squash_to, s.count);
        c |= ImGui::SliderInt("squash to", &s.squash_to, 0, s.count, s.squash_to ? "%d" : "all");
        int lambda = static_cast<int>(s.lambda);
        const char* lambdas[] = {"max", "mean", "sum"};
        if (ImGui::Combo("squash with", &lambda, lambdas, 3)) {
          s.lambda = static_cast<SquashLambda>(lambda);
          c = true;
        }
        c |= ImGui::SliderInt("n-best (N)", &s.n_best, 1, 4);
        // The colour cost of the scores (ScoreOptions): variance is the thesis' and the fast one.
        const ColorCost costs[] = {ColorCost::kVariance, ColorCost::kTrimmedVariance,
                                   ColorCost::kMedianAbsoluteDeviation, ColorCost::kRobust};
        const char* cost_names[] = {"variance (fast)", "trimmed (slow)", "mad (slow)",
                                    "robust (slow)"};
        int cost = 0;
        for (int i = 0; i < 4; ++i)
          if (costs[i] == s.cost) cost = i;
        if (ImGui::Combo("colour cost", &cost, cost_names, 4)) {
          s.cost = costs[cost];
          c = true;
        }
        if (c) {
          plane_set_ = s;
          SetFocusMode(FocusMode::kPlaneSet);
        }
        ImGui::Checkbox("score view", &show_scores_);
        if (scores_) ImGui::TextWrapped("%s", scores_->Describe().c_str());
      }
    }
    if (ImGui::CollapsingHeader("Depth map")) {
      // A depth or disparity map as the focal surface: a PFM or EXR file (or drop one on the
      // window), or depth from focus at the centre camera.
      ImGui::InputText("map file", map_field_, sizeof map_field_);
      int kind = map_is_disparity_ ? 0 : 1;
      const char* kinds[] = {"disparity", "depth"};
      if (ImGui::Combo("holds", &kind, kinds, 2)) map_is_disparity_ = kind == 0;
      ImGui::InputText("seen by (R,C)", map_camera_field_, sizeof map_camera_field_);
      if (ImGui::Button("Focus on the map")) FocusOnMapFile(map_field_);
      ImGui::SameLine();
      if (ImGui::Button("Depth from focus (J)")) StartDepthFromFocus();
      if (depth_job_.running()) ImGui::TextUnformatted("estimating depth...");
      if (focus_mode_ == FocusMode::kMap)
        ImGui::TextUnformatted(map_.file.empty() ? "focused on the estimated map"
                                                 : "focused on the map file");
    }
    if (ImGui::CollapsingHeader("Aperture", ImGuiTreeNodeFlags_DefaultOpen)) {
      int s = 1;
      for (int i = 0; i < 4; ++i)
        if (kShapes[i] == view_.aperture.shape) s = i;
      if (view_.aperture.shape == ApertureShape::kImage) ImGui::TextUnformatted("image aperture");
      if (ImGui::Combo("shape", &s, kShapeNames, 4)) {
        view_.aperture.shape = kShapes[s];
        Changed();
      }
      float size = static_cast<float>(view_.aperture.size);
      if (ImGui::SliderFloat("size", &size, 0.5f, 40.0f, "%.2f spacings",
                             ImGuiSliderFlags_Logarithmic)) {
        view_.aperture.size = size;
        Changed();
      }
      ImGui::InputText("##apimage", aperture_field_, sizeof aperture_field_);
      ImGui::SameLine();
      if (ImGui::Button("Image aperture")) SetImageAperture(aperture_field_);
      ImGui::Checkbox("camera-surface inset (K)", &show_inset_);
      bool raw = view_.aperture.vignetting == Vignetting::kRaw;
      if (ImGui::Checkbox("raw vignetting (V)", &raw)) {
        view_.aperture.vignetting = raw ? Vignetting::kRaw : Vignetting::kRenormalize;
        Changed();
      }
    }
    if (ImGui::CollapsingHeader("Camera path")) {
      ImGui::Text("%zu key views, %.1f s", keys_.size(),
                  PathDuration(keys_.size(), seconds_per_key_));
      if (ImGui::Button("Add key view (B)")) AddKeyView();
      ImGui::SameLine();
      if (ImGui::Button(playing_ ? "Stop (Space)" : "Play (Space)"))
        OnKey(GLFW_KEY_SPACE, GLFW_PRESS, 0);
      ImGui::SameLine();
      if (ImGui::Button("Clear")) {
        keys_.clear();
        playing_ = false;
      }
      ImGui::SliderFloat("s per key", &seconds_per_key_, 0.1f, 20.0f, "%.1f",
                         ImGuiSliderFlags_Logarithmic);
      ImGui::SliderFloat("fps", &path_fps_, 1, 60, "%.0f");
      ImGui::InputText("##pathfile", camera_path_field_, sizeof camera_path_field_);
      ImGui::SameLine();
      if (ImGui::Button("Save##path")) SaveCameraPath(camera_path_field_, true);
      ImGui::SameLine();
      if (ImGui::Button("Load##path")) LoadCameraPath(camera_path_field_);
      ImGui::InputText("##export", export_field_, sizeof export_field_);
      ImGui::SameLine();
      if (ImGui::Button("Export")) StartExport(export_field_, export_force_);
      ImGui::Checkbox("overwrite", &export_force_);
      ImGui::SameLine();
      ImGui::TextDisabled("a folder of PNGs, or .mp4");
      if (export_job_.running())
        ImGui::ProgressBar(
            export_total_ > 0 ? static_cast<float>(*export_done_) / export_total_ : 0,
            ImVec2(-1, 0),
            fmt::format("{}/{} frames", export_done_->load(), export_total_).c_str());
    }
    if (ImGui::CollapsingHeader("View file")) {
      ImGui::InputText("##view", view_field_, sizeof view_field_);
      if (ImGui::Button("Save (ctrl+S)")) SaveView(view_field_, true);
      ImGui::SameLine();
      if (ImGui::Button("Load (ctrl+O)")) LoadViewFile(view_field_);
      ImGui::SameLine();
      if (ImGui::Button("Screenshot (P)")) OnKey(GLFW_KEY_P, GLFW_PRESS, 0);
    }
  } else if (!load_.running()) {
    ImGui::TextWrapped("Drop a light field folder or file on the window, or type its path above.");
  }
  ImGui::TextDisabled("F1: help   Tab: hide panels");
  ImGui::End();
  if (lf_ && focus_mode_ == FocusMode::kPlaneSet && show_scores_) DrawScores();
  if (lf_ && show_inset_) DrawApertureInset();
  if (lf_ && picking_points_) {  // three-point mode: the points picked so far, where they are seen
    const DesiredCamera camera = FrameCamera();
    for (const Vec3& p : picking_)
      if (const auto px = camera.projection().Project(p))
        ImGui::GetForegroundDrawList()->AddCircleFilled(
            ImVec2(static_cast<float>(px->x()) + 0.5f, static_cast<float>(px->y()) + 0.5f), 4,
            IM_COL32(80, 255, 120, 255));
  }
  if (lf_ && look_inside_) {
    DrawLookInside();
    if (look_.valid) {  // the looked-at pixel
      ImDrawList* dl = ImGui::GetForegroundDrawList();
      const ImVec2 c(static_cast<float>(look_x_) + 0.5f, static_cast<float>(look_y_) + 0.5f);
      dl->AddCircle(c, 6, IM_COL32(255, 220, 0, 255), 16, 1.5f);
      dl->AddLine(ImVec2(c.x - 10, c.y), ImVec2(c.x - 4, c.y), IM_COL32(255, 220, 0, 255), 1.5f);
      dl->AddLine(ImVec2(c.x + 4, c.y), ImVec2(c.x + 10, c.y), IM_COL32(255, 220, 0, 255), 1.5f);
      dl->AddLine(ImVec2(c.x, c.y - 10), ImVec2(c.x, c.y - 4), IM_COL32(255, 220, 0, 255), 1.5f);
      dl->AddLine(ImVec2(c.x, c.y + 4), ImVec2(c.x, c.y + 10), IM_COL32(255, 220, 0, 255), 1.5f);
    }
  }

  // Frame time and renderer, always on screen with the panels.
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(fb_w_) - 8, static_cast<float>(fb_h_) - 8),
                          ImGuiCond_Always, ImVec2(1, 1));
  ImGui::SetNextWindowBgAlpha(0.55f);
  ImGui::Begin("##stats", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoFocusOnAppearing);
  ImGui::Text("%s%s%s | frame %.1f ms | render %.1f ms%s", ToString(view_.renderer).c_str(),
              render_path_.empty() ? "" : " ", render_path_.c_str(), frame_ms_, last_render_ms_,
              shown_scale_ == 1.0 && shown_stride_ == 1
                  ? (shown_gen_ == generation_ ? " | exact" : "")
                  : fmt::format(" | preview {:.0f}%{}", 100 * shown_scale_,
                                shown_stride_ > 1 ? ", 1/4 cameras" : "")
                        .c_str());
  ImGui::End();
  if (drag_ == DragMode::kRegion) {
    ImGui::GetForegroundDrawList()->AddRect(ImVec2(press_x_, press_y_), ImVec2(last_x_, last_y_),
                                            IM_COL32(255, 220, 0, 255), 0, 0, 2);
  }
}

// The score view (Fig. 4-10, 4-13): the plane set's score texture of one plane, or the plane
// each pixel scores best on, at the pixels of the scores' reference camera.
void App::DrawScores() {
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(fb_w_) - 8, 8), ImGuiCond_Always, ImVec2(1, 0));
  ImGui::Begin("Scores", &show_scores_, ImGuiWindowFlags_AlwaysAutoResize);
  if (!scores_ || score_textures_.empty()) {
    ImGui::TextUnformatted("scoring...");
    ImGui::End();
    return;
  }
  const ScoreVolume& v = scores_->volume;
  const int n = static_cast<int>(v.size());
  ImGui::SetNextItemWidth(200);
  ImGui::SliderInt("plane", &score_plane_, -1, n - 1, score_plane_ < 0 ? "best" : "%d");
  const int i = score_plane_ < 0 ? n : score_plane_;
  const float w = 256, h = w * score_h_ / std::max(1, score_w_);
  ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(score_textures_[i])),
               ImVec2(w, h));
  if (score_plane_ < 0)
    ImGui::TextUnformatted("best plane per pixel (blue: plane 0, nearest)");
  else if (score_plane_ < static_cast<int>(v.inverse_depths.size()))
    ImGui::Text("plane %d at depth %.4g (white: likely)", score_plane_,
                1.0 / v.inverse_depths[score_plane_]);
  ImGui::End();
}

void App::DrawFrame() {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, fb_w_, fb_h_);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0.08f, 0.08f, 0.09f, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  if (lf_ && tex_w_ > 0 && (shown_gen_ > 0)) {
    glUseProgram(program_);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, gl_texture_ ? gl_texture_ : texture_);
    if (gl_texture_) {
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    }
    glUniform1i(glGetUniformLocation(program_, "frame"), 0);
    glUniform1i(glGetUniformLocation(program_, "encode"), gl_texture_ ? 1 : 0);
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glBindVertexArray(0);
  }
}

// ---- Script.

// Runs the script's next event when the app is ready for it. Returns false when it is done.
bool App::StepScript() {
  if (script_pos_ >= script_.size()) return false;
  if (Clock::now() < wait_until_) return true;
  // Every event waits for loads and focus searches, so a script never races them.
  if (Busy()) return true;
  const ScriptEvent& e = script_[script_pos_];
  using T = ScriptEvent::Type;
  if (e.type != T::kDrop && e.type != T::kWaitMs && !lf_) {
    SetStatus(fmt::format("script action {}: no light field is open", e.action), true);
    script_pos_ = script_.size();
    return false;
  }
  switch (e.type) {
    case T::kPress: OnMouseButton(e.button, GLFW_PRESS, e.mods, e.x, e.y); break;
    case T::kMove: OnCursor(e.x, e.y); break;
    case T::kRelease: OnMouseButton(e.button, GLFW_RELEASE, e.mods, e.x, e.y); break;
    case T::kScroll: OnScroll(e.scroll, e.mods); break;
    case T::kKey:
      OnKey(e.key, GLFW_PRESS, e.mods);
      OnKey(e.key, GLFW_RELEASE, e.mods);
      break;
    case T::kDrop: OnDrop(e.paths); break;
    case T::kWaitMs:
      wait_until_ = Clock::now() + std::chrono::microseconds(static_cast<int64_t>(e.ms * 1000));
      break;
    case T::kWaitExact:
      if (!ExactOnScreen()) return true;
      break;
  }
  ++script_pos_;
  return true;
}

int App::Run() {
  if (!opt_.script.empty()) {
    try {
      script_ = ReadScript(opt_.script);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "drlf-view: error: %s\n", e.what());
      return 1;
    }
  }
  for (const std::string* out : {&opt_.screenshot, &opt_.save_view, &opt_.save_status,
                                 &opt_.save_epi, &opt_.export_path, &opt_.save_camera_path}) {
    try {
      if (out == &opt_.export_path && !out->empty())
        CheckExportTarget(*out, opt_.force);  // a folder of frames, or an .mp4
      else if (!out->empty())
        CheckWritable(*out, opt_.force);
    } catch (const OutputExistsError& e) {
      std::fprintf(stderr, "drlf-view: error: %s (pass --force to overwrite)\n", e.what());
      return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "drlf-view: error: %s\n", e.what());
      return 1;
    }
  }
  if (!opt_.view_file.empty()) {
    try {
      pending_view_ = ReadViewFile(opt_.view_file);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "drlf-view: error: %s\n", e.what());
      return 1;
    }
  }
  if (!InitWindow()) return 1;
  show_ui_ = !opt_.hide_ui;
  Progress::SetEnabled(false);
  Progress::SetObserver(OnProgress);
  if (!opt_.input.empty()) StartLoad(opt_.input);
  if (opt_.bench) return RunBench();

  bool final_frame = false;
  while (!glfwWindowShouldClose(window_)) {
    const auto t0 = Clock::now();
    // Sleep until an event (input, or a worker's finished frame or job: they post an empty event)
    // or until the input settles and the exact frame is due; never spin while a frame renders, so
    // the UI thread leaves the cores to the renderer.
    double timeout = load_.running() ? 0.05 : 0.25;  // the progress bar's refresh
    const double since = MsSince(last_input_);
    if (since < kInputSettleMs)
      timeout = std::min(timeout, (kInputSettleMs - since) / 1000 + 0.002);
    if (!script_.empty() || final_frame) {
      const double wait_ms = -MsSince(wait_until_);
      if (script_pos_ < script_.size() && wait_ms > 0)
        timeout = std::min(timeout, wait_ms / 1000);
      else if (!Busy() && !worker_->busy())
        timeout = 0;  // the next event, or the final capture, can run now
    }
    if (timeout > 0)
      glfwWaitEventsTimeout(timeout);
    else
      glfwPollEvents();
    glfwGetFramebufferSize(window_, &fb_w_, &fb_h_);
    if (fb_w_ != tex_w_ || fb_h_ != tex_h_) {
      if (shown_scale_ == 1.0 && shown_gen_ == generation_) Changed();  // a resize is a new frame
    }
    PollJobs();
    const bool scripting = !script_.empty() && StepScript();
    StepPlayback();
    if (worker_->Take(&frame_)) UploadFrame(frame_);
    RequestFrame();
    UpdateLookInside();

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (show_ui_) DrawUi();
    if (show_help_) DrawHelp();
    ImGui::Render();
    DrawFrame();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

    // Scripted mode: once every action has run, wait for the exact frame, then write the outputs.
    if (!script_.empty() || opt_.exit) {
      // --export-path: the camera path once the script has run, before the other outputs.
      if (!scripting && !Busy() && !opt_.export_path.empty() && !export_started_ && lf_) {
        export_started_ = true;
        if (opt_.seconds_per_key) seconds_per_key_ = static_cast<float>(*opt_.seconds_per_key);
        path_fps_ = static_cast<float>(opt_.path_fps);
        StartExport(opt_.export_path, opt_.force);
      }
      if (!scripting && !Busy() && (ExactOnScreen() || !lf_ || render_error_)) {
        if (final_frame) {
          // The status first: the message on screen in the captured frame.
          if (!opt_.save_status.empty()) SaveStatus(opt_.save_status);
          if (!opt_.screenshot.empty()) Screenshot(opt_.screenshot, opt_.force);
          if (!opt_.save_view.empty()) SaveView(opt_.save_view, opt_.force);
          if (!opt_.save_epi.empty()) SaveEpi(opt_.save_epi);
          if (!opt_.save_camera_path.empty()) SaveCameraPath(opt_.save_camera_path, opt_.force);
          if (opt_.exit) glfwSetWindowShouldClose(window_, GLFW_TRUE);
          script_.clear();
          script_done_ = true;
        }
        final_frame = !script_done_;  // draw the exact frame once more, then capture it
      }
    }
    glfwSwapBuffers(window_);
    frame_ms_ = 0.9 * frame_ms_ + 0.1 * MsSince(t0);
  }
  return 0;
}

// ---- Benchmark: whole frames (render + UI + present) per configuration.

int App::RunBench() {
  // Wait for the light field.
  while (load_.running()) {
    glfwPollEvents();
    PollJobs();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  PollJobs();
  if (!lf_) {
    std::fprintf(stderr, "drlf-view: error: %s\n", status_.c_str());
    return 1;
  }
  struct Config {
    int w, h;
    double diameter;
  };
  const std::vector<Config> configs = {
      {510, 510, 5.8}, {510, 510, 14.5}, {1024, 768, 5.8}, {1024, 768, 14.5}};
  const View base = view_;
  const NavCamera base_nav = nav_;
  for (const Config& c : configs) {
    glfwSetWindowSize(window_, c.w, c.h);
    for (int i = 0; i < 50; ++i) {  // let the window manager (or Xvfb) apply the size
      glfwPollEvents();
      glfwGetFramebufferSize(window_, &fb_w_, &fb_h_);
      if (fb_w_ == c.w && fb_h_ == c.h) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    view_ = base;
    nav_ = base_nav;
    view_.aperture.shape = ApertureShape::kDisc;
    view_.aperture.size = c.diameter;
    Changed();
    std::vector<double> frame_ms, render_ms;
    for (int f = 0; f < opt_.bench_frames + 1; ++f) {
      const auto t0 = Clock::now();
      glfwPollEvents();
      Changed();  // every frame is a new exact frame, as while the user drags
      RequestFrame(true);
      if (view_.renderer == ViewRenderer::kCoherent) {
        worker_->Wait();
        if (worker_->Take(&frame_)) UploadFrame(frame_);
      }
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      if (show_ui_) DrawUi();
      ImGui::Render();
      DrawFrame();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      glfwSwapBuffers(window_);
      glFinish();
      if (f > 0) {  // the first frame warms up (texture allocation, GL upload)
        frame_ms.push_back(MsSince(t0));
        render_ms.push_back(last_render_ms_);
      }
      frame_ms_ = MsSince(t0);
    }
    if (render_error_) {
      std::fprintf(stderr, "drlf-view: error: %s\n", status_.c_str());
      return 1;
    }
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      const size_t n = v.size();
      return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    };
    const ResolvedView rv = ResolveView(*lf_, ViewOfFrame());
    nlohmann::ordered_json j;
    j["config"] = fmt::format("{}x{}-disc{:g}", c.w, c.h, c.diameter);
    j["renderer"] = ToString(view_.renderer);
    j["path"] = render_path_;
    j["width"] = fb_w_;
    j["height"] = fb_h_;
    j["aperture"] = "disc";
    j["aperture_size"] = c.diameter;
    j["focus_disparity"] = focus_disparity_;
    j["cameras_in_aperture"] = CamerasInAperture(*lf_, rv.camera, rv.settings);
    j["frames"] = opt_.bench_frames;
    j["ui"] = show_ui_;
    j["ms_per_frame"] = std::round(median(frame_ms) * 100) / 100;
    j["render_ms"] = std::round(median(render_ms) * 100) / 100;
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int RunViewer(const ViewerOptions& options) {
  App app(options);
  return app.Run();
}

}  // namespace drlf::viewer
