# drlf-view: the interactive viewer (GLFW + Dear ImGui + libepoxy, Debian's packages). Debian's
# libimgui-dev ships the core and the GLFW and OpenGL 3 backends in one static libimgui.a, found
# through pkg-config ("imgui"); GLFW through its CMake package (glfw3).
find_package(glfw3 3.3 REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

# The window's parts: app (the glue: window, loop, frames), view_model (what is shown), keymap
# (the one key table), render_worker, display, input, outputs, bench, and a file per panel.
add_library(drlf_view_app STATIC app.cc bench.cc camera_path.cc display.cc input.cc keymap.cc
  layout.cc look_inside.cc navigation.cc outputs.cc panel_help.cc panel_inset.cc panel_look_inside.cc
  panel_main.cc panel_scores.cc prints.cc render_worker.cc script.cc view_model.cc viewer.cc widgets.cc)
target_include_directories(drlf_view_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(drlf_view_app PUBLIC drlf::view drlf::render drlf::render_gl drlf::analysis
  drlf::bench_suite
  drlf::rayspace drlf::integral
  PkgConfig::IMGUI PkgConfig::EPOXY glfw nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_options(drlf_view_app PRIVATE ${DRLF_WARNINGS} ${DRLF_SANITIZE_FLAGS})

add_executable(drlf-view main.cc)
target_link_libraries(drlf-view PRIVATE drlf_view_app CLI11::CLI11)
target_compile_options(drlf-view PRIVATE ${DRLF_WARNINGS} ${DRLF_SANITIZE_FLAGS})
install(TARGETS drlf-view RUNTIME DESTINATION bin)

if(DRLF_BUILD_TESTS)
  drlf_add_test(NAME drlf_view_navigation_test SRCS navigation_test.cc script_test.cc
    camera_path_test.cc
    LINK drlf_view_app drlf::synth)
  # A real window under Xvfb: each run starts its own X server (xvfb-run -a). Installed by
  # scripts/setup.sh; only a machine without it skips these, saying so (a failure under
  # DRLF_REQUIRE_GL, as in CI).
  find_program(DRLF_XVFB_RUN xvfb-run)
  drlf_add_test(NAME drlf_view_test SRCS viewer_test.cc viewer_layout_test.cc
    LINK drlf_view_app drlf::synth nlohmann_json::nlohmann_json)
  target_compile_definitions(drlf_view_test PRIVATE
    DRLF_VIEW_BINARY="$<TARGET_FILE:drlf-view>" DRLF_CLI_BINARY="$<TARGET_FILE:drlf>"
    DRLF_XVFB_RUN="$<$<BOOL:${DRLF_XVFB_RUN}>:${DRLF_XVFB_RUN}>"
    DRLF_CONFORMANCE_TABLE="${PROJECT_SOURCE_DIR}/src/drlf/view/testdata/conformance.json")
  add_dependencies(drlf_view_test drlf-view drlf)
endif()
