// Autostereoscopic output (integral/, thesis Ch. 8 and Section 9.3): integral prints for a lens
// array, their viewing simulator, Looking Glass quilts and lenticular prints. The same library
// calls as drlf integral, integral-view, quilt and lenticular, which place the sheet and the
// views' cameras from the view (PlacementForView, QuiltCameraOptionsForView).

#include <cmath>

#include "common.h"
#include "drlf/image/image_io.h"
#include "drlf/integral/integral.h"
#include "drlf/integral/lens_array.h"
#include "drlf/integral/lenticular.h"
#include "drlf/integral/quilt.h"
#include "drlf/integral/simulate.h"
#include "drlf/render/gl/gl_context.h"
#include "drlf/view/session.h"
#include "view_binding.h"

namespace drlf::python {

namespace fs = std::filesystem;

namespace {

using OptPair = std::optional<std::pair<double, double>>;

// The lens array a preset names, with the overrides drlf integral's lens flags take (the same
// ranges); ValueError naming the keyword, and "lens: ..." for an array that cannot be made
// (LensArray's checks: a sheet smaller than one lens, a pitch under two print pixels).
LensArray LensArrayFrom(const std::string& lens, const std::optional<std::string>& layout,
                        std::optional<double> pitch, std::optional<double> lens_focal,
                        const OptPair& sheet, std::optional<double> dpi) {
  // The library resolves and checks the request (Schema::kIntegral's specs); its ParameterError
  // becomes a ValueError naming the keyword its row gives.
  LensArrayRequest request;
  request.preset = lens;
  request.layout = layout;
  request.pitch_mm = pitch;
  request.focal_mm = lens_focal;
  request.dpi = dpi;
  request.sheet_mm = sheet;
  const LensArraySpec spec = ResolveLensArray(request);
  try {
    return LensArray(spec);
  } catch (const InputError& e) {
    throw std::invalid_argument(std::string("lens: ") + e.what());
  }
}

// The desired-camera keywords of drlf.View are not taken: the views' (or the lenslets') cameras are
// made from the light field, as the commands take no camera flags; a view (or view file) given
// names its camera, which places the sheet or the views' row. TypeError naming the keyword.
void RejectCameraKeywords(const char* function, const py::dict& kw) {
  for (const char* k : {"camera", "camera_of", "size", "fov", "focal_length", "principal_point",
                        "position", "rotate", "look_at"})
    if (kw.contains(k))
      throw py::type_error(std::string(function) + "() got the camera keyword '" + k +
                           "': its cameras come from the light field; give a drlf.View (or a "
                           "view file) whose camera places them");
}

// Runs a render; an OpenGL failure is a bad renderer argument, as in LightField.render.
template <typename F>
Image Rendered(F&& render) {
  try {
    return render();
  } catch (const GlError& e) {
    throw std::invalid_argument(std::string("renderer: ") + e.what());
  }
}

std::optional<double> Finite(const char* what, std::optional<double> v) {
  if (v && !std::isfinite(*v)) ThrowValue(what, "expected a finite number");
  return v;
}

// The view of a quilt or a lenticular print (the camera keywords refused), with the first and last
// camera's s checked.
View ViewForCameraLine(const char* function, const PyLightField& l, const py::object& view,
                       const py::dict& kw, std::optional<double> s_min,
                       std::optional<double> s_max) {
  Finite("s_min", s_min);
  Finite("s_max", s_max);
  RejectCameraKeywords(function, kw);
  return ViewForLightField(ViewFromKeywords(l, view, kw), *l.lf);
}

// The view resolved, and the line of cameras of a quilt or a lenticular print: on the view's
// camera row when the caller gave a view, else on the middle row (drlf quilt's and drlf
// lenticular's rule).
struct CameraLine {
  ResolvedView resolved;
  QuiltCameraOptions cameras;
};
CameraLine ResolveCameraLine(ViewSession& session, const View& v, bool names_camera,
                             std::optional<double> s_min, std::optional<double> s_max) {
  CameraLine line{session.Resolve(v), {}};
  const ResolvedView& r = line.resolved;
  line.cameras = QuiltCameraOptionsForView(session.light_field(), r.settings.focal,
                                           names_camera ? &r.camera : nullptr, s_min, s_max);
  return line;
}

// The quilt layout of a device preset with the keywords' overrides (drlf quilt's --tiles, --size,
// --aspect); ValueError naming the keyword.
QuiltLayout QuiltLayoutFrom(const std::string& device, std::optional<int> columns,
                            std::optional<int> rows, std::optional<int> width,
                            std::optional<int> height, std::optional<double> aspect) {
  const auto preset = FindQuiltPreset(device);
  if (!preset) {
    std::string names;
    for (const auto& p : QuiltPresets()) names += (names.empty() ? "" : ", ") + p.name;
    ThrowValue("device", "unknown device '" + device + "' (presets: " + names + ")");
  }
  QuiltLayout layout = QuiltLayoutOf(*preset);
  auto count = [](const char* what, int v, int max) {
    if (v < 1 || v > max) ThrowValue(what, fmt::format("expected 1 to {}, got {}", max, v));
    return v;
  };
  if (columns) layout.cols = count("columns", *columns, 100);
  if (rows) layout.rows = count("rows", *rows, 100);
  if (width) layout.width = count("width", *width, 32768);
  if (height) layout.height = count("height", *height, 32768);
  if (aspect) {
    if (!(std::isfinite(*aspect) && *aspect > 0 && *aspect <= 100))
      ThrowValue("aspect", fmt::format("expected a number in (0, 100], got {:g}", *aspect));
    layout.aspect = *aspect;
  }
  try {
    ValidateQuiltLayout(layout);
  } catch (const InputError& e) {
    throw std::invalid_argument(std::string("columns, rows, width, height: ") + e.what());
  }
  return layout;
}

constexpr const char* kLensKeywords =
    R"(The lens array: lens, a preset ('hex300', the thesis' Fresnel #300; 'hex1mm', 'hex2mm',
'square1mm', 'square2mm'; lenticular 'lpi20', 'lpi40', 'lpi60', 'lpi75', 'lpi100':
drlf.lens_arrays()), with overrides layout ('hex', 'square', 'lenticular'), pitch (mm),
lens_focal (mm, the sheet's thickness), sheet=(width, height) in mm (default 100x75) and dpi, as
drlf integral's --lens, --layout, --pitch, --lens-focal, --sheet and --dpi.)";

// LightField.integral.
void DefIntegral(LightFieldClass& lf_class) {
  lf_class.def(
      "integral",
      [](const PyLightField& l, const py::object& view, const std::string& lens,
         const std::optional<std::string>& layout, std::optional<double> pitch,
         std::optional<double> lens_focal, const OptPair& sheet, std::optional<double> dpi,
         std::optional<std::tuple<double, double, double>> place, std::optional<double> array_width,
         const py::kwargs& kw) {
        const LightField& lf = *l.lf;
        const LensArray array = LensArrayFrom(lens, layout, pitch, lens_focal, sheet, dpi);
        if (array.layout() == LensLayout::kLenticular)
          ThrowValue("lens", "a lenticular sheet; use LightField.lenticular for it");
        // The library checks them (kArrayWidthSpec, "integral.place") before it renders.
        std::optional<Vec3> stz;
        if (place) stz = Vec3(std::get<0>(*place), std::get<1>(*place), std::get<2>(*place));
        RejectCameraKeywords("integral", kw);
        const bool names_camera = !view.is_none();
        const View v = ViewForLightField(ViewFromKeywords(l, view, kw), lf);
        Image print;
        {
          py::gil_scoped_release release;
          // As every front end renders a view: through a session (a plane set, Section 4.3, is ray
          // traced).
          ViewSession session(l.lf);
          const ViewRenderer renderer = ViewSession::RendererFor(v);
          const ResolvedView r = session.Resolve(v);
          ArrayPlacement placement;
          try {
            placement = PlacementForView(lf, array, r.settings.focal,
                                         names_camera ? &r.camera : nullptr, stz, array_width);
          } catch (const ParameterError& e) {
            // The library's "focus" error says to place the sheet: here that is place=.
            if (e.parameter() != "focus") throw;
            throw std::invalid_argument("focus: " + e.message() + " (place=(s, t, z))");
          }
          IntegralOptions io;
          io.show_progress = false;
          // One OpenGL context serves one thread; the CPU renderers take lenslets concurrently.
          io.parallel_lenslets = KindOf(renderer) != RendererKind::kGl;
          print = Rendered([&] {
            return RenderIntegral(lf, array, placement, r.settings, session.renderer(renderer), io);
          });
        }
        return TakeImage(std::move(print), false);
      },
      py::arg("view") = py::none(), py::kw_only(), py::arg("lens") = "hex300",
      py::arg("layout") = py::none(), py::arg("pitch") = py::none(),
      py::arg("lens_focal") = py::none(), py::arg("sheet") = py::none(),
      py::arg("dpi") = py::none(), py::arg("place") = py::none(),
      py::arg("array_width") = py::none(),
      (std::string(R"(An integral photograph (thesis Ch. 8), as `drlf integral`: one sub-image
per lenslet of a fly's-eye lens array, composited at the print's resolution; float32 linear RGB
(H, W, 3) of the print's pixels (write it with drlf.write_image; drlf.integral_view simulates
looking at it through the array).

The view (a drlf.View, a view file or None, with drlf.View's keywords but not the camera's:
TypeError) gives the focus and aperture; a plane set (focus_planes) is not drawn by GL. The sheet
goes where `drlf integral` puts it: at place=(s, t, z) when given (camera spacings on the camera
surface, z along its normal); else, given a view, facing its camera where the camera's axis meets
the focus (Section 9.3), so the print shows what lf.render(view) shows; else facing the camera
surface where the focus meets the central view's axis, so objects in focus appear on the print's
surface. array_width: the sheet's width in world units (default: the camera's field of view there).
)") + kLensKeywords)
          .c_str());
}

// LightField.quilt.
void DefQuilt(LightFieldClass& lf_class) {
  lf_class.def(
      "quilt",
      [](const PyLightField& l, const py::object& view, const std::string& device,
         std::optional<int> columns, std::optional<int> rows, std::optional<int> width,
         std::optional<int> height, std::optional<double> aspect, std::optional<double> s_min,
         std::optional<double> s_max, const py::kwargs& kw) {
        const LightField& lf = *l.lf;
        const QuiltLayout layout = QuiltLayoutFrom(device, columns, rows, width, height, aspect);
        const View v = ViewForCameraLine("quilt", l, view, kw, s_min, s_max);
        Image quilt;
        {
          py::gil_scoped_release release;
          ViewSession session(l.lf);
          const CameraLine line = ResolveCameraLine(session, v, !view.is_none(), s_min, s_max);
          std::vector<DesiredCamera> cameras;
          try {
            cameras = QuiltCameras(lf, layout, line.cameras);
          } catch (const InputError& e) {
            throw std::invalid_argument(std::string("s_min, s_max: ") + e.what());
          }
          quilt = Rendered([&] {
            return RenderQuilt(lf, layout, cameras, line.resolved.settings,
                               session.renderer(ViewSession::RendererFor(v)), false);
          });
        }
        return TakeImage(std::move(quilt), false);
      },
      py::arg("view") = py::none(), py::kw_only(), py::arg("device") = "portrait",
      py::arg("columns") = py::none(), py::arg("rows") = py::none(), py::arg("width") = py::none(),
      py::arg("height") = py::none(), py::arg("aspect") = py::none(), py::arg("s_min") = py::none(),
      py::arg("s_max") = py::none(),
      R"(A Looking Glass quilt, as `drlf quilt`: columns x rows views from a horizontal line of
camera positions (view 0 leftmost, in the bottom-left tile), all converging on the plane where
the focus meets the central view's axis (the display's plane); float32 linear RGB of
(height, width, 3). Write it with drlf.write_image under drlf.quilt_name(...) so the Looking Glass
software reads its layout.

device: a preset ('portrait', 'go', '16-landscape', '16-portrait', '32-landscape',
'32-portrait', '65'; drlf.quilt_presets()) giving the tiles, quilt size and display aspect;
columns, rows, width, height (pixels) and aspect (display width / height) override it, as
--tiles, --size and --aspect do. s_min, s_max: the first and last camera's s in camera spacings
(default: the light field's extent), as --from and --to. The view (a drlf.View, a view file or
None, with drlf.View's keywords but not the camera's: TypeError) gives the focus, aperture and
renderer; given a view, the views lie on its camera's row of the camera surface, else on the
middle row. ValueError naming the keyword for a bad value, and 'focus' for a
focus that meets the central axis at infinity. The GIL is released while rendering.)");
}

