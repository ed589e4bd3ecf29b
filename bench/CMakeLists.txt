# Google Benchmark suite (speed is measured here, never by timed assertions in tests).
add_executable(drlf_bench render_bench.cc)
target_link_libraries(drlf_bench PRIVATE drlf::render drlf::bench_suite drlf::synth benchmark::benchmark benchmark::benchmark_main)
target_compile_options(drlf_bench PRIVATE ${DRLF_WARNINGS})
add_executable(drlf_analysis_bench analysis_bench.cc)
target_link_libraries(drlf_analysis_bench PRIVATE drlf::analysis drlf::synth benchmark::benchmark benchmark::benchmark_main)
# The baseline to beat (OpenCV shift-and-sum) and the memory limit; OpenCV appears only here.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
target_sources(drlf_bench PRIVATE coherent_bench.cc)
target_link_libraries(drlf_bench PRIVATE opencv_core opencv_imgproc TBB::tbb)
# Depth accuracy on the synthetic depth scenes and HCI backgammon (not a timing benchmark).
add_executable(drlf_depth_eval depth_eval.cc)
target_link_libraries(drlf_depth_eval PRIVATE drlf::analysis drlf::synth drlf::lightfield)
target_include_directories(drlf_depth_eval PRIVATE ${PROJECT_SOURCE_DIR}/src)
# Ground-truth fidelity of the aperture sampling (virtual cameras, occlusion test) on every
# synthetic scene kind (not a timing benchmark): docs/sampling.md.
add_executable(drlf_fidelity fidelity.cc)
target_link_libraries(drlf_fidelity PRIVATE drlf::analysis drlf::synth drlf::render)
target_include_directories(drlf_fidelity PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(drlf_fidelity PRIVATE ${DRLF_WARNINGS})
