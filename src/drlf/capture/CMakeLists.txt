# Capture preprocessing and calibration (thesis Sections 9.1 and 9.2). OpenCV appears only here.
# Camera raw files through LibRaw (Debian libraw-dev), its thread-safe build libraw_r preferred.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d features2d)
find_package(PkgConfig REQUIRED)
pkg_search_module(LIBRAW REQUIRED IMPORTED_TARGET libraw_r libraw)
drlf_add_library(NAME capture
  SRCS raw.cc camera_raw.cc demosaic.cc calibrate.cc rectify.cc
  LINK drlf::render ${OpenCV_LIBS} PkgConfig::LIBRAW)
target_include_directories(drlf_capture SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
drlf_add_test(NAME capture_test SRCS raw_test.cc camera_raw_test.cc demosaic_test.cc calibrate_test.cc rectify_test.cc
  LINK drlf::capture drlf::synth)
