// drlf.View (view/view.h, view_file.h; docs/view.md) and LightField.render.

#include <pybind11/eigen.h>

#include <chrono>
#include <cmath>
#include <mutex>

#include "common.h"
#include "drlf/lightfield/json_reader.h"
#include "drlf/render/gl/gl_renderer.h"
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
  if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v))
    ThrowValue(what, "expected an integer, got " + py::repr(v).cast<std::string>());
  return v.cast<int>();
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::optional<ApertureShape> ShapeNamed(const std::string& name) {
  const std::string l = Lower(name);
  if (l == "box") return ApertureShape::kBox;
  if (l == "tent") return ApertureShape::kTent;
  if (l == "gaussian") return ApertureShape::kGaussian;
  if (l == "disc") return ApertureShape::kDisc;
  return std::nullopt;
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

FocusPlaneSet& PlaneSet(View* v) {
  if (!std::holds_alternative<FocusPlaneSet>(v->focus)) v->focus = FocusPlaneSet{};
  return std::get<FocusPlaneSet>(v->focus);
}

}  // namespace

const std::vector<std::string>& ViewKeywords() {
  static const std::vector<std::string> k = {"camera",
                                             "camera_of",
                                             "size",
                                             "fov",
                                             "focal_length",
                                             "principal_point",
                                             "position",
                                             "rotate",
                                             "look_at",
                                             "focus",
                                             "focus_depth",
                                             "focus_disparity",
                                             "focus_plane",
                                             "focus_points",
                                             "focus_depth_map",
                                             "focus_disparity_map",
                                             "focus_map_camera",
                                             "focus_planes",
                                             "planes_by_disparity",
                                             "squash_to",
                                             "squash_function",
                                             "cost",
                                             "keep",
                                             "tolerance",
                                             "scores_camera",
                                             "n_best",
                                             "shrink_aperture",
                                             "aperture",
                                             "aperture_size",
                                             "vignetting",
                                             "exclude",
                                             "renderer"};
  return k;
}

