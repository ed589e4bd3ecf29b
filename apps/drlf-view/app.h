#pragma once
// drlf-view's glue: the window, the frame loop, the workers' results, the input handlers. What is
// shown lives in the view model (view_model.h); each panel draws in its own file (panel_*.cc),
// the keys are one table (keymap.cc), the outputs and the benchmark have their own files.

#include <epoxy/gl.h>
// GLFW after epoxy, which provides the GL declarations.
#include <GLFW/glfw3.h>

#include <array>
#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera_path.h"
#include "display.h"
#include "drlf/analysis/autofocus.h"
#include "drlf/analysis/sampling.h"
#include "drlf/integral/lens_array.h"
#include "drlf/render/gl/gl_renderer.h"
#include "drlf/view/session.h"
#include "keymap.h"
#include "layout.h"
#include "panels.h"
#include "render_worker.h"
#include "script.h"
#include "view_model.h"
#include "viewer.h"

namespace drlf::viewer {

enum class DragMode { kNone, kPan, kDolly, kRotate, kRegion };

// Input counts as active this long after the last event.
inline constexpr double kInputSettleMs = 150.0;

// A focus search's result (click-to-focus or auto-focus on a rectangle).
struct FocusResult {
  std::string kind;  // "click" or "region"
  bool found = false;
  double disparity = 0, depth = 0;
  Vec3 p_world = Vec3::Zero();
  double x = 0, y = 0;              // click
  PixelRegion region;               // region
  double plane_step_disparity = 0;  // spacing of the swept planes
};

// Auto-focus on a rectangle of the frame (ctrl-drag; F: the whole frame): a rectangle of more
// than four times a subsample's pixels is swept on the subsample (AutoFocusSubsample).
AutoFocusOptions ViewerAutoFocusOptions(const PixelRegion& region, Vignetting vignetting,
                                        std::vector<uint8_t> excluded);

// The light field's load: views read so far of the total (0 of 0 until the loader says).
void LoadProgress(int64_t* done, int64_t* total);

// The camera path: key views, playback, export (a job: frames rendered off the UI thread).
struct CameraPathState {
  std::vector<KeyView> keys;
  float seconds_per_key = 2, fps = 25;
  bool playing = false;
  Clock::time_point play_start;
  char export_field[1024] = "path.mp4";
  char file_field[1024] = "camera_path.json";
  bool loaded = false;  // --camera-path, once
  bool export_force = false;
  Job<std::string> export_job;
  std::shared_ptr<std::atomic<int>> export_done = std::make_shared<std::atomic<int>>(0);
  // Set when the window closes: the export stops after its current frame and leaves nothing.
  std::shared_ptr<std::atomic<bool>> export_cancel = std::make_shared<std::atomic<bool>>(false);
  int export_total = 0;
  bool export_started = false;  // scripted mode: --export-path started
};

class App {
 public:
  explicit App(const ViewerOptions& o) : opt_(o) {}
  ~App();
  int Run();

  // The input handlers, called by the GLFW callbacks (after ImGui has had its say) and by the
  // script with the same arguments. Positions are in the window's framebuffer pixels; the
  // handlers take them to the frame's (the frame starts at the docked panel's right edge).
  void OnMouseButton(int button, int action, int mods, double x, double y);
  // over_ui: the cursor is over a panel (it then moves no look-inside ray).
  void OnCursor(double x, double y, bool over_ui = false);
  void OnScroll(double steps, int mods);
  void OnKey(int key, int action, int mods);
  void OnDrop(const std::vector<std::string>& paths);

  // The key map (keymap.cc): every key's action, in the order the help lists them.
  static const std::vector<KeyAction> kKeyActions;
  // The panel's widgets by name, for scripts (widgets.cc).
  static const std::vector<WidgetAction> kWidgetActions;

  // Whether a window point is over the panels or a window (a press there is the widget's).
  bool OverUi(double x, double y) const;

 private:
  // app.cc: the window, the loop, the jobs, the frames.
  bool InitWindow();
  // The window's size, the panel's width, and the frame's place and size (model_.fb_w, fb_h).
  void UpdateLayout();
  UiRect FrameRect() const;
  void StartLoad(const std::string& path);
  void PollJobs();
  void PollFocusJob();
  void ApplyLoaded(std::shared_ptr<LightField> lf);
  void RequestFrame(bool force = false);
  bool RenderGl(double scale);
  void UploadFrame(const RenderResult& r);
  // One frame of the UI (ImGui), drawn over the light field's frame.
  void DrawWindow(bool help);
  bool ExactOnScreen() const;
  bool Busy() const;
  bool StepScript();
  // A script's {"action": name, "value": V} for a widget (widgets.cc).
  void RunWidgetAction(const std::string& name, const std::string& value);
  // After the script: the camera path export, then (on the exact frame) the outputs.
  void StepScriptedOutputs(bool scripting, bool* final_frame);
  void SetStatus(const std::string& s, bool error = false) { status_.Set(s, error); }

  // input.cc: focus searches (analysis/autofocus.h) and depth from focus, on their own threads.
  void StartDrag(double x, double y);
  void CheckOnData();
  // Continuous auto-focus (U): once input settles with the camera somewhere new, F again.
  bool AutoFocusDue() const;
  void ToggleContinuousAutoFocus();
  void StepContinuousAutoFocus();
  void FocusAtPixel(double x, double y);
  void RegionFocus(PixelRegion region);
  void StartDepthFromFocus();

