#include "common.h"

#include <climits>
#include <csignal>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include "drlf/lightfield/cache.h"
#include "drlf/util/error.h"
#include "drlf/view/schema.h"

namespace drlf::python {

namespace {

py::dtype DtypeOf(PixelFormat f) {
  switch (f) {
    case PixelFormat::kU8: return py::dtype::of<uint8_t>();
    case PixelFormat::kU16: return py::dtype::of<uint16_t>();
    case PixelFormat::kF32: return py::dtype::of<float>();
  }
  return py::dtype::of<float>();
}

void SetReadOnly(py::array& a) {
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
}

}  // namespace

py::array ImageView(const Image& image, py::handle base) {
  const ssize_t bpc = BytesPerChannel(image.format());
  const std::vector<ssize_t> shape = {image.height(), image.width(), image.channels()};
  const std::vector<ssize_t> strides = {bpc * image.width() * image.channels(),
                                        bpc * image.channels(), bpc};
  // pybind11 copies unless a base is given; with one the array points at the pixels as they are.
  py::array a(DtypeOf(image.format()), shape, strides, image.raw(), base);
  SetReadOnly(a);
  return a;
}

py::array TakeImage(Image&& image, bool squeeze) {
  auto* owned = new Image(std::move(image));
  py::capsule owner(owned, [](void* p) { delete static_cast<Image*>(p); });
  const ssize_t bpc = BytesPerChannel(owned->format());
  const ssize_t w = owned->width(), h = owned->height(), c = owned->channels();
  if (squeeze && c == 1)
    return py::array(DtypeOf(owned->format()), {h, w}, {bpc * w, bpc}, owned->raw(), owner);
  return py::array(DtypeOf(owned->format()), {h, w, c}, {bpc * w * c, bpc * c, bpc}, owned->raw(),
                   owner);
}

Image FloatImageFromArray(const py::handle& array, const std::string& what, int channels) {
  auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!a) ThrowValue(what, "expected a NumPy array of shape (H, W) or (H, W, C)");
  if (a.ndim() != 2 && a.ndim() != 3)
    ThrowValue(what, "expected an array of shape (H, W) or (H, W, C), got " +
                         std::to_string(a.ndim()) + " dimensions");
  const int h = static_cast<int>(a.shape(0)), w = static_cast<int>(a.shape(1));
  const int c = a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 1;
  if (h < 1 || w < 1 || c < 1) ThrowValue(what, "expected a non-empty array");
  if (channels > 0 && c != channels)
    ThrowValue(what,
               "expected " + std::to_string(channels) + " channel(s), got " + std::to_string(c));
  Image image(w, h, c);
  std::memcpy(image.raw(), a.data(), image.size_bytes());
  return image;
}

Image ImageFromArray(const py::handle& array, const std::string& what, ColorEncoding encoding) {
  auto a = py::array::ensure(array);
  if (!a) ThrowValue(what, "expected a NumPy array of shape (H, W) or (H, W, C)");
  PixelFormat f;
  if (a.dtype().is(py::dtype::of<uint8_t>()))
    f = PixelFormat::kU8;
  else if (a.dtype().is(py::dtype::of<uint16_t>()))
    f = PixelFormat::kU16;
  else
    return FloatImageFromArray(array, what);
  a = py::array::ensure(a, py::array::c_style);
  if (a.ndim() != 2 && a.ndim() != 3)
    ThrowValue(what, "expected an array of shape (H, W) or (H, W, C)");
  const int c = a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 1;
  Image image(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)), c, f, encoding);
  std::memcpy(image.raw(), a.data(), image.size_bytes());
  return image;
}

std::optional<long long> IndexOf(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return std::nullopt;
  PyObject* index = PyNumber_Index(value.ptr());
  if (!index) {
    PyErr_Clear();
    return std::nullopt;
  }
  int overflow = 0;
  const long long i = PyLong_AsLongLongAndOverflow(index, &overflow);
  Py_DECREF(index);
  if (overflow) return overflow > 0 ? LLONG_MAX : LLONG_MIN;
  return i;
}

