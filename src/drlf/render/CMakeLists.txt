drlf_add_library(NAME render
  SRCS desired_camera.cc camera_file.cc registry.cc render.cc aperture_sampling.cc coherent.cc coherent_jobs.cc coherent_per_ray.cc coherent_planar_per_ray.cc
    coherent_kernels.cc
  LINK drlf::focal drlf::aperture hwy::hwy)
drlf_add_test(NAME render_test SRCS render_test.cc LINK drlf::render drlf::synth)
drlf_add_test(NAME coherent_test SRCS coherent_test.cc LINK drlf::render drlf::synth drlf::lightfield)
drlf_add_test(NAME coherent_per_ray_test SRCS coherent_per_ray_test.cc LINK drlf::render drlf::synth)
drlf_add_test(NAME aperture_kernels_test SRCS aperture_kernels_test.cc LINK drlf::render drlf::synth)
add_subdirectory(gl)
