drlf_add_library(NAME bench_suite SRCS bench_suite.cc LINK drlf::render drlf::view drlf::analysis)
