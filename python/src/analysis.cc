// Focus analysis (analysis/): depth from focus and the HCI metrics, auto-focus and click-to-focus,
// plane-sweep scores and the multi-focal plane set (thesis Section 4.3, Ch. 10).

#include <pybind11/eigen.h>

#include <cmath>

#include "common.h"
#include "drlf/analysis/autofocus.h"
#include "drlf/analysis/depth_from_focus.h"
#include "drlf/analysis/ghosting.h"
#include "drlf/analysis/multifocal.h"
#include "drlf/lightfield/focus_range.h"
#include "view_binding.h"

namespace drlf::python {

namespace {

std::vector<uint8_t> ExcludedMask(const LightField& lf, const py::object& exclude) {
  if (exclude.is_none()) return {};
  std::vector<uint8_t> mask(lf.size(), 0);
  if (py::isinstance<py::str>(exclude) || py::isinstance<py::int_>(exclude))
    mask[CameraIndex(lf, exclude, "exclude")] = 1;
  else
    for (const auto& e : exclude.cast<py::iterable>()) mask[CameraIndex(lf, e, "exclude")] = 1;
  return mask;
}

// The colour cost of the scores as every front end names and checks it (view/schema.h): a
// ParameterError becomes a ValueError naming the keyword.
void SetScoreCost(ScoreOptions* o, const std::string& cost, double keep, double tolerance) {
  o->cost = kColorCostNames.Parse(cost, "focus.cost");
  kKeepFractionSpec.Check(keep, "focus.keep");
  kToleranceSpec.Check(tolerance, "focus.tolerance");
  o->keep_fraction = keep;
  o->tolerance = tolerance;
}

// The planes of a sweep: depths=(near, far, count) uniform in 1/z, disparities=(near, far,
// count), or `count` planes over the suggested focus range.
PlaneStack Planes(const LightField& lf, const py::object& depths, const py::object& disparities,
                  int default_count) {
  if (!depths.is_none() && !disparities.is_none())
    throw py::value_error("planes: give depths or disparities, not both");
  auto triple = [](const py::object& o, const char* what) {
    if (!py::isinstance<py::sequence>(o) || py::len(o) != 3)
      ThrowValue(what, "expected (near, far, count)");
    const auto t = o.cast<py::sequence>();
    const double a = t[0].cast<double>(), b = t[1].cast<double>();
    const int n = t[2].cast<int>();
    if (n < 1 || n > 4096) ThrowValue(what, "expected a count in 1..4096");
    return std::make_tuple(a, b, n);
  };
  if (!depths.is_none()) {
    const auto [a, b, n] = triple(depths, "depths");
    if (!(a > 0) || !(b > 0)) ThrowValue("depths", "expected positive depths");
    return PlanesByDepth(lf, a, b, n);
  }
  if (!disparities.is_none()) {
    const auto [a, b, n] = triple(disparities, "disparities");
    if (!std::isfinite(a) || !std::isfinite(b))
      ThrowValue("disparities", "expected finite disparities");
    return PlanesByDisparity(lf, a, b, n);
  }
  const FocusRange r = SuggestFocusRange(lf);
  return PlanesByDisparity(lf, r.near_disparity, r.far_disparity, default_count);
}

py::dict PlanesDict(const PlaneStack& s) {
  py::dict d;
  std::vector<double> depth(s.size());
  for (size_t k = 0; k < s.size(); ++k) depth[k] = s.depth(k);
  d["disparities"] = py::array(py::cast(s.disparities));
  d["depths"] = py::array(py::cast(depth));
  return d;
}

py::array Stack(std::vector<Image>& images) {
  // (planes, H, W) float32, one copy into the array (the volume is rebuilt per call anyway).
  if (images.empty()) return py::array_t<float>(std::vector<ssize_t>{0, 0, 0});
  const ssize_t n = images.size(), h = images[0].height(), w = images[0].width();
  py::array_t<float> out({n, h, w});
  float* p = out.mutable_data();
  for (const Image& im : images) {
    std::memcpy(p, im.raw(), im.size_bytes());
    p += h * w;
  }
  return out;
}

// Depth from focus (Ch. 10) and its evaluation: lf.depth, drlf.evaluate_disparity.
void BindDepth(py::module_& m, LightFieldClass& lf_class) {
  lf_class.def(
      "depth",
      [](const PyLightField& l, const py::object& view, const std::string& method,
         const py::object& disparity_range, double planes, const std::string& cost,
         std::optional<double> keep, double tolerance, const std::string& filter,
         const py::object& exclude, int median_radius, bool refine, double p1, double p2,
         double focus_cue, double focus_radius, double deviation_window, double median_keep) {
        const LightField& lf = *l.lf;
        DepthOptions d;
        d.view = view.is_none() ? lf.CentreCamera() : CameraIndex(lf, view, "view");
        // Names and ranges as `drlf depth` checks them (view/schema.h, ValidateDepthOptions);
        // a ParameterError becomes a ValueError naming the keyword.
        d.method = kDepthMethodNames.Parse(method, "method");
        d.planes = kDepthPlanesSpec.CheckedInt(planes);
        SetScoreCost(&d.scores, cost, keep ? *keep : d.scores.keep_fraction, tolerance);
        d.scores.filter = kSampleFilterNames.Parse(filter, "scores.filter");
        d.scores.excluded = ExcludedMask(lf, exclude);
        d.median_radius = median_radius;
        d.refine = refine;
        d.sgm.p1 = p1;
        d.sgm.p2 = p2;
        d.focus_weight = focus_cue;
        d.focus_radius = kFocusRadiusSpec.CheckedInt(focus_radius);
        d.scores.deviation_window = kDeviationWindowSpec.CheckedInt(deviation_window);
        d.median_keep_steps = median_keep;
        if (!disparity_range.is_none())
          d.disparity_range = disparity_range.cast<std::pair<double, double>>();
        ValidateDepthOptions(d);
        if (!d.disparity_range) d.disparity_range = SuggestedDepthSweep(lf);
        DepthMap out = RunInterruptible([&] { return DepthFromFocus(lf, d); });
        py::dict result = PlanesDict(out.planes);
        result["disparity"] = TakeImage(std::move(out.disparity));
        result["depth"] = TakeImage(std::move(out.depth));
        result["confidence"] = TakeImage(std::move(out.confidence));
        result["view"] = d.view;
        return result;
      },
      // The defaults are DepthOptions' own, as `drlf depth` shows them (Schema::kDepth).
      py::arg("view") = py::none(), py::kw_only(),
      py::arg("method") = std::string(kDepthMethodNames.Name(DepthOptions().method)),
      py::arg("range") = py::none(), py::arg("planes") = DepthOptions().planes,
      py::arg("cost") = std::string(kColorCostNames.Name(DepthOptions().scores.cost)),
      py::arg("keep") = py::none(), py::arg("tolerance") = DepthOptions().scores.tolerance,
      py::arg("filter") = std::string(kSampleFilterNames.Name(DepthOptions().scores.filter)),
      py::arg("exclude") = py::none(), py::arg("median_radius") = DepthOptions().median_radius,
      py::arg("refine") = DepthOptions().refine, py::arg("p1") = DepthOptions().sgm.p1,
      py::arg("p2") = DepthOptions().sgm.p2, py::arg("focus_cue") = DepthOptions().focus_weight,
      py::arg("focus_radius") = DepthOptions().focus_radius,
      py::arg("deviation_window") = DepthOptions().scores.deviation_window,
      py::arg("median_keep") = DepthOptions().median_keep_steps,
      R"(Depth from focus (thesis Ch. 10), as `drlf depth`: the disparity map of one view.

view: the camera whose depth is estimated (index, (row, col) or 'R,C'; default the centre).
method: 'sgm' (semi-global matching, default) or 'wta' (winner-take-all + weighted median).
range: the disparities (near, far) swept in `planes` planes (`drlf depth --range`); default the suggested focus range widened
by 10% of its span. cost, keep (default 0.3), tolerance, filter ('cubic' or 'bilinear'): the
colour cost. exclude: cameras left out. median_radius (-1: the method's default), refine, p1, p2.
focus_cue (sgm: the share of the focus cue, 0..1; default 0), focus_radius, deviation_window
(default 1; 0: per-pixel deviations), median_keep (sgm, plane steps; default 2): as `drlf depth`.
Returns a dict: disparity (H, W float32, px per camera spacing, HCI sign), depth (world units
along the normal), confidence ([0, 1]), disparities and depths of the planes, view. The GIL is
released while it runs; Ctrl-C stops it between rows (KeyboardInterrupt).)");

  m.def(
      "evaluate_disparity",
      [](const py::array& estimate, const py::array& truth, double threshold, int border) {
        const Image e = FloatImageFromArray(estimate, "estimate", 1);
        const Image t = FloatImageFromArray(truth, "truth", 1);
        if (e.width() != t.width() || e.height() != t.height())
          ThrowValue("truth", "expected the estimate's size " + std::to_string(e.width()) + "x" +
                                  std::to_string(e.height()) + ", got " +
                                  std::to_string(t.width()) + "x" + std::to_string(t.height()));
        if (!(threshold > 0)) ThrowValue("threshold", "expected a positive number");
        if (border < 0) ThrowValue("border", "expected >= 0");
        const DisparityErrors r = EvaluateDisparity(e, t, threshold, border);
        py::dict d;
        d["bad_pixel_percent"] = r.bad_pixel_percent;
        d["mse_x100"] = r.mse_x100;
        d["pixels"] = r.pixels;
        return d;
      },
      py::arg("estimate"), py::arg("truth"), py::arg("threshold") = 0.07, py::arg("border") = 15,
      R"(The HCI benchmark's metrics (Honauer et al. 2016), as `drlf evaluate-depth`: the
percentage of pixels whose disparity is off by more than threshold (BadPix) and the mean squared
error times 100, without a `border` pixel frame; non-finite pixels count as bad and are left out
of the MSE. Returns {'bad_pixel_percent', 'mse_x100', 'pixels'}.)");
}

// Auto-focus and click-to-focus (Ch. 10): lf.autofocus, lf.click_to_focus.
void BindFocus(LightFieldClass& lf_class) {
  lf_class.def(
      "autofocus",
      [](const PyLightField& l, const py::object& view, const py::object& depths,
         const py::object& disparities, const py::object& region, int n_best,
         const py::kwargs& kw) {
        const LightField& lf = *l.lf;
        PyView pv = ViewFromKeywords(l, view, kw);
        // Auto-focus needs a shallow depth of field: AutoFocusOptions' wide aperture unless one
        // is given.
        if (!pv.aperture_given) {
          pv.view.aperture.shape = AutoFocusOptions().aperture.shape();
          pv.view.aperture.size = AutoFocusOptions().aperture.size();
        }
        const DesiredCamera camera = ResolveViewCamera(lf, pv.view.camera);
        const PlaneStack stack = Planes(lf, depths, disparities, kAutoFocusPlanes);
        AutoFocusOptions o;
        o.aperture = ResolveViewAperture(pv.view.aperture);
        o.vignetting = pv.view.aperture.vignetting;
        o.excluded = ResolveViewExcluded(lf, pv.view);
        if (!region.is_none()) {
          const auto r = region.cast<std::tuple<int, int, int, int>>();
          PixelRegion reg{std::get<0>(r), std::get<1>(r), std::get<2>(r), std::get<3>(r)};
          if (reg.x < 0 || reg.y < 0 || reg.width < 3 || reg.height < 3 ||
              reg.x + reg.width > camera.width() || reg.y + reg.height > camera.height())
            ThrowValue("region", "expected (x, y, w, h) of at least 3x3 inside the " +
                                     std::to_string(camera.width()) + "x" +
                                     std::to_string(camera.height()) + " view");
          o.region = reg;
        }
        o.n_best = kAutoFocusNBestSpec.CheckedInt(n_best);
        AutoFocusResult r;
        {
          py::gil_scoped_release release;
          r = AutoFocus(lf, camera, stack, o);
        }
        py::dict d = PlanesDict(stack);
        d["energy"] = py::array(py::cast(r.energy));
        d["best"] = r.best;
        d["n_best"] = r.n_best;
        d["depth"] = stack.depth(r.best);
        d["disparity"] = stack.disparities[r.best];
        return d;
      },
      py::arg("view") = py::none(), py::kw_only(), py::arg("depths") = py::none(),
      py::arg("disparities") = py::none(), py::arg("region") = py::none(),
      py::arg("n_best") = AutoFocusOptions().n_best,
      R"(Auto-focus (thesis Ch. 10), as `drlf autofocus`: renders a sweep
of planes with a wide aperture (a disc of 6 unless the view gives one) and measures each image's
gradient energy. Planes: depths=(near, far, count) uniform in 1/z, disparities=(near, far,
count), or 32 over the suggested focus range. region=(x, y, w, h) measures only that part of the
desired view; view and keywords (drlf.View's) give the camera, aperture and excluded cameras.
Returns a dict: depths, disparities, energy (per plane), best (index), depth and disparity of
the best plane, n_best (up to n_best planes, most energy first: the planes for a multi-focal
render).)");

  lf_class.def(
      "click_to_focus",
      [](const PyLightField& l, double x, double y, const py::object& view,
         const py::object& depths, const py::object& disparities, int window_radius,
         const py::kwargs& kw) {
        const LightField& lf = *l.lf;
        const PyView pv = ViewFromKeywords(l, view, kw);
        const DesiredCamera camera = ResolveViewCamera(lf, pv.view.camera);
        if (!(x >= 0 && y >= 0 && x <= camera.width() - 1 && y <= camera.height() - 1))
          ThrowValue("pixel", "outside the " + std::to_string(camera.width()) + "x" +
                                  std::to_string(camera.height()) + " view");
        const PlaneStack stack = Planes(lf, depths, disparities, kAutoFocusPlanes);
        if (stack.size() < 3) ThrowValue("planes", "click-to-focus needs at least 3 planes");
        ClickFocusOptions co;
        co.scores.excluded = ResolveViewExcluded(lf, pv.view);
        co.window_radius = window_radius;
        ClickFocus f;
        {
          py::gil_scoped_release release;
          f = ClickToFocus(lf, camera, x, y, stack, co);
        }
        if (!f.found) return py::object(py::none());
        py::dict d;
        d["depth"] = f.depth;
        d["disparity"] = f.disparity;
        d["point"] = Vec3(f.p_world);
        d["plane"] = f.plane;
        d["cost"] = py::array(py::cast(f.cost));
        return py::object(d);
      },
      py::arg("x"), py::arg("y"), py::arg("view") = py::none(), py::kw_only(),
      py::arg("depths") = py::none(), py::arg("disparities") = py::none(),
      py::arg("window_radius") = ClickFocusOptions().window_radius,
      R"(Click-to-focus (Section 7.4), as `drlf autofocus --pixel`:
the plane on which the cameras agree best about pixel (x, y) of the desired view. Returns
{'depth', 'disparity', 'point' (world), 'plane', 'cost' (per plane)}, or None when no camera
sees the pixel's ray. Focus on it with lf.render(focus_disparity=r['disparity']).)");
}

// Focus scores and the multi-focal plane set (Section 4.3): lf.scores, lf.focal_surface_set.
void BindScores(LightFieldClass& lf_class) {
  lf_class.def(
      "scores",
      [](const PyLightField& l, const py::object& camera, const py::object& depths,
         const py::object& disparities, const std::string& cost, double keep, double tolerance,
         const py::object& exclude) {
        const LightField& lf = *l.lf;
        const int ref = camera.is_none() ? lf.CentreCamera() : CameraIndex(lf, camera, "camera");
        const PlaneStack stack = Planes(lf, depths, disparities, 16);
        ScoreOptions o;
        SetScoreCost(&o, cost, keep, tolerance);
        o.excluded = ExcludedMask(lf, exclude);
        ScoreVolume v;
        {
          py::gil_scoped_release release;
          v = ComputeScores(lf, DesiredCamera::OfDataCamera(lf, ref), stack, o);
        }
        py::dict d = PlanesDict(stack);
        d["score"] = Stack(v.score);
        d["cost"] = Stack(v.cost);
        return d;
      },
      py::arg("camera") = py::none(), py::kw_only(), py::arg("depths") = py::none(),
      py::arg("disparities") = py::none(), py::arg("cost") = "trimmed", py::arg("keep") = 0.5,
      py::arg("tolerance") = 0.03, py::arg("exclude") = py::none(),
      R"(Focus scores of a plane sweep (Section 4.3, Fig. 4-12), as `drlf scores`: for every
plane and every pixel of a data camera's view (default the centre one), how well the cameras
agree about the colour there. Planes as autofocus() takes them (default 16 over the suggested
range). Returns a dict: score (planes, H, W) in [0, 1], cost (planes, H, W; NaN where no camera
votes), depths, disparities.)");

  lf_class.def(
      "focal_surface_set",
      [](const PyLightField& l, const py::object& depths, const py::object& disparities,
         int squash_to, const std::string& squash_function, const py::object& camera,
         const std::string& cost, double keep, double tolerance) {
        const LightField& lf = *l.lf;
        MultiFocalOptions o;
        o.planes = Planes(lf, depths, disparities, 16);
        o.reference_camera =
            camera.is_none() ? lf.CentreCamera() : CameraIndex(lf, camera, "camera");
        if (squash_to < 0 || squash_to > static_cast<int>(o.planes.size()))
          ThrowValue("squash_to", "expected 0.." + std::to_string(o.planes.size()));
        o.squash_to = squash_to;
        o.lambda = kSquashLambdaNames.Parse(squash_function, "focus.squash_function");
        SetScoreCost(&o.scores, cost, keep, tolerance);
        ScoredPlaneSet s;
        {
          py::gil_scoped_release release;
          s = BuildFocalSurfaceSet(lf, o);
        }
        py::dict d;
        d["disparities"] = py::array(py::cast(s.volume.disparities));
        std::vector<double> depth;
        for (double q : s.volume.inverse_depths)
          depth.push_back(q == 0 ? std::numeric_limits<double>::infinity() : 1.0 / q);
        d["depths"] = py::array(py::cast(depth));
        d["score"] = Stack(s.volume.score);
        d["description"] = s.Describe();
        return d;
      },
      py::kw_only(), py::arg("depths") = py::none(), py::arg("disparities") = py::none(),
      py::arg("squash_to") = 4, py::arg("squash_function") = "max", py::arg("camera") = py::none(),
      py::arg("cost") = "trimmed", py::arg("keep") = 0.5, py::arg("tolerance") = 0.03,
      R"(The multi-focal plane set of Section 4.3: planes scored at a
data camera's pixels (default the centre one) and squashed to squash_to (0: keep all) with
squash_function. Returns {'depths', 'disparities', 'score' (planes, H, W), 'description'}. To
render with such a set, pass focus_planes=(near, far, count), squash_to=... to render().)");
}

// The ghosting measure of a rendered view (analysis/ghosting.h), as `drlf ghosting` measures it.
void BindGhosting(LightFieldClass& lf_class) {
  lf_class.def(
      "ghosting",
      [](const PyLightField& l, const py::object& view, const py::object& disparity_map,
         double threshold, const py::kwargs& kw) {
        const LightField& lf = *l.lf;
        GhostingOptions g;
        g.threshold = threshold;
        ValidateGhostingOptions(g);
        std::optional<Image> disparity;
        if (!disparity_map.is_none())
          disparity = FloatImageFromArray(disparity_map, "disparity_map", 1);
        const View v = ViewForLightField(ViewFromKeywords(l, view, kw), lf);
        struct Measured {
          GhostingResult r;
          Image image;
          int view = 0;
        };
        Measured m = RunInterruptible([&] {
          ResolvedView resolved;
          RenderOutput out = RenderView(lf, v, &resolved);
          const auto scene =
              GhostingSceneSurface(lf, resolved.camera, disparity ? &*disparity : nullptr);
          const Image d = CopyDisplacements(lf, resolved.camera, resolved.settings.focal, scene);
          return Measured{MeasureGhosting(out.color, d, g), std::move(out.color),
                          NearestDataCamera(lf, resolved.camera)};
        });
        py::dict result;
        result["energy"] = m.r.energy;
        result["fraction"] = m.r.fraction;
        result["pixels"] = m.r.pixels;
        result["map"] = TakeImage(std::move(m.r.map));
        result["image"] = TakeImage(std::move(m.image), false);
        result["view"] = m.view;
        return result;
      },
      py::arg("view") = py::none(), py::kw_only(), py::arg("disparity_map") = py::none(),
      py::arg("threshold") = GhostingOptions().threshold,
      R"(Renders a view (lf.render's view and keywords) and measures its ghosts, as drlf ghosting:
the energy of the repeated copies a sparse aperture leaves (docs/focus.md, "Ghosts").
Returns {'energy': G in [0, 1] (0: a smooth blur, 1/2: an edge's copies), 'fraction' of the
pixels measured, 'pixels', 'map' (H, W) float32 (NaN where not measured; its mean over the
measured pixels is G), 'image' the render (H, W, 3), 'view' the data camera whose disparities
give the scene}. disparity_map: that camera's disparity (H, W) in pixels per camera spacing (HCI
sign); default its depth from focus. threshold: measure pixels whose copies lie at least this many
pixels apart per camera spacing.)");
}

}  // namespace

void BindAnalysis(py::module_& m) {
  LightFieldClass lf_class = LightFieldClassOf(m);
  BindDepth(m, lf_class);
  BindFocus(lf_class);
  BindScores(lf_class);
  BindGhosting(lf_class);
}

}  // namespace drlf::python
