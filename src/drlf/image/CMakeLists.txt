# OpenCV's core and imgproc for the Sobel operator of GradientEnergy (metrics.cc), privately: no
# header of this layer names OpenCV.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
drlf_add_library(NAME image
  SRCS image.cc color.cc image_io.cc metrics.cc resample.cc
  LINK drlf::math OpenImageIO::OpenImageIO)
target_link_libraries(drlf_image PRIVATE opencv_core opencv_imgproc)
target_include_directories(drlf_image SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
drlf_add_test(NAME image_test SRCS image_test.cc color_test.cc image_io_test.cc resample_test.cc
  metrics_test.cc LINK drlf::image)
