#pragma once
// The OpenGL renderer of thesis Section 7.3 in modern form: every view in one texture array,
// uploaded once; per frame either
//  - kAccumulate: for each data camera, its polygon R_K (the square of its aperture support on C,
//    projected into the desired image; the view's footprint when the desired camera sits on C)
//    drawn with the projective texture coordinates M(C->D) = M(F->D) H(K->F) P(C->K) of Section
//    7.3, modulated by the aperture weight and added into a float accumulation buffer (additive
//    blending; alpha = weight), then a resolve pass that divides by the weight sum (renormalised)
//    or by the lattice normaliser (raw vignetting); or
//  - kSinglePass: one full-screen pass whose fragment shader intersects each pixel's ray with C
//    and F and loops over the cameras of its aperture, mirroring ReconstructRay.
// Focal surfaces that are not one plane (depth and disparity maps, Section 4.3's scored plane
// sets with n-best blending) and apertures chosen per ray (shrink at the edge, aperture_scale)
// take the single pass with per-pixel inputs: the CPU finds each ray's focal point(s) (as a
// parallax along the ray), blend weights and aperture size once, in double precision, as
// RenderPerRay does (gl_per_ray.h), and the shader reconstructs and blends (docs/gl.md).
// Both sample the views with GL's bilinear filter (GL_LINEAR) from a linear-light texture when
// this driver's filter is exact enough (GlViewStorage, probed at construction), else fetch texels
// and interpolate in float in the shader, and mirror Aperture::Weight and Image::Bilerp 1:1 in
// GLSL (gl_shaders.cc), so they match RenderRayTraced to float precision (docs/gl.md states the
// tolerance).

#include <cstdint>
#include <memory>
#include <string>

#include "drlf/render/gl/gl_context.h"
#include "drlf/render/render.h"

namespace drlf {

enum class GlMethod { kSinglePass, kAccumulate };
std::string ToString(GlMethod m);  // "single", "accum"

// How the views are stored and filtered on the GPU (docs/gl.md, "View storage"):
//  kSrgb8: GL_SRGB8, sRGB 8-bit views as they are; GL decodes each texel to linear before its
//    bilinear filter (so blending stays in linear light). 3 bytes a pixel.
//  kLinear8: GL_RGB8, linear 8-bit views, GL's bilinear filter. 3 bytes a pixel.
//  kFloat: GL_RGB32F of the views' exact linear values (the CPU's decode), GL's filter.
//    12 bytes a pixel.
//  kExact: no GL filtering: the 8-bit codes (RGB8UI, decoded through the CPU's table) or linear
//    RGB32F, four texels fetched and interpolated in float in the shader.
//  kAuto: the first of kSrgb8 / kLinear8 (8-bit views of one encoding) and kFloat (at most
//    kMaxFloatViewBytes) whose filter this driver gets within kMaxFilterError of the CPU's
//    Image::Bilerp on a probe texture, else kExact. On Mesa's llvmpipe the 8-bit formats fail
//    (an approximate sRGB decode, 1.2e-3; 8-bit filtering of GL_RGB8, 3.9e-3) and kFloat passes.
//    Where the probe passed, an image aperture's filter is sampled through GL's filter too.
enum class GlViewStorage { kAuto, kSrgb8, kLinear8, kFloat, kExact };
std::string ToString(GlViewStorage s);               // "auto", "srgb8", "rgb8", "rgb32f", "exact"
inline constexpr double kMaxFilterError = 2e-5;      // linear light, the probe's largest error
inline constexpr double kMaxFloatViewBytes = 2.0e9;  // kAuto's budget for kFloat

class GlRenderer {
 public:
  // Uploads lf's views into a texture array on the current OpenGL 4.3 core context (a GlContext
  // or the viewer's own); the context must stay current on this thread for every later call and
  // the destructor. lf must outlive the renderer. storage: see GlViewStorage; kSrgb8 and
  // kLinear8 need 8-bit views of that encoding (std::invalid_argument otherwise). Throws GlError
  // when the views do not fit (texture size or layer limits) or a GL call fails.
  explicit GlRenderer(const LightField& lf, GlViewStorage storage = GlViewStorage::kAuto);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  const LightField& lightfield() const { return *lf_; }
  // The storage in use (never kAuto), and for kAuto what the probe measured, e.g.
  // "srgb8: filter off by 1.2e-03; rgb32f: filter off by 3.6e-07" (empty when storage was given).
  GlViewStorage storage() const;
  const std::string& storage_note() const;

  // Renders one frame of the desired camera like RenderRayTraced (same cameras, weights,
  // normalisation, border rule, and where the settings choose per ray its surface_index and
  // aperture_size) and reads it back. std::invalid_argument for an excluded mask or an
  // aperture_scale of the wrong size, or n_best < 1.
  RenderOutput Render(const DesiredCamera& camera, const RenderSettings& settings,
                      GlMethod method) const;
  // The same without the read-back: returns the name of an RGBA32F texture (rgb: linear colour,
  // a: weight), camera.width() x camera.height(), valid until the next call; row 0 at the bottom
  // of GL's window coordinates is image row 0. For the interactive viewer.
  uint32_t RenderToTexture(const DesiredCamera& camera, const RenderSettings& settings,
                           GlMethod method) const;
  // The method a frame takes: kAccumulate draws one focal plane and one aperture per frame (a
  // homography per camera polygon), so frames that are not planar or choose per ray take
  // kSinglePass whichever is asked.
  static GlMethod MethodFor(const RenderSettings& settings, GlMethod method);

 private:
  struct State;
  const LightField* lf_;
  std::unique_ptr<State> state_;
};

// A Renderer (render/render.h, kind kGl) that owns a headless context (made here when null) and
// uploads a light field on its first frame, again only when Render is given another one. Throws
// GlError when no context can be made.
std::unique_ptr<Renderer> MakeGlRenderer(GlMethod method,
                                         std::shared_ptr<GlContext> context = nullptr);

}  // namespace drlf
