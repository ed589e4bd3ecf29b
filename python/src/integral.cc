// Integral photographs (integral/, thesis Ch. 8): a print for a lens array, rendered from a view.

#include <cmath>

#include "common.h"
#include "drlf/integral/integral.h"
#include "drlf/integral/lens_array.h"
#include "view_binding.h"

namespace drlf::python {

namespace {

// The distance along C's normal, in camera spacings, of a focal plane parallel to C: where the
// sheet goes by default (objects on the focal plane appear on the print's surface).
std::optional<double> ParallelFocusDistance(const LightField& lf, const View& view) {
  double z = 0;
  if (const auto* d = std::get_if<FocusDepth>(&view.focus))
    z = d->depth;
  else if (const auto* p = std::get_if<FocusDisparity>(&view.focus))
    z = lf.disparity_model().DepthFromDisparity(p->disparity);
  else
    return std::nullopt;
  if (!std::isfinite(z) || z == 0) return std::nullopt;
  return z / lf.surface().s_axis().norm();
}

}  // namespace

void BindIntegral(py::module_& m) {
  py::class_<PyLightField, std::shared_ptr<PyLightField>> lf_class(
      m.attr("LightField").cast<py::class_<PyLightField, std::shared_ptr<PyLightField>>>());
  lf_class.def(
      "integral",
      [](const PyLightField& l, const py::object& view, const std::string& lens,
         std::optional<std::pair<double, double>> sheet, std::optional<double> dpi,
         std::optional<std::tuple<double, double, double>> place, std::optional<double> array_width,
         const py::kwargs& kw) {
        const LightField& lf = *l.lf;
        auto spec = FindLensArrayPreset(lens);
        if (!spec) {
          std::string names;
          for (const auto& p : LensArrayPresets()) names += (names.empty() ? "" : ", ") + p.name;
          ThrowValue("lens", "unknown lens array '" + lens + "' (presets: " + names + ")");
        }
        if (sheet) {
          if (!(sheet->first > 0 && sheet->second > 0 && sheet->first <= 5000 &&
                sheet->second <= 5000))
            ThrowValue("sheet", "expected (width, height) in (0, 5000] mm");
          spec->width_mm = sheet->first;
          spec->height_mm = sheet->second;
        }
        if (dpi) {
          if (!(*dpi > 0 && *dpi <= 20000)) ThrowValue("dpi", "expected (0, 20000]");
          spec->dpi = *dpi;
        }
        if (array_width && !(*array_width > 0 && std::isfinite(*array_width)))
          ThrowValue("array_width", "expected a positive width in world units");
        const LensArray array(*spec);
        if (array.layout() == LensLayout::kLenticular)
          ThrowValue("lens", "a lenticular sheet; interlacing is not in the Python module yet");
        PyView pv = ViewFromKeywords(view, kw);
        const View v = ViewForLightField(pv, lf);
        Vec3 stz;
        if (place) {
          stz = Vec3(std::get<0>(*place), std::get<1>(*place), std::get<2>(*place));
        } else {
          const auto z = ParallelFocusDistance(lf, v);
          if (!z)
            ThrowValue("place",
                       "give the sheet's (s, t, z) (camera spacings), or focus on a "
                       "finite plane parallel to the camera surface (focus_depth or "
                       "focus_disparity)");
          stz = Vec3(0, 0, *z);
        }
        View rv = v;
        if (std::holds_alternative<FocusPlaneSet>(rv.focus)) rv.renderer = ViewRenderer::kRayTrace;
        Image print;
        {
          py::gil_scoped_release release;
          const ResolvedView r = ResolveView(lf, rv);
          const ArrayPlacement placement = DefaultPlacement(lf, array, stz, array_width);
          IntegralOptions io;
          io.show_progress = false;
          io.parallel_lenslets =
              rv.renderer != ViewRenderer::kGl && rv.renderer != ViewRenderer::kGlAccumulate;
          const auto renderer = rv.renderer == ViewRenderer::kRayTrace
                                    ? MakeRenderer(RendererKind::kRayTrace)
                                    : MakeRenderer(RendererKind::kCoherent);
          if (!io.parallel_lenslets)
            throw std::invalid_argument(
                "renderer: integral prints render with 'coherent' or 'raytrace' from Python");
          print = RenderIntegral(lf, array, placement, r.settings, *renderer, io);
        }
        return TakeImage(std::move(print), false);
      },
      py::arg("view") = py::none(), py::kw_only(), py::arg("lens") = "hex300",
      py::arg("sheet") = py::none(), py::arg("dpi") = py::none(), py::arg("place") = py::none(),
      py::arg("array_width") = py::none(), R"(An integral photograph (thesis Ch. 8), as `drlf
integral`: one sub-image per lenslet of a lens array, composited at the print's resolution;
float32 linear RGB (H, W, 3) of the print's pixels (write it with drlf.write_image at its dpi).

lens: a preset ('hex300', the thesis' Fresnel #300, and the others `drlf integral --help`
lists); sheet=(width, height) in mm (default 100x75), dpi. The view (and drlf.View's keywords)
gives the focus and aperture. The sheet faces the camera surface centred at place=(s, t, z)
(camera spacings on C, z along its normal), by default on the focal plane (focus_depth or
focus_disparity): objects there appear on the print's surface. array_width: the sheet's width in
world units (default: the default camera's field of view there).)");
}

}  // namespace drlf::python
