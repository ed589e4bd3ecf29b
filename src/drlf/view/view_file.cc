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
  try {
    return NumberFromJson(v, where);
  } catch (const ParameterError& e) {
    in.Fail(where, e.message());
  }
}

// The keys of an object the reader knows: its structural ones and its rows' members.
std::vector<std::string> Keys(std::vector<std::string> structural, std::string_view prefix) {
  for (std::string& k : MemberKeys(prefix)) structural.push_back(std::move(k));
  return structural;
}

// The scalar members under PREFIX (view/schema.h: one row each) that OBJECT holds, set in *view.
// A key the view has no place for (a plane set's option under another focus) is left, as the
// reader's warning about unknown keys has said.
void ReadMembers(const JsonReader& in, const Json& object, std::string_view prefix, View* view) {
  for (const SchemaField* f : MemberFields(prefix)) {
    const auto it =
        object.find(std::string(f->path.substr(prefix.empty() ? 0 : prefix.size() + 1)));
    if (it == object.end()) continue;
    try {
      f->member.set(*view, *it);
    } catch (const ParameterError& e) {
      in.Fail(e.parameter(), e.message());
    }
  }
}

// The scalar members of a view into its file: those of the top level into *top, the others into
// their objects in *nested (created where the view had none; their keys stay sorted, as the
// structure's are).
void WriteMembers(const View& view, nlohmann::ordered_json* top, Json* nested) {
  for (const SchemaField& f : SchemaFields(Schema::kView)) {
    if (!f.member) continue;
    const std::optional<Json> value = f.member.get(view);
    if (!value) continue;
    const size_t dot = f.path.find('.');
    if (dot == std::string_view::npos)
      (*top)[std::string(f.path)] = *value;
    else
      (*nested)[std::string(f.path.substr(0, dot))][std::string(f.path.substr(dot + 1))] = *value;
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

// The camera's keys besides its members (fov_deg, focal_px).
std::vector<std::string> CameraKeys() {
  return Keys({"of", "size", "principal_point", "position_stz", "rotate_deg", "look_at"}, "camera");
}

ViewCamera ReadCamera(const JsonReader& in, const Json& j) {
  const std::string where = "camera";
  in.RequireObject(j, where);
  ViewCamera cam;
  if (JsonReader::HasProjection(j) || j.contains("width") || j.contains("height")) {
    cam.given = ReadDesiredCamera(in, j, where, CameraKeys());
  } else {
    in.WarnUnknownKeys(j, where, CameraKeys());
  }
  if (const Json* v = Find(j, "of")) cam.of = ReadCameraRef(in, *v, "camera.of");
  DesiredCameraEdit& e = cam.edit;
  if (const Json* v = Find(j, "size")) e.size = ReadSize(in, *v, "camera.size");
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
    in.WarnUnknownKeys(j, where, Keys({"type", "depths", "disparities", "scores_camera"}, "focus"));
    FocusPlaneSet f;
    const Json* depths = Find(j, "depths");
    const Json* disparities = Find(j, "disparities");
    if (depths && disparities) in.Fail(where, "give depths or disparities, not both");
    if (depths) f.range = ReadRange(in, *depths, "focus.depths");
    if (disparities) {
      f.range = ReadRange(in, *disparities, "focus.disparities");
      f.by_disparity = true;
    }
    if (const Json* v = Find(j, "scores_camera"))
      f.scores_camera = ReadCameraRef(in, *v, "focus.scores_camera");
    return f;  // its scalars are members (ReadMembers)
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
                   if (f.scores_camera) j["scores_camera"] = CameraRefToJson(*f.scores_camera);
                 },
             },
             focus);
  return j;
}

ViewAperture ReadAperture(const JsonReader& in, const Json& j, const fs::path& base) {
  const std::string where = "aperture";
  in.RequireObject(j, where);
  in.WarnUnknownKeys(j, where, Keys({"shape", "image"}, "aperture"));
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
  return a;  // its scalars are members (ReadMembers)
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
  return j;  // its scalars are members (WriteMembers)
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
      j, "",
      Keys({"drlf_view", "camera", "focus", "aperture", "exclude", "data_cameras", "sampling"},
           ""));
  View view;
  // The structure (which focus, which aperture), then the scalar members that fill it.
  if (const Json* v = Find(j, "camera")) view.camera = ReadCamera(in, *v);
  if (const Json* v = Find(j, "focus")) view.focus = ReadFocus(in, *v, base);
  if (const Json* v = Find(j, "aperture")) view.aperture = ReadAperture(in, *v, base);
  ReadMembers(in, j, "", &view);
  for (const char* object : {"camera", "focus", "aperture"})
    if (const Json* v = Find(j, object)) ReadMembers(in, *v, object, &view);
  if (const Json* v = Find(j, "exclude")) {
    if (!v->is_array()) in.Fail("exclude", fmt::format("expected an array, got {}", JsonShape(*v)));
    for (size_t i = 0; i < v->size(); ++i)
      view.exclude.push_back(ReadCameraRef(in, (*v)[i], fmt::format("exclude[{}]", i)));
  }
  for (const char* object : {"data_cameras", "sampling"})
    if (const Json* v = Find(j, object)) {
      in.RequireObject(*v, object);
      in.WarnUnknownKeys(*v, object, MemberKeys(object));
      ReadMembers(in, *v, object, &view);
    }
  try {
    ValidateView(view);
  } catch (const ParameterError& e) {
    in.Fail(e.parameter(), e.message());
  }
  return view;
}

nlohmann::ordered_json ViewToJson(const View& view, const fs::path& base) {
  // The structure, then the scalar members that fill it (view/schema.h).
  Json nested = {{"camera", CameraToJson(view.camera)},
                 {"focus", FocusToJson(view.focus, base)},
                 {"aperture", ApertureToJson(view.aperture, base)}};
  nlohmann::ordered_json top;
  WriteMembers(view, &top, &nested);
  nlohmann::ordered_json j;
  j["drlf_view"] = kViewFileVersion;
  for (const char* object : {"camera", "focus", "aperture"}) j[object] = nested[object];
  Json exclude = Json::array();
  for (const CameraRef& r : view.exclude) exclude.push_back(CameraRefToJson(r));
  j["exclude"] = exclude;
  for (auto& [key, value] : top.items()) j[key] = value;  // the renderer
  // Objects only a member makes (data_cameras, sampling, only when not at their defaults): last.
  for (auto& [key, value] : nested.items())
    if (!j.contains(key)) j[key] = value;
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