// LightField.lenticular and drlf.lenticular_test_strip.
void DefLenticular(py::module_& m, LightFieldClass& lf_class) {
  lf_class.def(
      "lenticular",
      [](const PyLightField& l, const py::object& view, const std::string& lens,
         const std::optional<std::string>& layout, std::optional<double> pitch,
         std::optional<double> lens_focal, const OptPair& sheet, std::optional<double> dpi,
         std::optional<int> views, std::optional<double> s_min, std::optional<double> s_max,
         const py::kwargs& kw) {
        const LightField& lf = *l.lf;
        const LensArray array = LensArrayFrom(lens, layout, pitch, lens_focal, sheet, dpi);
        if (array.layout() != LensLayout::kLenticular)
          ThrowValue("lens", "'" + lens + "' is not a lenticular sheet (use LightField.integral)");
        if (views) kLenticularViewsSpec.Check(*views);
        const int n = views ? *views : DefaultLenticularViews(array);
        const View v = ViewForCameraLine("lenticular", l, view, kw, s_min, s_max);
        Image print;
        {
          py::gil_scoped_release release;
          ViewSession session(l.lf);
          const CameraLine line = ResolveCameraLine(session, v, !view.is_none(), s_min, s_max);
          print = Rendered([&] {
            return RenderLenticular(lf, array, n, line.cameras, line.resolved.settings,
                                    session.renderer(ViewSession::RendererFor(v)));
          });
        }
        return TakeImage(std::move(print), false);
      },
      py::arg("view") = py::none(), py::kw_only(), py::arg("lens") = "lpi60",
      py::arg("layout") = py::none(), py::arg("pitch") = py::none(),
      py::arg("lens_focal") = py::none(), py::arg("sheet") = py::none(),
      py::arg("dpi") = py::none(), py::arg("views") = py::none(), py::arg("s_min") = py::none(),
      py::arg("s_max") = py::none(),
      (std::string(R"(A lenticular print, as `drlf lenticular`: `views` views (default: the printed
pixels per lens) from a horizontal line of cameras converging on the focus, interlaced in strips
under the sheet's cylindrical lenses; float32 linear RGB (H, W, 3) at the print's dpi.

s_min, s_max: the first and last camera's s (default: the light field's extent), as --from and
--to; the view and its keywords as in LightField.quilt. drlf.lenticular_test_strip prints the
pitch calibration strip. The GIL is released while rendering.
)") + kLensKeywords)
          .c_str());

  m.def(
      "lenticular_test_strip",
      [](const std::string& lens, const std::optional<std::string>& layout,
         std::optional<double> pitch, std::optional<double> lens_focal, const OptPair& sheet,
         std::optional<double> dpi, double step, int bands) {
        const LensArray array = LensArrayFrom(lens, layout, pitch, lens_focal, sheet, dpi);
        if (array.layout() != LensLayout::kLenticular)
          ThrowValue("lens", "'" + lens + "' is not a lenticular sheet");
        if (!(std::isfinite(step) && step > 0 && step <= 100))
          ThrowValue("step", fmt::format("expected lpi in (0, 100], got {:g}", step));
        if (bands < 0 || bands > 50)
          ThrowValue("bands", fmt::format("expected 0 to 50, got {}", bands));
        PitchTestOptions o;
        o.nominal_lpi = array.LensesPerInch();
        o.step_lpi = step;
        o.bands_each_side = bands;
        o.dpi = array.spec().dpi;
        o.width_mm = array.spec().width_mm;
        PitchTestStrip strip;
        {
          py::gil_scoped_release release;
          strip = MakePitchTestStrip(o);
        }
        return py::make_tuple(TakeImage(std::move(strip.image), false), strip.lpi);
      },
      py::kw_only(), py::arg("lens") = "lpi60", py::arg("layout") = py::none(),
      py::arg("pitch") = py::none(), py::arg("lens_focal") = py::none(),
      py::arg("sheet") = py::none(), py::arg("dpi") = py::none(), py::arg("step") = 0.1,
      py::arg("bands") = 5,
      (std::string(R"(The pitch calibration strip of `drlf lenticular --test-strip`: (image, lpi),
one band per trial pitch nominal +- k * step lpi (k = 0..bands), each interlacing black and white
at that pitch, labelled; lpi lists the bands' pitches top to bottom. Seen through the sheet, the
band at the sheet's true pitch looks flat.
)") + kLensKeywords)
          .c_str());
}

