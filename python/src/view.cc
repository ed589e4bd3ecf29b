// drlf.View (view/view.h, view_file.h; docs/view.md) and LightField.render.

#include <pybind11/eigen.h>

#include <chrono>
#include <climits>
#include <cmath>
#include <cstring>
#include <mutex>

#include "common.h"
#include "drlf/lightfield/json_reader.h"
#include "drlf/render/gl/gl_renderer.h"
#include "drlf/render/registry.h"
#include "drlf/view/schema.h"
#include "drlf/view/session.h"
#include "drlf/view/view_file.h"
#include "view_binding.h"

namespace drlf::python {

namespace fs = std::filesystem;

namespace {

double Number(const py::handle& v, const std::string& what) {
  if (py::isinstance<py::str>(v)) {
    const std::string s = v.cast<std::string>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    ThrowValue(what, "expected a number, got '" + s + "'");
  }
  if (py::isinstance<py::bool_>(v))
    ThrowValue(what, "expected a number, got " + py::repr(v).cast<std::string>());
  try {
    return v.cast<double>();
  } catch (const py::cast_error&) {
    ThrowValue(what, "expected a number, got " + py::repr(v).cast<std::string>());
  }
}

Vec3 Vector3(const py::handle& v, const std::string& what) {
  if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v) || py::len(v) != 3)
    ThrowValue(what, "expected 3 numbers, got " + py::repr(v).cast<std::string>());
  const auto s = v.cast<py::sequence>();
  return Vec3(Number(s[0], what), Number(s[1], what), Number(s[2], what));
}

Vec2 Vector2(const py::handle& v, const std::string& what) {
  if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v) || py::len(v) != 2)
    ThrowValue(what, "expected 2 numbers, got " + py::repr(v).cast<std::string>());
  const auto s = v.cast<py::sequence>();
  return Vec2(Number(s[0], what), Number(s[1], what));
}

int Int(const py::handle& v, const std::string& what) {
  const auto i = IndexOf(v);
  if (!i) ThrowValue(what, "expected an integer, got " + py::repr(v).cast<std::string>());
  if (*i < INT_MIN || *i > INT_MAX)
    ThrowValue(what, "expected an integer, got " + std::to_string(*i));
  return static_cast<int>(*i);
}

// An integer field (view/schema.h): any real number, checked by its spec as every front end
// checks it (so 1.5 and NaN get the same message as in a view file or on the command line).
int IntField(const py::handle& v, const ParameterSpec& spec, const std::string& what) {
  if (py::isinstance<py::bool_>(v) ||
      !(py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v) ||
        py::hasattr(v, "__index__")))
    ThrowValue(what, "expected an integer, got " + py::repr(v).cast<std::string>());
  return spec.CheckedInt(v.cast<double>());
}

// An enum field by its table (any case, either spelling): ParameterError naming the field.
template <typename E, size_t N>
E EnumField(const py::handle& v, const EnumNames<E, N>& names, const std::string& path) {
  if (!py::isinstance<py::str>(v))
    throw ParameterError(
        path, fmt::format("expected {}, got {}", names.Choices(), py::repr(v).cast<std::string>()));
  return names.Parse(v.cast<std::string>(), path);
}

// A depth or disparity map focus from a file name or an array.
FocusMap MapFocus(const py::handle& v, bool disparity, const std::string& what) {
  FocusMap f;
  f.disparity = disparity;
  if (py::isinstance<py::str>(v) || py::hasattr(v, "__fspath__"))
    f.file = py::str(v).cast<std::string>();
  else
    f.image = std::make_shared<const Image>(FloatImageFromArray(v, what, 1));
  return f;
}

// Whether the row's keyword is its own (not shared with another row, as focus_planes is).
bool OwnsKeyword(const SchemaField& f) {
  int n = 0;
  for (const SchemaField& g : SchemaFields(Schema::kView)) n += g.keyword == f.keyword;
  return !f.keyword.empty() && n == 1;
}

