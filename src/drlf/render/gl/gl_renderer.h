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
// Both fetch texels with texelFetch and bilinear weights in float (GL's own filtering keeps only
// 8 bits of sub-texel position), decode 8-bit sRGB with the same table as the CPU, and mirror
// Aperture::Weight and Image::Bilerp 1:1 in GLSL (gl_shaders.cc), so they match RenderRayTraced to
// float precision (docs/gl.md states the tolerance).
// Planar focal surfaces only: depth-map focal surfaces throw InputError.

#include <cstdint>
#include <memory>
#include <string>

#include "drlf/render/gl/gl_context.h"
#include "drlf/render/render.h"

namespace drlf {

enum class GlMethod { kSinglePass, kAccumulate };
std::string ToString(GlMethod m);  // "single", "accum"

class GlRenderer {
 public:
  // Uploads lf's views into a texture array on the current OpenGL 4.3 core context (a GlContext
  // or the viewer's own); the context must stay current on this thread for every later call and
  // the destructor. lf must outlive the renderer. 8-bit views stay 8-bit on the GPU (RGB8UI,
  // decoded in the shader); 16-bit and float views go up as linear RGB32F. Throws GlError when
  // the views do not fit (texture size or layer limits) or a GL call fails.
  explicit GlRenderer(const LightField& lf);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  const LightField& lightfield() const { return *lf_; }

  // Renders one frame of the desired camera like RenderRayTraced (same cameras, weights,
  // normalisation, border rule) and reads it back. InputError for a depth-map focal surface;
  // std::invalid_argument for an excluded mask of the wrong size.
  RenderOutput Render(const DesiredCamera& camera, const RenderSettings& settings,
                      GlMethod method) const;
  // The same without the read-back: returns the name of an RGBA32F texture (rgb: linear colour,
  // a: weight), camera.width() x camera.height(), valid until the next call; row 0 at the bottom
  // of GL's window coordinates is image row 0. For the interactive viewer.
  uint32_t RenderToTexture(const DesiredCamera& camera, const RenderSettings& settings,
                           GlMethod method) const;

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
