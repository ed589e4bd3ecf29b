// drlf-view's window: GLFW events, the load and focus jobs' results, the frames of the render
// worker and the gl renderers, the frame loop.

#include "app.h"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "drlf/lightfield/loaders.h"
#include "drlf/util/error.h"
#include "drlf/util/progress.h"
#include "drlf/view/view_file.h"
#include "outputs.h"

namespace drlf::viewer {
namespace fs = std::filesystem;

namespace {

// ---- Load progress, from drlf's progress bars (util/progress.h) on the loader's threads.
std::atomic<int64_t> g_progress_done{0}, g_progress_total{0};
void OnProgress(const std::string&, int64_t done, int64_t total) {
  g_progress_done = done;
  g_progress_total = total;
}

// Previews with fewer cameras keep every second camera of the grid in s and t (a quarter of them)
// when the aperture holds at least this many, with renormalised vignetting (raw weights would
// darken by the cameras left out).
constexpr int kFewerCamerasMin = 32;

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

// Whether the cursor is over a widget: ImGui says so, or (a move and a press in one frame,
// before ImGui's hover catches up) it lies on a window the last frame drew.
bool CursorOverUi(GLFWwindow* w, double* x, double* y) {
  glfwGetCursorPos(w, x, y);
  ToFramebuffer(w, x, y);
  return ImGui::GetIO().WantCaptureMouse || AppOf(w)->OverUi(*x, *y);
}

void MouseButtonCallback(GLFWwindow* w, int button, int action, int mods) {
  ImGui_ImplGlfw_MouseButtonCallback(w, button, action, mods);
  // A press over a panel belongs to ImGui; a release always reaches the app (ending its drag).
  double x, y;
  if (CursorOverUi(w, &x, &y) && action == GLFW_PRESS) return;
  AppOf(w)->OnMouseButton(button, action, mods, x, y);
}
void CursorCallback(GLFWwindow* w, double x, double y) {
  ToFramebuffer(w, &x, &y);
  AppOf(w)->OnCursor(x, y, ImGui::GetIO().WantCaptureMouse || AppOf(w)->OverUi(x, y));
}
void ScrollCallback(GLFWwindow* w, double dx, double dy) {
  ImGui_ImplGlfw_ScrollCallback(w, dx, dy);
  double x, y;
  if (CursorOverUi(w, &x, &y)) return;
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

}  // namespace

void LoadProgress(int64_t* done, int64_t* total) {
  *total = g_progress_total.load();
  *done = g_progress_done.load();
}

App::~App() {
  worker_.reset();
  // Jobs still running (a load, a focus search) finish before GLFW goes; they post to it.
  load_.Join();
  focus_job_.Join();
  depth_job_.Join();
  *path_.export_cancel = true;
  path_.export_job.Join();
  print_job_.Join();
  if (window_) {
    glfwMakeContextCurrent(window_);
    gl_.reset();
    display_.Release();
    scores_.Release();
    look_.Release();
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
  bool frame_size = false;  // w x h is the frame's, not the window's
  if (!opt_.view_file.empty() && opt_.width == 0) {
    // Open at the view file's frame size when it names one, so the frame is the file's.
    try {
      const View v = ReadViewFile(opt_.view_file);
      if (v.camera.given) {
        w = v.camera.given->width();
        h = v.camera.given->height();
        frame_size = true;
      } else if (v.camera.edit.size) {
        std::tie(w, h) = *v.camera.edit.size;
        frame_size = true;
      }
    } catch (const std::exception&) {
      // Reported when the view is applied.
    }
  }
  // The docked panel: kDefaultPanelWidth, or 40% of a narrow window; beside a view file's frame.
  panel_w_ = ClampPanelWidth(std::min(kDefaultPanelWidth, 0.4f * w), w);
  if (frame_size && !opt_.hide_ui) {
    panel_w_ = kDefaultPanelWidth;
    w += static_cast<int>(panel_w_);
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
  ImGui::StyleColorsDark();  // opaque windows: none lies over the frame's centre (layout.h)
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

  display_.Init();
  worker_ = std::make_unique<RenderWorker>();
  return true;
}

// ---- Loading and the jobs' results.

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
      if (model_.lf) std::snprintf(path_field_, sizeof path_field_, "%s", model_.lf_path.c_str());
    } else {
      const auto previous = model_.lf;
      const std::string previous_path = model_.lf_path;
      try {
        model_.lf_path = loading_path_;
        ApplyLoaded(std::move(lf));
      } catch (const std::exception& e) {  // a light field the viewer cannot show
        model_.lf = previous;
        model_.lf_path = previous_path;
        if (model_.lf) model_.range = SuggestFocusRange(*model_.lf);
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
      m.camera = CameraRef::AtIndex(model_.lf->CentreCamera());
      model_.FocusOnMap(m);
      if (model_.focus_mode == FocusMode::kMap)
        SetStatus(fmt::format("depth from focus: focused on the disparity map of camera {}",
                              model_.lf->camera(model_.lf->CentreCamera()).name));
    }
  }
  std::string exported;
  if (print_job_.Poll(&exported, &error))
    SetStatus(error.empty() ? exported : "export: " + error, !error.empty());
  if (path_.export_job.Poll(&exported, &error)) {
    if (!error.empty())
      SetStatus("export: " + error, true);
    else
      SetStatus(exported);
  }
  PollFocusJob();
}

void App::PollFocusJob() {
  FocusResult f;
  std::string error;
  if (!focus_job_.Poll(&f, &error)) return;
  if (!error.empty()) {
    SetStatus("focus: " + error, true);
  } else if (!f.found) {
    SetStatus("focus: no camera sees that part of the view", true);
  } else {
    focus_results_.push_back(f);
    const bool finite = std::isfinite(f.depth) && f.p_world.allFinite();
    if (f.kind == "click" && model_.picking_points) {
      model_.PickedPoint(f.p_world, f.disparity, f.x, f.y, finite);
    } else {
      model_.SetFocusDisparity(f.disparity);
      SetStatus(fmt::format("{}: focus at disparity {:.4g}{}",
                            f.kind == "click" ? "click-to-focus" : "auto-focus", f.disparity,
                            DepthNote(model_.lf->disparity_model(), f.disparity)));
    }
  }
}

void App::ApplyLoaded(std::shared_ptr<LightField> lf) {
  model_.SetLightField(std::move(lf));
  gl_.reset();
  const LightField& l = *model_.lf;
  // The message first: what the view's settings refuse (an aperture image, a view file's
  // field) then stays on screen after it.
  SetStatus(fmt::format("opened {}: {} views of {}x{} ({})", model_.lf_path, l.size(), l.width(),
                        l.height(), l.source_format()));
  model_.SetDefaultView();
  if (pending_view_) {
    model_.AdoptView(*pending_view_);
    pending_view_.reset();
  }
  if (!opt_.camera_path.empty() && !path_.loaded) {
    path_.loaded = true;
    LoadCameraPath(opt_.camera_path);
  }
}

bool App::Busy() const {
  return load_.running() || focus_job_.running() || depth_job_.running() ||
         path_.export_job.running() || print_job_.running() || !pending_shot_.empty() ||
         AutoFocusDue();
}

bool App::ExactOnScreen() const {
  return model_.lf && shown_gen_ == model_.generation && shown_scale_ == 1.0 &&
         shown_stride_ == 1 && !render_error_;
}

// ---- Frames.

void App::RequestFrame(bool force) {
  ViewModel& m = model_;
  if (!m.lf || m.fb_w <= 0 || m.fb_h <= 0) return;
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
    if (m.view.renderer == ViewRenderer::kCoherent && m.lf->grid() &&
        m.view.aperture.vignetting == Vignetting::kRenormalize &&
        cameras_full_ >= kFewerCamerasMin) {
      stride = 2;
      ms /= 4;
    }
    if (ms > target) scale = std::clamp(std::sqrt(target / ms), 0.2, 1.0);
  }
  scale = scale > 0.95 ? 1.0 : std::round(scale * 20) / 20;
  // Virtual cameras and the occlusion test are drawn by the CPU (ViewSession::RendererFor).
  if (m.view.renderer != ViewRenderer::kCoherent && !SamplingNeedsDepths(m.view.sampling)) {
    if (gl43_ && (force || shown_gen_ != m.generation || shown_scale_ != scale)) {
      if (RenderGl(scale)) return;
    } else if (gl43_) {
      return;
    }
    if (!gl43_) {
      SetStatus("the gl renderers need OpenGL 4.3; using coherent", true);
      m.view.renderer = ViewRenderer::kCoherent;
    } else {
      return;
    }
  }
  if (!force && submitted_gen_ == m.generation && submitted_scale_ == scale &&
      submitted_stride_ == stride)
    return;
  // The worker takes the newest request; one still pending is replaced.
  RenderRequest r;
  r.lf = m.lf;
  r.view = m.ViewOfFrame(scale);
  r.generation = m.generation;
  r.scale = scale;
  r.camera_stride = stride;
  worker_->Submit(std::move(r));
  submitted_gen_ = m.generation;
  submitted_scale_ = scale;
  submitted_stride_ = stride;
}

bool App::RenderGl(double scale) {
  const auto t0 = Clock::now();
  try {
    if (!gl_ || gl_lf_ != model_.lf.get()) {
      gl_ = std::make_unique<GlRenderer>(*model_.lf);
      gl_lf_ = model_.lf.get();
      gl_session_.emplace(model_.lf);
    }
    // A plane set is scored here once per set (the session keeps it while the desired camera
    // moves); depth and disparity maps and plane sets take the GL single pass (per-ray inputs).
    const ResolvedView r = gl_session_->Resolve(model_.ViewOfFrame(scale));
    if (scale == 1) focal_ = std::make_shared<const FocalSurface>(r.settings.focal);
    if (r.plane_set != scores_.scores) {
      scores_.Update(r.plane_set);
      if (scores_.scores && model_.focus_mode == FocusMode::kPlaneSet)
        SetStatus("multi-focal: " + scores_.scores->Describe());
    }
    const GlMethod method = GlRenderer::MethodFor(
        r.settings, model_.view.renderer == ViewRenderer::kGlAccumulate ? GlMethod::kAccumulate
                                                                        : GlMethod::kSinglePass);
    const GLuint texture = gl_->RenderToTexture(r.camera, r.settings, method);
    // RenderToTexture leaves its own framebuffer, viewport and program bound.
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    display_.ShowGlTexture(texture, r.camera.width(), r.camera.height());
    shown_gen_ = model_.generation;
    shown_scale_ = scale;
    shown_stride_ = 1;
    last_render_ms_ = MsSince(t0);
    if (scale == 1) last_exact_ms_ = last_render_ms_;
    render_path_ = ToString(method);
    render_error_ = false;
    return true;
  } catch (const std::exception& e) {
    gl_.reset();
    display_.ShowGlTexture(0, display_.width(), display_.height());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    SetStatus(
        fmt::format("{} renderer: {}; using coherent", ToString(model_.view.renderer), e.what()),
        true);
    model_.view.renderer = ViewRenderer::kCoherent;
    model_.Changed();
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
  if (r.scores != scores_.scores) {
    scores_.Update(r.scores);
    if (scores_.scores && model_.focus_mode == FocusMode::kPlaneSet)
      SetStatus("multi-focal: " + scores_.scores->Describe());
  }
  display_.Upload(r.out.color.width(), r.out.color.height(), r.rgba.data());
  shown_gen_ = r.generation;
  shown_scale_ = r.scale;
  shown_stride_ = r.camera_stride;
}

void App::UpdateLayout() {
  glfwGetFramebufferSize(window_, &win_w_, &win_h_);
  const float panel = panel_collapsed_ ? kCollapsedPanelWidth : ClampPanelWidth(panel_w_, win_w_);
  frame_x_ = show_ui_ ? std::min(static_cast<int>(std::lround(panel)), std::max(0, win_w_ - 1)) : 0;
  model_.fb_w = std::max(1, win_w_ - frame_x_);
  model_.fb_h = std::max(1, win_h_);
}

UiRect App::FrameRect() const {
  return {static_cast<float>(frame_x_), 0, static_cast<float>(model_.fb_w),
          static_cast<float>(model_.fb_h)};
}

bool App::OverUi(double x, double y) const {
  if (show_ui_ && x < frame_x_) return true;  // the docked panel
  return PointOverUi(static_cast<float>(x), static_cast<float>(y));
}

void App::DrawWindow(bool help) {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  if (script_mouse_) {  // a script's mouse instead of the pointer's
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(static_cast<float>(script_mx_), static_cast<float>(script_my_));
    for (int b = 0; b < 3; ++b) io.MouseDown[b] = script_down_[b];
  }
  ImGui::NewFrame();
  if (show_ui_) DrawUi();
  if (help) DrawHelpWindow(win_w_, win_h_, &show_help_);
  ImGui::Render();
  display_.Draw(frame_x_, model_.fb_w, model_.fb_h, win_w_, win_h_, model_.lf && shown_gen_ > 0);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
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
  if (e.type != T::kDrop && e.type != T::kWaitMs && !model_.lf) {
    SetStatus(fmt::format("script action {}: no light field is open", e.action), true);
    script_pos_ = script_.size();
    return false;
  }
  const bool mouse = e.type == T::kPress || e.type == T::kMove || e.type == T::kRelease;
  if (mouse) {  // ImGui sees the script's mouse (DrawWindow)
    script_mouse_ = true;
    script_mx_ = e.x;
    script_my_ = e.y;
    if (e.button >= 0 && e.button < 3 && e.type != T::kMove)
      script_down_[e.button] = e.type == T::kPress;
  }
  // P waits for the exact frame, as the window's key does (pending_shot_).
  if (e.type == T::kKey && !ExactOnScreen())
    if (const KeyAction* a = FindKeyAction(e.key, e.mods);
        a && std::string(a->name) == "screenshot")
      return true;
  switch (e.type) {
    // As the window's callbacks: a press on a widget is the widget's, a release always the app's.
    case T::kPress:
      if (!OverUi(e.x, e.y)) OnMouseButton(e.button, GLFW_PRESS, e.mods, e.x, e.y);
      break;
    case T::kMove: OnCursor(e.x, e.y, OverUi(e.x, e.y)); break;
    case T::kRelease: OnMouseButton(e.button, GLFW_RELEASE, e.mods, e.x, e.y); break;
    case T::kScroll: OnScroll(e.scroll, e.mods); break;
    case T::kKey:
      OnKey(e.key, GLFW_PRESS, e.mods);
      OnKey(e.key, GLFW_RELEASE, e.mods);
      break;
    case T::kDrop: OnDrop(e.paths); break;
    case T::kSet:
      // Through the view file's reader: a refused value is the message every front end gives.
      try {
        model_.AdoptView(WithViewFileField(model_.ViewOfFrame(), e.paths[0],
                                           nlohmann::json::parse(e.value), "set"));
      } catch (const InputError& err) {
        SetStatus(err.what(), true);
      }
      break;
    case T::kWidget: RunWidgetAction(e.paths[0], e.value); break;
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

// Scripted mode: once every action has run, wait for the exact frame, then write the outputs.
void App::StepScriptedOutputs(bool scripting, bool* final_frame) {
  // --export-path: the camera path once the script has run, before the other outputs.
  if (!scripting && !Busy() && !opt_.export_path.empty() && !path_.export_started && model_.lf) {
    path_.export_started = true;
    if (opt_.seconds_per_key) path_.seconds_per_key = static_cast<float>(*opt_.seconds_per_key);
    path_.fps = static_cast<float>(opt_.path_fps);
    StartExport(opt_.export_path, opt_.force);
  }
  if (!scripting && !Busy() && (ExactOnScreen() || !model_.lf || render_error_)) {
    if (*final_frame) {
      WriteScriptOutputs();
      if (opt_.exit) glfwSetWindowShouldClose(window_, GLFW_TRUE);
      script_.clear();
      script_done_ = true;
    }
    *final_frame = !script_done_;  // draw the exact frame once more, then capture it
  }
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
  if (!CheckOutputs(opt_)) return 1;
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
    UpdateLayout();
    if (model_.fb_w != display_.width() || model_.fb_h != display_.height()) {
      if (shown_scale_ == 1.0 && shown_gen_ == model_.generation)
        model_.Changed();  // a resize is a new frame
    }
    PollJobs();
    const bool scripting = !script_.empty() && StepScript();
    StepPlayback();
    CheckOnData();
    StepContinuousAutoFocus();
    if (worker_->Take(&frame_)) UploadFrame(frame_);
    RequestFrame();
    if (look_.on && model_.lf && ExactOnScreen() && focal_) look_.Update(model_, *focal_);
    DrawWindow(show_help_);
    if (!pending_shot_.empty() && (ExactOnScreen() || !model_.lf || render_error_)) {
      Screenshot(pending_shot_, false);  // P: the exact frame, as drawn
      pending_shot_.clear();
    }
    if (!script_.empty() || opt_.exit) StepScriptedOutputs(scripting, &final_frame);
    glfwSwapBuffers(window_);
    frame_ms_ = 0.9 * frame_ms_ + 0.1 * MsSince(t0);
  }
  return 0;
}

}  // namespace drlf::viewer