// A Python scalar as the JSON a row's member takes (a number, a name, a flag); other values get
// the message a view file gives for them.
Json JsonOfScalar(const py::handle& v, const SchemaField& f) {
  if (py::isinstance<py::bool_>(v)) return Json(v.cast<bool>());
  if (py::isinstance<py::str>(v)) return Json(v.cast<std::string>());
  if (py::isinstance<py::int_>(v) || py::hasattr(v, "__index__")) {
    const double x = v.cast<double>();
    return std::abs(x) < 9e15 ? Json(v.cast<int64_t>()) : Json(x);
  }
  if (py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")) return Json(v.cast<double>());
  throw ParameterError(std::string(f.path),
                       "expected " +
                           std::string(f.kind == FieldKind::kEnum   ? f.choices
                                       : f.kind == FieldKind::kFlag ? "True or False"
                                                                    : "a number") +
                           ", got " + py::repr(v).cast<std::string>());
}

py::object Warnings() { return py::module_::import("warnings"); }

// A filter array passes light: every weight finite and >= 0, some > 0 (Aperture::FromImage
// says the last).
void CheckFilterWeights(const Image& filter) {
  const float* p = filter.data<float>();
  for (int y = 0; y < filter.height(); ++y)
    for (int x = 0; x < filter.width(); ++x)
      for (int c = 0; c < filter.channels(); ++c) {
        const float w = p[(static_cast<size_t>(y) * filter.width() + x) * filter.channels() + c];
        const std::string at = " at (" + std::to_string(y) + ", " + std::to_string(x) + ")";
        if (!std::isfinite(w))
          ThrowValue("aperture", "the filter array has " +
                                     std::string(std::isnan(w) ? "NaN" : "an infinite value") + at +
                                     ": expected finite weights >= 0");
        if (w < 0)
          ThrowValue("aperture", "the filter array has a negative weight, " +
                                     py::repr(py::float_(w)).cast<std::string>() + "," + at +
                                     ": expected weights >= 0");
      }
}

FocusPlaneSet& PlaneSet(View* v) {
  if (!std::holds_alternative<FocusPlaneSet>(v->focus)) v->focus = FocusPlaneSet{};
  return std::get<FocusPlaneSet>(v->focus);
}

}  // namespace

const std::vector<std::string>& ViewKeywords() {
  // The keyword column of the view's schema rows (view/schema.h), each once.
  static const std::vector<std::string> k = [] {
    std::vector<std::string> out;
    for (const SchemaField& f : SchemaFields(Schema::kView))
      if (!f.keyword.empty() &&
          std::find(out.begin(), out.end(), std::string(f.keyword)) == out.end())
        out.emplace_back(f.keyword);
    return out;
  }();
  return k;
}

// The keywords of the view before the rule flag -> keyword (schema.h), each a deprecated alias of
// its row's keyword now.
constexpr std::pair<const char*, const char*> kDeprecatedKeywords[] = {
    {"focus_depth_map", "focus_depthmap"},
    {"focus_disparity_map", "focus_disparitymap"},
    {"focus_map_camera", "depthmap_camera"},
    {"planes_by_disparity", "focus_planes_disparity"}};

py::dict WithoutDeprecatedKeywords(const py::dict& given) {
  py::dict kw;
  for (const auto& [key, value] : given) {
    std::string k = key.cast<std::string>();
    for (const auto& [old_name, name] : kDeprecatedKeywords)
      if (k == old_name) {
        if (given.contains(name)) throw py::type_error("View got both " + k + " and " + name);
        Warnings().attr("warn")(k + " is deprecated: use " + name,
                                py::module_::import("builtins").attr("DeprecationWarning"), 3);
        k = name;
      }
    kw[py::str(k)] = value;
  }
  return kw;
}

