# Test support (temporary folders, the shared data path). Linked by every test.
drlf_add_library(NAME testing SRCS testing.cc dng.cc LINK drlf::image GTest::gtest)
