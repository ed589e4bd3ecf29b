find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc ximgproc)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
drlf_add_library(NAME analysis
  SRCS sampling.cc scores.cc sweep_kernels.cc depth_kernels.cc radiance.cc multifocal.cc autofocus.cc depth_from_focus.cc sgm.cc
       visualize.cc ghosting.cc
  LINK drlf::render hwy::hwy ${OpenCV_LIBS} PkgConfig::CAIRO)
target_include_directories(drlf_analysis SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
drlf_add_test(NAME scores_test SRCS scores_test.cc LINK drlf::analysis drlf::synth)
drlf_add_test(NAME multifocal_test SRCS multifocal_test.cc LINK drlf::analysis drlf::synth)
drlf_add_test(NAME autofocus_test SRCS autofocus_test.cc LINK drlf::analysis drlf::synth)
drlf_add_test(NAME depth_from_focus_test SRCS depth_from_focus_test.cc LINK drlf::analysis drlf::synth)
drlf_add_test(NAME visualize_test SRCS visualize_test.cc LINK drlf::analysis)
drlf_add_test(NAME posed_truth_test SRCS posed_truth_test.cc LINK drlf::analysis drlf::synth drlf::view)
drlf_add_test(NAME thin_lens_test SRCS thin_lens_test.cc LINK drlf::analysis drlf::synth)
drlf_add_test(NAME aperture_sampling_test SRCS aperture_sampling_test.cc LINK drlf::analysis drlf::synth)
drlf_add_test(NAME ghosting_test SRCS ghosting_test.cc LINK drlf::analysis drlf::synth)