void ApplyViewKeywords(PyView* pv, const py::dict& given) {
  View& v = pv->view;
  const py::dict kw = WithoutDeprecatedKeywords(given);
  // The focus first (a plane set's options apply to it), then the rest, in any order.
  int focus_given = 0;
  for (const char* k : {"focus", "focus_depth", "focus_disparity", "focus_plane", "focus_points",
                        "focus_depthmap", "focus_disparitymap", "focus_planes"})
    if (kw.contains(k) && !kw[k].is_none()) ++focus_given;
  if (focus_given > 1)
    throw py::value_error(
        "focus: give at most one of focus_depth, focus_disparity, focus_plane, "
        "focus_points, focus_depthmap, focus_disparitymap, focus_planes");
  for (const auto& [key, value] : kw) {
    const std::string k = key.cast<std::string>();
    if (std::find(ViewKeywords().begin(), ViewKeywords().end(), k) == ViewKeywords().end())
      throw py::type_error("View got an unexpected keyword argument '" + k + "'");
  }
  auto get = [&](const char* k) -> py::object {
    if (!kw.contains(k)) return py::object();
    py::object o = kw[k];
    return o.is_none() ? py::object() : o;
  };

  // Focus.
  if (auto o = get("focus")) {
    if (!py::isinstance<py::str>(o) || o.cast<std::string>() != "default")
      ThrowValue("focus", "expected 'default' (use focus_depth=... and the like for the others)");
    v.focus = FocusDefault{};
  }
  if (auto o = get("focus_depth")) v.focus = FocusDepth{Number(o, "focus_depth")};
  if (auto o = get("focus_disparity")) v.focus = FocusDisparity{Number(o, "focus_disparity")};
  if (auto o = get("focus_plane")) {
    if (!py::isinstance<py::sequence>(o) || py::len(o) != 2)
      ThrowValue("focus_plane", "expected (point, normal)");
    const auto s = o.cast<py::sequence>();
    v.focus = FocusPlane{Vector3(s[0], "focus_plane"), Vector3(s[1], "focus_plane")};
  }
  if (auto o = get("focus_points")) {
    if (!py::isinstance<py::sequence>(o) || py::len(o) != 3)
      ThrowValue("focus_points", "expected three points");
    const auto s = o.cast<py::sequence>();
    FocusPoints p;
    for (int i = 0; i < 3; ++i) p.points[i] = Vector3(s[i], "focus_points");
    v.focus = p;
  }
  if (auto o = get("focus_depthmap")) v.focus = MapFocus(o, false, "focus_depthmap");
  if (auto o = get("focus_disparitymap")) v.focus = MapFocus(o, true, "focus_disparitymap");
  if (auto o = get("depthmap_camera")) {
    if (!std::holds_alternative<FocusMap>(v.focus))
      ThrowValue("depthmap_camera", "needs focus_depthmap or focus_disparitymap");
    std::get<FocusMap>(v.focus).camera = CameraRefFrom(o, "depthmap_camera");
  }
  if (auto o = get("focus_planes")) {
    FocusPlaneSet& s = PlaneSet(&v);
    if (IsInteger(o)) {
      s.range.reset();  // the suggested focus range
      s.count = IntField(o, kPlaneCountSpec, "focus_planes");
    } else {
      if (!py::isinstance<py::sequence>(o) || py::len(o) != 3)
        ThrowValue("focus_planes", "expected (near, far, count) or a count");
      const auto t = o.cast<py::sequence>();
      s.range = std::make_pair(Number(t[0], "focus_planes"), Number(t[1], "focus_planes"));
      s.count = IntField(t[2], kPlaneCountSpec, "focus_planes");
    }
  }
  bool set_option = get("focus_planes_disparity") || get("scores_camera");
  for (const SchemaField* f : MemberFields("focus"))
    set_option |= bool(get(std::string(f->keyword).c_str()));
  if (set_option && !std::holds_alternative<FocusPlaneSet>(v.focus))
    throw py::value_error(
        "focus_planes: focus_planes_disparity, squash_to, squash_function, cost, keep, tolerance, "
        "scores_camera and n_best describe a plane set; give focus_planes");
  if (std::holds_alternative<FocusPlaneSet>(v.focus)) {
    FocusPlaneSet& s = std::get<FocusPlaneSet>(v.focus);
    if (auto o = get("focus_planes_disparity")) s.by_disparity = o.cast<bool>();
    if (auto o = get("scores_camera")) s.scores_camera = CameraRefFrom(o, "scores_camera");
  }

  // Aperture.
  if (auto o = get("aperture")) {
    pv->aperture_given = true;
    if (py::isinstance<py::str>(o) || py::hasattr(o, "__fspath__")) {
      SetViewApertureFilter(&v.aperture, py::str(o).cast<std::string>());
    } else {
      v.aperture.shape = ApertureShape::kImage;
      v.aperture.image.clear();
      auto filter = std::make_shared<const Image>(FloatImageFromArray(o, "aperture"));
      CheckFilterWeights(*filter);
      v.aperture.filter = std::move(filter);
    }
  }
  // The scalar members (view/schema.h): each set through its row, as a view file sets it. A
  // keyword that several rows share (focus_planes, aperture) is the structure's, above.
  for (const SchemaField& f : SchemaFields(Schema::kView)) {
    if (!f.member || !OwnsKeyword(f)) continue;
    const py::object o = get(std::string(f.keyword).c_str());
    if (!o) continue;
    f.member.set(v, JsonOfScalar(o, f));
    // The numbers of the aperture describe its filter: the data set's own aperture is not used.
    if (f.path.starts_with("aperture.") && f.kind == FieldKind::kNumber) pv->aperture_given = true;
  }

  // Camera: a given camera or a data camera's, then the edits.
  ViewCamera& c = v.camera;
  if (auto o = get("camera")) {
    // (P, width, height)
    if (!py::isinstance<py::sequence>(o) || py::len(o) != 3)
      ThrowValue("camera", "expected (P, width, height) with P the 3x4 pixel_from_world");
    const auto t = o.cast<py::sequence>();
    auto p = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(t[0]);
    if (!p || p.ndim() != 2 || p.shape(0) != 3 || p.shape(1) != 4)
      ThrowValue("camera", "expected P as a 3x4 array");
    Mat34 P;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 4; ++k) P(r, k) = p.at(r, k);
    const int w = Int(t[1], "camera"), h = Int(t[2], "camera");
    if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide)
      ThrowValue("camera", "expected a width and height in 1.." + std::to_string(kMaxImageSide));
    try {
      c.given = DesiredCamera(Projection(P), w, h);
    } catch (const std::invalid_argument& e) {
      ThrowValue("camera", e.what());
    }
    c.of.reset();
  }
  if (auto o = get("camera_of")) {
    c.of = CameraRefFrom(o, "camera_of");
    c.given.reset();
  }
  if (auto o = get("size")) {
    if (!py::isinstance<py::sequence>(o) || py::len(o) != 2)
      ThrowValue("size", "expected (width, height)");
    const auto t = o.cast<py::sequence>();
    c.edit.size = std::make_pair(Int(t[0], "size"), Int(t[1], "size"));
  }
  if (auto o = get("principal_point")) c.edit.principal_point = Vector2(o, "principal_point");
  if (auto o = get("position")) c.edit.position_stz = Vector3(o, "position");
  if (auto o = get("rotate")) c.edit.rotate_deg = Vector3(o, "rotate");
  if (auto o = get("look_at")) c.edit.look_at = Vector3(o, "look_at");

  if (auto o = get("exclude")) {
    v.exclude.clear();
    if (py::isinstance<py::str>(o) || IsInteger(o)) {
      v.exclude.push_back(CameraRefFrom(o, "exclude"));
    } else {
      for (const auto& e : o.cast<py::iterable>()) v.exclude.push_back(CameraRefFrom(e, "exclude"));
    }
  }
  ValidateView(v);  // ParameterError -> ValueError naming the keyword
}

