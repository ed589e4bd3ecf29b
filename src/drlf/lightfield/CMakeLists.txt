drlf_add_library(NAME lightfield
  SRCS lightfield.cc camera_ref.cc disparity_range.cc focus_range.cc json_reader.cc loaders.cc
       manifest.cc stanford.cc hci.cc hci2013.cc lfr.cc grid.cc quilt.cc cache.cc posed.cc posed_write.cc
  LINK drlf::image drlf::util nlohmann_json::nlohmann_json PkgConfig::HDF5 xtensor)
drlf_add_test(NAME lightfield_test SRCS lightfield_test.cc loaders_test.cc LINK drlf::lightfield)
drlf_add_test(NAME cache_test SRCS cache_test.cc LINK drlf::lightfield)
# The formats rebuilt from the built-in sample, each compared with the sample's own render: these
# need the sample (synth) and a renderer (render), layers above this one, so they are a test of
# their own rather than part of lightfield_test.
drlf_add_test(NAME lightfield_formats_test SRCS formats_test.cc posed_test.cc
  LINK drlf::lightfield drlf::synth drlf::render PkgConfig::HDF5 xtensor)
