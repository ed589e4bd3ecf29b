// Capture preprocessing and rectification (capture/, thesis Ch. 9) and radiance images (Section
// 4.3, Fig. 4-12): each a function of arrays.

#include <cmath>

#include "common.h"
#include "drlf/analysis/radiance.h"
#include "drlf/capture/demosaic.h"
#include "drlf/capture/raw.h"
#include "drlf/capture/rectify.h"
#include "view_binding.h"

namespace drlf::python {

namespace {

BayerPattern PatternFrom(const std::string& name) {
  const auto p = ParseBayerPattern(name);
  if (!p) ThrowValue("pattern", "expected rggb, bggr, grbg or gbrg, got '" + name + "'");
  return *p;
}

// A one-channel float image from a (H, W) array (a raw frame, a dark, a flat).
Image Plane(const py::handle& array, const std::string& what) {
  return FloatImageFromArray(array, what, 1);
}

void RequireSameSize(const Image& a, const Image& b, const std::string& what) {
  if (a.width() != b.width() || a.height() != b.height())
    ThrowValue(what, "is " + std::to_string(b.width()) + "x" + std::to_string(b.height()) +
                         ", the raw frame " + std::to_string(a.width()) + "x" +
                         std::to_string(a.height()));
}

}  // namespace

void BindCapture(py::module_& m) {
  m.def(
      "mosaic",
      [](const py::array& rgb, const std::string& pattern) {
        const Image im = FloatImageFromArray(rgb, "rgb", 3);
        return TakeImage(MosaicFromRgb(im, PatternFrom(pattern)));
      },
      py::arg("rgb"), py::arg("pattern") = "rggb",
      R"(The Bayer mosaic a sensor with colour filter `pattern` records of a linear RGB image
(H, W, 3): float32 (H, W), each pixel its filter's colour.)");
  m.def(
      "demosaic",
      [](const py::array& mosaic, const std::string& pattern, const std::string& method) {
        const auto md = ParseDemosaicMethod(method);
        if (!md) ThrowValue("method", "unknown demosaicing method '" + method + "'");
        if (IsLibRawMethod(*md))
          ThrowValue("method",
                     "'" + method + "' develops camera raw files only (drlf capture-correct)");
        const Image im = Plane(mosaic, "mosaic");
        const BayerPattern p = PatternFrom(pattern);
        Image out;
        {
          py::gil_scoped_release release;
          out = Demosaic(im, p, *md);
        }
        return TakeImage(std::move(out), false);
      },
      py::arg("mosaic"), py::arg("pattern") = "rggb", py::arg("method") = "directional",
      R"(Bayer demosaicing (thesis 9.1) of a linear float mosaic (H, W): float32 linear RGB
(H, W, 3). method: 'directional' (drlf's edge-directed default), 'malvar', 'bilinear',
'edge-aware' or '2x2' (the thesis' filter), as `drlf capture-correct --demosaic`.)");
  m.def(
      "correct_frame",
      [](const py::array& raw, const py::object& dark, const py::object& flat,
         std::optional<double> flat_target) {
        const Image r = Plane(raw, "raw");
        Image d(r.width(), r.height(), 1);
        if (!dark.is_none()) {
          d = Plane(dark, "dark");
          RequireSameSize(r, d, "dark");
        }
        Image out = SubtractDark(r, d);
        if (!flat.is_none()) {
          Image f = Plane(flat, "flat");
          RequireSameSize(r, f, "flat");
          f = SubtractDark(f, d);
          const double target = flat_target ? *flat_target : MedianValue(f);
          if (!(target > 0) || !std::isfinite(target))
            ThrowValue("flat_target", "expected a positive level");
          out = ApplyFlatField(out, FlatFieldGain(f, target));
        } else if (flat_target) {
          ThrowValue("flat_target", "needs a flat");
        }
        return TakeImage(std::move(out));
      },
      py::arg("raw"), py::kw_only(), py::arg("dark") = py::none(), py::arg("flat") = py::none(),
      py::arg("flat_target") = py::none(),
      R"(Raw-frame correction (thesis 9.1), as `drlf capture-correct` before demosaicing: the
master dark (H, W) subtracted, then the flat field's gain applied, where gain = flat_target /
(flat - dark) per pixel (flat_target: the dark-subtracted flat's median by default). float32
(H, W). Average several darks with numpy first (the master dark).)");

  LightFieldClass lf_class = LightFieldClassOf(m);
  lf_class.def(
      "rectify",
      [](const PyLightField& l, std::optional<double> focal_px, bool per_view) {
        const LightField& lf = *l.lf;
        if (!lf.grid()) ThrowValue("lf", "rectification needs a grid light field");
        if (focal_px && !(*focal_px > 0 && std::isfinite(*focal_px)))
          ThrowValue("focal_px", "expected a positive focal length in pixels");
        auto out = std::make_shared<PyLightField>();
        py::dict info;
        Rectification r;
        {
          py::gil_scoped_release release;
          std::vector<Image> views;
          for (const DataCamera& c : lf.cameras())
            views.push_back(c.image);  // a copy: the rectified light field owns its views
          RectifyOptions o;
          o.focal_px = focal_px;
          o.per_view = per_view;
          o.show_progress = false;
          MatchOptions mo;  // drlf rectify's defaults
          mo.show_progress = false;
          r = RectifyGrid(views, *lf.grid(), o, mo);
          out->lf = std::make_shared<const LightField>(RectifiedLightField(std::move(views), r));
        }
        info["focal_px"] = r.focal_px;
        info["focal_source"] = r.focal_source;
        return py::make_tuple(out, info);
      },
      py::kw_only(), py::arg("focal_px") = py::none(), py::arg("per_view") = true,
      R"(Two-axis rectification of a grid capture (thesis 9.2), as `drlf rectify`: matches
neighbouring views, estimates one rotation per view (or one common, per_view=False) and the
focal length (unless focal_px is given), and returns (LightField, info): the calibrated light
field (one P per camera, unit camera spacing; the images are not resampled) and a dict with
focal_px and focal_source.)");
  lf_class.def(
      "radiance",
      [](const PyLightField& l, double x, double y, const py::object& view, const py::kwargs& kw) {
        const LightField& lf = *l.lf;
        if (!lf.grid()) ThrowValue("lf", "radiance images need a grid light field");
        const View v = ViewForLightField(ViewFromKeywords(l, view, kw), lf);
        const ResolvedView r = ResolveView(lf, v);
        if (!(x >= 0 && y >= 0 && x < r.camera.width() && y < r.camera.height()))
          ThrowValue("x, y", "outside the desired image");
        RadianceImage ri;
        {
          py::gil_scoped_release release;
          ri = RadianceAt(lf, r.camera.RayThroughPixel(static_cast<int>(x), static_cast<int>(y)),
                          r.settings.focal);
        }
        py::array_t<bool> valid({lf.grid()->rows, lf.grid()->cols});
        auto vm = valid.mutable_unchecked<2>();
        for (int i = 0; i < lf.grid()->rows; ++i)
          for (int j = 0; j < lf.grid()->cols; ++j)
            vm(i, j) = ri.valid[static_cast<size_t>(i) * lf.grid()->cols + j] != 0;
        py::dict out;
        out["image"] = TakeImage(std::move(ri.image), false);
        out["valid"] = valid;
        out["cost"] = ri.cost;
        out["score"] = ri.score;
        return out;
      },
      py::arg("x"), py::arg("y"), py::arg("view") = py::none(),
      R"(The radiance image (Section 4.3, Fig. 4-12) of the desired ray through pixel (x, y) of
the view's camera on the view's focal surface: what every data camera sees at that focal point.
A dict: image (rows, cols, 3) float32 linear RGB, black where no camera saw it; valid (rows,
cols) bool; cost (the colour spread) and score. Smooth and tight where the focal point lies on
a surface. drlf.View's keywords set the focus (focus_depth=..., focus_disparity=...).)");
}

}  // namespace drlf::python
