# The web page export (docs/web.md). The page's sources (page/) are compiled into the library as a
# generated header, so an installed drlf writes pages without its source tree; so is the aperture
# GLSL the page's fragment shader shares with the OpenGL renderer (render/gl/bilerp.glsl and
# aperture.glsl).
include(${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake)
drlf_add_library(NAME web
  SRCS web_export.cc
  LINK drlf::view drlf::analysis OpenImageIO::OpenImageIO)
drlf_embed_files(TARGET drlf_web HEADER drlf/web/web_page_files.h
  BASE ${CMAKE_CURRENT_SOURCE_DIR}/page
  FILES index.html drlf-web.css drlf-web-util.js drlf-web.js render.vert.glsl render.frag.glsl
  NAMESPACE drlf::web_page)
drlf_embed_files(TARGET drlf_web HEADER drlf/web/web_glsl_files.h
  BASE ${PROJECT_SOURCE_DIR}/src/drlf/render/gl FILES bilerp.glsl aperture.glsl NAMESPACE drlf::web_glsl)
drlf_add_test(NAME web_export_test SRCS web_export_test.cc LINK drlf::web drlf::synth)
