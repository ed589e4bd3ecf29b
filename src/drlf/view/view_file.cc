#include "drlf/view/view_file.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drlf/render/camera_file.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/error.h"
#include "drlf/util/overloaded.h"
#include "drlf/view/schema.h"

namespace drlf {
namespace fs = std::filesystem;

namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// A data camera: "R,C", an index, or [R, C].
CameraRef ReadCameraRef(const JsonReader& in, const Json& v, const std::string& where) {
  if (v.is_number_integer()) return CameraRef::AtIndex(in.Integer(v, where, 0));
  if (v.is_array() && v.size() == 2)
    return CameraRef::AtGrid(in.Integer(v[0], where + "[0]", 0),
                             in.Integer(v[1], where + "[1]", 0));
  if (v.is_string())
    if (const auto ref = CameraRef::Parse(v.get<std::string>())) return *ref;
  in.Fail(where, fmt::format("expected a data camera \"ROW,COL\" or an index, got {}", v.dump()));
}

Json CameraRefToJson(const CameraRef& ref) {
  return ref.grid ? Json(ref.ToString()) : Json(ref.index);
}

// Optional members of object.
const Json* Find(const Json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

fs::path ReadPath(const JsonReader& in, const Json& v, const std::string& where,
                  const fs::path& base) {
  const fs::path p = in.String(v, where);
  return p.is_absolute() ? p : base / p;
}

std::string WritePath(const fs::path& p, const fs::path& base) {
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec);
  const fs::path abs_base = fs::absolute(base.empty() ? fs::path(".") : base, ec);
  const fs::path rel = abs.lexically_normal().lexically_relative(abs_base.lexically_normal());
  // Below the base folder: relative, so the view travels with its folder; otherwise absolute.
  if (!rel.empty() && *rel.begin() != "..") return rel.generic_string();
  return abs.lexically_normal().generic_string();
}

// A number of a field whose range ValidateView checks: a JSON number, or "inf", "-inf" or "nan"
// (any case), so that every value reaches the one check and its message (view/schema.h).
double FieldNumber(const JsonReader& in, const Json& v, const std::string& where) {
  if (v.is_string()) {
    const std::string s = Lower(v.get<std::string>());
    if (s == "inf" || s == "+inf" || s == "infinity")
      return std::numeric_limits<double>::infinity();
    if (s == "-inf" || s == "-infinity") return -std::numeric_limits<double>::infinity();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  }
  return in.Number(v, where);
}

// An integer field: any number, checked by its spec as every front end checks it.
int FieldInteger(const JsonReader& in, const Json& v, const std::string& where,
                 const ParameterSpec& spec) {
  const double x = FieldNumber(in, v, where);
  try {
    return spec.CheckedInt(x, where);
  } catch (const ParameterError& e) {
    in.Fail(where, e.message());
  }
}

// An enum field: its name in any case or spelling the table accepts.
template <typename E, size_t N>
E ReadEnum(const JsonReader& in, const Json& v, const std::string& where,
           const EnumNames<E, N>& names) {
  const std::string name = in.String(v, where);
  try {
    return names.Parse(name, where);
  } catch (const ParameterError& e) {
    in.Fail(where, e.message());
  }
}

Json Number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

std::pair<int, int> ReadSize(const JsonReader& in, const Json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 2)
    in.Fail(where, fmt::format("expected [width, height], got {}", JsonShape(v)));
  return {in.Integer(v[0], where + "[0]", 1), in.Integer(v[1], where + "[1]", 1)};
}

Vec2 ReadVec2(const JsonReader& in, const Json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 2)
    in.Fail(where, fmt::format("expected 2 numbers, got {}", JsonShape(v)));
  return Vec2(in.Number(v[0], where + "[0]"), in.Number(v[1], where + "[1]"));
}

constexpr const char* kEditKeys[] = {
    "of",           "size",       "fov_deg", "focal_px", "principal_point",
    "position_stz", "rotate_deg", "look_at"};

