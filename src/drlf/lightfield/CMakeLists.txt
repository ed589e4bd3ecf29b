drlf_add_library(NAME lightfield
  SRCS lightfield.cc camera_ref.cc disparity_range.cc focus_range.cc json_reader.cc loaders.cc manifest.cc stanford.cc hci.cc grid.cc quilt.cc cache.cc
  LINK drlf::image drlf::util nlohmann_json::nlohmann_json)
drlf_add_test(NAME lightfield_test SRCS lightfield_test.cc loaders_test.cc LINK drlf::lightfield)
drlf_add_test(NAME cache_test SRCS cache_test.cc LINK drlf::lightfield)
