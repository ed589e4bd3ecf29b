#pragma once
// GLSL sources of the OpenGL renderer (Section 7.3). The shared part mirrors the CPU's per-ray
// math 1:1: Image::Bilerp (border rule and clamping), the 8-bit decode table, the per-camera
// homography M(C->D) of Section 7.3 and, from aperture.glsl (the text the web page's shader
// shares), Aperture::Weight for every shape, the aperture centre (where the desired ray crosses
// C) and ForEachApertureCamera's walk.

#include <string>

namespace drlf::gl {

// Binding points and attachment layout shared by the shaders and gl_renderer.cc.
constexpr int kCellsBinding = 0;    // SSBO: struct Cell { vec4 h0, h1, h2, st; }
constexpr int kCornersBinding = 1;  // SSBO: vec4 corners[4 * cells] (homogeneous desired pixels)
constexpr int kViewsUnit = 0, kFilterUnit = 1, kAccUnit = 2, kNormUnit = 3, kRaysUnit = 4,
              kApTableUnit = 5;

// Values of the ap_shape uniform.
enum ApertureCode {
  kApBox = 0,
  kApTent = 1,
  kApGaussian = 2,
  kApDisc = 3,
  kApImage = 4,
  kApBilinear = 5,
  kApImageFiltered = 6  // kApImage through GL's bilinear filter
};
// Values of the mode uniform of the single-pass shader.
enum SinglePassMode { kConstantWeights = 0, kCameraList = 1, kGridWalk = 2 };

// How the fragment shaders read the views (the views uniform):
//  kCodesFetched: RGB8UI codes, texelFetch, decoded through the lut uniform array, bilinear in
//    the shader (4 taps);
//  kFloatFetched: linear RGB32F, texelFetch, bilinear in the shader;
//  kFiltered: any linear-light texture (GL_SRGB8 decodes before filtering) sampled once with
//    GL_LINEAR and clamp-to-edge at texel centres (uv + 0.5) * inv_view_size.
// All three keep Image::Bilerp's border rule (tested on the unnormalised position).
enum ViewSampling { kCodesFetched = 0, kFloatFetched = 1, kFiltered = 2 };

std::string FullScreenVertexShader();
// The mode and the aperture shape are compiled in: llvmpipe evaluates every side of a branch on a
// uniform. uniform_cells > 0: the cells come from a uniform block of that many cells at binding
// kCellsBinding (much faster on llvmpipe), 0: from the Cells storage buffer.
std::string SinglePassFragmentShader(ViewSampling views, SinglePassMode mode, ApertureCode shape,
                                     int uniform_cells);
// The single pass for frames that choose per ray (gl_per_ray.h): the cells hold H_i and e_i,
// each pixel's n_focal focal points and its aperture come from the rays and ap_table textures;
// first_focal: a second output (location 1), the first focal point that found samples.
std::string PerRayFragmentShader(ViewSampling views, SinglePassMode mode, ApertureCode shape,
                                 int uniform_cells, int n_focal, bool first_focal);
std::string AccumulateVertexShader();
// constant_weight: every fragment of a cell has the cell's weight (st.z); otherwise the aperture
// function per pixel.
std::string AccumulateFragmentShader(ViewSampling views, bool constant_weight, ApertureCode shape);
std::string ResolveFragmentShader();
// Samples layer 0 of a 256x2 kFiltered view array into a 1024x2 target (gl_renderer.cc's
// filter probe).
std::string FilterProbeFragmentShader();

}  // namespace drlf::gl