py::dict ViewDict(const View& v) {
  const std::string text = ViewToJson(v, fs::path()).dump();
  return py::module_::import("json").attr("loads")(text);
}

const Renderer& RendererFor(ViewRenderer r) {
  thread_local std::unique_ptr<Renderer> renderers[4];
  auto& slot = renderers[static_cast<int>(r)];
  // From the registry (render/registry.h): ParameterError("renderer") -> ValueError naming the
  // keyword when this build or machine has no such renderer.
  if (!slot) slot = MakeRendererNamed(ToString(r));
  return *slot;
}

View ViewForLightField(const PyView& pv, const LightField& lf) {
  return pv.aperture_given ? pv.view : WithDataSetAperture(pv.view, lf);
}

ResolvedView ResolveViewForPython(const LightField& lf, const View& view) {
  try {
    return ResolveView(lf, view);
  } catch (const ParameterError& e) {
    // Both map keywords fill focus.file (view/schema.h): name the one given.
    const auto* m = std::get_if<FocusMap>(&view.focus);
    if (e.parameter() == "focus.file" && m && m->disparity)
      throw py::value_error("focus_disparitymap: " + e.message());
    throw;
  }
}

RenderOutput RenderView(const LightField& lf, const View& view, ResolvedView* resolved) {
  // A plane set chooses its plane per ray: not drawn by GL (the coherent renderer draws it), as
  // every front end does.
  View v = view;
  v.renderer = ViewSession::RendererFor(v);
  ResolvedView r = ResolveViewForPython(lf, v);
  RenderOutput out;
  try {
    RendererFor(v.renderer).RenderInto(lf, r.camera, r.settings, &out);
  } catch (const GlError& e) {
    throw std::invalid_argument(std::string("renderer: ") + e.what());
  }
  if (resolved) *resolved = std::move(r);
  return out;
}

