// The panel's widgets as actions of the key map's name space: a script's {"action": name,
// "value": V} sets a widget as a person does in the panel (a field and its Enter, a slider, a
// box, a button with its field), through the same model calls. The view's own fields are also
// reachable with {"set": "aperture.size", "value": 4} (the view file's reader); these are the
// widgets that are not fields of the view.

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "app.h"
#include "drlf/integral/lens_array.h"
#include "drlf/util/error.h"
#include "drlf/view/schema.h"

namespace drlf::viewer {
namespace {

using Json = nlohmann::json;

double Number(const Json& v) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) ThrowInputError("expected a number");
  return v.get<double>();
}

int Integer(const Json& v) {
  if (!v.is_number_integer()) ThrowInputError("expected an integer");
  return v.get<int>();
}

bool Boolean(const Json& v) {
  if (!v.is_boolean()) ThrowInputError("expected true or false");
  return v.get<bool>();
}

std::string Text(const Json& v) {
  if (!v.is_string()) ThrowInputError("expected a string");
  return v.get<std::string>();
}

std::vector<double> Numbers(const Json& v, size_t n) {
  if (!v.is_array() || v.size() != n) ThrowInputError("expected a list of {} numbers", n);
  std::vector<double> out;
  for (const Json& x : v) out.push_back(Number(x));
  return out;
}

// A panel's text field, as typing it does.
template <size_t N>
void SetField(char (&field)[N], const std::string& text) {
  if (text.size() >= N) ThrowInputError("longer than the field's {} characters", N - 1);
  std::memcpy(field, text.c_str(), text.size() + 1);
}

// An integer of a view field's widget range (view/schema.h), as its slider allows.
int InWidgetRange(const Json& v, const char* path) {
  const int i = Integer(v);
  const SchemaField& f = Field(Schema::kView, path);
  if (i < f.widget_lo || i > f.widget_hi)
    ThrowInputError("expected {} to {}, got {}", f.widget_lo, f.widget_hi, i);
  return i;
}

// A lens preset of the right kind for the Export section's pickers.
std::string LensPreset(const Json& v, bool lenticular) {
  const std::string name = Text(v);
  const auto spec = FindLensArrayPreset(name);
  if (!spec || (spec->layout == LensLayout::kLenticular) != lenticular)
    ThrowInputError("no {} preset named '{}'", lenticular ? "lenticular sheet" : "fly's-eye array",
                    name);
  return spec->name;
}

// The depth of a plane focus where the set knows depths.
double KnownFocusDepth(const ViewModel& m) {
  const DisparityModel& dm = m.lf->disparity_model();
  if (!dm.depth_known())
    ThrowInputError("the set states no calibration: its depths are unknown (focus by disparity)");
  if (m.focus_mode != FocusMode::kPlane || m.tilted)
    ThrowInputError("the focus is not a plane parallel to the camera surface");
  return dm.DepthFromDisparity(m.focus_disparity);
}

}  // namespace

