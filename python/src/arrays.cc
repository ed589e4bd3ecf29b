// Light fields from NumPy arrays and as one: LightField.from_arrays, LightField.array (a 5-D view,
// zero-copy where the views lie evenly spaced in memory) and lf[r, c].

#include <cmath>
#include <cstring>
#include <vector>

#include "common.h"

namespace drlf::python {

namespace {

// What a view array holds: the pixel format its dtype maps to without a conversion, if any.
std::optional<PixelFormat> ExactFormat(const py::array& a) {
  if (a.dtype().is(py::dtype::of<uint8_t>())) return PixelFormat::kU8;
  if (a.dtype().is(py::dtype::of<uint16_t>())) return PixelFormat::kU16;
  if (a.dtype().is(py::dtype::of<float>())) return PixelFormat::kF32;
  return std::nullopt;
}

// The views of `views` as (rows, cols) of (H, W, C) arrays: a 5-D (or, one channel, 4-D) array
// sliced without a copy, or a list of rows of arrays.
std::vector<std::vector<py::array>> ViewGrid(const py::handle& views) {
  std::vector<std::vector<py::array>> grid;
  auto as_view = [](py::object o, const std::string& where) {
    py::array a = py::array::ensure(o);
    if (!a) ThrowValue("views", where + ": expected an (H, W, C) array");
    if (a.ndim() == 2) a = a.attr("reshape")(a.shape(0), a.shape(1), 1);
    if (a.ndim() != 3)
      ThrowValue("views", where + ": expected an (H, W) or (H, W, C) array, got " +
                              std::to_string(a.ndim()) + " dimensions");
    return a;
  };
  if (py::isinstance<py::array>(views)) {
    py::array a = py::reinterpret_borrow<py::array>(views);
    if (a.ndim() == 4) a = a.attr("reshape")(a.shape(0), a.shape(1), a.shape(2), a.shape(3), 1);
    if (a.ndim() != 5)
      ThrowValue("views", "expected a (rows, cols, H, W, C) or (rows, cols, H, W) array, got " +
                              std::to_string(a.ndim()) + " dimensions");
    for (ssize_t r = 0; r < a.shape(0); ++r) {
      grid.emplace_back();
      for (ssize_t c = 0; c < a.shape(1); ++c)
        grid.back().push_back(as_view(a[py::make_tuple(r, c)], "view"));
    }
  } else if (py::isinstance<py::sequence>(views) && !py::isinstance<py::str>(views)) {
    const auto rows = py::reinterpret_borrow<py::sequence>(views);
    for (size_t r = 0; r < rows.size(); ++r) {
      const py::object row = rows[r];
      if (!py::isinstance<py::sequence>(row) || py::isinstance<py::array>(row) ||
          py::isinstance<py::str>(row))
        ThrowValue("views", "expected a list of rows, each a list of (H, W, C) arrays; row " +
                                std::to_string(r) + " is " +
                                py::repr(row.get_type()).cast<std::string>());
      grid.emplace_back();
      const auto cols = py::reinterpret_borrow<py::sequence>(row);
      for (size_t c = 0; c < cols.size(); ++c)
        grid.back().push_back(
            as_view(cols[c], "view (" + std::to_string(r) + ", " + std::to_string(c) + ")"));
    }
  } else {
    throw py::type_error(
        "from_arrays(): views: expected a (rows, cols, H, W, C) array or a list "
        "of rows of (H, W, C) arrays, got " +
        py::repr(views.get_type()).cast<std::string>());
  }
  if (grid.empty() || grid[0].empty()) ThrowValue("views", "expected at least one view");
  for (size_t r = 0; r < grid.size(); ++r)
    if (grid[r].size() != grid[0].size())
      ThrowValue("views", "row " + std::to_string(r) + " has " + std::to_string(grid[r].size()) +
                              " views, row 0 has " + std::to_string(grid[0].size()));
  if (grid.size() > 4096 || grid[0].size() > 4096)
    ThrowValue("views", "expected at most 4096 rows and columns");
  return grid;
}

// The image of one view array: the array's own pixels (Image::View, kept alive by a reference to
// the array) when its dtype is uint8, uint16 or float32 and it is C-contiguous; else a copy (a
// strided array's codes or values as they are, other floats as float32).
Image ViewImage(const py::array& a, ColorEncoding encoding, const std::string& where) {
  const int h = static_cast<int>(a.shape(0)), w = static_cast<int>(a.shape(1));
  const int c = static_cast<int>(a.shape(2));
  if (h < 1 || w < 1 || c < 1 || c > 4)
    ThrowValue("views", where + ": expected H, W >= 1 and 1 to 4 channels, got " +
                            std::to_string(h) + "x" + std::to_string(w) + "x" + std::to_string(c));
  const char kind = a.dtype().kind();
  const std::optional<PixelFormat> f = ExactFormat(a);
  if (!f && kind != 'f')
    throw py::type_error("from_arrays(): views: expected uint8, uint16 or float arrays, got " +
                         py::str(a.dtype()).cast<std::string>());
  if (f && (a.flags() & py::array::c_style)) {
    // One reference to the array per view; released with the GIL held (the light field may be
    // freed by whichever thread lets go of it last).
    auto* keep = new py::object(a);
    std::shared_ptr<void> owner(keep, [](void* p) {
      py::gil_scoped_acquire gil;
      delete static_cast<py::object*>(p);
    });
    return Image::View(w, h, c, *f, encoding, std::move(owner), const_cast<void*>(a.data()));
  }
  // A copy: of a strided array's codes or values as they are, or of other floats as float32.
  Image image(w, h, c, f ? *f : PixelFormat::kF32, encoding);
  const py::array dense =
      f ? py::array::ensure(a, py::array::c_style)
        : py::array(py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a));
  std::memcpy(image.raw(), dense.data(), image.size_bytes());
  return image;
}

Projection GivenProjection(const py::handle& projections, int rows, int cols, int r, int c) {
  auto p = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(projections);
  const bool grid_shape = p && p.ndim() == 4 && p.shape(0) == rows && p.shape(1) == cols &&
                          p.shape(2) == 3 && p.shape(3) == 4;
  const bool flat_shape =
      p && p.ndim() == 3 && p.shape(0) == rows * cols && p.shape(1) == 3 && p.shape(2) == 4;
  if (!grid_shape && !flat_shape)
    ThrowValue("projections", "expected a (" + std::to_string(rows) + ", " + std::to_string(cols) +
                                  ", 3, 4) or (" + std::to_string(rows * cols) +
                                  ", 3, 4) array of pixel_from_world matrices");
  const double* m = p.data() + 12 * (static_cast<ssize_t>(r) * cols + c);
  Mat34 P;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) {
      P(i, k) = m[4 * i + k];
      if (!std::isfinite(P(i, k)))
        ThrowValue("projections", "camera (" + std::to_string(r) + ", " + std::to_string(c) +
                                      ") has a non-finite entry");
    }
  try {
    return Projection(P);
  } catch (const std::invalid_argument& e) {
    ThrowValue("projections",
               "camera (" + std::to_string(r) + ", " + std::to_string(c) + "): " + e.what());
  }
}

