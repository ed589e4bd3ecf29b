// Ray-space analysis (rayspace/): epipolar-plane images, their reparameterization by a focal line
// (Ch. 5, Fig. 5-1) and their power spectra (Appendix A).

#include "common.h"
#include "drlf/rayspace/epi.h"
#include "drlf/rayspace/fourier.h"

namespace drlf::python {

namespace {

py::dict EpiDict(Epi&& e) {
  py::dict d;
  d["s"] = py::array(py::cast(e.s));
  d["cameras"] = e.cameras;
  d["reference_row"] = e.reference_row;
  d["image"] = TakeImage(std::move(e.image), false);
  return d;
}

Grid GridFrom(const py::array& a, const char* what) {
  // An EPI: (rows, W) luminance, or (rows, W, C) linear RGB (Rec. 709 luminance taken).
  const Image im = FloatImageFromArray(a, what);
  if (im.width() < 2 || im.height() < 2) ThrowValue(what, "an EPI needs at least 2x2 pixels");
  if (im.channels() == 1) {
    Grid g(im.height(), im.width());
    for (int y = 0; y < im.height(); ++y)
      for (int x = 0; x < im.width(); ++x) g(y, x) = im.at(x, y, 0);
    return g;
  }
  return LuminanceGrid(im);
}

py::array GridArray(const Grid& g) {
  py::array_t<double> out({static_cast<ssize_t>(g.rows()), static_cast<ssize_t>(g.cols())});
  std::memcpy(out.mutable_data(), g.data(), sizeof(double) * g.size());
  return out;
}

}  // namespace

void BindRaySpace(py::module_& m) {
  LightFieldClass lf_class = LightFieldClassOf(m);
  lf_class.def(
      "epi",
      [](const PyLightField& l, std::optional<int> row, std::optional<int> v,
         std::optional<int> col, std::optional<int> u, std::optional<double> focus_disparity,
         double gradient, double u0) {
        EpiSlice slice;
        if (row && v && !col && !u) {
          slice = {EpiAxis::kSU, *row, *v};
        } else if (col && u && !row && !v) {
          slice = {EpiAxis::kTV, *col, *u};
        } else {
          throw py::value_error(
              "epi: give row= and v= (a row of cameras, an image row) or col= and u= (a column "
              "of cameras, an image column)");
        }
        const LightField& lf = *l.lf;
        if (!lf.grid()) throw py::value_error("epi: the light field is not a grid");
        const bool su = slice.axis == EpiAxis::kSU;
        const int lines = su ? lf.grid()->rows : lf.grid()->cols;
        const int pixels = su ? lf.height() : lf.width();
        if (slice.line < 0 || slice.line >= lines)
          ThrowValue(su ? "row" : "col", "expected 0.." + std::to_string(lines - 1) + ", got " +
                                             std::to_string(slice.line));
        if (slice.pixel < 0 || slice.pixel >= pixels)
          ThrowValue(su ? "v" : "u", "expected 0.." + std::to_string(pixels - 1) + ", got " +
                                         std::to_string(slice.pixel));
        Epi e;
        {
          py::gil_scoped_release release;
          e = ExtractEpi(*l.lf, slice);
          if (focus_disparity) {
            EpiFocus f;
            f.disparity = *focus_disparity;
            f.gradient = gradient;
            f.u0 = u0;
            e = ReparameterizeEpi(e, f);
          }
        }
        return EpiDict(std::move(e));
      },
      py::kw_only(), py::arg("row") = py::none(), py::arg("v") = py::none(),
      py::arg("col") = py::none(), py::arg("u") = py::none(),
      py::arg("focus_disparity") = py::none(), py::arg("gradient") = 0.0, py::arg("u0") = 0.0,
      R"(An epipolar-plane image (thesis Ch. 5), as `drlf epi`: row=T, v=V takes image row V of
every camera of grid row T (rows: cameras, columns: u); col=S, u=U image column U of grid column
S. Without focus_disparity the pixels are the views' stored codes (see `encoding`); with it the
EPI is reparameterized by the focal line d(u) = focus_disparity + gradient (u - u0) (Fig. 5-1c,
d): features of that disparity become vertical, float32 linear RGB. Returns a dict: image
(rows, W, C), s (camera-surface coordinate per row), cameras (index per row), reference_row.
OSError for a light field that is not a grid or a line outside it.)");

  m.def(
      "power_spectrum",
      [](const py::array& epi, bool window, bool log) {
        const Grid g = GridFrom(epi, "epi");
        SpectrumOptions o;
        o.window = window;
        const Grid p = PowerSpectrum(g, o);
        return GridArray(log ? Grid((1.0 + p).log10()) : p);
      },
      py::arg("epi"), py::kw_only(), py::arg("window") = true, py::arg("log") = false,
      R"(The centred power spectrum |fftshift(fft2(epi))|^2 of an EPI (Appendix A; FFTW), mean
removed, Hann window unless window=False; log=True gives log10(1 + power). epi: (rows, W)
luminance or (rows, W, 3) linear RGB (Rec. 709 luminance). Row j is k_s = (j - rows//2) / rows
cycles per camera, column i is k_u = (i - W//2) / W cycles per pixel. float64 (rows, W).)");
  m.def(
      "dominant_disparity",
      [](const py::array& power, double min_d, double max_d, double step) {
        auto p = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(power);
        if (!p || p.ndim() != 2) ThrowValue("power", "expected a 2-D power spectrum");
        if (!(step > 0) || !(max_d > min_d)) ThrowValue("step", "expected min < max and step > 0");
        Grid g(p.shape(0), p.shape(1));
        std::memcpy(g.data(), p.data(), sizeof(double) * g.size());
        return DominantDisparity(g, min_d, max_d, step);
      },
      py::arg("power"), py::arg("min_disparity") = -2.0, py::arg("max_disparity") = 2.0,
      py::arg("step") = 0.01, R"(The disparity whose spectral line k_s = d k_u holds the most of a
power spectrum's energy (a feature I(u, s) = g(u + d s) puts its spectrum on that line), searched
over [min_disparity, max_disparity] in steps, as `drlf spectrum` reports it.)");
}

}  // namespace drlf::python
