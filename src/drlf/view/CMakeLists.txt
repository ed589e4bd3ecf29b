drlf_add_library(NAME view
  SRCS sampling.cc schema.cc session.cc view.cc view_file.cc
  LINK drlf::analysis drlf::render drlf::integral)
drlf_add_test(NAME view_test SRCS view_test.cc LINK drlf::view drlf::synth)
drlf_add_test(NAME schema_test SRCS schema_test.cc LINK drlf::view)
