#include "drlf/view/schema.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "drlf/analysis/autofocus.h"
#include "drlf/analysis/depth_from_focus.h"
#include "drlf/analysis/scores.h"
#include "drlf/aperture/aperture.h"
#include "drlf/integral/integral.h"
#include "drlf/integral/lens_array.h"
#include "drlf/integral/lenticular.h"
#include "drlf/render/desired_camera.h"
#include "drlf/util/error.h"
#include "drlf/view/export_options.h"
#include "drlf/view/view.h"

namespace drlf {
namespace {

// The members of a view that rows name (ViewMember). A Ref finds the member in a view: a
// function View& -> T*, nullptr where the view has none (a plane set's option on another focus).

template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

double NumberFromJson(const Json& v, std::string_view path) {
  if (v.is_string()) {
    const std::string s = Lower(v.get<std::string>());
    if (s == "inf" || s == "+inf" || s == "infinity")
      return std::numeric_limits<double>::infinity();
    if (s == "-inf" || s == "-infinity") return -std::numeric_limits<double>::infinity();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  }
  if (!v.is_number() || v.is_boolean())
    ThrowParameterError(std::string(path), "expected a number, got {}", JsonShape(v));
  return v.get<double>();
}

namespace {

Json NumberToJson(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

// A member read and written through `read` and `write`; with omit_default, left out of files
// while it has the default view's value (files of views without it stay as they were).
template <typename Ref, typename Read, typename Write>
ViewMember MakeMember(Ref ref, Read read, Write write, bool omit_default = false) {
  using Value = std::remove_pointer_t<std::invoke_result_t<Ref, View&>>;
  std::optional<Value> omitted;
  if (omit_default) {
    View defaults;
    if (const Value* x = ref(defaults)) omitted = *x;
  }
  ViewMember m;
  m.get = [=](const View& view) -> std::optional<Json> {
    const Value* x = ref(const_cast<View&>(view));
    if (!x || (omitted && *x == *omitted)) return std::nullopt;
    if constexpr (IsOptional<Value>::value) {
      if (!*x) return std::nullopt;
      return write(**x);
    } else {
      return write(*x);
    }
  };
  m.set = [=](View& view, const Json& v) {
    Value* x = ref(view);
    if (x) *x = read(v);
    return x != nullptr;
  };
  return m;
}

template <typename Ref>
ViewMember NumberMember(std::string_view path, const ParameterSpec& spec, Ref ref,
                        bool omit_default) {
  if (spec.integer)
    return MakeMember(
        ref, [path, &spec](const Json& v) { return spec.CheckedInt(NumberFromJson(v, path)); },
        [](int x) { return Json(x); }, omit_default);
  return MakeMember(
      ref, [path](const Json& v) { return NumberFromJson(v, path); }, NumberToJson, omit_default);
}

template <typename E, size_t N, typename Ref>
ViewMember EnumMember(std::string_view path, const EnumNames<E, N>& table, Ref ref,
                      bool omit_default = false) {
  return MakeMember(
      ref,
      [path, &table](const Json& v) {
        // A whole number reads as its digits: names that are numbers (virtual cameras "4").
        if (v.is_number_integer())
          return table.Parse(std::to_string(v.get<int64_t>()), std::string(path));
        if (!v.is_string())
          ThrowParameterError(std::string(path), "expected {}, got {}", table.Choices(),
                              JsonShape(v));
        return table.Parse(v.get<std::string>(), std::string(path));
      },
      [&table](E e) { return Json(std::string(table.Name(e))); }, omit_default);
}

template <typename Ref>
ViewMember FlagMember(std::string_view path, Ref ref) {
  return MakeMember(
      ref,
      [path](const Json& v) {
        if (!v.is_boolean())
          ThrowParameterError(std::string(path), "expected true or false, got {}", JsonShape(v));
        return v.get<bool>();
      },
      [](bool b) { return Json(b); });
}

SchemaField OtherField(std::string_view path, std::string_view flag, std::string_view keyword,
                       FieldKind kind) {
  SchemaField f;
  f.path = path;
  f.flag = flag;
  f.keyword = keyword;
  f.kind = kind;
  return f;
}

template <typename E, size_t N, typename Ref = std::nullptr_t>
SchemaField EnumField(std::string_view path, std::string_view flag, std::string_view keyword,
                      const EnumNames<E, N>& table, E default_value, Ref ref = nullptr,
                      bool omit_default = false) {
  SchemaField f = OtherField(path, flag, keyword, FieldKind::kEnum);
  f.choices = table.Choices();
  for (const auto& n : table.names) f.names.emplace_back(n.name);
  f.default_text = std::string(table.Name(default_value));
  if constexpr (!std::is_same_v<Ref, std::nullptr_t>)
    f.member = EnumMember(path, table, ref, omit_default);
  return f;
}

template <typename Ref = std::nullptr_t>
SchemaField NumberField(std::string_view path, std::string_view flag, std::string_view keyword,
                        const ParameterSpec& spec, std::string default_text, Ref ref = nullptr,
                        bool omit_default = false) {
  SchemaField f =
      OtherField(path, flag, keyword, spec.integer ? FieldKind::kInteger : FieldKind::kNumber);
  f.spec = &spec;
  f.default_text = std::move(default_text);
  if constexpr (!std::is_same_v<Ref, std::nullptr_t>)
    f.member = NumberMember(path, spec, ref, omit_default);
  return f;
}

template <typename Ref>
SchemaField FlagField(std::string_view path, std::string_view flag, std::string_view keyword,
                      Ref ref) {
  SchemaField f = OtherField(path, flag, keyword, FieldKind::kFlag);
  f.member = FlagMember(path, ref);
  return f;
}

// A plane set's member: nullptr while the focus is another kind.
template <typename T>
T* InPlaneSet(View& v, T FocusPlaneSet::*member) {
  auto* set = std::get_if<FocusPlaneSet>(&v.focus);
  return set ? &(set->*member) : nullptr;
}

// The rest of a row: the flag's value name, help group and help text, and a widget's range.
SchemaField With(SchemaField f, std::string_view type_name, std::string_view group,
                 std::string_view help, double widget_lo = 0, double widget_hi = 0,
                 bool widget_log = false) {
  f.type_name = type_name;
  f.group = group;
  f.help = help;
  f.widget_lo = widget_lo;
  f.widget_hi = widget_hi;
  f.widget_log = widget_log;
  return f;
}

// The colour cost's fields, the same in a plane set and in the depth options.
constexpr const char* kCostHelp =
    "Colour cost of the scores: trimmed (variance of the best --keep fraction of the cameras "
    "about the median: robust to occluded cameras), variance (the thesis' plain variance), mad "
    "(median absolute deviation) or robust";
constexpr const char* kKeepHelp = "trimmed cost: fraction of the cameras kept, in (0, 1]";
constexpr const char* kToleranceHelp =
    "Colour spread (sRGB, per channel) at which the score falls to exp(-1.5); score = "
    "exp(-cost / (2 tolerance^2))";

// The desired camera (Section 7.1) and the data cameras (Section 9.2).
std::vector<SchemaField> MakeCameraFields() {
  return {
      // The desired camera (Section 7.1).
      With(OtherField("camera.of", "--camera-of", "camera_of", FieldKind::kCamera), "R,C",
           "Desired camera",
           "Start from data camera R,C (grid row, column) or I (index): its pose, intrinsics and "
           "size"),
      With(OtherField("camera.size", "--size", "size", FieldKind::kVector), "WxH", "Desired camera",
           "Output size WxH in pixels (scales the intrinsics; at most 16384 a side and 64 "
           "megapixels)"),
      With(NumberField("camera.fov_deg", "--fov", "fov", kFovSpec, "",
                       [](View& v) { return &v.camera.edit.fov_deg; }),
           "DEG", "Desired camera", "Horizontal field of view in degrees (0..180)", 5, 120),
      With(NumberField("camera.focal_px", "--focal-length", "focal_length", kFocalLengthSpec, "",
                       [](View& v) { return &v.camera.edit.focal_px; }),
           "PX", "Desired camera", "Focal length in pixels"),
      With(OtherField("camera.principal_point", "", "principal_point", FieldKind::kVector), "X,Y",
           "Desired camera", "Principal point in pixels"),
      With(OtherField("camera.position_stz", "--position", "position", FieldKind::kVector), "S,T,Z",
           "Desired camera",
           "Desired camera position S,T,Z: (S, T) on the camera surface in camera spacings (0,0 = "
           "centre), Z along its normal (negative: behind the cameras, positive: towards the "
           "scene)"),
      With(OtherField("camera.rotate_deg", "--rotate", "rotate", FieldKind::kVector), "Y,P,R",
           "Desired camera", "Rotate the desired camera by YAW,PITCH,ROLL degrees"),
      With(OtherField("camera.look_at", "--look-at", "look_at", FieldKind::kVector), "X,Y,Z",
           "Desired camera", "Turn the desired camera to look at world point X,Y,Z"),
      With(OtherField("camera", "--camera", "camera", FieldKind::kPath), "FILE", "Desired camera",
           "Desired camera from a JSON file: {\"P\": 3x4 rows, \"width\": W, \"height\": H}, or "
           "K, R, t (x_cam = R x_world + t) instead of P"),
      // The data cameras (Section 9.2).
      With(NumberField(
               "data_cameras.focal_scale", "--data-focal-scale", "", kDataFocalScaleSpec, "1",
               [](View& v) { return &v.data_cameras.focal_scale; }, true),
           "F", "Data cameras",
           "Multiply every data camera's focal length by F about its principal point (Section "
           "9.2: for sets whose focal length is a guess, such as plain grids; adjust it in "
           "drlf-view until the images look undistorted)",
           0.25, 4, true),
  };
}

// The focal surface (Section 4.2) and a scored plane set (Section 4.3).
std::vector<SchemaField> MakeFocusFields() {
  const FocusPlaneSet set;
  return {
      // The focal surface (Section 4.2).
      With(OtherField("focus.type", "", "focus", FieldKind::kAlternative), "TYPE", "Focus",
           "default, depth, disparity, plane, points, depth_map, disparity_map or plane_set; "
           "default: the data set's stated default focus, else the middle of the suggested range"),
      With(NumberField("focus.depth", "--focus-depth", "focus_depth", kFocusDepthSpec, ""), "Z",
           "Focus",
           "Focus on the plane parallel to the camera surface at distance Z (world units; 'inf' "
           "for infinity)"),
      With(NumberField("focus.disparity", "--focus-disparity", "focus_disparity",
                       kFocusDisparitySpec, ""),
           "D", "Focus",
           "Focus on the plane parallel to the camera surface with disparity D (pixels per unit "
           "camera spacing in the reference view)"),
      With(OtherField("focus.point", "--focus-plane", "focus_plane", FieldKind::kVector), "X,Y,Z",
           "Focus", "Focus on the plane through point PX,PY,PZ with normal NX,NY,NZ"),
      With(OtherField("focus.normal", "--focus-plane", "focus_plane", FieldKind::kVector), "X,Y,Z",
           "Focus", "The normal of the plane of --focus-plane"),
      With(OtherField("focus.points", "--focus-points", "focus_points", FieldKind::kVector),
           "X,Y,Z", "Focus", "Focus on the plane through three world points x,y,z"),
      With(OtherField("focus.file", "--focus-depthmap", "focus_depthmap", FieldKind::kPath), "FILE",
           "Focus",
           "Focus on a depth map: float image of camera-space z for the desired camera (or the "
           "--depthmap-camera)"),
      With(OtherField("focus.file", "--focus-disparitymap", "focus_disparitymap", FieldKind::kPath),
           "FILE", "Focus",
           "Focus on a disparity map (pixels per unit camera spacing, HCI sign) for the desired "
           "camera (or the --depthmap-camera)"),
      With(OtherField("focus.camera", "--depthmap-camera", "depthmap_camera", FieldKind::kCamera),
           "R,C", "Focus",
           "The depth or disparity map belongs to data camera R,C (or index I), not to the "
           "desired camera"),
      // A scored plane set (Section 4.3).
      With(OtherField("focus.depths", "--focus-planes", "focus_planes", FieldKind::kVector),
           "NEAR:FAR:COUNT", "Multiple focal surfaces",
           "Multi-focal rendering (Section 4.3): score COUNT planes from depth NEAR to FAR "
           "(uniform in 1/z; FAR may be inf) and render every ray with its best-scoring plane"),
      With(OtherField("focus.disparities", "--focus-planes", "focus_planes", FieldKind::kVector),
           "NEAR:FAR:COUNT", "Multiple focal surfaces",
           "A plane set's range as disparities (with --focus-planes-disparity)"),
      With(OtherField("focus.disparities", "--focus-planes-disparity", "focus_planes_disparity",
                      FieldKind::kFlag),
           "", "Multiple focal surfaces",
           "Read --focus-planes as disparities (pixels per camera step) instead of depths"),
      With(NumberField("focus.count", "--focus-planes", "focus_planes", kPlaneCountSpec,
                       std::to_string(set.count),
                       [](View& v) { return InPlaneSet(v, &FocusPlaneSet::count); }),
           "COUNT", "Multiple focal surfaces", "The number of planes scored", 2, 64),
      With(NumberField("focus.squash_to", "--squash-to", "squash_to", kSquashToSpec, "0",
                       [](View& v) { return InPlaneSet(v, &FocusPlaneSet::squash_to); }),
           "K", "Multiple focal surfaces",
           "Squash the scores of the COUNT planes to K planes (Fig. 4-13) before rendering", 1, 16),
      With(EnumField("focus.squash_function", "--squash-function", "squash_function",
                     kSquashLambdaNames, set.lambda,
                     [](View& v) { return InPlaneSet(v, &FocusPlaneSet::lambda); }),
           "NAME", "Multiple focal surfaces",
           "Combining function lambda of the squash: max (the thesis), mean or sum"),
      With(EnumField("focus.cost", "--cost", "cost", kColorCostNames, set.cost,
                     [](View& v) { return InPlaneSet(v, &FocusPlaneSet::cost); }),
           "NAME", "Scores", kCostHelp),
      With(NumberField("focus.keep", "--keep", "keep", kKeepFractionSpec,
                       fmt::format("{:g}", set.keep),
                       [](View& v) { return InPlaneSet(v, &FocusPlaneSet::keep); }),
           "F", "Scores", kKeepHelp, 0.05, 1),
      With(NumberField("focus.tolerance", "--tolerance", "tolerance", kToleranceSpec,
                       fmt::format("{:g}", set.tolerance),
                       [](View& v) { return InPlaneSet(v, &FocusPlaneSet::tolerance); }),
           "T", "Scores", kToleranceHelp, 0.005, 0.3, true),
      With(
          OtherField("focus.scores_camera", "--scores-camera", "scores_camera", FieldKind::kCamera),
          "R,C", "Multiple focal surfaces",
          "Data camera R,C whose pixels carry the score textures (default: the centre)"),
      With(NumberField("focus.n_best", "--n-best", "n_best", kNBestSpec, std::to_string(set.n_best),
                       [](View& v) { return InPlaneSet(v, &FocusPlaneSet::n_best); }),
           "N", "Multiple focal surfaces",
           "Blend the N best-scoring planes per ray, weighted by score", 1, 4),
  };
}

// The synthetic aperture (Section 4.1), the cameras left out and the renderer (Ch. 7).
std::vector<SchemaField> MakeApertureFields() {
  const ViewAperture aperture;
  return {
      // The synthetic aperture (Section 4.1).
      With(EnumField("aperture.shape", "--aperture", "aperture", kApertureShapeNames,
                     aperture.shape),
           "SHAPE|FILE", "Aperture",
           "Aperture filter: box|tent|gaussian|disc, or a grayscale image file whose first "
           "channel (read as linear values) is the filter"),
      With(
          NumberField("aperture.size", "--aperture-size", "aperture_size", kApertureSizeSpec,
                      fmt::format("{:g}", aperture.size), [](View& v) { return &v.aperture.size; }),
          "D", "Aperture",
          "Aperture support width in camera spacings (the disc's diameter, at most 1000); the "
          "default tent of width 2 is bilinear interpolation between the 4 nearest cameras",
          0.5, 40, true),
      With(NumberField(
               "aperture.aspect", "--aperture-aspect", "aperture_aspect", kApertureAspectSpec,
               fmt::format("{:g}", aperture.aspect), [](View& v) { return &v.aperture.aspect; },
               true),
           "A", "Aperture",
           "An elliptical aperture: its height is A times its width (--aperture-size), A in "
           "[0.01, 1]; every shape is squashed alike (a box becomes a rectangle)",
           0.05, 1),
      With(NumberField(
               "aperture.angle_deg", "--aperture-angle", "aperture_angle", kApertureAngleSpec,
               fmt::format("{:g}", aperture.angle_deg),
               [](View& v) { return &v.aperture.angle_deg; }, true),
           "DEG", "Aperture",
           "The angle of an elliptical aperture's width from the camera surface's s axis towards "
           "t, in degrees",
           -90, 90),
      With(OtherField("aperture.image", "--aperture", "aperture", FieldKind::kPath), "FILE",
           "Aperture", "A grayscale image whose first channel (linear) is the filter"),
      With(EnumField("aperture.vignetting", "--vignetting", "vignetting", kVignettingNames,
                     aperture.vignetting, [](View& v) { return &v.aperture.vignetting; }),
           "MODE", "Aperture",
           "Where the aperture reaches past the cameras: raw (image darkens) or renormalize"),
      With(FlagField("aperture.shrink_at_edge", "--shrink-aperture", "shrink_aperture",
                     [](View& v) { return &v.aperture.shrink_at_edge; }),
           "", "Multiple focal surfaces",
           "Shrink the aperture near the edge of the camera surface so it stays inside"),
      // The cameras left out, and the renderer (Ch. 7).
      With(OtherField("exclude", "--exclude", "exclude", FieldKind::kCamera), "R,C", "Views",
           "Leave data camera R,C (or index I) out of the reconstruction; repeatable"),
      With(EnumField("renderer", "--renderer", "renderer", kViewRendererNames,
                     ViewRenderer::kCoherent, [](View& v) { return &v.renderer; }),
           "NAME", "Rendering",
           "coherent: the memory-coherent SIMD renderer (default; the reference's result to "
           "float precision); raytrace: the per-pixel reference (Section 7.1); gl: OpenGL "
           "(Section 7.3), one fragment-shader pass per frame; gl-accum: OpenGL, each camera's "
           "polygon added into a float accumulation buffer. Both gl methods run headless through "
           "EGL (Mesa's llvmpipe when there is no GPU) and draw every focal surface (gl-accum "
           "hands maps, plane sets and per-ray apertures to the single pass); virtual cameras "
           "and the occlusion test, and plane sets on the command line, are drawn by coherent"),
  };
}

// How the aperture is sampled beyond the cameras (render/aperture_sampling.h). Files leave them
// out at their defaults, so views without them stay as they were.
std::vector<SchemaField> MakeSamplingFields() {
  const ViewSampling s;
  return {
      With(EnumField(
               "sampling.virtual_cameras", "--virtual-cameras", "virtual_cameras",
               kVirtualCameraNames, s.virtual_cameras,
               [](View& v) { return &v.sampling.virtual_cameras; }, true),
           "auto|N|off", "Aperture sampling",
           "Virtual cameras between the data cameras, N per spacing along each axis (2..8), so "
           "that a wide aperture blurs instead of showing copies; auto: the plenoptic sampling "
           "bound for the scene's depth range against the focal surface. Per ray only where "
           "copies would be more than --max-copy-px pixels apart; needs the cameras' depth maps "
           "(--camera-depth) and a grid set"),
      With(EnumField(
               "sampling.occlusion", "--occlusion", "occlusion", kOcclusionTestNames, s.occlusion,
               [](View& v) { return &v.sampling.occlusion; }, true),
           "auto|on|off", "Aperture sampling",
           "Leave out (weight 1e-3) the cameras whose depth map says they see something nearer "
           "than the focal point, renormalised: no occlusion seams in a novel view focused on a "
           "depth map. auto: on with virtual cameras and a depth-map focus"),
      With(EnumField(
               "sampling.depth", "--camera-depth", "camera_depth", kCameraDepthSourceNames, s.depth,
               [](View& v) { return &v.sampling.depth; }, true),
           "auto|given|focus", "Aperture sampling",
           "The cameras' depth maps for virtual cameras and the occlusion test: given (the set's "
           "depth/ folder, as drlf synth writes it), focus (depth from focus of the centre "
           "camera, warped to the others) or auto (given when there, else focus)"),
      With(NumberField(
               "sampling.max_copy_px", "--max-copy-px", "max_copy_px", kMaxCopySpec,
               fmt::format("{:g}", s.max_copy_px), [](View& v) { return &v.sampling.max_copy_px; },
               true),
           "PX", "Aperture sampling",
           "The largest distance in pixels between the copies of a defocused point that a ray "
           "keeps; more virtual cameras where they would be further apart",
           0.25, 4, true),
      With(NumberField(
               "sampling.occlusion_tolerance", "--occlusion-tolerance", "occlusion_tolerance",
               kOcclusionToleranceSpec, fmt::format("{:g}", s.occlusion_tolerance),
               [](View& v) { return &v.sampling.occlusion_tolerance; }, true),
           "F", "Aperture sampling",
           "How much nearer than the focal point (a fraction of its depth) a camera's depth must "
           "be to count as an occluder",
           0.005, 0.3, true),
  };
}

std::vector<SchemaField> MakeViewFields() {
  std::vector<SchemaField> fields = MakeCameraFields();
  for (auto make : {MakeFocusFields, MakeApertureFields, MakeSamplingFields}) {
    std::vector<SchemaField> more = make();
    fields.insert(fields.end(), std::make_move_iterator(more.begin()),
                  std::make_move_iterator(more.end()));
  }
  return fields;
}

std::vector<SchemaField> MakeDepthFields() {
  const DepthOptions d;
  return {
      With(OtherField("view", "--view", "view", FieldKind::kCamera), "R,C", "",
           "Data camera R,C (or index I) to estimate (default: centre)"),
      With(EnumField("method", "--method", "method", kDepthMethodNames, d.method), "sgm|wta", "",
           "sgm: semi-global matching over the cost volume (colour-adaptive penalties), parabola "
           "refinement, weighted median r 4; wta: winner-take-all per pixel, parabola, weighted "
           "median r 12 (the method before SGM)"),
      With(OtherField("disparity_range", "--range", "range", FieldKind::kVector), "A:B", "",
           "Disparities to sweep, NEAR:FAR (default: the suggested focus range + 10%)"),
      With(NumberField("planes", "--planes", "planes", kDepthPlanesSpec, std::to_string(d.planes)),
           "N", "", "Number of planes in the sweep"),
      With(EnumField("scores.cost", "--cost", "cost", kColorCostNames, d.scores.cost), "NAME",
           "Scores", kCostHelp),
      With(NumberField("scores.keep_fraction", "--keep", "keep", kKeepFractionSpec,
                       fmt::format("{:g}", d.scores.keep_fraction)),
           "F", "Scores", kKeepHelp),
      With(NumberField("scores.tolerance", "--tolerance", "tolerance", kToleranceSpec,
                       fmt::format("{:g}", d.scores.tolerance)),
           "T", "Scores", kToleranceHelp),
      With(EnumField("scores.filter", "--filter", "filter", kSampleFilterNames, d.scores.filter),
           "cubic|bilinear", "",
           "How views are sampled between pixels: cubic (Catmull-Rom; no pull towards whole-pixel "
           "shifts) or bilinear"),
      With(NumberField("sgm.p1", "--p1", "p1", kSgmPenaltySpec, fmt::format("{:g}", d.sgm.p1)), "P",
           "",
           "sgm: penalty of a one-plane change between neighbours (matching cost 1 - score is in "
           "[0, 1])"),
      With(NumberField("sgm.p2", "--p2", "p2", kSgmPenaltySpec, fmt::format("{:g}", d.sgm.p2)), "P",
           "", "sgm: penalty of a larger jump where the colour is constant"),
      With(NumberField("focus_weight", "--focus-cue", "focus_cue", kFocusWeightSpec,
                       fmt::format("{:g}", d.focus_weight)),
           "W", "",
           "sgm: share of the matching cost taken from the focus cue (Chapter 10: the gradient "
           "energy of the image refocused on each plane); 0 uses the correspondence cue alone. "
           "Off by default: on the test scenes it did not help (docs/focus.md)"),
      With(NumberField("focus_radius", "--focus-radius", "focus_radius", kFocusRadiusSpec,
                       std::to_string(d.focus_radius)),
           "R", "", "Window radius of the focus cue's gradient energy"),
      With(OtherField("refine", "--no-refine", "refine", FieldKind::kFlag), "", "",
           "Keep the winning plane's disparity (no parabola between planes)"),
      With(EnumField("aggregation.kind", "--aggregate", "aggregate", kCostAggregationNames,
                     d.aggregation.kind),
           "KIND", "", "Cost aggregation before the choice: none, box or guided (guided filter)"),
      With(NumberField("aggregation.radius", "--aggregate-radius", "aggregate_radius",
                       kAggregationRadiusSpec, "4"),
           "R", "", "Aggregation window radius"),
      With(NumberField("median_radius", "--median-radius", "median_radius", kMedianRadiusSpec, ""),
           "R", "",
           "Radius of the edge-aware weighted median filter after the choice (0: none; default: "
           "4 with sgm, 12 with wta)"),
      With(NumberField("median_keep_steps", "--median-keep", "median_keep", kMedianKeepSpec,
                       fmt::format("{:g}", d.median_keep_steps)),
           "STEPS", "",
           "sgm: the median replaces only disparities more than this many plane steps from it (0: "
           "every pixel takes the median)"),
      With(NumberField("scores.deviation_window", "--deviation-window", "deviation_window",
                       kDeviationWindowSpec, std::to_string(d.scores.deviation_window)),
           "R", "",
           "Trimmed cost: where the view's texture is weak (under 3 codes per pixel), average "
           "each camera's deviations over a (2R+1)^2 window before ranking, so 8-bit views are "
           "not pulled to whole-pixel disparities (0: per pixel)"),
      With(OtherField("exclude", "--exclude", "exclude", FieldKind::kCamera), "R,C", "",
           "Leave data camera R,C out of the scores; repeatable"),
  };
}

std::vector<SchemaField> MakeAutofocusFields() {
  const AutoFocusOptions a;
  static const std::string planes_help = fmt::format(
      "Planes NEAR:FAR:COUNT as depths (default: {} over the suggested range)", kAutoFocusPlanes);
  return {
      With(OtherField("autofocus.region", "--region", "region", FieldKind::kVector), "X,Y,W,H", "",
           "Measure only this region X,Y,W,H of the view"),
      With(OtherField("autofocus.pixel", "--pixel", "", FieldKind::kVector), "X,Y", "",
           "Click-to-focus: the depth and 3-D point that bring pixel X,Y into focus"),
      With(OtherField("autofocus.planes", "--planes", "depths", FieldKind::kVector),
           "NEAR:FAR:COUNT", "", planes_help),
      With(OtherField("autofocus.disparities", "--disparity", "disparities", FieldKind::kFlag), "",
           "", "Read --planes as disparities"),
      With(NumberField("autofocus.n_best", "--n-best", "n_best", kAutoFocusNBestSpec,
                       std::to_string(a.n_best)),
           "N", "", "How many best planes to list (for --focus-planes)"),
      With(NumberField("autofocus.window_radius", "", "window_radius", kClickFocusWindowSpec,
                       std::to_string(ClickFocusOptions().window_radius)),
           "R", "",
           "Click-to-focus: the colour costs of a (2R+1)^2 window around the pixel are summed"),
  };
}

std::vector<SchemaField> MakeIntegralFields() {
  SchemaField lens = OtherField("lens", "--lens", "lens", FieldKind::kEnum);
  for (const LensArraySpec& p : LensArrayPresets()) {
    lens.names.push_back(p.name);
    lens.choices += (lens.choices.empty() ? "" : ", ") + p.name;
  }
  lens.default_text = "hex300";
  SchemaField layout =
      EnumField("lens.layout", "--layout", "layout", kLensLayoutNames, LensLayout::kHex);
  layout.default_text.clear();  // the preset's
  SchemaField sheet = OtherField("lens.sheet_mm", "--sheet", "sheet", FieldKind::kVector);
  sheet.spec = &kLensSheetSpec;
  sheet.default_text = "100x75";
  return {
      With(std::move(lens), "PRESET", "Lens array",
           "The lens array (Ch. 8): a preset (hex300 is the thesis' array), which the fields "
           "below change"),
      With(std::move(layout), "NAME", "Lens array",
           "Layout in place of the preset's: hex (fly's-eye, hexagonal), square or lenticular"),
      With(NumberField("lens.pitch_mm", "--pitch", "pitch", kLensPitchSpec, ""), "MM", "Lens array",
           "Lens pitch in mm, in place of the preset's (a lenticular sheet: the lens width)"),
      With(NumberField("lens.focal_mm", "--lens-focal", "lens_focal", kLensFocalSpec, ""), "MM",
           "Lens array",
           "Lens focal length (= the sheet's thickness) in mm, in place of the preset's"),
      With(std::move(sheet), "WxH", "Lens array", "The sheet's width and height, mm"),
      With(NumberField("lens.dpi", "--dpi", "dpi", kLensDpiSpec, ""), "DPI", "Lens array",
           "Print resolution in dots per inch, in place of the preset's"),
      With(OtherField("integral.place", "--place", "place", FieldKind::kVector), "S,T,Z",
           "Placement",
           "The sheet's centre at (s, t) on the camera surface and Z camera spacings along its "
           "normal, facing it (default: where the focus meets the view's axis)"),
      With(NumberField("integral.array_width", "--array-width", "array_width", kArrayWidthSpec, ""),
           "W", "Placement",
           "The sheet's width in world units (default: as wide as the view's field of view at the "
           "sheet)"),
      With(NumberField("lenticular.views", "--views", "views", kLenticularViewsSpec, ""), "N",
           "Views", "A lenticular print's number of views (default: the printed pixels per lens)"),
  };
}

// The web page export has no Python keywords: Python writes no page.
std::vector<SchemaField> MakeExportFields() {
  const WebExportOptions w;
  SchemaField views = OtherField("export.views", "--views", "", FieldKind::kVector);
  views.spec = &kWebViewsSpec;
  SchemaField budget =
      NumberField("export.budget_mb", "--budget-mb", "", kWebBudgetSpec,
                  fmt::format("{:g}", static_cast<double>(w.budget_bytes) / 1048576.0));
  SchemaField gpu_budget =
      NumberField("export.gpu_budget_mb", "--gpu-budget-mb", "", kWebGpuBudgetSpec,
                  fmt::format("{:g}", static_cast<double>(w.gpu_budget_bytes) / 1048576.0));
  return {
      With(NumberField("export.max_size", "--max-size", "", kWebMaxSizeSpec,
                       std::to_string(w.max_size)),
           "PX", "",
           "Longest side of a view in the page, pixels (views are resized in linear light)"),
      With(std::move(views), "RxC", "",
           "Keep ROWSxCOLS views of the grid, spread evenly over it (corners kept)"),
      With(std::move(budget), "N", "",
           "Download budget in MiB: the views are resized, then subsampled, until the folder "
           "fits; what was dropped is printed and recorded in manifest.json"),
      With(std::move(gpu_budget), "N", "",
           "GPU memory budget in MiB for the decoded atlases (4 bytes a texel): the views are "
           "resized, then subsampled, until they fit"),
      With(EnumField("export.format", "--image-format", "", kWebImageFormatNames, w.format),
           "jpeg|png", "", "Atlas images: jpeg (smaller) or png (lossless)"),
      With(NumberField("export.jpeg_quality", "--quality", "", kWebQualitySpec,
                       std::to_string(w.jpeg_quality)),
           "Q", "", "JPEG quality"),
      With(NumberField("export.max_texture_size", "--max-texture", "", kWebMaxTextureSpec,
                       std::to_string(w.max_texture_size)),
           "PX", "",
           "Largest atlas side in pixels (WebGL2 guarantees 2048; 4096 is all but universal)"),
      With(NumberField("export.depth_planes", "--depth-planes", "", kWebDepthPlanesSpec,
                       std::to_string(w.depth_planes)),
           "N", "", "Planes of the depth-from-focus sweep behind click-to-focus"),
      With(OtherField("export.depth_map", "--no-depth-map", "", FieldKind::kFlag), "", "",
           "Skip the click-to-focus depth map (faster export; clicks then do nothing)"),
  };
}

template <typename Pred>
const SchemaField* FindIf(Schema schema, Pred pred) {
  for (const SchemaField& f : SchemaFields(schema))
    if (pred(f)) return &f;
  return nullptr;
}

std::string KindName(FieldKind k) {
  switch (k) {
    case FieldKind::kNumber: return "number";
    case FieldKind::kInteger: return "integer";
    case FieldKind::kEnum: return "name";
    case FieldKind::kFlag: return "on/off";
    case FieldKind::kVector: return "numbers";
    case FieldKind::kCamera: return "camera";
    case FieldKind::kPath: return "file";
    case FieldKind::kAlternative: return "name";
  }
  return "?";
}

// Markdown table cells: no '|' inside.
std::string Cell(std::string_view s) {
  std::string out;
  for (const char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

const std::vector<SchemaField>& SchemaFields(Schema schema) {
  static const std::vector<SchemaField> view = MakeViewFields();
  static const std::vector<SchemaField> depth = MakeDepthFields();
  static const std::vector<SchemaField> autofocus = MakeAutofocusFields();
  static const std::vector<SchemaField> integral = MakeIntegralFields();
  static const std::vector<SchemaField> web_export = MakeExportFields();
  switch (schema) {
    case Schema::kView: return view;
    case Schema::kDepth: return depth;
    case Schema::kAutofocus: return autofocus;
    case Schema::kIntegral: return integral;
    case Schema::kExport: return web_export;
  }
  throw std::logic_error("schema: no such set");
}

const SchemaField* FindFieldInAnySet(std::string_view path) {
  for (const auto& n : kSchemaNames.names)
    if (const SchemaField* f = FindField(n.value, path)) return f;
  return nullptr;
}

const SchemaField* FindField(Schema schema, std::string_view path) {
  return FindIf(schema, [&](const SchemaField& f) { return f.path == path; });
}

const SchemaField& Field(Schema schema, std::string_view path) {
  if (const SchemaField* f = FindField(schema, path)) return *f;
  throw std::logic_error(fmt::format("schema: no field {}", path));
}

const SchemaField* FieldForFlag(Schema schema, std::string_view flag) {
  return FindIf(schema, [&](const SchemaField& f) { return !flag.empty() && f.flag == flag; });
}

const SchemaField* FieldForKeyword(Schema schema, std::string_view keyword) {
  return FindIf(schema,
                [&](const SchemaField& f) { return !keyword.empty() && f.keyword == keyword; });
}

std::vector<const SchemaField*> MemberFields(std::string_view prefix) {
  std::vector<const SchemaField*> out;
  for (const SchemaField& f : SchemaFields(Schema::kView)) {
    if (!f.member) continue;
    const size_t dot = f.path.rfind('.');
    const std::string_view parent = dot == std::string_view::npos ? "" : f.path.substr(0, dot);
    if (parent == prefix) out.push_back(&f);
  }
  return out;
}

std::vector<std::string> MemberKeys(std::string_view prefix) {
  std::vector<std::string> keys;
  for (const SchemaField* f : MemberFields(prefix))
    keys.emplace_back(f->path.substr(prefix.empty() ? 0 : prefix.size() + 1));
  return keys;
}

std::string SchemaMarkdown(Schema schema) {
  std::string out =
      "| field | flag | Python | kind | default | range or names | what it does |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const SchemaField& f : SchemaFields(schema)) {
    std::string range;
    if (f.spec)
      range = f.spec->unit.empty() ? f.spec->RangeText()
                                   : fmt::format("{} {}", f.spec->RangeText(), f.spec->unit);
    if (f.kind == FieldKind::kEnum) {
      for (const std::string& n : f.names)
        range = range.empty() ? n : fmt::format("{}, {}", range, n);
    }
    const auto code = [](std::string_view s) {
      return s.empty() ? std::string() : fmt::format("`{}`", s);
    };
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", code(f.path), code(f.flag),
                       code(f.keyword), KindName(f.kind), Cell(f.default_text), Cell(range),
                       Cell(f.help));
  }
  return out;
}

}  // namespace drlf
