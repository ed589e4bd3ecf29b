drlf_add_library(NAME math SRCS projection.cc rotation.cc LINK drlf::util Eigen3::Eigen)
drlf_add_test(NAME math_test SRCS projection_test.cc rotation_test.cc LINK drlf::math)
drlf_add_test(NAME homography_test SRCS homography_test.cc LINK drlf::math)