void ApplyViewKeywords(PyView* pv, const py::dict& kw) {
  View& v = pv->view;
  // The focus first (a plane set's options apply to it), then the rest, in any order.
  int focus_given = 0;
  for (const char* k : {"focus", "focus_depth", "focus_disparity", "focus_plane", "focus_points",
                        "focus_depth_map", "focus_disparity_map", "focus_planes"})
    if (kw.contains(k) && !kw[k].is_none()) ++focus_given;
  if (focus_given > 1)
    throw py::value_error(
        "focus: give at most one of focus_depth, focus_disparity, focus_plane, "
        "focus_points, focus_depth_map, focus_disparity_map, focus_planes");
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
  if (auto o = get("focus_depth_map")) v.focus = MapFocus(o, false, "focus_depth_map");
  if (auto o = get("focus_disparity_map")) v.focus = MapFocus(o, true, "focus_disparity_map");
  if (auto o = get("focus_map_camera")) {
    if (!std::holds_alternative<FocusMap>(v.focus))
      ThrowValue("focus_map_camera", "needs focus_depth_map or focus_disparity_map");
    std::get<FocusMap>(v.focus).camera = CameraRefFrom(o, "focus_map_camera");
  }
  if (auto o = get("focus_planes")) {
    FocusPlaneSet& s = PlaneSet(&v);
    if (py::isinstance<py::int_>(o)) {
      s.range.reset();  // the suggested focus range
      s.count = Int(o, "focus_planes");
    } else {
      if (!py::isinstance<py::sequence>(o) || py::len(o) != 3)
        ThrowValue("focus_planes", "expected (near, far, count) or a count");
      const auto t = o.cast<py::sequence>();
      s.range = std::make_pair(Number(t[0], "focus_planes"), Number(t[1], "focus_planes"));
      s.count = Int(t[2], "focus_planes");
    }
  }
  const bool set_option = get("planes_by_disparity") || get("squash_to") ||
                          get("squash_function") || get("cost") || get("keep") ||
                          get("tolerance") || get("scores_camera") || get("n_best");
  if (set_option && !std::holds_alternative<FocusPlaneSet>(v.focus))
    throw py::value_error(
        "focus_planes: planes_by_disparity, squash_to, squash_function, cost, keep, tolerance, "
        "scores_camera and n_best describe a plane set; give focus_planes");
  if (std::holds_alternative<FocusPlaneSet>(v.focus)) {
    FocusPlaneSet& s = std::get<FocusPlaneSet>(v.focus);
    if (auto o = get("planes_by_disparity")) s.by_disparity = o.cast<bool>();
    if (auto o = get("squash_to")) s.squash_to = Int(o, "squash_to");
    if (auto o = get("squash_function")) {
      const std::string n = Lower(o.cast<std::string>());
      if (n != "max" && n != "mean" && n != "sum")
        ThrowValue("squash_function", "expected max, mean or sum, got '" + n + "'");
      s.lambda = SquashLambdaFromString(n);
    }
    if (auto o = get("cost")) {
      const std::string n = Lower(o.cast<std::string>());
      if (n != "variance" && n != "trimmed" && n != "mad" && n != "robust")
        ThrowValue("cost", "expected variance, trimmed, mad or robust, got '" + n + "'");
      s.cost = ColorCostFromString(n);
    }
    if (auto o = get("keep")) s.keep = Number(o, "keep");
    if (auto o = get("tolerance")) s.tolerance = Number(o, "tolerance");
    if (auto o = get("scores_camera")) s.scores_camera = CameraRefFrom(o, "scores_camera");
    if (auto o = get("n_best")) s.n_best = Int(o, "n_best");
  }
  if (auto o = get("shrink_aperture")) v.aperture.shrink_at_edge = o.cast<bool>();

  // Aperture.
  if (auto o = get("aperture")) {
    pv->aperture_given = true;
    if (py::isinstance<py::str>(o) && ShapeNamed(o.cast<std::string>())) {
      v.aperture.shape = *ShapeNamed(o.cast<std::string>());
      v.aperture.image.clear();
      v.aperture.filter.reset();
    } else if (py::isinstance<py::str>(o) || py::hasattr(o, "__fspath__")) {
      v.aperture.shape = ApertureShape::kImage;
      v.aperture.image = py::str(o).cast<std::string>();
      v.aperture.filter.reset();
    } else {
      v.aperture.shape = ApertureShape::kImage;
      v.aperture.image.clear();
      v.aperture.filter = std::make_shared<const Image>(FloatImageFromArray(o, "aperture"));
    }
  }
  if (auto o = get("aperture_size")) {
    pv->aperture_given = true;
    v.aperture.size = Number(o, "aperture_size");
  }
  if (auto o = get("vignetting")) {
    const std::string n = Lower(o.cast<std::string>());
    if (n != "raw" && n != "renormalize")
      ThrowValue("vignetting", "expected raw or renormalize, got '" + n + "'");
    v.aperture.vignetting = n == "raw" ? Vignetting::kRaw : Vignetting::kRenormalize;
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
  if (auto o = get("fov")) c.edit.fov_deg = Number(o, "fov");
  if (auto o = get("focal_length")) c.edit.focal_px = Number(o, "focal_length");
  if (auto o = get("principal_point")) c.edit.principal_point = Vector2(o, "principal_point");
  if (auto o = get("position")) c.edit.position_stz = Vector3(o, "position");
  if (auto o = get("rotate")) c.edit.rotate_deg = Vector3(o, "rotate");
  if (auto o = get("look_at")) c.edit.look_at = Vector3(o, "look_at");

  if (auto o = get("exclude")) {
    v.exclude.clear();
    if (py::isinstance<py::str>(o) || py::isinstance<py::int_>(o)) {
      v.exclude.push_back(CameraRefFrom(o, "exclude"));
    } else {
      for (const auto& e : o.cast<py::iterable>()) v.exclude.push_back(CameraRefFrom(e, "exclude"));
    }
  }
  if (auto o = get("renderer")) {
    const std::string n = o.cast<std::string>();
    const auto r = ViewRendererFromString(n);
    if (!r) ThrowValue("renderer", "expected coherent, raytrace, gl or gl-accum, got '" + n + "'");
    v.renderer = *r;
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
  if (!slot) {
    if (r == ViewRenderer::kGl || r == ViewRenderer::kGlAccumulate) {
      try {
        slot =
            MakeGlRenderer(r == ViewRenderer::kGl ? GlMethod::kSinglePass : GlMethod::kAccumulate);
      } catch (const GlError& e) {
        throw std::invalid_argument(std::string("renderer: no OpenGL here (") + e.what() +
                                    "); use renderer='coherent' or 'raytrace'");
      }
    } else {
      slot = MakeRenderer(KindOf(r));
    }
  }
  return *slot;
}

View ViewForLightField(const PyView& pv, const LightField& lf) {
  return pv.aperture_given ? pv.view : WithDataSetAperture(pv.view, lf);
}

RenderOutput RenderView(const LightField& lf, const View& view, ResolvedView* resolved) {
  // A plane set chooses its plane per ray: ray traced, as the command line does.
  View v = view;
  if (std::holds_alternative<FocusPlaneSet>(v.focus) && v.renderer != ViewRenderer::kRayTrace)
    v.renderer = ViewRenderer::kRayTrace;
  ResolvedView r = ResolveView(lf, v);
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
    } else {
      pv = view.cast<PyView>();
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

void BindView(py::module_& m) {
  py::class_<PyView>(m, "View", R"(A view: everything one render needs (docs/view.md), as
`drlf render` takes it and view.json stores it: the desired camera, the focal surface, the
synthetic aperture, the cameras left out and the renderer.

Keywords (every one optional; the names of `drlf render`'s flags):
  camera=(P, width, height)  an explicit 3x4 pixel_from_world; camera_of=(row, col) | 'R,C' | i
  size=(w, h), fov (degrees), focal_length (px), principal_point=(x, y),
  position=(s, t, z) (camera spacings), rotate=(yaw, pitch, roll) (degrees), look_at=(x, y, z)
  focus_depth (world units, 'inf'), focus_disparity (px per camera spacing, HCI sign),
  focus_plane=(point, normal), focus_points=(p0, p1, p2),
  focus_depth_map / focus_disparity_map (a PFM/EXR file or a float (H, W) array),
  focus_map_camera (the data camera that sees the map; else the desired camera),
  focus_planes=(near, far, count) or count (Section 4.3 plane set) with planes_by_disparity,
  squash_to, squash_function ('max', 'mean', 'sum'), cost ('trimmed', 'variance', 'mad',
  'robust'), keep, tolerance, scores_camera, n_best, shrink_aperture
  aperture ('box', 'tent', 'gaussian', 'disc', an image file or a 2-D array: the filter),
  aperture_size (support width in camera spacings), vignetting ('renormalize' or 'raw')
  exclude (cameras left out), renderer ('coherent', 'raytrace', 'gl', 'gl-accum')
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
      .def(py::pickle(
          [](const PyView& pv) {
            return py::make_tuple(ViewToJson(pv.view, fs::path()).dump(), pv.aperture_given);
          },
          [](const py::tuple& t) {
            PyView pv;
            const std::string text = t[0].cast<std::string>();
            const JsonReader reader("view");
            pv.view = ViewFromJson(reader, Json::parse(text), fs::path());
            pv.aperture_given = t[1].cast<bool>();
            return pv;
          }));

  py::class_<PyLightField, std::shared_ptr<PyLightField>> lf_class(
      m.attr("LightField").cast<py::class_<PyLightField, std::shared_ptr<PyLightField>>>());
  lf_class.def(
      "render",
      [](const PyLightField& l, const py::object& view, bool weights, const py::kwargs& kw) {
        const PyView pv = ViewFromKeywords(l, view, kw);
        const View v = ViewForLightField(pv, *l.lf);
        RenderOutput out;
        {
          py::gil_scoped_release release;
          out = RenderView(*l.lf, v, nullptr);
        }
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
(focus_planes) is ray traced.
weights=True returns (rgb, weight): the fraction of the aperture that found samples, (H, W).
The GIL is released while rendering.)");
  lf_class.def(
      "resolve_view",
      [](const PyLightField& l, const py::object& view, const py::kwargs& kw) {
        const PyView pv = ViewFromKeywords(l, view, kw);
        PyView out;
        ResolvedView r;
        {
          py::gil_scoped_release release;
          r = ResolveView(*l.lf, ViewForLightField(pv, *l.lf));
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

}  // namespace drlf::python
