drlf_add_library(NAME image
  SRCS image.cc color.cc image_io.cc metrics.cc resample.cc
  LINK drlf::math OpenImageIO::OpenImageIO)
drlf_add_test(NAME image_test SRCS image_test.cc color_test.cc image_io_test.cc resample_test.cc
  LINK drlf::image)
