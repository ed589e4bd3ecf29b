// The compiled part of the Python package drlf (python/drlf/__init__.py re-exports it).

#include <cstdlib>
#include <cstring>
#include <memory>

#include "common.h"
#include "drlf/render/gl/gl_registry.h"
#include "drlf/util/log.h"
#include "drlf/util/parallel.h"

namespace drlf::python {
namespace {

std::unique_ptr<ThreadLimit> g_thread_limit;

// The function behind a class attribute (a method, a static method), or nullptr for others.
PyObject* FunctionOf(PyObject* attribute) {
  if (PyInstanceMethod_Check(attribute))
    attribute = PyInstanceMethod_GET_FUNCTION(attribute);
  else if (PyObject_TypeCheck(attribute, &PyStaticMethod_Type))
    attribute = py::handle(attribute).attr("__func__").ptr();
  return PyCFunction_Check(attribute) ? attribute : nullptr;
}

// Gives a pybind11 function the text signature CPython reads (its doc starting "name(...)\n--\n\n",
// which inspect.signature and help() use): rewrite(qualname, doc) returns the new doc, or None.
void SetDoc(PyObject* function, const std::string& qualname, const py::function& rewrite) {
  auto* f = reinterpret_cast<PyCFunctionObject*>(function);
  if (!f->m_ml->ml_doc) return;
  const py::object doc = rewrite(qualname, f->m_ml->ml_doc);
  if (doc.is_none()) return;
  // pybind11 allocated the doc with strdup and frees it with free (pybind11.h), as here.
  std::free(const_cast<char*>(f->m_ml->ml_doc));
  f->m_ml->ml_doc = strdup(doc.cast<std::string>().c_str());
}

void InstallTextSignatures(py::module_& m, const py::function& rewrite) {
  for (const auto& [key, value] : m.attr("__dict__").cast<py::dict>()) {
    const std::string name = key.cast<std::string>();
    if (PyCFunction_Check(value.ptr())) {
      SetDoc(value.ptr(), name, rewrite);
    } else if (PyType_Check(value.ptr()) &&
               py::str(value.attr("__module__")).cast<std::string>() == "drlf._drlf") {
      // inspect.signature(drlf.View) reads its __init__'s.
      for (const auto& [k, attribute] : value.attr("__dict__").cast<py::dict>())
        if (PyObject* f = FunctionOf(attribute.ptr()))
          SetDoc(f, name + "." + k.cast<std::string>(), rewrite);
    }
  }
}

}  // namespace
}  // namespace drlf::python

PYBIND11_MODULE(_drlf, m) {
  namespace py = pybind11;
  using namespace drlf::python;
  m.doc() = "drlf: light field rendering by dynamic reparameterization (the compiled core).";
  m.attr("__version__") = DRLF_VERSION;
  // A library used from Python speaks only when something is wrong.
  drlf::SetLogLevel(drlf::LogLevel::kQuiet);
  RegisterErrors(m);
  drlf::RegisterGlRenderers();
  BindLightField(m);
  BindView(m);
  BindAnalysis(m);
  BindRaySpace(m);
  BindIntegral(m);
  BindCapture(m);
  BindColour(m);

  m.def(
      "_install_text_signatures",
      [m](const py::function& rewrite) mutable { InstallTextSignatures(m, rewrite); },
      py::arg("rewrite"),
      "Gives every function and class of the core its text signature "
      "(drlf/_signatures.py; called once by drlf/__init__.py).");
  m.def(
      "set_threads",
      [](int n) {
        if (n < 0) ThrowValue("threads", "expected 0 (all cores) or a positive count");
        g_thread_limit = n > 0 ? std::make_unique<drlf::ThreadLimit>(n) : nullptr;
      },
      py::arg("threads"), R"(Limits the threads drlf's parallel loops use in this process (oneTBB);
0 restores all cores. drlf.batch sets it per worker.)");
  m.def(
      "set_log_level",
      [](const std::string& level) {
        if (level == "quiet")
          drlf::SetLogLevel(drlf::LogLevel::kQuiet);
        else if (level == "normal")
          drlf::SetLogLevel(drlf::LogLevel::kNormal);
        else if (level == "verbose")
          drlf::SetLogLevel(drlf::LogLevel::kVerbose);
        else
          ThrowValue("level", "expected quiet, normal or verbose, got '" + level + "'");
      },
      py::arg("level"), R"(What drlf logs on stderr: 'quiet' (warnings and errors; the default in
Python), 'normal' (what the command line prints) or 'verbose'.)");
}
