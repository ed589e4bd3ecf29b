# The web page export (docs/web.md). The page's sources (page/) are compiled into the library as a
# generated header, so an installed drlf writes pages without its source tree.
set(DRLF_WEB_PAGE_FILES index.html drlf-web.css drlf-web.js render.vert.glsl render.frag.glsl)
set(web_page_header ${CMAKE_CURRENT_BINARY_DIR}/generated/drlf/web/web_page_files.h)
set(web_page_sources)
foreach(f IN LISTS DRLF_WEB_PAGE_FILES)
  list(APPEND web_page_sources ${CMAKE_CURRENT_SOURCE_DIR}/page/${f})
endforeach()
string(JOIN "|" web_page_list ${DRLF_WEB_PAGE_FILES})
add_custom_command(
  OUTPUT ${web_page_header}
  COMMAND ${CMAKE_COMMAND} -DOUT=${web_page_header} -DBASE=${CMAKE_CURRENT_SOURCE_DIR}/page
          "-DFILES=${web_page_list}" -DNAMESPACE=drlf::web_page
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${web_page_sources} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the web page sources"
  VERBATIM)
drlf_add_library(NAME web
  SRCS web_export.cc ${web_page_header}
  LINK drlf::view drlf::analysis OpenImageIO::OpenImageIO)
target_include_directories(drlf_web PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
drlf_add_test(NAME web_export_test SRCS web_export_test.cc LINK drlf::web drlf::synth)
