# The OpenGL renderer (Section 7.3): headless through EGL, GL and EGL entry points through libepoxy.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
drlf_add_library(NAME render_gl
  SRCS gl_context.cc gl_registry.cc gl_shaders.cc gl_renderer.cc
  LINK drlf::render PkgConfig::EPOXY)
drlf_add_test(NAME gl_renderer_test SRCS gl_renderer_test.cc
  LINK drlf::render_gl drlf::synth drlf::lightfield)
