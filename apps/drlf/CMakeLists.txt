# The drlf command line: one dispatcher (main.cc) and one file per subcommand.
find_package(CLI11 REQUIRED)

add_executable(drlf
  main.cc
  stderr_filter.cc
  cli_common.cc
  cli_errors.cc
  cli_parse.cc
  flags_output.cc
  flags_schema.cc
  flags_view.cc
  info.cc
  render.cc
  schema.cc
  sweep.cc
  convert.cc
  synth.cc
  truth.cc
  analysis_flags.cc
  scores.cc
  depth.cc
  evaluate_depth.cc
  autofocus.cc
  radiance.cc
  ghosting.cc
  epi.cc
  fourier.cc
  spectrum.cc
  raydiagram.cc
  rectify.cc
  capture_correct.cc
  bench.cc
  integral.cc
  integral_view.cc
  quilt.cc
  lenticular.cc
  export_web.cc)
target_link_libraries(drlf PRIVATE drlf::render drlf::render_gl drlf::bench_suite drlf::analysis drlf::rayspace drlf::capture drlf::integral drlf::synth drlf::view drlf::web
  CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(drlf PRIVATE ${DRLF_WARNINGS} ${DRLF_SANITIZE_FLAGS})
target_compile_definitions(drlf PRIVATE DRLF_VERSION="${PROJECT_VERSION}")
install(TARGETS drlf RUNTIME DESTINATION bin)

# End-to-end tests of the built binary, one per family of subcommands.
function(drlf_add_cli_test name src)
  drlf_add_test(NAME ${name} SRCS ${src} LINK drlf::image nlohmann_json::nlohmann_json ${ARGN})
  target_compile_definitions(${name} PRIVATE DRLF_CLI_BINARY="$<TARGET_FILE:drlf>")
  add_dependencies(${name} drlf)
endfunction()
if(DRLF_BUILD_TESTS)
  drlf_add_cli_test(drlf_cli_test cli_test.cc drlf::render_gl)
  drlf_add_cli_test(drlf_focus_cli_test focus_cli_test.cc)
  drlf_add_cli_test(drlf_ghosting_cli_test ghosting_cli_test.cc)
  drlf_add_cli_test(drlf_rayspace_cli_test rayspace_cli_test.cc)
  drlf_add_cli_test(drlf_integral_cli_test integral_cli_test.cc)
  drlf_add_cli_test(drlf_capture_cli_test capture_cli_test.cc drlf::capture drlf::synth)
  drlf_add_cli_test(drlf_cache_cli_test cache_cli_test.cc drlf::synth)
  drlf_add_cli_test(drlf_view_cli_test view_cli_test.cc)
  drlf_add_cli_test(drlf_bad_input_cli_test bad_input_cli_test.cc)
  # One table of inputs for every front end (view/schema.h): flags and view files here.
  drlf_add_cli_test(drlf_conformance_cli_test conformance_cli_test.cc drlf::view)
  target_compile_definitions(drlf_conformance_cli_test PRIVATE
    DRLF_CONFORMANCE_TABLE="${PROJECT_SOURCE_DIR}/src/drlf/view/testdata/conformance.json"
    DRLF_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
  # The exported web page in headless Chromium (software GL), against drlf render.
  drlf_add_cli_test(drlf_web_cli_test web_cli_test.cc)
  # The page used as people use it: scripted input through the DevTools protocol (Node).
  drlf_add_cli_test(drlf_web_page_test web_page_test.cc)
  target_compile_definitions(drlf_web_page_test PRIVATE
    DRLF_WEB_DRIVER="${CMAKE_CURRENT_SOURCE_DIR}/web_page_driver.mjs")
endif()
