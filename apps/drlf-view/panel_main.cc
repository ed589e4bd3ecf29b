// drlf-view's main panel (top left: open, camera, focus, depth map, aperture, camera path, view
// file), the windows over the frame in their order, and the frame's statistics.

#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "app.h"
#include "drlf/math/format.h"
#include "drlf/view/schema.h"

namespace drlf::viewer {
namespace {

// A slider over a view field's widget range, as its schema row gives it (view/schema.h): the
// same range every front end shows for the field.
bool FieldSlider(const char* label, const char* path, double* value, const char* format) {
  const SchemaField& f = Field(Schema::kView, path);
  float v = static_cast<float>(*value);
  const bool changed = ImGui::SliderFloat(label, &v, static_cast<float>(f.widget_lo),
                                          static_cast<float>(f.widget_hi), format,
                                          f.widget_log ? ImGuiSliderFlags_Logarithmic : 0);
  if (changed) *value = v;
  return changed;
}

bool FieldSlider(const char* label, const char* path, int* value, int hi = 0) {
  const SchemaField& f = Field(Schema::kView, path);
  return ImGui::SliderInt(label, value, static_cast<int>(f.widget_lo),
                          hi > 0 ? hi : static_cast<int>(f.widget_hi));
}

}  // namespace

// The panels in the order ImGui stacks them (later ones on top): the docked panel, then the
// floating windows over the frame, each kept off the frame's centre and the pixel it describes.
void App::DrawUi() {
  DrawMainPanel();
  const bool lf = model_.lf != nullptr;
  const UiRect frame = FrameRect();
  if (lf && model_.focus_mode == FocusMode::kPlaneSet && scores_.show) scores_.Draw(frame);
  if (lf && inset_.show) inset_.Draw(model_, look_, frame);
  DrawOverlays();
}

void App::DrawMainPanel() {
  const float h = static_cast<float>(win_h_);
  ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
  if (panel_collapsed_) {  // a strip with the button that opens the panel
    ImGui::SetNextWindowSize(ImVec2(kCollapsedPanelWidth, h), ImGuiCond_Always);
    ImGui::Begin("##panel_strip", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove);
    if (ImGui::SmallButton(">")) panel_collapsed_ = false;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("show the panel");
    ImGui::End();
    return;
  }
  // Docked at the left, the window's height; its right edge resizes it (the frame follows).
  ImGui::SetNextWindowSize(ImVec2(ClampPanelWidth(panel_w_, win_w_), h), ImGuiCond_Always);
  ImGui::SetNextWindowSizeConstraints(ImVec2(kMinPanelWidth, h),
                                      ImVec2(ClampPanelWidth(1e6f, win_w_), h));
  ImGui::Begin("drlf-view", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoBringToFrontOnFocus);
  panel_w_ = ImGui::GetWindowWidth();
  ImGui::PushItemWidth(-ImGui::GetFontSize() * 7.5f);  // room for the widgets' labels
  if (ImGui::SmallButton("<")) panel_collapsed_ = true;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("collapse the panel (Tab hides every window)");
  ImGui::SameLine();
  DrawLoadSection();
  if (const LightField* lf = model_.lf.get()) {
    ImGui::Text("%zu views of %dx%d, %s", lf->size(), lf->width(), lf->height(),
                lf->source_format().c_str());
    int r = 0;
    while (kRenderers[r] != model_.view.renderer && r < 2) ++r;
    const char* names[] = {"coherent (CPU)", "gl", "gl-accum"};
    if (ImGui::Combo("renderer", &r, names, gl43_ ? 3 : 1)) {
      model_.view.renderer = kRenderers[r];
      model_.Changed();
    }
    DrawCameraSection();
    DrawFocusSection();
    DrawDepthMapSection();
    DrawApertureSection();
    DrawCameraPathSection();
    DrawViewFileSection();
    DrawExportSection();
  } else if (!load_.running()) {
    ImGui::TextWrapped("Drop a light field folder or file on the window, or type its path above.");
  }
  ImGui::TextDisabled("F1: help   Tab: hide panels");
  DrawStats();
  ImGui::PopItemWidth();
  ImGui::End();
}

// The light field's path, the load's progress, the status message.
void App::DrawLoadSection() {
  ImGui::SetNextItemWidth(-60);
  // Enter in the field opens it, as the button does.
  if (ImGui::InputText("##path", path_field_, sizeof path_field_,
                       ImGuiInputTextFlags_EnterReturnsTrue))
    StartLoad(path_field_);
  ImGui::SameLine();
  if (ImGui::Button("Open")) StartLoad(path_field_);
  if (load_.running()) {
    int64_t done = 0, total = 0;
    LoadProgress(&done, &total);
    ImGui::ProgressBar(total > 0 ? static_cast<float>(done) / total : 0.0f, ImVec2(-1, 0),
                       total > 0 ? fmt::format("{}/{} views", done, total).c_str() : "opening");
  }
  if (!status_.text.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text,
                          status_.error ? ImVec4(1, 0.45f, 0.4f, 1) : ImVec4(0.8f, 0.9f, 1, 1));
    ImGui::TextWrapped("%s", status_.text.c_str());
    ImGui::PopStyleColor();
  }
}

