// The compiled part of the Python package drlf (python/drlf/__init__.py re-exports it).

#include <memory>

#include "common.h"
#include "drlf/render/gl/gl_registry.h"
#include "drlf/util/log.h"
#include "drlf/util/parallel.h"

namespace drlf::python {
namespace {

std::unique_ptr<ThreadLimit> g_thread_limit;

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