// clang-format off
const std::vector<WidgetAction> App::kWidgetActions = {
    // Open.
    {"open", "PATH", "the path field and its Enter: open a light field", false,
     [](App& a, const Json& v) { SetField(a.path_field_, Text(v)); a.StartLoad(a.path_field_); }},
    {"panel_width", "PIXELS", "the docked panel's width (its edge's drag)", false,
     [](App& a, const Json& v) { a.panel_w_ = static_cast<float>(Number(v)); }},
    {"panel_collapsed", "BOOL", "the panel's < and > buttons", false,
     [](App& a, const Json& v) { a.panel_collapsed_ = Boolean(v); }},
    // Camera.
    {"pose", "[s, t, z]", "the s t z field (camera spacings) and its Enter", true,
     [](App& a, const Json& v) {
       const std::vector<double> p = Numbers(v, 3);
       a.model_.nav.set_centre(WorldFromStz(*a.model_.lf, Vec3(p[0], p[1], p[2])));
       a.model_.CameraMoved();
     }},
    {"orientation", "[yaw, pitch, roll]", "the yaw pitch roll field (degrees) and its Enter", true,
     [](App& a, const Json& v) {
       const std::vector<double> r = Numbers(v, 3);
       const Mat3 home = NavCamera(DesiredCamera::Default(*a.model_.lf)).rotation();
       a.model_.nav.SetYawPitchRoll(home, Vec3(r[0], r[1], r[2]));
       a.model_.CameraMoved();
     }},
    {"snap", "[row, col]", "the row, col field and Snap", true,
     [](App& a, const Json& v) {
       if (!v.is_array() || v.size() != 2) ThrowInputError("expected [row, col]");
       if (!a.model_.lf->grid()) ThrowInputError("the light field has no camera grid");
       const int i = a.model_.lf->CameraAt(Integer(v[0]), Integer(v[1]));
       if (i < 0) ThrowInputError("no camera at row {}, column {}", v[0].dump(), v[1].dump());
       a.model_.SnapTo(i);
     }},
    {"orbit", "BOOL", "the box: right-drag orbits the focus under the cursor", true,
     [](App& a, const Json& v) { a.model_.rotate_about_point = Boolean(v); }},
    // Focus.
    {"focus_disparity", "PIXELS", "the focus slider: a plane of that disparity", true,
     [](App& a, const Json& v) { a.model_.SetFocusDisparity(Number(v)); }},
    {"focus_distance", "WORLD", "the focus distance field (calibrated sets) and its Enter", true,
     [](App& a, const Json& v) {
       KnownFocusDepth(a.model_);
       const double z = Number(v);
       if (z == 0) ThrowInputError("expected a distance off the camera surface");
       a.model_.SetFocusDisparity(a.model_.lf->disparity_model().DisparityFromDepth(z));
     }},
    {"f_number", "N", "the f-number field (calibrated sets): the aperture's width, focus / N", true,
     [](App& a, const Json& v) {
       KnownFocusDepth(a.model_);
       if (!a.model_.SetFNumber(Number(v)))
         ThrowInputError("expected N > 0, a finite focus and an aperture of 0.5 to 1000 spacings");
     }},
    {"tilted", "BOOL", "the tilted plane box (T)", true,
     [](App& a, const Json& v) {
       a.model_.tilted = Boolean(v);
       a.model_.SetFocusMode(FocusMode::kPlane);
     }},
    {"tilt_angles", "[about_t, about_s]", "the tilted plane's sliders (degrees; turns it on)",
     true,
     [](App& a, const Json& v) {
       const std::vector<double> t = Numbers(v, 2);
       if (std::abs(t[0]) > 80 || std::abs(t[1]) > 80) ThrowInputError("expected -80 to 80 degrees");
       a.model_.tilted = true;
       a.model_.tilt_t_deg = t[0];
       a.model_.tilt_s_deg = t[1];
       a.model_.SetFocusMode(FocusMode::kPlane);
     }},
    {"continuous_autofocus_on", "BOOL", "the continuous box (U)", true,
     [](App& a, const Json& v) {
       if (Boolean(v) != a.continuous_af_) a.ToggleContinuousAutoFocus();
     }},
    {"multi_focal_on", "BOOL", "the multi-focal box (M)", true,
     [](App& a, const Json& v) {
       a.model_.SetFocusMode(Boolean(v) ? FocusMode::kPlaneSet : FocusMode::kPlane);
     }},
    {"planes_scored", "N", "multi-focal: the planes scored slider (turns it on)", true,
     [](App& a, const Json& v) {
       FocusPlaneSet& s = a.model_.plane_set;
       s.count = InWidgetRange(v, "focus.count");
       s.squash_to = std::min(s.squash_to, s.count);
       a.model_.SetFocusMode(FocusMode::kPlaneSet);
     }},
    {"squash_to", "N", "multi-focal: the squash to slider (0: all)", true,
     [](App& a, const Json& v) {
       FocusPlaneSet& s = a.model_.plane_set;
       const int n = Integer(v);
       if (n < 0 || n > s.count) ThrowInputError("expected 0 to {} (the planes scored)", s.count);
       s.squash_to = n;
       a.model_.SetFocusMode(FocusMode::kPlaneSet);
     }},
    {"squash_with", "max, mean or sum", "multi-focal: the squash with box", true,
     [](App& a, const Json& v) {
       a.model_.plane_set.lambda = kSquashLambdaNames.Parse(Text(v), "squash_with");
       a.model_.SetFocusMode(FocusMode::kPlaneSet);
     }},
    {"colour_cost", "NAME", "multi-focal: the colour cost box (variance, trimmed, ...)", true,
     [](App& a, const Json& v) {
       a.model_.plane_set.cost = kColorCostNames.Parse(Text(v), "colour_cost");
       a.model_.SetFocusMode(FocusMode::kPlaneSet);
     }},
    {"score_view", "BOOL", "multi-focal: the score view box", false,
     [](App& a, const Json& v) { a.scores_.show = Boolean(v); }},
    // Depth map.
    {"map_holds", "disparity or depth", "the map's holds box", false,
     [](App& a, const Json& v) {
       const std::string k = Text(v);
       if (k != "disparity" && k != "depth") ThrowInputError("expected disparity or depth");
       a.model_.map_is_disparity = k == "disparity";
     }},
    {"map_seen_by", "R,C", "the map's seen by field (empty: the desired camera)", false,
     [](App& a, const Json& v) { SetField(a.model_.map_camera_field, Text(v)); }},
    {"focus_on_map", "FILE", "the map file field and Focus on the map", true,
     [](App& a, const Json& v) {
       SetField(a.model_.map_field, Text(v));
       a.model_.FocusOnMapFile(a.model_.map_field);
     }},
    // Aperture.
    {"aperture_image", "FILE", "the image aperture field and its button", true,
     [](App& a, const Json& v) {
       SetField(a.model_.aperture_field, Text(v));
       a.model_.SetImageAperture(a.model_.aperture_field);
     }},
    {"inset", "BOOL", "the camera-surface inset box (K)", false,
     [](App& a, const Json& v) { a.inset_.show = Boolean(v); }},
    {"look", "BOOL", "look inside on or off (I)", false,
     [](App& a, const Json& v) {
       if (Boolean(v) != a.look_.on) a.look_.Toggle();
     }},
    // Camera path.
    {"seconds_per_key", "S", "the camera path's s per key slider", false,
     [](App& a, const Json& v) { a.path_.seconds_per_key = static_cast<float>(Number(v)); }},
    {"path_fps", "FPS", "the camera path's fps slider", false,
     [](App& a, const Json& v) { a.path_.fps = static_cast<float>(Number(v)); }},
    {"clear_key_views", "true", "the camera path's Clear", false,
     [](App& a, const Json& v) {
       if (Boolean(v)) a.path_.keys.clear();
     }},
    {"save_camera_path", "FILE", "the path file field and Save", false,
     [](App& a, const Json& v) {
       SetField(a.path_.file_field, Text(v));
       a.SaveCameraPath(a.path_.file_field, a.opt_.force);
     }},
    {"load_camera_path", "FILE", "the path file field and Load", true,
     [](App& a, const Json& v) {
       SetField(a.path_.file_field, Text(v));
       a.LoadCameraPath(a.path_.file_field);
     }},
    {"export_camera_path", "TARGET", "the export field and Export (a folder of PNGs, or .mp4)",
     true,
     [](App& a, const Json& v) {
       SetField(a.path_.export_field, Text(v));
       a.StartExport(a.path_.export_field, a.path_.export_force || a.opt_.force);
     }},
    {"export_overwrite", "BOOL", "the camera path's overwrite box", false,
     [](App& a, const Json& v) { a.path_.export_force = Boolean(v); }},
    // View file and exports: the fields the keys (ctrl+S, ctrl+O, ctrl+E, ctrl+I, ctrl+L) use.
    {"view_file", "FILE", "the view file field", false,
     [](App& a, const Json& v) { SetField(a.view_field_, Text(v)); }},
    {"quilt_file", "FILE", "the quilt's file field", false,
     [](App& a, const Json& v) { SetField(a.quilt_field_, Text(v)); }},
    {"integral_file", "FILE", "the integral photograph's file field", false,
     [](App& a, const Json& v) { SetField(a.integral_field_, Text(v)); }},
    {"integral_lens", "PRESET", "the integral photograph's lens array (hex300, ...)", false,
     [](App& a, const Json& v) { a.integral_lens_ = LensPreset(v, false); }},
    {"lenticular_file", "FILE", "the lenticular print's file field", false,
     [](App& a, const Json& v) { SetField(a.lenticular_field_, Text(v)); }},
    {"lenticular_lens", "PRESET", "the lenticular print's sheet (lpi60, ...)", false,
     [](App& a, const Json& v) { a.lenticular_lens_ = LensPreset(v, true); }},
};
// clang-format on

const std::vector<WidgetAction>& WidgetMap() { return App::kWidgetActions; }

const WidgetAction* FindWidgetAction(const std::string& name) {
  for (const WidgetAction& w : WidgetMap())
    if (name == w.name) return &w;
  return nullptr;
}

// A script's {"action": name, "value": V}: the widget set as the panel sets it; a value it
// refuses is a message naming the widget, as a field's refusal is.
void App::RunWidgetAction(const std::string& name, const std::string& value) {
  const WidgetAction* w = FindWidgetAction(name);
  if (!w) return;
  if (w->needs_lf && !model_.lf) {
    SetStatus(fmt::format("{}: no light field is open", name), true);
    return;
  }
  try {
    w->set(*this, Json::parse(value));
  } catch (const std::exception& e) {
    SetStatus(fmt::format("{}: {}", name, e.what()), true);
  }
}

}  // namespace drlf::viewer