void App::DrawCameraSection() {
  if (!ImGui::CollapsingHeader("Camera", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ViewModel& m = model_;
  // The pose, editable: (s, t, z) in camera spacings, and yaw, pitch, roll in degrees from the
  // default camera's orientation (NavCamera::YawPitchRoll); Enter applies a field.
  const Vec3 stz = PositionStz(*m.lf, m.nav.centre());
  float at[3] = {static_cast<float>(stz.x()), static_cast<float>(stz.y()),
                 static_cast<float>(stz.z())};
  if (ImGui::InputFloat3("s t z", at, "%.3f", ImGuiInputTextFlags_EnterReturnsTrue)) {
    m.nav.set_centre(WorldFromStz(*m.lf, Vec3(at[0], at[1], at[2])));
    m.CameraMoved();
  }
  const Mat3 home = NavCamera(DesiredCamera::Default(*m.lf)).rotation();
  const Vec3 ypr = m.nav.YawPitchRoll(home);
  float turn[3] = {static_cast<float>(ypr.x()), static_cast<float>(ypr.y()),
                   static_cast<float>(ypr.z())};
  if (ImGui::InputFloat3("yaw pitch roll", turn, "%.2f", ImGuiInputTextFlags_EnterReturnsTrue)) {
    m.nav.SetYawPitchRoll(home, Vec3(turn[0], turn[1], turn[2]));
    m.CameraMoved();
  }
  if (off_data_)
    ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "off the data: no camera in the aperture (Home)");
  double fov = m.nav.fov_deg();
  if (FieldSlider("fov (deg)", "camera.fov_deg", &fov, "%.1f")) {
    m.nav.set_fov_deg(fov);
    m.Changed();
  }
  if (ImGui::Button("Reset (R)")) OnKey(GLFW_KEY_R, GLFW_PRESS, 0);
  ImGui::SameLine();
  if (ImGui::Button("Nearest camera (C)")) OnKey(GLFW_KEY_C, GLFW_PRESS, 0);
  ImGui::SameLine();
  if (ImGui::Button("Back (Home)")) OnKey(GLFW_KEY_HOME, GLFW_PRESS, 0);
  ImGui::Checkbox("orbit the focus under the cursor (O)", &m.rotate_about_point);
  if (m.rotate_about_point && m.pivot)
    ImGui::Text("last pivot %.4g spacings away",
                (*m.pivot - m.nav.centre()).norm() / CameraSpacing(*m.lf));
  // Section 9.2: on a set whose focal length is a guess, adjust it until the images look
  // undistorted (move into the scene, turn: straight lines stay straight, parallax right).
  double fs = m.view.data_cameras.focal_scale;
  if (FieldSlider("data f (x)", "data_cameras.focal_scale", &fs, "%.3f")) m.SetDataFocalScale(fs);
  ImGui::Text("data cameras %.0f px, %.1f deg (%s)", m.data_focal.px, m.data_focal.fov_deg,
              m.lf->calibrated() ? "calibrated" : "guessed");
  if (m.lf->grid()) {
    static int rc[2] = {0, 0};
    ImGui::InputInt2("row, col", rc);
    ImGui::SameLine();
    if (ImGui::Button("Snap")) m.SnapTo(m.lf->CameraAt(rc[0], rc[1]));
  }
}

void App::DrawFocusSection() {
  if (!ImGui::CollapsingHeader("Focus", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ViewModel& m = model_;
  if (m.focus_mode == FocusMode::kFile) ImGui::TextUnformatted("the view file's focal surface");
  float d = static_cast<float>(m.focus_disparity);
  const float lo = static_cast<float>(std::min(m.range.near_disparity, m.range.far_disparity));
  const float hi = static_cast<float>(std::max(m.range.near_disparity, m.range.far_disparity));
  // While a map, a plane set or the view file's surface is the focus, the slider's disparity is
  // not in use: the slider offers a plane ("focus on a plane").
  const bool plane = m.focus_mode == FocusMode::kPlane;
  if (ImGui::SliderFloat(plane ? "disparity" : "plane at", &d, lo, hi,
                         plane ? "%.3f px" : "(not in use)"))
    m.SetFocusDisparity(d);
  // Depth only where the set states its calibration (DisparityModel::depth_known).
  const DisparityModel& dm = m.lf->disparity_model();
  if (!plane)
    ImGui::TextDisabled("the focus is the %s",
                        m.focus_mode == FocusMode::kMap        ? "depth map"
                        : m.focus_mode == FocusMode::kPlaneSet ? "multi-focal set"
                        : m.focus_mode == FocusMode::kPoints   ? "three-point plane"
                                                               : "view file's surface");
  else if (dm.depth_known()) {
    // The focus distance in the data's own (world) units, editable: Enter focuses there.
    float z = static_cast<float>(dm.DepthFromDisparity(m.focus_disparity));
    if (ImGui::InputFloat("focus distance", &z, 0, 0, "%.4g",
                          ImGuiInputTextFlags_EnterReturnsTrue) &&
        std::isfinite(z) && z != 0)
      m.SetFocusDisparity(dm.DisparityFromDepth(z));
  } else
    ImGui::TextDisabled("depth unknown: no calibration");
  if (ImGui::Checkbox("tilted plane (T)", &m.tilted)) m.SetFocusMode(FocusMode::kPlane);
  if (m.tilted && m.focus_mode == FocusMode::kPlane) {
    float a = static_cast<float>(m.tilt_t_deg), b = static_cast<float>(m.tilt_s_deg);
    bool c = ImGui::SliderFloat("about t (deg)", &a, -80, 80, "%.1f");
    c |= ImGui::SliderFloat("about s (deg)", &b, -80, 80, "%.1f");
    if (c) {
      m.tilt_t_deg = a;
      m.tilt_s_deg = b;
      m.UpdateFocusFromUi();
    }
  }
  if (ImGui::Button("Auto-focus view (F)")) OnKey(GLFW_KEY_F, GLFW_PRESS, 0);
  ImGui::SameLine();
  if (bool c = continuous_af_; ImGui::Checkbox("continuous (U)", &c)) ToggleContinuousAutoFocus();
  if (ImGui::Button(m.picking_points ? "Cancel 3 points (L)" : "Plane by 3 clicks (L)"))
    m.StartPickingPoints();
  if (m.picking_points)
    ImGui::Text("click point %zu of 3", m.picking.size() + 1);
  else if (m.focus_mode == FocusMode::kPoints)
    ImGui::TextUnformatted("the plane through the three clicked points");
  if (focus_job_.running()) {
    ImGui::SameLine();
    ImGui::TextUnformatted("searching...");
  }
  // Section 4.3: many planes scored at the centre camera's pixels, squashed to a few, each ray
  // drawn with its best plane (or its n best blended by score).
  bool multi = m.focus_mode == FocusMode::kPlaneSet;
  if (ImGui::Checkbox("multi-focal (M)", &multi))
    m.SetFocusMode(multi ? FocusMode::kPlaneSet : FocusMode::kPlane);
  if (multi) DrawPlaneSetControls();
}

// The multi-focal set's parameters, the score view's switch, the set as the library describes it.
void App::DrawPlaneSetControls() {
  FocusPlaneSet s = model_.plane_set;
  bool c = FieldSlider("planes scored", "focus.count", &s.count);
  s.squash_to = std::min(s.squash_to, s.count);
  c |= ImGui::SliderInt("squash to", &s.squash_to, 0, s.count, s.squash_to ? "%d" : "all");
  int lambda = static_cast<int>(s.lambda);
  const char* lambdas[] = {"max", "mean", "sum"};
  if (ImGui::Combo("squash with", &lambda, lambdas, 3)) {
    s.lambda = static_cast<SquashLambda>(lambda);
    c = true;
  }
  c |= FieldSlider("n-best (N)", "focus.n_best", &s.n_best);
  // The colour cost of the scores (ScoreOptions): variance is the thesis' and the fast one.
  const ColorCost costs[] = {ColorCost::kVariance, ColorCost::kTrimmedVariance,
                             ColorCost::kMedianAbsoluteDeviation, ColorCost::kRobust};
  const char* cost_names[] = {"variance (fast)", "trimmed (slow)", "mad (slow)", "robust (slow)"};
  int cost = 0;
  for (int i = 0; i < 4; ++i)
    if (costs[i] == s.cost) cost = i;
  if (ImGui::Combo("colour cost", &cost, cost_names, 4)) {
    s.cost = costs[cost];
    c = true;
  }
  if (c) {
    model_.plane_set = s;
    model_.SetFocusMode(FocusMode::kPlaneSet);
  }
  ImGui::Checkbox("score view", &scores_.show);
  if (scores_.scores) ImGui::TextWrapped("%s", scores_.scores->Describe().c_str());
}

// A depth or disparity map as the focal surface: a PFM or EXR file (or drop one on the window),
// or depth from focus at the centre camera.
void App::DrawDepthMapSection() {
  if (!ImGui::CollapsingHeader("Depth map")) return;
  ViewModel& m = model_;
  ImGui::InputText("map file", m.map_field, sizeof m.map_field);
  int kind = m.map_is_disparity ? 0 : 1;
  const char* kinds[] = {"disparity", "depth"};
  if (ImGui::Combo("holds", &kind, kinds, 2)) m.map_is_disparity = kind == 0;
  ImGui::InputText("seen by (R,C)", m.map_camera_field, sizeof m.map_camera_field);
  if (ImGui::Button("Focus on the map")) m.FocusOnMapFile(m.map_field);
  ImGui::SameLine();
  if (ImGui::Button("Depth from focus (J)")) StartDepthFromFocus();
  if (depth_job_.running()) ImGui::TextUnformatted("estimating depth...");
  if (m.focus_mode == FocusMode::kMap)
    ImGui::TextUnformatted(m.map.file.empty() ? "focused on the estimated map"
                                              : "focused on the map file");
}

void App::DrawApertureSection() {
  if (!ImGui::CollapsingHeader("Aperture", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ViewModel& m = model_;
  // The shape box names the shape in use: "image" while an image aperture is (no shape of the
  // list is then selected).
  const bool image = m.view.aperture.shape == ApertureShape::kImage;
  int s = -1;
  for (int i = 0; i < 4; ++i)
    if (kShapes[i] == m.view.aperture.shape) s = i;
  if (ImGui::BeginCombo("shape", image ? "image" : s >= 0 ? ShapeNames()[s] : "?")) {
    for (int i = 0; i < 4; ++i)
      if (ImGui::Selectable(ShapeNames()[i], i == s)) {
        m.view.aperture.shape = kShapes[i];
        m.Changed();
      }
    ImGui::EndCombo();
  }
  if (FieldSlider("size", "aperture.size", &m.view.aperture.size, "%.2f spacings")) m.Changed();
  if (m.lf->disparity_model().depth_known())  // in the data's units where it is calibrated
    ImGui::TextDisabled("= %.4g world units across", m.view.aperture.size * CameraSpacing(*m.lf));
  // As a lens's f-number (focus distance / width), editable: Enter sizes the aperture to it.
  if (const std::optional<double> n = m.FNumber()) {
    float f = static_cast<float>(*n);
    if (ImGui::InputFloat("f-number", &f, 0, 0, "f/%.3g", ImGuiInputTextFlags_EnterReturnsTrue))
      m.SetFNumber(f);
  }
  if (FieldSlider("aspect", "aperture.aspect", &m.view.aperture.aspect, "%.2f")) m.Changed();
  if (FieldSlider("angle", "aperture.angle_deg", &m.view.aperture.angle_deg, "%.0f deg"))
    m.Changed();
  ImGui::InputText("##apimage", m.aperture_field, sizeof m.aperture_field);
  ImGui::SameLine();
  if (ImGui::Button("Image aperture")) m.SetImageAperture(m.aperture_field);
  ImGui::Checkbox("camera-surface inset (K)", &inset_.show);
  bool raw = m.view.aperture.vignetting == Vignetting::kRaw;
  if (ImGui::Checkbox("raw vignetting (V)", &raw)) {
    m.view.aperture.vignetting = raw ? Vignetting::kRaw : Vignetting::kRenormalize;
    m.Changed();
  }
  DrawSamplingControls();
}

// Virtual cameras and the occlusion test (render/aperture_sampling.h): the schema's names; a
// frame that uses them is drawn by the CPU (ViewSession::RendererFor), two per spacing while
// the view moves and the full density when it stops (ViewModel::ViewOfFrame).
void App::DrawSamplingControls() {
  ViewModel& m = model_;
  ViewSampling& v = m.view.sampling;
  const auto combo = [&](const char* label, const auto& table, auto* value) {
    if (!ImGui::BeginCombo(label, std::string(table.Name(*value)).c_str())) return;
    for (size_t i = 0; i < table.names.size(); ++i) {
      if (!table.IsCanonical(i)) continue;
      const std::string name(table.names[i].name);
      if (ImGui::Selectable(name.c_str(), table.names[i].value == *value)) {
        *value = table.names[i].value;
        m.Changed();
      }
    }
    ImGui::EndCombo();
  };
  combo("virtual cameras", kVirtualCameraNames, &v.virtual_cameras);
  combo("occlusion test", kOcclusionTestNames, &v.occlusion);
  if (SamplingNeedsDepths(v)) combo("camera depth", kCameraDepthSourceNames, &v.depth);
}

void App::DrawCameraPathSection() {
  if (!ImGui::CollapsingHeader("Camera path")) return;
  CameraPathState& p = path_;
  ImGui::Text("%zu key views, %.1f s", p.keys.size(),
              PathDuration(p.keys.size(), p.seconds_per_key));
  if (ImGui::Button("Add key view (B)")) AddKeyView();
  ImGui::SameLine();
  if (ImGui::Button(p.playing ? "Stop (Space)" : "Play (Space)"))
    OnKey(GLFW_KEY_SPACE, GLFW_PRESS, 0);
  ImGui::SameLine();
  if (ImGui::Button("Clear")) {
    p.keys.clear();
    p.playing = false;
  }
  ImGui::SliderFloat("s per key", &p.seconds_per_key, 0.1f, 20.0f, "%.1f",
                     ImGuiSliderFlags_Logarithmic);
  ImGui::SliderFloat("fps", &p.fps, 1, 60, "%.0f");
  ImGui::InputText("##pathfile", p.file_field, sizeof p.file_field);
  ImGui::SameLine();
  if (ImGui::Button("Save##path")) SaveCameraPath(p.file_field, true);
  ImGui::SameLine();
  if (ImGui::Button("Load##path")) LoadCameraPath(p.file_field);
  ImGui::InputText("##export", p.export_field, sizeof p.export_field);
  ImGui::SameLine();
  if (ImGui::Button("Export")) StartExport(p.export_field, p.export_force);
  ImGui::Checkbox("overwrite", &p.export_force);
  ImGui::SameLine();
  ImGui::TextDisabled("a folder of PNGs, or .mp4");
  if (p.export_job.running())
    ImGui::ProgressBar(p.export_total > 0 ? static_cast<float>(*p.export_done) / p.export_total : 0,
                       ImVec2(-1, 0),
                       fmt::format("{}/{} frames", p.export_done->load(), p.export_total).c_str());
}

void App::DrawViewFileSection() {
  if (!ImGui::CollapsingHeader("View file")) return;
  ImGui::InputText("##view", view_field_, sizeof view_field_);
  if (ImGui::Button("Save (ctrl+S)")) SaveView(view_field_, true);
  ImGui::SameLine();
  if (ImGui::Button("Load (ctrl+O)")) LoadViewFile(view_field_);
  ImGui::SameLine();
  if (ImGui::Button("Screenshot (P)")) OnKey(GLFW_KEY_P, GLFW_PRESS, 0);
}

// Over the frame: the points picked so far (three-point mode), look inside and its pixel, the
// auto-focus rectangle.
void App::DrawOverlays() {
  if (!model_.lf) return;
  const float fx = static_cast<float>(frame_x_);
  if (model_.picking_points) {  // the points picked so far, where they are seen
    const DesiredCamera camera = model_.FrameCamera();
    for (const Vec3& p : model_.picking)
      if (const auto px = camera.projection().Project(p))
        ImGui::GetBackgroundDrawList()->AddCircleFilled(
            ImVec2(fx + static_cast<float>(px->x()) + 0.5f, static_cast<float>(px->y()) + 0.5f), 4,
            IM_COL32(80, 255, 120, 255));
  }
  if (look_.on) {
    look_.Draw(FrameRect());
    look_.DrawMarker(fx);
  }
  if (drag_ == DragMode::kRegion) {  // the auto-focus rectangle being dragged
    ImGui::GetForegroundDrawList()->AddRect(
        ImVec2(fx + static_cast<float>(press_x_), static_cast<float>(press_y_)),
        ImVec2(fx + static_cast<float>(last_x_), static_cast<float>(last_y_)),
        IM_COL32(255, 220, 0, 255), 0, 0, 2);
  }
}

// Frame time and renderer, at the panel's foot.
void App::DrawStats() {
  ImGui::Separator();
  if (!model_.lf) {
    ImGui::TextDisabled("no light field open");
  } else {
    const bool exact = shown_scale_ == 1.0 && shown_stride_ == 1;
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
    ImGui::TextWrapped("%s%s%s | frame %.1f ms | render %.1f ms%s",
                       ToString(model_.view.renderer).c_str(), render_path_.empty() ? "" : " ",
                       render_path_.c_str(), frame_ms_, last_render_ms_,
                       shown_gen_ == 0 ? " | rendering"
                       : exact         ? (shown_gen_ == model_.generation ? " | exact" : "")
                                       : fmt::format(" | preview {:.0f}%{}", 100 * shown_scale_,
                                             shown_stride_ > 1 ? ", 1/4 cameras" : "")
                                     .c_str());
    ImGui::PopStyleColor();
  }
}

}  // namespace drlf::viewer