  // panel_*.cc: the panels.
  void DrawUi();
  void DrawMainPanel();
  void DrawLoadSection();
  void DrawCameraSection();
  void DrawFocusSection();
  void DrawPlaneSetControls();
  void DrawDepthMapSection();
  void DrawApertureSection();
  void DrawSamplingControls();
  void DrawCameraPathSection();
  void DrawViewFileSection();
  void DrawOverlays();
  void DrawStats();

  // outputs.cc: screenshots, view files, the status, the EPI, camera path files and export.
  void Screenshot(const std::filesystem::path& path, bool overwrite);
  void ScreenshotNow();  // P: a time-stamped PNG in the working folder
  void SaveView(const std::filesystem::path& path, bool overwrite);
  void LoadViewFile(const std::filesystem::path& path);
  void SaveStatus(const std::filesystem::path& path);
  void SaveEpi(const std::filesystem::path& path);
  void AddKeyView();
  void TogglePlayback();
  void StepPlayback();
  void LoadCameraPath(const std::filesystem::path& file);
  void SaveCameraPath(const std::filesystem::path& file, bool overwrite);
  bool StartExport(const std::filesystem::path& target, bool overwrite);
  // prints.cc: the view as a quilt, an integral photograph or a lenticular print.
  void ExportQuilt(const std::filesystem::path& target, bool overwrite);
  void ExportIntegral(const std::filesystem::path& target, bool overwrite);
  void ExportLenticular(const std::filesystem::path& target, bool overwrite);
  void DrawExportSection();
  // The outputs of scripted mode, after the script's exact frame.
  void WriteScriptOutputs();

  // bench.cc.
  int RunBench();
  void BenchAutoFocus();

  ViewerOptions opt_;
  GLFWwindow* window_ = nullptr;
  bool gl43_ = false;
  StatusLog status_;
  ViewModel model_{opt_, &status_};

  // Jobs.
  Job<std::shared_ptr<LightField>> load_;
  std::string loading_path_;
  std::optional<View> pending_view_;             // --view: applied to the first light field loaded
  Job<std::shared_ptr<const Image>> depth_job_;  // depth from focus
  Job<FocusResult> focus_job_;
  // The exports of the view (prints.cc): ctrl+E a quilt, ctrl+I an integral photograph, ctrl+L a
  // lenticular print, one at a time; their files and lens arrays (drlf integral's and drlf
  // lenticular's defaults).
  Job<std::string> print_job_;
  char quilt_field_[1024] = "view.png";
  char integral_field_[1024] = "integral.png";
  char lenticular_field_[1024] = "lenticular.png";
  std::string integral_lens_ = LensArrayRequest{}.preset;
  std::string lenticular_lens_ = "lpi60";
  std::vector<FocusResult> focus_results_;

  // Frames.
  std::unique_ptr<RenderWorker> worker_;
  RenderResult frame_;
  Display display_;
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
  std::unique_ptr<GlRenderer> gl_;         // in the window's own context
  std::optional<ViewSession> gl_session_;  // the gl frames' views, resolved
  const LightField* gl_lf_ = nullptr;
  std::shared_ptr<const FocalSurface> focal_;  // the exact frame's focal surface

  // The panels' own state.
  ScoreView scores_;
  LookInsideView look_;
  ApertureInset inset_;
  CameraPathState path_;

  // Input.
  DragMode drag_ = DragMode::kNone;
  double press_x_ = 0, press_y_ = 0, last_x_ = 0, last_y_ = 0;
  bool moved_ = false;
  double drag_rate_ = 0;  // the drag's rate, from its start (StartDrag)
  // Whether the camera is over the data (CheckOnData): the generation checked, the fewest
  // cameras in the aperture seen and how many views were checked (status.json), off the data.
  uint64_t checked_gen_ = 0;
  int aperture_min_ = 0, aperture_checks_ = 0;
  bool off_data_ = false;
  Clock::time_point last_input_ = Clock::now() - std::chrono::seconds(10);
  bool show_ui_ = true, show_help_ = false;
  // Layout (layout.h): the window's framebuffer size, the docked panel's width and whether it is
  // collapsed, the frame's left edge (the panel's right edge; 0 without the panels).
  int win_w_ = 0, win_h_ = 0, frame_x_ = 0;
  float panel_w_ = kDefaultPanelWidth;
  bool panel_collapsed_ = false;
  // A script's mouse, which ImGui sees instead of the pointer's (so a scripted click on a widget
  // works the widget), while a script has moved it.
  bool script_mouse_ = false;
  double script_mx_ = 0, script_my_ = 0;
  bool script_down_[3] = {false, false, false};
  // Continuous auto-focus: on, and the pose it last focused from.
  bool continuous_af_ = false;
  Vec3 af_centre_ = Vec3::Constant(std::nan(""));
  Mat3 af_rotation_ = Mat3::Zero();
  // P: the screenshot's file, taken once the exact frame is drawn.
  std::string pending_shot_;
  char path_field_[1024] = "";
  char view_field_[1024] = "view.json";

  // Script.
  std::vector<ScriptEvent> script_;
  size_t script_pos_ = 0;
  Clock::time_point wait_until_ = Clock::now();
  bool script_done_ = false;
};

}  // namespace drlf::viewer