// The print of integral_view: a file (with the sidecar drlf integral wrote beside it, into *info)
// or an array.
Image ReadPrintArgument(const py::object& print_in, std::optional<PrintInfo>* info) {
  if (py::isinstance<py::str>(print_in) || py::hasattr(print_in, "__fspath__")) {
    const fs::path path = py::str(print_in).cast<std::string>();
    py::gil_scoped_release release;
    if (!fs::exists(path)) throw InputError(path.string() + ": the print does not exist");
    if (fs::exists(PrintInfoPath(path))) *info = ReadPrintInfo(PrintInfoPath(path));
    return ReadImage(path);
  }
  return FloatImageFromArray(print_in, "print", 3);
}

using Triple = std::tuple<double, double, double>;

// integral_view's eye: infinitely far in direction, else at eye_world (through the print's
// placement), else at eye_mm on the sheet; ValueError naming the keyword.
Eye EyeFrom(const Triple& eye_mm, const std::optional<Triple>& eye_world,
            const std::optional<Triple>& direction, const std::optional<PrintInfo>& info) {
  auto vec = [](const Triple& v) { return Vec3(std::get<0>(v), std::get<1>(v), std::get<2>(v)); };
  if (direction) {
    const Vec3 d = vec(*direction);
    if (!(d.allFinite() && d.z() > 0))
      ThrowValue("direction", "expected a finite direction towards the viewer (z > 0)");
    return Eye::InDirection(d);
  }
  if (eye_world) {
    if (!info)
      ThrowValue("eye_world",
                 "needs the print's placement: a print file with the .json "
                 "drlf integral writes beside it");
    const Vec3 w = vec(*eye_world);
    if (!w.allFinite()) ThrowValue("eye_world", "expected a finite point");
    const Eye eye = Eye::At(info->placement.SheetFromWorld(w));
    if (!(eye.v.z() > 0)) ThrowValue("eye_world", "the eye must be in front of the sheet");
    return eye;
  }
  const Vec3 e = vec(eye_mm);
  if (!(e.allFinite() && e.z() > 0))
    ThrowValue("eye", "the eye must be in front of the sheet (z > 0 mm)");
  return Eye::At(e);
}