PyView ViewFromKeywords(const PyLightField& l, const py::object& view, const py::dict& kw) {
  PyView pv;
  if (!view.is_none()) {
    if (py::isinstance<py::str>(view) || py::hasattr(view, "__fspath__")) {
      pv.view = ReadViewFile(py::str(view).cast<std::string>());
      pv.aperture_given = true;
    } else if (py::isinstance<PyView>(view)) {
      pv = view.cast<PyView>();
    } else {
      throw py::type_error("view: expected a drlf.View, a view file's path or None, got " +
                           py::repr(view.get_type()).cast<std::string>());
    }
  }
  if (py::len(kw) > 0) ApplyViewKeywords(&pv, kw);
  // A view judged with rescaled data cameras (Section 9.2) renders right only on a light field
  // rescaled the same way; the view functions take the light field as it is.
  if (const double s = pv.view.data_cameras.focal_scale; s != 1.0 && s != l.data_focal_scale)
    throw std::invalid_argument(fmt::format(
        "view: data_cameras.focal_scale is {:g} but this light field's data cameras are scaled "
        "by {:g}: use lf.with_data_focal_scale({:g}) of the light field as opened",
        s, l.data_focal_scale, s));
  return pv;
}

namespace {

// A view's arrays (an aperture filter, a focus map given as an array) apart from the rest, which
// a view file holds: for pickling and comparing views.
constexpr const char* kInMemory = "<in memory>";
struct ViewArrays {
  std::shared_ptr<const Image> filter, map;
};

View WithoutArrays(View v, ViewArrays* arrays) {
  if (v.aperture.filter) {
    arrays->filter = std::move(v.aperture.filter);
    v.aperture.filter.reset();
    v.aperture.image = kInMemory;
  }
  if (auto* m = std::get_if<FocusMap>(&v.focus); m && m->image) {
    arrays->map = std::move(m->image);
    m->image.reset();
    m->file = kInMemory;
  }
  return v;
}

View WithArrays(View v, const ViewArrays& arrays) {
  if (arrays.filter) {
    v.aperture.image.clear();
    v.aperture.filter = arrays.filter;
  }
  if (auto* m = std::get_if<FocusMap>(&v.focus); m && arrays.map) {
    m->file.clear();
    m->image = arrays.map;
  }
  return v;
}

bool SamePixels(const std::shared_ptr<const Image>& a, const std::shared_ptr<const Image>& b) {
  if (!a || !b) return a == b;
  return a->width() == b->width() && a->height() == b->height() && a->channels() == b->channels() &&
         a->format() == b->format() && std::memcmp(a->raw(), b->raw(), a->size_bytes()) == 0;
}

bool ViewsEqual(const PyView& a, const PyView& b) {
  ViewArrays x, y;
  return a.aperture_given == b.aperture_given &&
         WithoutArrays(a.view, &x) == WithoutArrays(b.view, &y) && SamePixels(x.filter, y.filter) &&
         SamePixels(x.map, y.map);
}

View ViewFromText(const std::string& text) {
  return ViewFromJson(JsonReader("view"), Json::parse(text), fs::path());
}

py::tuple PickleView(const PyView& pv) {
  ViewArrays arrays;
  const View v = WithoutArrays(pv.view, &arrays);
  auto array = [](const std::shared_ptr<const Image>& im) -> py::object {
    if (!im) return py::none();
    return TakeImage(Image(*im), false);
  };
  return py::make_tuple(ViewToJson(v, fs::path()).dump(), pv.aperture_given, array(arrays.filter),
                        array(arrays.map));
}

PyView UnpickleView(const py::tuple& t) {
  PyView pv;
  ViewArrays arrays;
  if (t.size() == 4) {
    if (!t[2].is_none())
      arrays.filter = std::make_shared<const Image>(FloatImageFromArray(t[2], "aperture"));
    if (!t[3].is_none())
      arrays.map = std::make_shared<const Image>(FloatImageFromArray(t[3], "focus", 1));
  }
  pv.view = WithArrays(ViewFromText(t[0].cast<std::string>()), arrays);
  pv.aperture_given = t[1].cast<bool>();
  return pv;
}

}  // namespace

