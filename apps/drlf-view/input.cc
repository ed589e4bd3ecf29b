// drlf-view's input handlers (the GLFW callbacks' and the script's) and the focus searches they
// start: click-to-focus, auto-focus on a rectangle, depth from focus.

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>

#include "app.h"
#include "drlf/analysis/autofocus.h"
#include "drlf/analysis/depth_from_focus.h"

namespace drlf::viewer {
namespace fs = std::filesystem;

namespace {

// Click-to-focus and auto-focus sweep the library's kAutoFocusPlanes over the suggested focus
// range, uniform in disparity (docs/viewer.md).
constexpr int kFocusPlanes = kAutoFocusPlanes;

}  // namespace

AutoFocusOptions ViewerAutoFocusOptions(const PixelRegion& region, Vignetting vignetting,
                                        std::vector<uint8_t> excluded) {
  AutoFocusOptions o;  // Ch. 10: a wide disc, so only structure near each plane is sharp
  o.vignetting = vignetting;
  o.excluded = std::move(excluded);
  o.region = region;
  const AutoFocusSubsample sub;
  if (static_cast<int64_t>(region.width) * region.height >
      4LL * sub.tiles_x * sub.tiles_y * sub.tile * sub.tile)
    o.subsample = sub;
  return o;
}

void App::OnMouseButton(int button, int action, int mods, double x, double y) {
  last_input_ = Clock::now();
  x -= frame_x_;  // the frame's pixels
  if (action == GLFW_PRESS) {
    if (!model_.lf || drag_ != DragMode::kNone) return;
    press_x_ = last_x_ = x;
    press_y_ = last_y_ = y;
    moved_ = false;
    if (button == GLFW_MOUSE_BUTTON_LEFT)
      drag_ = (mods & GLFW_MOD_CONTROL) ? DragMode::kRegion
              : (mods & GLFW_MOD_SHIFT) ? DragMode::kDolly
                                        : DragMode::kPan;
    else if (button == GLFW_MOUSE_BUTTON_RIGHT)
      drag_ = DragMode::kRotate;
    StartDrag(x, y);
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
  x -= frame_x_;  // the frame's pixels
  if (!over_ui || drag_ != DragMode::kNone) {
    look_.hover_x = x;
    look_.hover_y = y;
  }
  if (drag_ == DragMode::kNone || !model_.lf) return;
  last_input_ = Clock::now();
  const double dx = x - last_x_, dy = y - last_y_;
  if (std::abs(x - press_x_) + std::abs(y - press_y_) >= 3) moved_ = true;
  if (!moved_) return;
  ViewModel& m = model_;
  const double spacing = CameraSpacing(*m.lf);
  switch (drag_) {
    case DragMode::kPan: m.nav.Pan(dx, dy, spacing); break;
    case DragMode::kDolly: m.nav.Dolly(dy, drag_rate_, spacing); break;
    case DragMode::kRotate:
      if (m.rotate_about_point && m.pivot)
        m.nav.RotateAboutByDrag(*m.pivot, dx, dy, drag_rate_);
      else
        m.nav.RotateByDrag(dx, dy);
      break;
    default: break;
  }
  if (drag_ != DragMode::kRegion) m.Changed();
  // A tilted plane follows the camera.
  if (drag_ != DragMode::kRegion && m.tilted && m.focus_mode == FocusMode::kPlane)
    m.UpdateFocusFromUi();
  last_x_ = x;
  last_y_ = y;
}

// The rates a drag keeps from its start (Section 7.4): an orbit about the focal surface's point
// under the cursor, swinging the camera across the grid over the window's width; a move into
// the scene, half the way to the focus over the window's height.
void App::StartDrag(double x, double y) {
  ViewModel& m = model_;
  const double spacing = CameraSpacing(*m.lf), extent = GridExtent(*m.lf);
  if (drag_ == DragMode::kDolly)
    drag_rate_ = DollySpacingsPerPixel(m.FocusDistanceSpacings(), extent, m.fb_h);
  if (drag_ != DragMode::kRotate || !m.rotate_about_point) return;
  // The exact frame's focal surface when it is of the current view, else the slider's plane
  // (the focus just changed: its frame is on the way).
  m.pivot = m.FocalPointUnder(x, y, ExactOnScreen() ? focal_.get() : nullptr);
  if (!m.pivot) {
    SetStatus("rotate about a point: the focus is at infinity there, so this turns about the eye");
    return;
  }
  const double distance = (*m.pivot - m.nav.centre()).norm() / spacing;
  drag_rate_ = OrbitDegreesPerPixel(distance, extent, m.fb_w);
  SetStatus(fmt::format(
      "rotating about the focal surface's point under ({:.0f}, {:.0f}), {:.4g} spacings away", x, y,
      distance));
}

// After every change of the view: whether the frame's central ray still crosses C where the
// aperture holds a camera; when it stops, the status says so and names the key that comes back.
void App::CheckOnData() {
  if (!model_.lf || checked_gen_ == model_.generation) return;
  checked_gen_ = model_.generation;
  const int n = model_.CamerasInApertureNow();
  if (n < 0) return;
  aperture_min_ = aperture_checks_ == 0 ? n : std::min(aperture_min_, n);
  ++aperture_checks_;
  if (n == 0 && !off_data_) {
    const KeyAction* back = FindKeyAction("back_to_data");
    SetStatus(fmt::format("the camera has left the data: no camera in the aperture ({} brings it "
                          "back)",
                          back && back->help_keys ? back->help_keys : "R"),
              true);
  }
  off_data_ = n == 0;
}

bool App::AutoFocusDue() const {
  const ViewModel& m = model_;
  return continuous_af_ && m.lf && m.focus_mode == FocusMode::kPlane && !m.tilted &&
         drag_ == DragMode::kNone && !focus_job_.running() &&
         !(m.nav.centre() == af_centre_ && m.nav.rotation() == af_rotation_);
}

void App::ToggleContinuousAutoFocus() {
  continuous_af_ = !continuous_af_;
  af_centre_ = Vec3::Constant(std::nan(""));  // due at once
  SetStatus(continuous_af_ ? "continuous auto-focus: on (the whole view, when the camera rests)"
                           : "continuous auto-focus: off");
}

void App::StepContinuousAutoFocus() {
  if (!AutoFocusDue() || MsSince(last_input_) < 2 * kInputSettleMs) return;
  af_centre_ = model_.nav.centre();
  af_rotation_ = model_.nav.rotation();
  RegionFocus(PixelRegion{0, 0, model_.fb_w, model_.fb_h});
}

void App::OnScroll(double steps, int mods) {
  ViewModel& m = model_;
  if (!m.lf) return;
  last_input_ = Clock::now();
  if (mods & GLFW_MOD_SHIFT) {
    m.view.aperture.size = std::clamp(m.view.aperture.size * std::pow(1.1, steps), 0.5, 1000.0);
    m.Changed();
  } else if (mods & GLFW_MOD_CONTROL) {
    m.nav.set_fov_deg(m.nav.fov_deg() - 2 * steps);
    m.Changed();
  } else {
    m.FocusStep(steps);  // away from the user: nearer
  }
}

// The key map (keymap.cc) says what each key does.
void App::OnKey(int key, int action, int mods) {
  if (action == GLFW_RELEASE) return;
  last_input_ = Clock::now();
  const KeyAction* a = FindKeyAction(key, mods);
  if (!a || !a->run || (a->needs_lf && !model_.lf)) return;
  a->run(*this, key);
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
  if (model_.lf && (ext == ".pfm" || ext == ".exr")) {
    model_.FocusOnMapFile(p);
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
  if (!model_.lf || focus_job_.running()) return;
  const DesiredCamera camera = model_.FrameCamera();
  if (!(x >= 0 && y >= 0 && x <= camera.width() - 1 && y <= camera.height() - 1)) return;
  std::vector<uint8_t> excluded;
  if (!model_.ExcludedOrReport(&excluded)) return;
  SetStatus(fmt::format("click-to-focus at ({:.0f}, {:.0f})...", x, y));
  focus_job_.Start([lf = model_.lf, camera, x, y, excluded, range = model_.range] {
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
  if (!model_.lf || focus_job_.running()) return;
  const DesiredCamera camera = model_.FrameCamera();
  region = ClipRegion(region, camera.width(), camera.height());
  if (region.width < 3 || region.height < 3) {
    SetStatus("auto-focus: drag a rectangle of at least 3x3 pixels", true);
    return;
  }
  SetStatus(fmt::format("auto-focus on {}x{} at ({}, {})...", region.width, region.height, region.x,
                        region.y));
  std::vector<uint8_t> excluded;
  if (!model_.ExcludedOrReport(&excluded)) return;
  const Vignetting vignetting = model_.view.aperture.vignetting;
  focus_job_.Start([lf = model_.lf, camera, region, excluded, vignetting, range = model_.range] {
    const PlaneStack stack =
        PlanesByDisparity(*lf, range.near_disparity, range.far_disparity, kFocusPlanes);
    const AutoFocusResult a =
        AutoFocus(*lf, camera, stack, ViewerAutoFocusOptions(region, vignetting, excluded));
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

// Depth from focus (Ch. 10, analysis/depth_from_focus.h) at the centre camera with the settings
// of `drlf depth` without options, so the map is the one that command writes; then focus on it.
void App::StartDepthFromFocus() {
  if (!model_.lf || depth_job_.running()) return;
  std::vector<uint8_t> excluded;
  if (!model_.ExcludedOrReport(&excluded)) return;
  SetStatus("depth from focus at the centre camera...");
  depth_job_.Start(
      [lf = model_.lf, excluded, range = model_.range]() -> std::shared_ptr<const Image> {
        DepthOptions d;
        d.view = lf->CentreCamera();
        d.scores.excluded = excluded;
        // The suggested focus range widened by 10% of its span at both ends, as `drlf depth`
        // sweeps.
        const double m = 0.1 * std::abs(range.near_disparity - range.far_disparity);
        const bool up = range.near_disparity > range.far_disparity;
        d.disparity_range =
            std::pair(range.near_disparity + (up ? m : -m), range.far_disparity - (up ? m : -m));
        return std::make_shared<const Image>(DepthFromFocus(*lf, d).disparity);
      });
}

}  // namespace drlf::viewer