ViewCamera ReadCamera(const JsonReader& in, const Json& j) {
  const std::string where = "camera";
  in.RequireObject(j, where);
  ViewCamera cam;
  if (JsonReader::HasProjection(j) || j.contains("width") || j.contains("height")) {
    cam.given = ReadDesiredCamera(in, j, where,
                                  {"of", "size", "fov_deg", "focal_px", "principal_point",
                                   "position_stz", "rotate_deg", "look_at"});
  } else {
    in.WarnUnknownKeys(j, where,
                       std::vector<std::string>(std::begin(kEditKeys), std::end(kEditKeys)));
  }
  if (const Json* v = Find(j, "of")) cam.of = ReadCameraRef(in, *v, "camera.of");
  DesiredCameraEdit& e = cam.edit;
  if (const Json* v = Find(j, "size")) e.size = ReadSize(in, *v, "camera.size");
  if (const Json* v = Find(j, "fov_deg")) e.fov_deg = FieldNumber(in, *v, "camera.fov_deg");
  if (const Json* v = Find(j, "focal_px")) e.focal_px = FieldNumber(in, *v, "camera.focal_px");
  if (const Json* v = Find(j, "principal_point"))
    e.principal_point = ReadVec2(in, *v, "camera.principal_point");
  if (const Json* v = Find(j, "position_stz"))
    e.position_stz = in.Vector3(*v, "camera.position_stz");
  if (const Json* v = Find(j, "rotate_deg")) e.rotate_deg = in.Vector3(*v, "camera.rotate_deg");
  if (const Json* v = Find(j, "look_at")) e.look_at = in.Vector3(*v, "camera.look_at");
  return cam;
}

Json CameraToJson(const ViewCamera& cam) {
  Json j = cam.given ? DesiredCameraToJson(*cam.given) : Json::object();
  if (cam.of) j["of"] = CameraRefToJson(*cam.of);
  const DesiredCameraEdit& e = cam.edit;
  if (e.size) j["size"] = {e.size->first, e.size->second};
  if (e.fov_deg) j["fov_deg"] = *e.fov_deg;
  if (e.focal_px) j["focal_px"] = *e.focal_px;
  if (e.principal_point) j["principal_point"] = {e.principal_point->x(), e.principal_point->y()};
  if (e.position_stz) j["position_stz"] = JsonFromVec3(*e.position_stz);
  if (e.rotate_deg) j["rotate_deg"] = JsonFromVec3(*e.rotate_deg);
  if (e.look_at) j["look_at"] = JsonFromVec3(*e.look_at);
  return j;
}

std::pair<double, double> ReadRange(const JsonReader& in, const Json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 2)
    in.Fail(where, fmt::format("expected [near, far], got {}", JsonShape(v)));
  return {in.NumberOrInfinity(v[0], where + "[0]"), in.NumberOrInfinity(v[1], where + "[1]")};
}

ViewFocus ReadFocus(const JsonReader& in, const Json& j, const fs::path& base) {
  const std::string where = "focus";
  in.RequireObject(j, where);
  const std::string type = Lower(in.String(in.Member(j, "type", where), "focus.type"));
  if (type == "default") {
    in.WarnUnknownKeys(j, where, {"type"});
    return FocusDefault{};
  }
  if (type == "depth") {
    in.WarnUnknownKeys(j, where, {"type", "depth"});
    return FocusDepth{FieldNumber(in, in.Member(j, "depth", where), "focus.depth")};
  }
  if (type == "disparity") {
    in.WarnUnknownKeys(j, where, {"type", "disparity"});
    return FocusDisparity{FieldNumber(in, in.Member(j, "disparity", where), "focus.disparity")};
  }
  if (type == "plane") {
    in.WarnUnknownKeys(j, where, {"type", "point", "normal"});
    return FocusPlane{in.Vector3(in.Member(j, "point", where), "focus.point"),
                      in.Vector3(in.Member(j, "normal", where), "focus.normal")};
  }
  if (type == "points") {
    in.WarnUnknownKeys(j, where, {"type", "points"});
    const Json& p = in.Member(j, "points", where);
    if (!p.is_array() || p.size() != 3)
      in.Fail("focus.points", fmt::format("expected three points, got {}", JsonShape(p)));
    FocusPoints f;
    for (int i = 0; i < 3; ++i) f.points[i] = in.Vector3(p[i], fmt::format("focus.points[{}]", i));
    return f;
  }
  if (type == "depth_map" || type == "disparity_map") {
    in.WarnUnknownKeys(j, where, {"type", "file", "camera"});
    FocusMap f;
    f.disparity = type == "disparity_map";
    f.file = ReadPath(in, in.Member(j, "file", where), "focus.file", base);
    if (const Json* v = Find(j, "camera")) f.camera = ReadCameraRef(in, *v, "focus.camera");
    return f;
  }
  if (type == "plane_set") {
    in.WarnUnknownKeys(j, where,
                       {"type", "depths", "disparities", "count", "squash_to", "squash_function",
                        "cost", "keep", "tolerance", "scores_camera", "n_best"});
    FocusPlaneSet f;
    const Json* depths = Find(j, "depths");
    const Json* disparities = Find(j, "disparities");
    if (depths && disparities) in.Fail(where, "give depths or disparities, not both");
    if (depths) f.range = ReadRange(in, *depths, "focus.depths");
    if (disparities) {
      f.range = ReadRange(in, *disparities, "focus.disparities");
      f.by_disparity = true;
    }
    if (const Json* v = Find(j, "count"))
      f.count = FieldInteger(in, *v, "focus.count", kPlaneCountSpec);
    if (const Json* v = Find(j, "squash_to"))
      f.squash_to = FieldInteger(in, *v, "focus.squash_to", kSquashToSpec);
    if (const Json* v = Find(j, "squash_function"))
      f.lambda = ReadEnum(in, *v, "focus.squash_function", kSquashLambdaNames);
    if (const Json* v = Find(j, "cost")) f.cost = ReadEnum(in, *v, "focus.cost", kColorCostNames);
    if (const Json* v = Find(j, "keep")) f.keep = FieldNumber(in, *v, "focus.keep");
    if (const Json* v = Find(j, "tolerance")) f.tolerance = FieldNumber(in, *v, "focus.tolerance");
    if (const Json* v = Find(j, "scores_camera"))
      f.scores_camera = ReadCameraRef(in, *v, "focus.scores_camera");
    if (const Json* v = Find(j, "n_best"))
      f.n_best = FieldInteger(in, *v, "focus.n_best", kNBestSpec);
    return f;
  }
  in.Fail("focus.type", fmt::format("expected default, depth, disparity, plane, points, depth_map, "
                                    "disparity_map or plane_set, got \"{}\"",
                                    type));
}

