// drlf.open, drlf.LightField and its cameras, the cache, images and the built-in sample.

#include <pybind11/eigen.h>

#include <filesystem>

#include "common.h"
#include "drlf/image/image_io.h"
#include "drlf/lightfield/cache.h"
#include "drlf/lightfield/focus_range.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/synth/synthetic.h"

namespace drlf::python {

namespace fs = std::filesystem;

namespace {

// The loader options drlf.open takes, as the command line's loader flags set them.
LoadOptions LoadOptionsFrom(const py::dict& kw) {
  LoadOptions o;
  o.show_progress = false;
  for (const auto& [key, value] : kw) {
    const std::string k = key.cast<std::string>();
    if (k == "format") {
      const std::string name = value.cast<std::string>();
      const auto f = ParseLightFieldFormat(name);
      if (!f) ThrowValue("format", "expected " + LightFieldFormatNames() + ", got '" + name + "'");
      o.format = *f;
    } else if (k == "grid") {
      if (value.is_none()) continue;
      int rows = 0, cols = 0;
      if (py::isinstance<py::str>(value)) {
        const std::string s = value.cast<std::string>();
        if (std::sscanf(s.c_str(), "%dx%d", &rows, &cols) != 2)
          ThrowValue("grid", "expected 'ROWSxCOLS' or (rows, cols), got '" + s + "'");
      } else {
        const auto t = value.cast<std::pair<int, int>>();
        rows = t.first;
        cols = t.second;
      }
      if (rows < 1 || cols < 1 || rows > 4096 || cols > 4096)
        ThrowValue("grid", "expected rows and columns in 1..4096, got " + std::to_string(rows) +
                               "x" + std::to_string(cols));
      o.grid = GridShape{rows, cols};
    } else if (k == "pattern") {
      o.pattern = value.cast<std::string>();
    } else if (k == "progress") {
      o.show_progress = value.cast<bool>();
    } else if (k == "data_fov") {  // pose lists: the library checks it (data_cameras.fov_deg)
      if (!value.is_none()) o.fov_deg = value.cast<double>();
    } else if (k == "downscale") {  // LLFF: images_K
      if (value.is_none()) continue;
      const int d = value.cast<int>();
      if (d < 2 || d > 64) ThrowValue("downscale", "expected 2..64, got " + std::to_string(d));
      o.downscale = d;
    } else {
      throw py::type_error("open() got an unexpected keyword argument '" + k +
                           "' (loader options: format, grid, pattern, progress)");
    }
  }
  return o;
}

py::object Warnings() { return py::module_::import("warnings"); }

py::dict ProvenanceDict(const LightFieldProvenance& p) {
  py::dict d;
  auto one = [](const Provenance& q) { return py::make_tuple(ToString(q.origin), q.detail); };
  d["grid"] = one(p.grid);
  d["positions"] = one(p.positions);
  d["intrinsics"] = one(p.intrinsics);
  d["baseline"] = one(p.baseline);
  d["disparity_range"] = one(p.disparity_range);
  d["default_focus"] = one(p.default_focus);
  d["notes"] = p.notes;
  return d;
}

std::shared_ptr<PyLightField> Open(const fs::path& fspath, const py::kwargs& kw) {
  const std::string path = fspath.string();
  py::dict options(kw);
  const LoadOptions o = LoadOptionsFrom(options);
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    const std::string text = path + ": no such file or folder (the light field to read)";
    PyErr_SetString(PyExc_FileNotFoundError, text.c_str());
    throw py::error_already_set();
  }
  auto out = std::make_shared<PyLightField>();
  {
    py::gil_scoped_release release;
    out->lf = std::make_shared<const LightField>(LoadLightField(path, o));
  }
  out->path = path;
  out->options = options;
  const LightField& lf = *out->lf;
  if (!lf.cameras().empty() && lf.camera(0).image.is_view()) {
    // LoadLightField memory-maps a cache given directly or lying beside a folder's manifest.
    out->cache = IsLightFieldCache(path) ? path : (fs::path(path) / kCacheFileName).string();
  }
  if (lf.provenance.grid.origin == Origin::kGuessed)
    Warnings().attr("warn")(path + ": " + lf.provenance.grid.detail +
                            "; give grid=(rows, cols) to override");
  return out;
}

struct PyCamera {
  std::shared_ptr<const LightField> lf;
  int index = 0;
  const DataCamera& cam() const { return lf->camera(index); }
};

// DisparityModel, CameraSurface and Camera: the geometry a LightField hands out.
void BindGeometry(py::module_& m) {
  py::class_<DisparityModel>(m, "DisparityModel", R"(The relation d = alpha q + beta between
disparity d (pixels per camera spacing, HCI sign) and the inverse distance q = 1/z of a plane
parallel to the camera surface (docs/conventions.md).)")
      .def_readonly("alpha", &DisparityModel::alpha, "Pixels of disparity per unit of 1/z.")
      .def_readonly("beta", &DisparityModel::beta, "Disparity of the plane at infinity.")
      .def("depth_from_disparity", &DisparityModel::DepthFromDisparity, py::arg("disparity"),
           "Depth z (world units along the normal) of the plane of this disparity; inf at q = 0.")
      .def("disparity_from_depth", &DisparityModel::DisparityFromDepth, py::arg("depth"),
           "Disparity of the plane at depth z (inf: the plane at infinity).")
      .def("__repr__", [](const DisparityModel& d) {
        return "DisparityModel(alpha=" + py::repr(py::float_(d.alpha)).cast<std::string>() +
               ", beta=" + py::repr(py::float_(d.beta)).cast<std::string>() + ")";
      });

  py::class_<CameraSurface>(m, "CameraSurface", R"(The camera surface C: the plane
origin + s * s_axis + t * t_axis; |s_axis| = |t_axis| = one camera spacing (thesis Ch. 3).)")
      .def_property_readonly("origin", &CameraSurface::origin, "World point at (s, t) = (0, 0).")
      .def_property_readonly("s_axis", &CameraSurface::s_axis, "One camera spacing along s.")
      .def_property_readonly("t_axis", &CameraSurface::t_axis, "One camera spacing along t.")
      .def_property_readonly("normal", &CameraSurface::normal,
                             "Unit normal, oriented towards the scene.")
      .def("world_from_st", &CameraSurface::world_from_st, py::arg("st"),
           "World point of camera-surface coordinates (s, t).")
      .def("st_from_world", &CameraSurface::st_from_world, py::arg("p_world"),
           "Camera-surface coordinates of the orthogonal projection of a world point.");

  py::class_<PyCamera>(m, "Camera", "One data camera D(s, t) of a light field.")
      .def_property_readonly(
          "index", [](const PyCamera& c) { return c.index; }, "Index in LightField.cameras.")
      .def_property_readonly(
          "name", [](const PyCamera& c) { return c.cam().name; }, "Source file or label.")
      .def_property_readonly(
          "grid",
          [](const PyCamera& c) -> py::object {
            if (!c.cam().grid) return py::none();
            return py::make_tuple(c.cam().grid->row, c.cam().grid->col);
          },
          "(row, col) in the grid, or None.")
      .def_property_readonly(
          "st", [](const PyCamera& c) -> Vec2 { return c.cam().st; },
          "Position (s, t) on the camera surface, in camera spacings.")
      .def_property_readonly(
          "P", [](const PyCamera& c) -> Mat34 { return c.cam().pixel_from_world(); },
          "The 3x4 projection pixel_from_world (float64).")
      .def_property_readonly(
          "centre", [](const PyCamera& c) -> Vec3 { return c.cam().centre(); },
          "Camera centre in world coordinates.")
      .def("__repr__", [](const PyCamera& c) {
        return "<drlf.Camera " + std::to_string(c.index) + " '" + c.cam().name + "'>";
      });
}

constexpr const char* kLightFieldDoc = R"(A loaded light field
(thesis Ch. 3): data cameras D(s, t) on a camera surface, each with its image and projection.

Open one with drlf.open(path). Views are read-only NumPy arrays onto the library's own storage
(for a .drlfcache, onto the memory-mapped file): no copy is made, and each array keeps the light
field alive.)";

