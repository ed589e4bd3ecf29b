#pragma once
// What the bindings of every area share: images <-> NumPy arrays, the light field's Python
// object, camera references, and the error translation. The module is a thin layer over the
// library calls that apps/drlf makes; nothing here computes anything the library does not.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <optional>
#include <string>

#include "drlf/image/image.h"
#include "drlf/lightfield/camera_ref.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/util/parallel.h"

namespace drlf::python {

namespace py = pybind11;

// The Python LightField: the library's light field, shared so that arrays onto its views keep it
// alive (each array's base is the Python object), plus how it was opened (for pickling).
struct PyLightField {
  std::shared_ptr<const LightField> lf;
  std::string path;               // what drlf.open was given ("" for a light field made in memory)
  py::dict options;               // the loader options it was given
  std::string cache;              // the .drlfcache it was memory-mapped from, if any
  double data_focal_scale = 1.0;  // its data cameras' focal lengths times this (Section 9.2)
};
using LightFieldClass = py::class_<PyLightField, std::shared_ptr<PyLightField>>;
// The module's LightField class (bound by BindLightField), for the other areas to add methods to.
inline LightFieldClass LightFieldClassOf(py::module_& m) {
  return m.attr("LightField").cast<LightFieldClass>();
}

// A read-only NumPy array onto an image's pixels, without a copy: (H, W, C) of uint8, uint16 or
// float32 as stored. `base` (the object that owns the pixels) becomes the array's base.
py::array ImageView(const Image& image, py::handle base);
// A NumPy array that takes the image over (no copy: a capsule owns it). One-channel images become
// (H, W) when squeeze, else (H, W, C). Writeable: the caller owns the result.
py::array TakeImage(Image&& image, bool squeeze = true);
// A float32 image copied from a NumPy array of shape (H, W) or (H, W, C) (any real dtype;
// integers are taken as they are, not divided). ValueError naming `what` for another shape.
Image FloatImageFromArray(const py::handle& array, const std::string& what, int channels = 0);
// A light-field image from a view array: uint8 / uint16 codes in `encoding`, or float32.
Image ImageFromArray(const py::handle& array, const std::string& what, ColorEncoding encoding);

// The value of an integer-like object (a Python int, a NumPy integer scalar or 0-d integer array:
// anything with __index__), or nullopt for anything else, bools included.
std::optional<long long> IndexOf(const py::handle& value);
inline bool IsInteger(const py::handle& value) { return IndexOf(value).has_value(); }

// A camera named as Python names one: an index, a (row, col) pair (tuple, list or array; integers
// of any integer type) or the string "R,C" / "I".
// ValueError naming `what` otherwise.
CameraRef CameraRefFrom(const py::handle& value, const std::string& what);
// Resolved against lf (ValueError naming `what` when it does not exist).
int CameraIndex(const LightField& lf, const py::handle& value, const std::string& what);

// While alive, Ctrl-C (SIGINT) also asks drlf's parallel loops to stop (RequestCancel, between a
// render's tiles or a sweep's rows): Python's own handler still runs, so KeyboardInterrupt is
// raised where RunInterruptible catches the Cancelled. Construct with the GIL held. Nests and
// overlaps across threads; the handler is Python's again when the last one ends.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};
// Raises the pending KeyboardInterrupt (PyErr_CheckSignals), or a new one off the main thread.
[[noreturn]] void ThrowInterrupt();
// fn() with the GIL released, in an InterruptScope: KeyboardInterrupt when Ctrl-C stops it.
template <typename Fn>
auto RunInterruptible(Fn&& fn) {
  InterruptScope scope;
  try {
    py::gil_scoped_release release;
    return fn();
  } catch (const Cancelled&) {
    ThrowInterrupt();
  }
}

// A ValueError "what: message".
[[noreturn]] void ThrowValue(const std::string& what, const std::string& message);

// Python keyword names for the library's parameters (ParameterError::parameter(): the view
// file's JSON paths and the library's own names): "aperture.size" -> "aperture_size".
std::string KeywordOf(const std::string& parameter);

void RegisterErrors(py::module_& m);
void BindLightField(py::module_& m);
// LightField.from_arrays, LightField.array and lf[r, c] (arrays.cc).
void DefLightFieldArrays(LightFieldClass& c);
void BindView(py::module_& m);
void BindAnalysis(py::module_& m);
void BindRaySpace(py::module_& m);
void BindIntegral(py::module_& m);
void BindCapture(py::module_& m);
void BindColour(py::module_& m);

}  // namespace drlf::python