double PositiveNumber(const py::handle& v, const std::string& what, const char* expected) {
  if (py::isinstance<py::bool_>(v) ||
      !(py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v) ||
        py::hasattr(v, "__float__")))
    throw py::type_error("from_arrays(): " + what + ": expected a number, got " +
                         py::repr(v.get_type()).cast<std::string>());
  const double x = v.cast<double>();
  if (!std::isfinite(x) || x <= 0)
    ThrowValue(what,
               std::string("expected ") + expected + ", got " + py::repr(v).cast<std::string>());
  return x;
}

std::shared_ptr<PyLightField> FromArrays(const py::object& views, const py::object& baseline,
                                         const py::object& focal_length,
                                         const py::object& projections,
                                         const std::optional<std::string>& encoding_name) {
  const auto grid_of_arrays = ViewGrid(views);
  const int rows = static_cast<int>(grid_of_arrays.size());
  const int cols = static_cast<int>(grid_of_arrays[0].size());
  const py::array& first = grid_of_arrays[0][0];
  const bool integer = ExactFormat(first) && ExactFormat(first) != PixelFormat::kF32;
  ColorEncoding encoding = integer ? ColorEncoding::kSRGB : ColorEncoding::kLinear;
  if (encoding_name) {
    if (*encoding_name == "srgb")
      encoding = ColorEncoding::kSRGB;
    else if (*encoding_name == "linear")
      encoding = ColorEncoding::kLinear;
    else
      ThrowValue("encoding", "expected 'srgb' or 'linear', got '" + *encoding_name + "'");
  }
  if (!projections.is_none() && (!baseline.is_none() || !focal_length.is_none()))
    throw py::type_error("from_arrays(): give projections, or baseline and focal_length, not both");
  const double spacing =
      baseline.is_none() ? 1.0 : PositiveNumber(baseline, "baseline", "a camera spacing > 0");
  const std::optional<double> focal =
      focal_length.is_none() ? std::nullopt
                             : std::optional<double>(PositiveNumber(
                                   focal_length, "focal_length", "a focal length in pixels > 0"));

  std::vector<DataCamera> cameras;
  const GridShape grid{rows, cols};
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const py::array& a = grid_of_arrays[r][c];
      const std::string where = "view (" + std::to_string(r) + ", " + std::to_string(c) + ")";
      if (!a.dtype().is(first.dtype()))
        ThrowValue("views", where + " is " + py::str(a.dtype()).cast<std::string>() +
                                ", view (0, 0) " + py::str(first.dtype()).cast<std::string>());
      for (int k = 0; k < 3; ++k)
        if (a.shape(k) != first.shape(k))
          ThrowValue("views", where + " is " + std::to_string(a.shape(0)) + "x" +
                                  std::to_string(a.shape(1)) + "x" + std::to_string(a.shape(2)) +
                                  ", view (0, 0) " + std::to_string(first.shape(0)) + "x" +
                                  std::to_string(first.shape(1)) + "x" +
                                  std::to_string(first.shape(2)));
      DataCamera cam;
      cam.image = ViewImage(a, encoding, where);
      cam.grid = GridIndex{r, c};
      cam.name = where;
      if (!projections.is_none()) {
        cam.projection = GivenProjection(projections, rows, cols, r, c);
      } else {
        // The shift-only grid of the loaders (ShiftOnlyProjection), with the camera spacing and
        // focal length given.
        Mat3 K, R;
        Vec3 t;
        ShiftOnlyProjection(r, c, grid, cam.image.width(), cam.image.height())
            .Decompose(&K, &R, &t);
        if (focal) K(0, 0) = K(1, 1) = *focal;
        cam.projection = Projection::FromKRt(K, R, spacing * t);
      }
      cameras.push_back(std::move(cam));
    }
  auto out = std::make_shared<PyLightField>();
  LightField lf(std::move(cameras), grid);
  lf.set_calibrated(!projections.is_none());
  lf.set_source_format("arrays");
  LightFieldProvenance& p = lf.provenance;
  p.grid = {Origin::kGiven, "the arrays' (rows, cols)"};
  if (projections.is_none()) {
    p.positions = {Origin::kGiven, fmt::format("a grid of spacing {:g}", spacing)};
    p.intrinsics = focal ? Provenance{Origin::kGiven, fmt::format("f = {:g} px", *focal)}
                         : Provenance{Origin::kGuessed,
                                      fmt::format("shift-only, f = max(width, height) = {} px",
                                                  std::max(lf.width(), lf.height()))};
  } else {
    p.positions = p.intrinsics = {Origin::kGiven, "the projections given"};
  }
  out->lf = std::make_shared<const LightField>(std::move(lf));
  return out;
}