// drlf.integral_view.
void DefIntegralView(py::module_& m) {
  m.def(
      "integral_view",
      [](const py::object& print_in, const std::optional<std::string>& lens,
         const std::optional<std::string>& layout, std::optional<double> pitch,
         std::optional<double> lens_focal, const OptPair& sheet, std::optional<double> dpi,
         std::tuple<double, double, double> eye_mm,
         std::optional<std::tuple<double, double, double>> eye_world,
         std::optional<std::tuple<double, double, double>> direction, bool blockers, double scale,
         bool lenslets) {
        std::optional<PrintInfo> info;
        const Image print = ReadPrintArgument(print_in, &info);
        LensArray array;
        if (lens) {
          array = LensArrayFrom(*lens, layout, pitch, lens_focal, sheet, dpi);
        } else if (info) {
          if (layout || pitch || lens_focal || sheet || dpi)
            ThrowValue("lens",
                       "give the preset that layout, pitch, lens_focal, sheet or dpi "
                       "override");
          array = LensArray(info->lens);
        } else {
          ThrowValue("lens",
                     "give the lens array (a print array, or a print file without the "
                     ".json drlf integral writes beside it)");
        }
        if (!(std::isfinite(scale) && scale > 0 && scale <= 100))
          ThrowValue("scale", fmt::format("expected pixels per mm in (0, 100], got {:g}", scale));
        const Eye eye = EyeFrom(eye_mm, eye_world, direction, info);
        if (print.width() != array.print_width() || print.height() != array.print_height())
          ThrowValue("print",
                     fmt::format("{} x {} pixels, but the lens array's print ({} at {:g} "
                                 "dpi, {:g} x {:g} mm) is {} x {}",
                                 print.width(), print.height(), array.spec().name, array.spec().dpi,
                                 array.spec().width_mm, array.spec().height_mm, array.print_width(),
                                 array.print_height()));
        LensletView seen_lenslets;
        Image seen;
        {
          py::gil_scoped_release release;
          SimulateOptions so;
          so.blockers = blockers;
          seen_lenslets = SimulateView(print, array, eye, so);
          seen = PaintLensletView(seen_lenslets, array, scale);
        }
        py::array out = TakeImage(std::move(seen), false);
        if (!lenslets) return py::object(out);
        py::array_t<uint8_t> zoned({array.rows(), array.cols()});
        auto z = zoned.mutable_unchecked<2>();
        for (int r = 0; r < array.rows(); ++r)
          for (int c = 0; c < array.cols(); ++c)
            z(r, c) = seen_lenslets.zoned[static_cast<size_t>(r) * array.cols() + c];
        return py::object(py::make_tuple(out, TakeImage(LensletImage(seen_lenslets, array), false),
                                         zoned.attr("astype")("bool")));
      },
      py::arg("print"), py::kw_only(), py::arg("lens") = py::none(), py::arg("layout") = py::none(),
      py::arg("pitch") = py::none(), py::arg("lens_focal") = py::none(),
      py::arg("sheet") = py::none(), py::arg("dpi") = py::none(),
      py::arg("eye") = std::make_tuple(0.0, 0.0, 300.0), py::arg("eye_world") = py::none(),
      py::arg("direction") = py::none(), py::arg("blockers") = false, py::arg("scale") = 4.0,
      py::arg("lenslets") = false,
      (std::string(R"(What an eye sees through a lens array laid on a print (thesis Ch. 8's paraxial
model), as `drlf integral-view`: each lenslet shows, as a whole, the print pixel where the line
through its principal point parallel to the eye's direction meets the print; past the viewing
range that pixel lies under the next lenslet and the picture repeats (zoning), or, with
blockers=True, the lenslet goes black. Returns the sheet seen straight on at `scale` pixels per
mm, float32 linear RGB; with lenslets=True, (seen, colours, zoned): one colour per lenslet
(rows, cols, 3) and where it is zoned (rows, cols) bool.

print: a float linear RGB array (H, W, 3) of the array's print size (LightField.integral's
output), or a print file: then the lens array comes from the .json beside it unless lens= is
given. eye=(x, y, z) mm from the sheet centre (x right, y down, z towards the viewer, default
(0, 0, 300)); eye_world=(x, y, z) in the light field's world units (a print file's placement);
direction=(x, y, z): an eye infinitely far that way. Walk the eye for an animation.
)") + kLensKeywords)
          .c_str());
}