Json FocusToJson(const ViewFocus& focus, const fs::path& base) {
  Json j = Json::object();
  std::visit(Overloaded{
                 [&](const FocusDefault&) { j["type"] = "default"; },
                 [&](const FocusDepth& f) {
                   j["type"] = "depth";
                   j["depth"] = Number(f.depth);
                 },
                 [&](const FocusDisparity& f) {
                   j["type"] = "disparity";
                   j["disparity"] = f.disparity;
                 },
                 [&](const FocusPlane& f) {
                   j["type"] = "plane";
                   j["point"] = JsonFromVec3(f.point);
                   j["normal"] = JsonFromVec3(f.normal);
                 },
                 [&](const FocusPoints& f) {
                   j["type"] = "points";
                   j["points"] = {JsonFromVec3(f.points[0]), JsonFromVec3(f.points[1]),
                                  JsonFromVec3(f.points[2])};
                 },
                 [&](const FocusMap& f) {
                   if (f.file.empty())
                     ThrowParameterError(
                         "focus.file", "a map held only in memory cannot be saved in a view file");
                   j["type"] = f.disparity ? "disparity_map" : "depth_map";
                   j["file"] = WritePath(f.file, base);
                   if (f.camera) j["camera"] = CameraRefToJson(*f.camera);
                 },
                 [&](const FocusPlaneSet& f) {
                   j["type"] = "plane_set";
                   if (f.range)
                     j[f.by_disparity ? "disparities" : "depths"] = {Number(f.range->first),
                                                                     Number(f.range->second)};
                   j["count"] = f.count;
                   j["squash_to"] = f.squash_to;
                   j["squash_function"] = ToString(f.lambda);
                   j["cost"] = ToString(f.cost);
                   j["keep"] = f.keep;
                   j["tolerance"] = f.tolerance;
                   if (f.scores_camera) j["scores_camera"] = CameraRefToJson(*f.scores_camera);
                   j["n_best"] = f.n_best;
                 },
             },
             focus);
  return j;
}

ViewAperture ReadAperture(const JsonReader& in, const Json& j, const fs::path& base) {
  const std::string where = "aperture";
  in.RequireObject(j, where);
  in.WarnUnknownKeys(
      j, where, {"shape", "image", "size", "aspect", "angle_deg", "vignetting", "shrink_at_edge"});
  ViewAperture a;
  const Json* shape = Find(j, "shape");
  const Json* image = Find(j, "image");
  if (shape && image) in.Fail(where, "give a shape or an image, not both");
  if (shape) {
    const std::string s = in.String(*shape, "aperture.shape");
    const auto named = NamedApertureShape(s);
    if (!named) in.Fail("aperture.shape", ApertureShapeRefusal(s));
    a.shape = *named;
  }
  if (image) {
    a.shape = ApertureShape::kImage;
    a.image = ReadPath(in, *image, "aperture.image", base);
  }
  if (const Json* v = Find(j, "size")) a.size = FieldNumber(in, *v, "aperture.size");
  if (const Json* v = Find(j, "aspect")) a.aspect = FieldNumber(in, *v, "aperture.aspect");
  if (const Json* v = Find(j, "angle_deg")) a.angle_deg = FieldNumber(in, *v, "aperture.angle_deg");
  if (const Json* v = Find(j, "vignetting"))
    a.vignetting = ReadEnum(in, *v, "aperture.vignetting", kVignettingNames);
  if (const Json* v = Find(j, "shrink_at_edge"))
    a.shrink_at_edge = in.Bool(*v, "aperture.shrink_at_edge");
  return a;
}