// The views' spacing in memory when camera i's pixels start at camera 0's plus i times it (a
// cache, or from_arrays of one array), else nullopt.
std::optional<ssize_t> EvenSpacing(const LightField& lf) {
  const auto* base = static_cast<const uint8_t*>(lf.camera(0).image.raw());
  const ssize_t step =
      lf.size() > 1 ? static_cast<const uint8_t*>(lf.camera(1).image.raw()) - base : 0;
  for (size_t i = 0; i < lf.size(); ++i)
    if (static_cast<const uint8_t*>(lf.camera(i).image.raw()) != base + step * ssize_t(i))
      return std::nullopt;
  return step;
}

py::array Array(const py::object& self) {
  const auto& l = self.cast<const PyLightField&>();
  const LightField& lf = *l.lf;
  const auto& g = lf.grid();
  if (!g || static_cast<size_t>(g->rows) * g->cols != lf.size())
    ThrowValue("array", "needs a full grid of cameras; this light field has " +
                            std::to_string(lf.size()) + " cameras" +
                            (g ? " on a " + std::to_string(g->rows) + "x" +
                                     std::to_string(g->cols) + " grid with absent cells"
                               : " and no grid") +
                            " (use lf.views)");
  const Image& im0 = lf.camera(0).image;
  const py::array first = ImageView(im0, self);
  const ssize_t bpc = BytesPerChannel(im0.format());
  std::vector<ssize_t> shape = {g->rows, g->cols, im0.height(), im0.width(), im0.channels()};
  const bool same_format = std::all_of(lf.cameras().begin(), lf.cameras().end(), [&](auto& c) {
    return c.image.format() == im0.format() && c.image.channels() == im0.channels();
  });
  if (!same_format) ThrowValue("array", "the views differ in pixel format or channels");
  if (const auto step = EvenSpacing(lf)) {
    const std::vector<ssize_t> strides = {
        *step * g->cols, *step, bpc * im0.width() * im0.channels(), bpc * im0.channels(), bpc};
    py::array a(first.dtype(), shape, strides, im0.raw(), self);
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return a;
  }
  // Views decoded one by one live in buffers of their own: one copy, read-only like the view.
  py::array a(first.dtype(), shape);
  auto* dst = static_cast<uint8_t*>(a.mutable_data());
  for (const DataCamera& c : lf.cameras()) {
    std::memcpy(dst, c.image.raw(), c.image.size_bytes());
    dst += c.image.size_bytes();
  }
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::object GetItem(const py::object& self, const py::object& key) {
  const auto& l = self.cast<const PyLightField&>();
  if (py::isinstance<py::tuple>(key) && py::len(key) == 2 && IsInteger(key[py::int_(0)]) &&
      IsInteger(key[py::int_(1)]) && l.lf->grid()) {
    // lf[r, c]: one view, always without a copy; negative indices count from the end.
    const auto& g = *l.lf->grid();
    long r = key[py::int_(0)].cast<long>(), c = key[py::int_(1)].cast<long>();
    if (r < 0) r += g.rows;
    if (c < 0) c += g.cols;
    if (r < 0 || r >= g.rows || c < 0 || c >= g.cols)
      throw py::index_error("camera (" + py::str(key[py::int_(0)]).cast<std::string>() + ", " +
                            py::str(key[py::int_(1)]).cast<std::string>() + ") outside the " +
                            std::to_string(g.rows) + "x" + std::to_string(g.cols) + " grid");
    const int i = l.lf->CameraAt(static_cast<int>(r), static_cast<int>(c));
    if (i < 0)
      throw py::index_error("camera (" + std::to_string(r) + ", " + std::to_string(c) +
                            ") is absent from this light field");
    return ImageView(l.lf->camera(i).image, self);
  }
  // Anything else indexes the 5-D array (rows, cols, H, W, C).
  return Array(self)[key];
}

}  // namespace

