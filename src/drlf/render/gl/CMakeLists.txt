# The OpenGL renderer (Section 7.3): headless through EGL, GL and EGL entry points through libepoxy.
# The GLSL it shares with the web page (bilerp.glsl, aperture.glsl) is compiled in.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
include(${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake)
drlf_add_library(NAME render_gl
  SRCS gl_context.cc gl_registry.cc gl_shaders.cc gl_renderer.cc gl_per_ray.cc
  LINK drlf::render PkgConfig::EPOXY)
drlf_embed_files(TARGET drlf_render_gl HEADER drlf/render/gl/gl_glsl_files.h
  BASE ${CMAKE_CURRENT_SOURCE_DIR} FILES bilerp.glsl aperture.glsl NAMESPACE drlf::gl_glsl)
drlf_add_test(NAME gl_renderer_test SRCS gl_renderer_test.cc
  LINK drlf::render_gl drlf::synth drlf::lightfield)
