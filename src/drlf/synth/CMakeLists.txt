drlf_add_library(NAME synth
  SRCS synthetic.cc synthetic_io.cc layouts.cc thin_lens.cc
  LINK drlf::lightfield nlohmann_json::nlohmann_json)
drlf_add_test(NAME synth_test SRCS synthetic_test.cc LINK drlf::synth)