void DefLightFieldArrays(LightFieldClass& c) {
  c.def(py::init([](const py::args&, const py::kwargs&) -> std::shared_ptr<PyLightField> {
          throw py::type_error(
              "LightField(): open one with drlf.open(path), or make one of arrays with "
              "drlf.LightField.from_arrays(views, ...)");
        }),
        "LightField is not constructed directly: drlf.open(path) reads one, "
        "LightField.from_arrays(views) makes one of NumPy arrays (TypeError).");
  c.def_static("from_arrays", &FromArrays, py::arg("views"), py::kw_only(),
               py::arg("baseline") = py::none(), py::arg("focal_length") = py::none(),
               py::arg("projections") = py::none(), py::arg("encoding") = py::none(),
               R"(A light field made in memory from arrays, without a copy where the dtype allows.

views: a (rows, cols, H, W, C) array ((rows, cols, H, W) for one channel), or a list of rows,
each a list of (H, W, C) arrays. uint8 and uint16 arrays hold codes, float arrays values;
encoding: 'srgb' (the default for integers) or 'linear' (the default for floats).
C-contiguous uint8, uint16 and float32 views are used where they lie (the light field keeps the
array alive and shares its memory: changing the array changes the light field); other floats
are converted to float32 copies.
The cameras: projections, a (rows, cols, 3, 4) or (rows * cols, 3, 4) array of pixel_from_world
matrices (a calibrated light field), or a shift-only grid as drlf reads plain grids: camera
(r, c) at ((c - (cols - 1) / 2) * baseline, (r - (rows - 1) / 2) * baseline, 0) looking down +z,
focal_length pixels (default max(H, W)), the principal point at the image centre. baseline is
the camera spacing in world units (default 1).
ValueError naming the argument for a bad shape or value, TypeError for a wrong type.)");
  c.def_property_readonly("array", &Array,
                          R"(The views as one read-only (rows, cols, H, W, C) array of the stored
codes (see `encoding`). Zero-copy when the views lie evenly spaced in memory, as in a
memory-mapped .drlfcache and a light field from_arrays of one C-contiguous array (then
np.shares_memory(lf.array, lf.view(0))); a light field decoded from image files holds each view
in a buffer of its own, and lf.array is then a copy, made on each access (write_cache() and open
the cache for the zero-copy array, or index views with lf[r, c], which never copies). ValueError
for a light field without a full grid.)");
  c.def("__getitem__", &GetItem, py::arg("key"),
        R"(lf[r, c]: the view of grid camera (r, c), read-only and without a copy (negative
indices count from the end; IndexError outside the grid). Any other key indexes lf.array.)");
}

}  // namespace drlf::python