CameraRef CameraRefFrom(const py::handle& value, const std::string& what) {
  if (py::isinstance<py::bool_>(value)) ThrowValue(what, "expected a camera, got a bool");
  if (const auto i = IndexOf(value)) {
    if (*i < 0) ThrowValue(what, "expected a camera index >= 0, got " + std::to_string(*i));
    if (*i > INT_MAX) ThrowValue(what, "expected a camera index, got " + std::to_string(*i));
    return CameraRef::AtIndex(static_cast<int>(*i));
  }
  if (py::isinstance<py::str>(value)) {
    const std::string s = value.cast<std::string>();
    if (auto r = CameraRef::Parse(s)) return *r;
    ThrowValue(what, "expected a camera 'R,C' or an index, got '" + s + "'");
  }
  if (py::isinstance<py::sequence>(value) && py::len(value) == 2) {
    const auto seq = value.cast<py::sequence>();
    const auto r = IndexOf(seq[0]), c = IndexOf(seq[1]);
    if (r && c && *r >= 0 && *c >= 0 && *r <= INT_MAX && *c <= INT_MAX)
      return CameraRef::AtGrid(static_cast<int>(*r), static_cast<int>(*c));
  }
  ThrowValue(what, "expected a camera: an index, (row, col) or 'R,C', got " +
                       py::repr(value).cast<std::string>());
}

int CameraIndex(const LightField& lf, const py::handle& value, const std::string& what) {
  return ResolveCameraRef(lf, CameraRefFrom(value, what), what);
}

namespace {

std::mutex g_interrupt_mutex;
int g_interrupt_scopes = 0;
struct sigaction g_python_sigint;  // Python's handler, chained to and restored

extern "C" void OnSigint(int signal) {
  RequestCancel();
  if (g_python_sigint.sa_handler != SIG_DFL && g_python_sigint.sa_handler != SIG_IGN)
    g_python_sigint.sa_handler(signal);
}

}  // namespace

InterruptScope::InterruptScope() {
  std::lock_guard<std::mutex> lock(g_interrupt_mutex);
  if (g_interrupt_scopes++ > 0) return;
  ClearCancel();
  struct sigaction ours = {};
  ours.sa_handler = OnSigint;
  sigemptyset(&ours.sa_mask);
  sigaction(SIGINT, &ours, &g_python_sigint);
  // Where Python does not handle SIGINT (SIG_DFL, SIG_IGN, or a handler of its own taking
  // siginfo), leave it as it was.
  if (g_python_sigint.sa_handler == SIG_DFL || g_python_sigint.sa_handler == SIG_IGN ||
      (g_python_sigint.sa_flags & SA_SIGINFO))
    sigaction(SIGINT, &g_python_sigint, nullptr);
}

InterruptScope::~InterruptScope() {
  std::lock_guard<std::mutex> lock(g_interrupt_mutex);
  if (--g_interrupt_scopes > 0) return;
  struct sigaction now;
  sigaction(SIGINT, nullptr, &now);
  if (now.sa_handler == OnSigint) sigaction(SIGINT, &g_python_sigint, nullptr);
  ClearCancel();
}

void ThrowInterrupt() {
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw py::error_already_set();
}

void ThrowValue(const std::string& what, const std::string& message) {
  throw py::value_error(what + ": " + message);
}

std::string KeywordOf(const std::string& parameter) {
  // The keyword the schema row of the parameter names (view/schema.h): a view's field, or an
  // analysis option's. The desired camera's own checks (ValidateDesiredCameraEdit) name its
  // fields bare ("fov_deg" for "camera.fov_deg").
  if (parameter == "data_cameras.fov_deg") return "data_fov";  // drlf.open's, as --data-fov
  for (const std::string& path : {parameter, "camera." + parameter})
    if (const SchemaField* f = FindFieldInAnySet(path); f && !f->keyword.empty())
      return std::string(f->keyword);
  return parameter;
}

void RegisterErrors(py::module_& m) {
  // Registered translators are tried last first: the most specific type is caught first.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParameterError& e) {
      const std::string text = KeywordOf(e.parameter()) + ": " + e.message();
      PyErr_SetString(PyExc_ValueError, text.c_str());
    } catch (const OutputExistsError& e) {
      const std::string text = std::string(e.what()) + " (pass overwrite=True to replace it)";
      PyErr_SetString(PyExc_FileExistsError, text.c_str());
    } catch (const InputError& e) {
      // Bad input data: a missing or malformed file, manifest, image or cache.
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace drlf::python
