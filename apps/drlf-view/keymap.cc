#include "keymap.h"

#include <fmt/format.h>

#include "app.h"

namespace drlf::viewer {

// One row per action, in the order of the help; a help line's inputs and text are on its first
// row. The lambdas are in App's scope, so they reach its parts.
// clang-format off
const std::vector<KeyAction> App::kKeyActions = {
    {"", {}, "left-drag", "move the camera perpendicular to the view (0.02 spacings/px)", true,
     nullptr},
    {"", {}, "shift + vertical drag",
     "move into / out of the scene (the window's height: half the way to the focus)", true,
     nullptr},
    {"", {}, "right-drag",
     "rotate about the eye (0.2 degrees/px), or about the focus under the cursor (O)", true,
     nullptr},
    {"rotate_about_point", {{GLFW_KEY_O}}, "O",
     "right-drag about the eye / the focus under the cursor (across the frame: the grid)", true,
     [](App& a, int) { a.model_.ToggleRotateAboutPoint(); }},
    {"", {}, "left click", "click-to-focus on that pixel (Section 7.4)", true, nullptr},
    {"", {}, "ctrl + left-drag", "auto-focus on the rectangle (Ch. 10)", true, nullptr},
    {"focus_nearer", {{GLFW_KEY_PAGE_UP}, {GLFW_KEY_EQUAL}}, "wheel / PageUp PageDown / + -",
     "focus nearer / farther", true,
     [](App& a, int) { a.model_.FocusStep(1); }},
    {"focus_farther", {{GLFW_KEY_PAGE_DOWN}, {GLFW_KEY_MINUS}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.FocusStep(-1); }},
    {"aperture_smaller", {{GLFW_KEY_Z}}, "shift + wheel, Z X", "aperture smaller / larger", true,
     [](App& a, int) { a.model_.ScaleAperture(0.8); }},
    {"aperture_larger", {{GLFW_KEY_X}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.ScaleAperture(1.25); }},
    {"", {}, "ctrl + wheel", "field of view", true, nullptr},
    {"data_focal_shorter", {{GLFW_KEY_COMMA}}, ", .",
     "data cameras' focal length shorter / longer (x2^(1/8), Section 9.2)", true,
     [](App& a, int) { a.model_.StepDataFocal(-1); }},
    {"data_focal_longer", {{GLFW_KEY_PERIOD}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.StepDataFocal(1); }},
    {"forward", {{GLFW_KEY_W}}, "W S / A D / Q E",
     "forward back (1/40 of the way to the focus) / left right / down up (0.25 spacings)", true,
     [](App& a, int) { a.model_.Move(Vec3(0, 0, a.model_.KeyDollySpacings())); }},
    {"back", {{GLFW_KEY_S}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.Move(Vec3(0, 0, -a.model_.KeyDollySpacings())); }},
    {"left", {{GLFW_KEY_A}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.Move(Vec3(-kKeyStepSpacings, 0, 0)); }},
    {"right", {{GLFW_KEY_D}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.Move(Vec3(kKeyStepSpacings, 0, 0)); }},
    {"down", {{GLFW_KEY_Q}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.Move(Vec3(0, kKeyStepSpacings, 0)); }},
    {"up", {{GLFW_KEY_E}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.Move(Vec3(0, -kKeyStepSpacings, 0)); }},
    {"turn_left", {{GLFW_KEY_LEFT}}, "arrow keys", "turn left right up down (2 degrees)", true,
     [](App& a, int) { a.model_.Turn(-kKeyStepDegrees, 0); }},
    {"turn_right", {{GLFW_KEY_RIGHT}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.Turn(kKeyStepDegrees, 0); }},
    {"turn_up", {{GLFW_KEY_UP}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.Turn(0, kKeyStepDegrees); }},
    {"turn_down", {{GLFW_KEY_DOWN}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.Turn(0, -kKeyStepDegrees); }},
    {"reset", {{GLFW_KEY_R}}, "R", "reset to the centre of the camera surface", true,
     [](App& a, int) { a.model_.ResetCamera(); }},
    {"back_to_data", {{GLFW_KEY_HOME}}, "Home",
     "back over the data when the camera has left it (no camera in the aperture)", true,
     [](App& a, int) { a.model_.BackToData(); }},
    {"nearest_camera", {{GLFW_KEY_C}}, "C, [ ]", "snap to the nearest data camera, previous / next",
     true, [](App& a, int) { a.model_.SnapTo(a.model_.NearestCamera()); }},
    {"previous_camera", {{GLFW_KEY_LEFT_BRACKET}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.SnapStep(-1); }},
    {"next_camera", {{GLFW_KEY_RIGHT_BRACKET}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.SnapStep(1); }},
    {"aperture_box", {{GLFW_KEY_1}}, "1 2 3 4", "aperture box, tent, gaussian, disc", true,
     [](App& a, int) { a.model_.SetApertureShape(ApertureShape::kBox); }},
    {"aperture_tent", {{GLFW_KEY_2}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.SetApertureShape(ApertureShape::kTent); }},
    {"aperture_gaussian", {{GLFW_KEY_3}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.SetApertureShape(ApertureShape::kGaussian); }},
    {"aperture_disc", {{GLFW_KEY_4}}, nullptr, nullptr, true,
     [](App& a, int) { a.model_.SetApertureShape(ApertureShape::kDisc); }},
    {"vignetting", {{GLFW_KEY_V}}, "V", "vignetting raw / renormalise", true,
     [](App& a, int) { a.model_.ToggleVignetting(); }},
    {"tilted_plane", {{GLFW_KEY_T}}, "T", "tilted focal plane on / off (angles in the panel)",
     true, [](App& a, int) { a.model_.ToggleTiltedPlane(); }},
    {"plane_by_points", {{GLFW_KEY_L}}, "L",
     "tilted plane through the next three clicked points (Fig. 4-7)", true,
     [](App& a, int) { a.model_.StartPickingPoints(); }},
    {"multi_focal", {{GLFW_KEY_M}}, "M", "multi-focal on / off: a scored plane set (Section 4.3)",
     true, [](App& a, int) { a.model_.ToggleMultiFocal(); }},
    {"n_best", {{GLFW_KEY_N}}, "N", "multi-focal: blend the 1, 2, 3, 4 best planes per ray", true,
     [](App& a, int) { a.model_.StepNBest(); }},
    {"depth_from_focus", {{GLFW_KEY_J}}, "J",
     "depth from focus at the centre camera, then focus on its map", true,
     [](App& a, int) { a.StartDepthFromFocus(); }},
    {"look_inside", {{GLFW_KEY_I}}, "I",
     "look inside: radiance image, colour cube and EPI under the cursor", true,
     [](App& a, int) { a.look_.Toggle(); }},
    {"aperture_inset", {{GLFW_KEY_K}}, "K",
     "inset of the camera surface: the aperture's cameras and weights", true,
     [](App& a, int) { a.inset_.show = !a.inset_.show; }},
    {"add_key_view", {{GLFW_KEY_B}}, "B / Space",
     "camera path: add a key view / play, stop (export in the panel)", true,
     [](App& a, int) { a.AddKeyView(); }},
    {"play", {{GLFW_KEY_SPACE}}, nullptr, nullptr, true,
     [](App& a, int) { a.TogglePlayback(); }},
    {"auto_focus_view", {{GLFW_KEY_F}}, "F", "auto-focus on the whole view (a subsample of it)",
     true,
     [](App& a, int) { a.RegionFocus(PixelRegion{0, 0, a.model_.fb_w, a.model_.fb_h}); }},
    {"continuous_autofocus", {{GLFW_KEY_U}}, "U",
     "continuous auto-focus on / off: F again whenever the camera comes to rest somewhere new",
     true, [](App& a, int) { a.ToggleContinuousAutoFocus(); }},
    {"next_renderer", {{GLFW_KEY_G}}, "G", "next renderer (coherent, gl, gl-accum)", true,
     [](App& a, int) { a.model_.NextRenderer(); }},
    {"screenshot", {{GLFW_KEY_P}, {GLFW_KEY_F12}}, "P or F12", "screenshot (PNG at window size)",
     false, [](App& a, int) { a.ScreenshotNow(); }},
    {"save_view", {{GLFW_KEY_S, GLFW_MOD_CONTROL}}, "ctrl+S / ctrl+O", "save / load the view file",
     false, [](App& a, int) { a.SaveView(a.view_field_, true); }},
    {"load_view", {{GLFW_KEY_O, GLFW_MOD_CONTROL}}, nullptr, nullptr, false,
     [](App& a, int) { a.LoadViewFile(a.view_field_); }},
    {"export_quilt", {{GLFW_KEY_E, GLFW_MOD_CONTROL}}, "ctrl+E",
     "the view as a Looking Glass quilt, named in the panel's Export section", true,
     [](App& a, int) { a.ExportQuilt(a.quilt_field_, a.opt_.force); }},
    {"export_integral", {{GLFW_KEY_I, GLFW_MOD_CONTROL}}, "ctrl+I / ctrl+L",
     "the view as an integral photograph / a lenticular print (lens arrays in the panel)", true,
     [](App& a, int) { a.ExportIntegral(a.integral_field_, a.opt_.force); }},
    {"export_lenticular", {{GLFW_KEY_L, GLFW_MOD_CONTROL}}, nullptr, nullptr, true,
     [](App& a, int) { a.ExportLenticular(a.lenticular_field_, a.opt_.force); }},
    {"panels", {{GLFW_KEY_TAB}}, "Tab", "hide / show the panels", false,
     [](App& a, int) { a.show_ui_ = !a.show_ui_; }},
    {"help", {{GLFW_KEY_F1}, {GLFW_KEY_H}}, "F1 or H, Esc", "this help", false,
     [](App& a, int) { a.show_help_ = !a.show_help_; }},
    {"close_help", {{GLFW_KEY_ESCAPE}}, nullptr, nullptr, false,
     [](App& a, int) { a.show_help_ = false; }},
    {"quit", {{GLFW_KEY_Q, GLFW_MOD_CONTROL}}, "ctrl+Q", "quit", false,
     [](App& a, int) { glfwSetWindowShouldClose(a.window_, GLFW_TRUE); }},
    {"", {}, "drop a file", "open a light field (a view .json: the view; .pfm .exr: a focus map)",
     false, nullptr},
};
// clang-format on

const std::vector<KeyAction>& KeyMap() { return App::kKeyActions; }

const KeyAction* FindKeyAction(int key, int mods) {
  if (key == 0) return nullptr;
  for (const bool with_mods : {true, false})
    for (const KeyAction& a : KeyMap())
      for (const KeyChord& c : a.keys)
        if (c.key == key && (c.mods != 0) == with_mods && (mods & c.mods) == c.mods) return &a;
  return nullptr;
}

const KeyAction* FindKeyAction(const std::string& name) {
  for (const KeyAction& a : KeyMap())
    if (!name.empty() && name == a.name) return &a;
  return nullptr;
}

std::vector<std::pair<std::string, std::string>> KeyHelpLines() {
  std::vector<std::pair<std::string, std::string>> lines;
  for (const KeyAction& a : KeyMap())
    if (a.help_keys) lines.emplace_back(a.help_keys, a.help);
  return lines;
}

std::string KeyHelpText() {
  std::string text;
  for (const auto& [keys, help] : KeyHelpLines())
    text += keys.size() < 23 ? fmt::format("  {:<22} {}\n", keys, help)
                             : fmt::format("  {}\n  {:<22} {}\n", keys, "", help);
  return text;
}

}  // namespace drlf::viewer