py::list SchemaRows(const std::string& name) {
  const Schema schema = kSchemaNames.Parse(name, "name");
  static const char* kKinds[] = {"number", "integer", "enum", "flag",
                                 "vector", "camera",  "path", "alternative"};
  py::list rows;
  for (const SchemaField& f : SchemaFields(schema)) {
    py::dict d;
    d["path"] = std::string(f.path);
    d["flag"] = std::string(f.flag);
    d["keyword"] = std::string(f.keyword);
    d["kind"] = kKinds[static_cast<int>(f.kind)];
    d["default"] = f.default_text;
    d["help"] = std::string(f.help);
    if (f.spec) {
      const NumberRange& r = f.spec->range;
      d["range"] = py::make_tuple(r.lo, r.hi, r.lo_open, r.hi_open, r.infinity, r.nonzero);
      d["unit"] = std::string(f.spec->unit);
      d["expected"] = f.spec->Expected();
    }
    if (f.kind == FieldKind::kEnum) {
      d["names"] = f.names;
      d["choices"] = f.choices;
    }
    if (f.has_widget()) d["widget"] = py::make_tuple(f.widget_lo, f.widget_hi, f.widget_log);
    rows.append(d);
  }
  return rows;
}

namespace {
void BindRendering(py::module_& m);
}  // namespace

