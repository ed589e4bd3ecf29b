#pragma once
// GLSL sources of the OpenGL renderer (Section 7.3). The shared part mirrors the CPU's per-ray
// math 1:1: Image::Bilerp (border rule and clamping), the 8-bit decode table, Aperture::Weight
// for every shape, the aperture centre (where the desired ray crosses C) and the per-camera
// homography M(C->D) of Section 7.3.

#include <string>

namespace drlf::gl {

// Binding points and attachment layout shared by the shaders and gl_renderer.cc.
constexpr int kCellsBinding = 0;    // SSBO: struct Cell { vec4 h0, h1, h2, st; }
constexpr int kCornersBinding = 1;  // SSBO: vec4 corners[4 * cells] (homogeneous desired pixels)
constexpr int kViewsUnit = 0, kFilterUnit = 1, kAccUnit = 2, kNormUnit = 3;

// Values of the ap_shape uniform.
enum ApertureCode {
  kApBox = 0,
  kApTent = 1,
  kApGaussian = 2,
  kApDisc = 3,
  kApImage = 4,
  kApBilinear = 5
};
// Values of the mode uniform of the single-pass shader.
enum SinglePassMode { kConstantWeights = 0, kCameraList = 1, kGridWalk = 2 };

// u8_views: views are RGB8UI codes decoded through the lut uniform array; otherwise linear
// RGB32F.
std::string FullScreenVertexShader();
std::string SinglePassFragmentShader(bool u8_views);
std::string AccumulateVertexShader();
std::string AccumulateFragmentShader(bool u8_views);
std::string ResolveFragmentShader();

}  // namespace drlf::gl