Json ApertureToJson(const ViewAperture& a, const fs::path& base) {
  Json j = Json::object();
  if (a.shape == ApertureShape::kImage) {
    if (a.image.empty())
      ThrowParameterError("aperture.image",
                          "a filter held only in memory cannot be saved in a view file");
    j["image"] = WritePath(a.image, base);
  } else {
    j["shape"] = ToString(a.shape);
  }
  j["size"] = a.size;
  // Only for an elliptical filter: files of round ones stay as they were.
  if (a.aspect != 1 || a.angle_deg != 0) {
    j["aspect"] = a.aspect;
    j["angle_deg"] = a.angle_deg;
  }
  j["vignetting"] = ToString(a.vignetting);
  j["shrink_at_edge"] = a.shrink_at_edge;
  return j;
}

}  // namespace

View ViewFromJson(const JsonReader& in, const Json& j, const fs::path& base) {
  if (!j.is_object())
    in.Fail("", fmt::format("expected a JSON object at the top level, got {}", JsonShape(j)));
  if (!j.contains("drlf_view")) in.Fail("drlf_view", "missing (is this a drlf view file?)");
  const Json& version = j["drlf_view"];
  if (!version.is_number_integer() || version.get<int64_t>() != kViewFileVersion)
    in.Fail("drlf_view", fmt::format("unsupported version {} (this drlf reads version {})",
                                     version.dump(), kViewFileVersion));
  in.WarnUnknownKeys(
      j, "", {"drlf_view", "camera", "focus", "aperture", "exclude", "renderer", "data_cameras"});
  View view;
  if (const Json* v = Find(j, "camera")) view.camera = ReadCamera(in, *v);
  if (const Json* v = Find(j, "focus")) view.focus = ReadFocus(in, *v, base);
  if (const Json* v = Find(j, "aperture")) view.aperture = ReadAperture(in, *v, base);
  if (const Json* v = Find(j, "exclude")) {
    if (!v->is_array()) in.Fail("exclude", fmt::format("expected an array, got {}", JsonShape(*v)));
    for (size_t i = 0; i < v->size(); ++i)
      view.exclude.push_back(ReadCameraRef(in, (*v)[i], fmt::format("exclude[{}]", i)));
  }
  if (const Json* v = Find(j, "renderer"))
    view.renderer = ReadEnum(in, *v, "renderer", kViewRendererNames);
  if (const Json* v = Find(j, "data_cameras")) {
    in.RequireObject(*v, "data_cameras");
    in.WarnUnknownKeys(*v, "data_cameras", {"focal_scale"});
    if (const Json* f = Find(*v, "focal_scale"))
      view.data_cameras.focal_scale = FieldNumber(in, *f, "data_cameras.focal_scale");
  }
  try {
    ValidateView(view);
  } catch (const ParameterError& e) {
    in.Fail(e.parameter(), e.message());
  }
  return view;
}

nlohmann::ordered_json ViewToJson(const View& view, const fs::path& base) {
  nlohmann::ordered_json j;
  j["drlf_view"] = kViewFileVersion;
  j["camera"] = CameraToJson(view.camera);
  j["focus"] = FocusToJson(view.focus, base);
  j["aperture"] = ApertureToJson(view.aperture, base);
  Json exclude = Json::array();
  for (const CameraRef& r : view.exclude) exclude.push_back(CameraRefToJson(r));
  j["exclude"] = exclude;
  j["renderer"] = ToString(view.renderer);
  // Only when it changes something: files of views judged with the loaded cameras stay as they
  // were.
  if (view.data_cameras.focal_scale != 1.0)
    j["data_cameras"] = {{"focal_scale", view.data_cameras.focal_scale}};
  return j;
}

View WithViewFileField(const View& view, const std::string& path, const Json& value,
                       const std::string& name) {
  Json j = Json::parse(ViewToJson(view, fs::path()).dump());
  Json* node = &j;
  size_t start = 0;
  for (size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', start)) {
    node = &(*node)[path.substr(start, dot - start)];
    if (!node->is_object()) *node = Json::object();
    start = dot + 1;
  }
  (*node)[path.substr(start)] = value;
  return ViewFromJson(JsonReader(name), j, fs::current_path());
}

View ReadViewFile(const fs::path& file) {
  const Json j = ReadJsonFile(file);
  return ViewFromJson(JsonReader(file.string()), j, file.parent_path());
}

void WriteViewFile(const fs::path& file, const View& view, bool overwrite) {
  const nlohmann::ordered_json j = ViewToJson(view, file.parent_path());
  WriteFileAtomically(file, j.dump(2) + "\n", overwrite);
}

}  // namespace drlf