void BindView(py::module_& m) {
  m.def("schema", &SchemaRows, py::arg("name") = "view",
        R"(The schema of a view ('view'), of lf.depth's options ('depth'), of lf.autofocus' and
lf.click_to_focus' ('autofocus'), of the lens arrays and sheet placement of lf.integral and
lf.lenticular ('integral') or of `drlf export-web` ('export'): one dict per field with
its view.json path, `drlf` flag, Python keyword, kind, default, help, and where they apply its
range (lo, hi, lo_open, hi_open, inf_ok, nonzero), unit, accepted names and a widget's range. Every
front end reads the same table (docs/view.md).)");
  py::class_<PyView>(m, "View", R"(A view: everything one render needs (docs/view.md), as
`drlf render` takes it and view.json stores it: the desired camera, the focal surface, the
synthetic aperture, the cameras left out and the renderer.

Keywords (every one optional; the names of `drlf render`'s flags):
  camera=(P, width, height)  an explicit 3x4 pixel_from_world; camera_of=(row, col) | 'R,C' | i
  size=(w, h), fov (degrees), focal_length (px), principal_point=(x, y),
  position=(s, t, z) (camera spacings), rotate=(yaw, pitch, roll) (degrees), look_at=(x, y, z)
  focus_depth (world units, 'inf'), focus_disparity (px per camera spacing, HCI sign),
  focus_plane=(point, normal), focus_points=(p0, p1, p2),
  focus_depthmap / focus_disparitymap (a PFM/EXR file or a float (H, W) array),
  depthmap_camera (the data camera that sees the map; else the desired camera),
  focus_planes=(near, far, count) or count (Section 4.3 plane set) with focus_planes_disparity,
  squash_to, squash_function ('max', 'mean', 'sum'), cost ('trimmed', 'variance', 'mad',
  'robust'), keep, tolerance, scores_camera, n_best, shrink_aperture
  aperture ('box', 'tent', 'gaussian', 'disc', an image file or a 2-D array: the filter),
  aperture_size (support width in camera spacings), aperture_aspect (an elliptical aperture's
  height / width, in [0.01, 1]) and aperture_angle (its width's angle from s towards t, degrees),
  vignetting ('renormalize' or 'raw')
  exclude (cameras left out), renderer ('coherent', 'raytrace', 'gl', 'gl-accum')
  virtual_cameras ('off', 'auto' or 2..8 per spacing), occlusion ('auto', 'on', 'off'),
  camera_depth ('auto', 'given', 'focus'), max_copy_px, occlusion_tolerance (docs/sampling.md)
Every keyword is its flag without the dashes, '-' read '_' (--focus-depthmap: focus_depthmap).
focus_depth_map, focus_disparity_map, focus_map_camera and planes_by_disparity, the names before
that rule, still work and warn (DeprecationWarning).
Bad values raise ValueError naming the keyword; unknown keywords TypeError.)")
      .def(py::init([](const py::kwargs& kw) {
             PyView pv;
             ApplyViewKeywords(&pv, kw);
             return pv;
           }),
           "A view from keywords (see the class help); View() is `drlf render`'s default.")
      .def_static(
          "load",
          [](const fs::path& path) {
            PyView pv;
            pv.view = ReadViewFile(path);
            pv.aperture_given = true;
            return pv;
          },
          py::arg("path"), R"(Reads a view file (view.json). OSError naming the file and the JSON
path of a bad value.)")
      .def(
          "save",
          [](const PyView& pv, const fs::path& path, bool overwrite) {
            WriteViewFile(path, pv.view, overwrite);
          },
          py::arg("path"), py::arg("overwrite") = false, R"(Writes the view as a view file,
atomically. FileExistsError when it exists and not overwrite; ValueError for what a file cannot
hold (a depth map or aperture given as an array).)")
      .def(
          "replace",
          [](const PyView& pv, const py::kwargs& kw) {
            PyView out = pv;
            ApplyViewKeywords(&out, kw);
            return out;
          },
          R"(A copy with the given keywords replacing those fields (as flags override a --view
file's): view.replace(aperture_size=3).)")
      .def(
          "to_dict", [](const PyView& pv) { return ViewDict(pv.view); },
          "The view as view.json holds it (a dict). Arrays given as maps or apertures cannot be "
          "written: ValueError.")
      .def_property_readonly(
          "aperture_size", [](const PyView& pv) { return pv.view.aperture.size; },
          "The aperture's support width in camera spacings.")
      .def_property_readonly(
          "aperture",
          [](const PyView& pv) -> py::object {
            if (pv.view.aperture.shape != ApertureShape::kImage)
              return py::str(ToString(pv.view.aperture.shape));
            if (pv.view.aperture.filter) return py::str("image");
            return py::str(pv.view.aperture.image.string());
          },
          "The aperture's shape ('box', 'tent', 'gaussian', 'disc') or its image file.")
      .def_property_readonly(
          "renderer", [](const PyView& pv) { return ToString(pv.view.renderer); },
          "'coherent', 'raytrace', 'gl' or 'gl-accum'.")
      .def_property_readonly(
          "focus", [](const PyView& pv) -> py::object { return ViewDict(pv.view)["focus"]; },
          "The focus as view.json holds it, e.g. {'type': 'depth', 'depth': 40.0}.")
      .def("__repr__",
           [](const PyView& pv) {
             try {
               return "drlf.View(" + ViewToJson(pv.view, fs::path()).dump() + ")";
             } catch (const std::exception&) {
               return std::string("drlf.View(<with in-memory arrays>)");
             }
           })
      .def_static(
          "from_dict",
          [](const py::dict& d) {
            const std::string text =
                py::module_::import("json").attr("dumps")(d).cast<std::string>();
            PyView pv;
            try {
              pv.view = ViewFromText(text);
            } catch (const InputError& e) {
              throw py::value_error(e.what());
            }
            pv.aperture_given = true;
            return pv;
          },
          py::arg("d"), R"(The view a dict holds as view.json holds it (to_dict's inverse, as
View.load reads a file): View.from_dict(v.to_dict()) == v for a view with an aperture. ValueError
"view: <json path>: ..." for a bad field.)")
      .def(
          "__eq__",
          [](const PyView& a, const py::object& b) -> py::object {
            if (!py::isinstance<PyView>(b))
              return py::reinterpret_borrow<py::object>(Py_NotImplemented);
            return py::bool_(ViewsEqual(a, b.cast<const PyView&>()));
          },
          py::arg("other"), R"(Whether two views render the same: every field equal, arrays by
their values, and both or neither giving an aperture (a view without one takes the data set's).)")
      .def(py::pickle(&PickleView, &UnpickleView));
  BindRendering(m);
}

namespace {

// LightField.render and the renders of many views (every one through a ViewSession).
void BindRendering(py::module_& m) {
  py::class_<PyLightField, std::shared_ptr<PyLightField>> lf_class(
      m.attr("LightField").cast<py::class_<PyLightField, std::shared_ptr<PyLightField>>>());
  lf_class.def(
      "render",
      [](const PyLightField& l, const py::object& view, bool weights, const py::kwargs& kw) {
        const PyView pv = ViewFromKeywords(l, view, kw);
        const View v = ViewForLightField(pv, *l.lf);
        // Ctrl-C stops it between tiles (KeyboardInterrupt).
        RenderOutput out = RunInterruptible([&] { return RenderView(*l.lf, v, nullptr); });
        py::array color = TakeImage(std::move(out.color), false);
        if (!weights) return py::object(color);
        return py::object(py::make_tuple(color, TakeImage(std::move(out.weight))));
      },
      py::arg("view") = py::none(), py::kw_only(), py::arg("weights") = false,
      R"(Renders a view (thesis Ch. 4): float32 linear RGB of shape (H, W, 3).

view: a drlf.View, a view file's path, or None (drlf render's defaults); keywords (those of
drlf.View) replace its fields, so lf.render(focus_depth=40, aperture='disc', aperture_size=8)
and lf.render(View.load('v.json')) both work. As on the command line, the data set's default
aperture applies when neither a view nor an aperture keyword gives one, and a plane set
(focus_planes) named for a GL renderer is drawn by the coherent one.
weights=True returns (rgb, weight): the fraction of the aperture that found samples, (H, W).
The GIL is released while rendering; Ctrl-C stops a render between tiles (KeyboardInterrupt).)");
  lf_class.def(
      "resolve_view",
      [](const PyLightField& l, const py::object& view, const py::kwargs& kw) {
        const PyView pv = ViewFromKeywords(l, view, kw);
        PyView out;
        ResolvedView r;
        {
          py::gil_scoped_release release;
          r = ResolveViewForPython(*l.lf, ViewForLightField(pv, *l.lf));
        }
        out.view = ViewToSave(*l.lf, ViewForLightField(pv, *l.lf), r.camera);
        out.view.data_cameras.focal_scale = l.data_focal_scale;
        out.aperture_given = true;
        return out;
      },
      py::arg("view") = py::none(), R"(The view made explicit for this light field, as `drlf
render --save-view` writes it: the desired camera as its exact projection and a default focus as
the disparity chosen, so saving it and rendering the file gives the same frame anywhere.)");
  lf_class.def(
      "desired_camera",
      [](const PyLightField& l, const py::object& view, const py::kwargs& kw) {
        const PyView pv = ViewFromKeywords(l, view, kw);
        const DesiredCamera c = ResolveViewCamera(*l.lf, pv.view.camera);
        return py::make_tuple(Mat34(c.projection().pixel_from_world()), c.width(), c.height());
      },
      py::arg("view") = py::none(),
      "The view's desired camera for this light field: (P, width, height), P the 3x4 "
      "pixel_from_world.");

  m.def(
      "_time_render_cpp",
      [](const PyLightField& l, const PyView& pv, int repeats) {
        // The C++ baseline of the benchmark (python/bench): the same library calls as
        // LightField.render, timed inside C++ with no Python in the loop.
        const View v = ViewForLightField(pv, *l.lf);
        py::gil_scoped_release release;
        std::vector<double> times;
        for (int i = 0; i < repeats; ++i) {
          const auto t0 = std::chrono::steady_clock::now();
          const RenderOutput out = RenderView(*l.lf, v, nullptr);
          times.push_back(
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          if (out.color.empty()) throw std::runtime_error("empty render");
        }
        return times;
      },
      py::arg("lf"), py::arg("view"), py::arg("repeats"),
      "Seconds per render of the same view, timed in C++ (the benchmark's baseline).");
}

}  // namespace

}  // namespace drlf::python
