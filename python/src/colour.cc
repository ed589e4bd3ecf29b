// drlf.to_linear and drlf.to_srgb: the library's sRGB transfer functions and code tables
// (image/color.h) over NumPy arrays of any shape, so Python decodes a view exactly as a renderer
// does.

#include <cstring>

#include "common.h"
#include "drlf/image/color.h"

namespace drlf::python {

namespace {

std::string DtypeName(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

py::array_t<float> Map(const py::array& in, const auto& fn) {
  py::array_t<float> out(std::vector<ssize_t>(in.shape(), in.shape() + in.ndim()));
  float* o = out.mutable_data();
  const ssize_t n = out.size();
  using T = std::decay_t<decltype(*fn.first)>;
  const T* x = static_cast<const T*>(in.data());
  py::gil_scoped_release release;
  for (ssize_t i = 0; i < n; ++i) o[i] = fn.second(x[i]);
  return out;
}

py::array_t<float> ToLinear(const py::handle& values) {
  py::array a = py::array::ensure(values);
  if (!a) throw py::type_error("to_linear(): expected an array of sRGB values or codes");
  a = py::array::ensure(a, py::array::c_style);
  if (a.dtype().is(py::dtype::of<uint8_t>())) {
    const float* lut = SrgbU8ToLinearTable();
    return Map(a, std::make_pair(static_cast<const uint8_t*>(nullptr),
                                 [lut](uint8_t v) { return lut[v]; }));
  }
  if (a.dtype().is(py::dtype::of<uint16_t>())) {
    const float* lut = SrgbU16ToLinearTable();
    return Map(a, std::make_pair(static_cast<const uint16_t*>(nullptr),
                                 [lut](uint16_t v) { return lut[v]; }));
  }
  if (a.dtype().kind() != 'f')
    throw py::type_error(
        "to_linear(): expected uint8 or uint16 sRGB codes or float sRGB values in "
        "[0, 1], got " +
        DtypeName(a));
  const auto f = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
  return Map(f, std::make_pair(static_cast<const float*>(nullptr),
                               [](float v) { return SrgbToLinear(v); }));
}

py::array_t<float> ToSrgb(const py::handle& values) {
  py::array a = py::array::ensure(values);
  if (!a) throw py::type_error("to_srgb(): expected an array of linear values");
  if (a.dtype().kind() != 'f')
    throw py::type_error("to_srgb(): expected float linear values, got " + DtypeName(a) +
                         (a.dtype().kind() == 'u'
                              ? " codes, which are already encoded (a view of an 'srgb' light "
                                "field: show it as it is, or drlf.to_linear() it first)"
                              : ""));
  const auto f = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
  return Map(f, std::make_pair(static_cast<const float*>(nullptr),
                               [](float v) { return LinearToSrgb(v); }));
}

}  // namespace

void BindColour(py::module_& m) {
  m.def("to_linear", &ToLinear, py::arg("values"),
        R"(Decodes sRGB to linear light (IEC 61966-2-1), as drlf decodes views: uint8 and uint16
codes through the library's tables (what a renderer samples, exactly), float values in [0, 1]
(clamped). Any shape; returns float32. TypeError for other dtypes (signed integers, bools).)");
  m.def("to_srgb", &ToSrgb, py::arg("linear"),
        R"(Encodes linear light (float, any shape) with the sRGB transfer function (IEC 61966-2-1),
as drlf encodes its output: values clipped to [0, 1], float32 in [0, 1], ready for matplotlib's
imshow. TypeError for integer input: integer codes are already encoded (drlf.to_linear decodes
them).)");
}

}  // namespace drlf::python