// The LightField's read-only description: where it came from, its size, grid and geometry.
void DefLightFieldProperties(LightFieldClass& c) {
  c.def_property_readonly(
       "path", [](const PyLightField& l) { return l.path; }, "What drlf.open was given.")
      .def_property_readonly(
          "cache",
          [](const PyLightField& l) -> py::object {
            return l.cache.empty() ? py::object(py::none()) : py::object(py::str(l.cache));
          },
          "The .drlfcache the views are memory-mapped from, or None when they were decoded.")
      .def_property_readonly(
          "format", [](const PyLightField& l) { return l.lf->source_format(); },
          "Where the data came from: 'stanford', 'hci', 'grid', 'manifest', ...")
      .def(
          "__len__", [](const PyLightField& l) { return l.lf->size(); }, "Number of cameras.")
      .def_property_readonly(
          "width", [](const PyLightField& l) { return l.lf->width(); }, "View width in pixels.")
      .def_property_readonly(
          "height", [](const PyLightField& l) { return l.lf->height(); }, "View height in pixels.")
      .def_property_readonly(
          "grid",
          [](const PyLightField& l) -> py::object {
            if (!l.lf->grid()) return py::none();
            return py::make_tuple(l.lf->grid()->rows, l.lf->grid()->cols);
          },
          "(rows, cols) of the camera grid, or None for an unstructured set.")
      .def_property_readonly(
          "calibrated", [](const PyLightField& l) { return l.lf->calibrated(); },
          "Whether the cameras come from a calibration (metric) or were assumed (shift-only).")
      .def_property_readonly(
          "surface", [](const PyLightField& l) { return l.lf->surface(); },
          "The camera surface C (CameraSurface).")
      .def_property_readonly(
          "disparity_model", [](const PyLightField& l) { return l.lf->disparity_model(); },
          "The DisparityModel d = alpha / z + beta.")
      .def_property_readonly(
          "depth_range",
          [](const PyLightField& l) -> py::object {
            if (!l.lf->depth_range) return py::none();
            return py::make_tuple(l.lf->depth_range->first, l.lf->depth_range->second);
          },
          "(near, far) scene depths the data set states, or None.")
      .def_property_readonly(
          "focus_range",
          [](const PyLightField& l) {
            const FocusRange r = SuggestFocusRange(*l.lf);
            return py::make_tuple(r.near_disparity, r.far_disparity);
          },
          "The suggested focus range (near, far) in disparity, as `drlf info` prints it.")
      .def_property_readonly(
          "centre_camera", [](const PyLightField& l) { return l.lf->CentreCamera(); },
          "Index of the camera nearest the centre of the camera surface (the reference view).")
      .def_property_readonly(
          "provenance", [](const PyLightField& l) { return ProvenanceDict(l.lf->provenance); },
          "Where the grid, positions, intrinsics, baseline, depth range and default view came "
          "from: {quantity: (origin, detail)} and 'notes'.")
      .def_property_readonly(
          "encoding",
          [](const PyLightField& l) {
            return l.lf->size() && l.lf->camera(0).image.encoding() == ColorEncoding::kSRGB
                       ? "srgb"
                       : "linear";
          },
          "How the view arrays' values are encoded: 'srgb' (8/16-bit codes) or 'linear'.")
      .def_property_readonly(
          "cameras",
          [](const PyLightField& l) {
            py::list out;
            for (size_t i = 0; i < l.lf->size(); ++i)
              out.append(PyCamera{l.lf, static_cast<int>(i)});
            return out;
          },
          "The data cameras (list of Camera), in row-major grid order for grids.");
}

