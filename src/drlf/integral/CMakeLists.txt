find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

drlf_add_library(NAME integral
  SRCS lens_array.cc integral.cc simulate.cc quilt.cc lenticular.cc
  LINK drlf::render OpenImageIO::OpenImageIO PkgConfig::CAIRO nlohmann_json::nlohmann_json)
drlf_add_test(NAME integral_test
  SRCS lens_array_test.cc integral_test.cc quilt_test.cc lenticular_test.cc
  LINK drlf::integral drlf::synth)
# Multi-focal prints: the integral renderer driven by analysis' MultiFocalRenderer (test only; the
# two libraries are peers and neither links the other).
drlf_add_test(NAME integral_multifocal_test SRCS integral_multifocal_test.cc
  LINK drlf::integral drlf::analysis drlf::synth)