// drlf.quilt_name, drlf.quilt_presets and drlf.lens_arrays.
void DefPresets(py::module_& m) {
  m.def(
      "quilt_name",
      [](const std::string& stem, int columns, int rows, double aspect) {
        return QuiltFileStem(stem, columns, rows, aspect);
      },
      py::arg("stem"), py::arg("columns"), py::arg("rows"), py::arg("aspect"),
      "The Looking Glass name of a quilt, <stem>_qs<columns>x<rows>a<aspect> (add .png), as "
      "`drlf quilt` names its output.");
  m.def(
      "quilt_presets",
      [] {
        py::dict d;
        for (const auto& p : QuiltPresets())
          d[py::str(p.name)] = py::dict(py::arg("device") = p.device, py::arg("columns") = p.cols,
                                        py::arg("rows") = p.rows, py::arg("width") = p.width,
                                        py::arg("height") = p.height, py::arg("aspect") = p.aspect);
        return d;
      },
      "The quilt device presets: name -> dict(device, columns, rows, width, height, aspect).");
  m.def(
      "lens_arrays",
      [] {
        py::dict d;
        for (const auto& p : LensArrayPresets())
          d[py::str(p.name)] = py::dict(
              py::arg("description") = p.description, py::arg("layout") = ToString(p.layout),
              py::arg("pitch") = p.pitch_mm, py::arg("lens_focal") = p.focal_mm,
              py::arg("sheet") = py::make_tuple(p.width_mm, p.height_mm), py::arg("dpi") = p.dpi);
        return d;
      },
      "The lens array presets: name -> dict(description, layout, pitch, lens_focal, sheet, dpi).");
}

}  // namespace

void BindIntegral(py::module_& m) {
  LightFieldClass lf_class = LightFieldClassOf(m);
  DefIntegral(lf_class);
  DefQuilt(lf_class);
  DefLenticular(m, lf_class);
  DefIntegralView(m);
  DefPresets(m);
}

}  // namespace drlf::python