// Its views (without a copy), a scaled copy, the cache writer and pickling.
void DefLightFieldMethods(LightFieldClass& c) {
  c.def(
       "camera_index",
       [](const PyLightField& l, const py::object& ref) {
         return CameraIndex(*l.lf, ref, "camera");
       },
       py::arg("camera"),
       "Index of a camera named by an index, (row, col) or 'R,C'; ValueError if none.")
      .def(
          "view",
          [](const py::object& self, const py::object& ref) {
            const auto& l = self.cast<const PyLightField&>();
            const int i = CameraIndex(*l.lf, ref, "camera");
            return ImageView(l.lf->camera(i).image, self);
          },
          py::arg("camera"), R"(The image of one camera (an index, (row, col) or 'R,C') as a
read-only (H, W, C) array of the stored codes (uint8/uint16 sRGB, or float32 linear; see
`encoding`), without a copy: its base is this LightField.)")
      .def_property_readonly(
          "views",
          [](const py::object& self) {
            const auto& l = self.cast<const PyLightField&>();
            py::list out;
            for (const DataCamera& c : l.lf->cameras()) out.append(ImageView(c.image, self));
            return out;
          },
          "Every camera's image as read-only arrays without a copy (list; see view()).")
      .def(
          "with_data_focal_scale",
          [](const PyLightField& l, double scale) {
            PyLightField out;
            try {
              out.lf = ScaleDataFocalLengths(l.lf, scale);
              out.data_focal_scale = l.data_focal_scale * scale;
            } catch (const ParameterError& e) {
              throw std::invalid_argument("scale: " + e.message());
            }
            return out;
          },
          py::arg("scale"), R"(Section 9.2: the light field with every data camera's focal length
times scale about its principal point (`drlf render --data-focal-scale`, a view file's
data_cameras.focal_scale), for sets whose focal length is a guess such as plain grids. The
pixels are shared, not copied. It is a light field made in memory: write_cache() it to pickle
it. Scaling a scaled light field multiplies the factors; views whose data_cameras.focal_scale
differs from the light field's factor raise ValueError. ValueError unless 0.01 <= scale <= 100.)")
      .def(
          "write_cache",
          [](const PyLightField& l, const fs::path& path, bool overwrite) {
            py::gil_scoped_release release;
            WriteLightFieldCache(*l.lf, path, overwrite);
          },
          py::arg("path"), py::arg("overwrite") = false, R"(Writes the decoded views to a
.drlfcache file (atomically), which drlf.open memory-maps instead of decoding again.)")
      .def("__repr__",
           [](const PyLightField& l) {
             std::string grid = l.lf->grid() ? std::to_string(l.lf->grid()->rows) + "x" +
                                                   std::to_string(l.lf->grid()->cols)
                                             : std::to_string(l.lf->size());
             const std::string where = l.path.empty() ? "in memory" : "'" + l.path + "'";
             return "<drlf.LightField " + where + " " + grid + " views of " +
                    std::to_string(l.lf->width()) + "x" + std::to_string(l.lf->height()) + " (" +
                    l.lf->source_format() + (l.cache.empty() ? "" : ", memory-mapped") + ")>";
           })
      .def("__reduce__", [](const PyLightField& l) {
        // Pickled by name: a worker reopens it (memory-mapping a cache costs next to nothing).
        if (l.path.empty())
          throw py::type_error("a LightField made in memory cannot be pickled; write_cache() it");
        return py::make_tuple(py::module_::import("drlf").attr("_reopen"),
                              py::make_tuple(l.cache.empty() ? l.path : l.cache,
                                             l.cache.empty() ? l.options : py::dict()));
      });
}

// drlf.open, read_image, write_image and synth.
void BindFunctions(py::module_& m) {
  m.def("open", &Open, py::arg("path"), R"(Opens a light field, as `drlf LF ...` reads one.

path: a folder (Stanford, HCI, old HCI, light-field-renderer, plain grid, or one holding
lightfield.json), a lightfield.json, an HDF5 file, a quilt, or a .drlfcache (memory-mapped; a
folder with lightfield.drlfcache beside its manifest is memory-mapped too).
Posed captures: an LLFF folder (poses_bounds.npy), a COLMAP project (sparse/0) or a pose list
(poses/*.json; give data_fov). Loader options (keywords): format ('auto', 'manifest',
'stanford', 'hci', 'hci2013', 'lfr', 'grid', 'quilt', 'llff', 'colmap', 'poses'), grid
('ROWSxCOLS' or (rows, cols)) and pattern (a glob) for plain grids, data_fov (pose lists: the
cameras' horizontal field of view, degrees), downscale (LLFF: open images_K), progress (a
progress bar on stderr while decoding; default False).
Raises FileNotFoundError when path does not exist, OSError for unreadable or malformed data,
ValueError for a bad option.)");
  m.def(
      "read_image",
      [](const fs::path& path, bool linear) {
        Image image;
        {
          py::gil_scoped_release release;
          ReadOptions o;
          o.force_rgb = false;
          image = ReadImage(path, o);
          if (linear) image = image.ToLinearFloat();
        }
        return TakeImage(std::move(image));
      },
      py::arg("path"), py::arg("linear") = true, R"(Reads an image file (PNG, JPEG, TIFF, EXR,
PFM, ...). linear: as float32 linear light (sRGB files decoded); else the stored codes. One-channel
images (depth and disparity maps) come back as (H, W), others as (H, W, C). PFM rows are put top
to bottom. OSError naming the file when it cannot be read.)");
  m.def(
      "write_image",
      [](const fs::path& path, const py::array& array, int bits, bool overwrite) {
        // Integer arrays are sRGB codes (as lf.view gives them), written as they are; floats are
        // linear light.
        const char kind = array.dtype().kind();
        if (kind != 'f' && !array.dtype().is(py::dtype::of<uint8_t>()) &&
            !array.dtype().is(py::dtype::of<uint16_t>()))
          throw py::type_error(
              "write_image(): image: expected float linear values or uint8 / "
              "uint16 sRGB codes, got " +
              py::str(array.dtype()).cast<std::string>());
        Image image = kind == 'f' ? FloatImageFromArray(array, "image")
                                  : ImageFromArray(array, "image", ColorEncoding::kSRGB);
        WriteOptions o;
        o.bits = bits;
        o.overwrite = overwrite;
        py::gil_scoped_release release;
        WriteImage(path, image, o);
      },
      py::arg("path"), py::arg("image"), py::arg("bits") = 8, py::arg("overwrite") = false,
      R"(Writes an image (H, W) or (H, W, C) atomically; the format follows the extension
(PNG/JPEG/TIFF are sRGB-encoded with `bits` 8 or 16, EXR and PFM hold linear float).
image: float values are linear light (a render); uint8 and uint16 values are sRGB codes, already
encoded (a view of an 'srgb' light field), and an 8-bit file gets the same codes back, so
write_image('v.png', lf.view(0)) writes the view as stored. TypeError for other dtypes;
FileExistsError when the file exists and not overwrite.)");

  m.def(
      "synth",
      [](const fs::path& path, const std::string& scene, int rows, int cols,
         std::pair<int, int> size, int supersample, bool overwrite, const std::string& layout,
         uint32_t seed) {
        SyntheticOptions s;
        s.layout = kCameraLayoutNames.Parse(layout, "layout");
        s.seed = seed;
        s.rows = rows;
        s.cols = cols;
        s.width = size.first;
        s.height = size.second;
        s.supersample = supersample;
        s.show_progress = false;
        s.scene = kSceneKindNames.Parse(scene, "scene");
        if (rows < 1 || cols < 1 || rows > 64 || cols > 64)
          ThrowValue("rows", "expected rows and cols in 1..64");
        if (size.first < 1 || size.second < 1 || size.first > 4096 || size.second > 4096)
          ThrowValue("size", "expected a width and height in 1..4096");
        if (supersample < 1 || supersample > 8) ThrowValue("supersample", "expected 1..8");
        py::gil_scoped_release release;
        WriteSyntheticLightField(MakeSyntheticLightField(s), path, overwrite);
      },
      py::arg("path"), py::arg("scene") = "default", py::arg("rows") = 16, py::arg("cols") = 16,
      py::arg("size") = std::pair<int, int>(320, 240), py::arg("supersample") = 3,
      py::arg("overwrite") = false, py::arg("layout") = "grid", py::arg("seed") = 1,
      R"(Writes the built-in sample (a procedural scene ray cast exactly; `drlf synth`) as a drlf
folder: lightfield.json, views/, depth/depth_RR_CC.pfm (camera-space z) and scene.json. scene:
'default', 'slanted', 'weak-texture' or 'fine-occluders'. size: (width, height). layout: 'grid',
or a posed capture ('jittered', 'handheld', 'flight'; offsets from seed) written as LLFF and
COLMAP text: images/, poses_bounds.npy, sparse/0/, depth/view_NNN.pfm, scene.json.)");
}

}  // namespace

void BindLightField(py::module_& m) {
  BindGeometry(m);
  LightFieldClass c(m, "LightField", kLightFieldDoc);
  DefLightFieldProperties(c);
  DefLightFieldMethods(c);
  DefLightFieldArrays(c);
  BindFunctions(m);
}

}  // namespace drlf::python
