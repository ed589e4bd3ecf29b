# The web page export (docs/web.md). The page's sources (page/) are compiled into the library as a
# generated header, so an installed drlf writes pages without its source tree.
include(${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake)
drlf_add_library(NAME web
  SRCS web_export.cc
  LINK drlf::view drlf::analysis OpenImageIO::OpenImageIO)
drlf_embed_files(TARGET drlf_web HEADER drlf/web/web_page_files.h
  BASE ${CMAKE_CURRENT_SOURCE_DIR}/page
  FILES index.html drlf-web.css drlf-web.js render.vert.glsl render.frag.glsl
  NAMESPACE drlf::web_page)
drlf_add_test(NAME web_export_test SRCS web_export_test.cc LINK drlf::web drlf::synth)
