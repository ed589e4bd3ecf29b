#pragma once
// Rendering a desired camera from a dynamically reparameterized light field (thesis Ch. 3, 4, 7).
//
// The per-ray reconstruction (ReconstructRay) is header-inline and allocation-free; the reference
// per-pixel ray tracer (Section 7.1) calls it for every pixel, and later renderers (memory-coherent
// SIMD, OpenGL) are tested against it.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drlf/aperture/aperture.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/render/aperture_sampling.h"
#include "drlf/render/desired_camera.h"

namespace drlf {

struct RenderSettings {
  FocalSurface focal;
  Aperture aperture;
  Vignetting vignetting = Vignetting::kRenormalize;
  // Cameras left out (e.g. held-out evaluation); empty means none. Indexed like lf.cameras().
  // An excluded camera is treated as absent from the lattice.
  std::vector<uint8_t> excluded;

  // Section 4.3, with a FocalSurfaceSet as the focal surface: 1 reconstructs each ray with its
  // best-scoring plane; n > 1 blends the n best, weighted by their scores.
  int n_best = 1;
  // Section 4.3's multiple apertures: shrink each ray's aperture so that its support stays inside
  // the rectangle of populated cameras on C (to width 2 m + 1, m the distance in camera spacings
  // from the aperture centre to the rectangle's edge) instead of reaching past it.
  bool shrink_aperture = false;
  // Per-pixel aperture: a one-channel image of the desired camera's size whose value scales the
  // aperture size at that pixel (per-region apertures are a piecewise-constant map). Empty: none.
  Image aperture_scale;
  // Virtual cameras inside the aperture and occlusion-aware blending (render/aperture_sampling.h);
  // the reference ray tracer renders frames that use them (the coherent renderer hands them to
  // it, the OpenGL renderer refuses them).
  ApertureSampling sampling;
};

// Whether the settings choose a focal surface or an aperture per ray (Section 4.3): a focal
// surface set, a shrinking or a per-pixel aperture. The coherent renderer takes its per-ray path
// for them (render/coherent.h), the OpenGL renderer its per-ray single pass (gl/gl_per_ray.h).
inline bool ChoosesPerRay(const RenderSettings& s) {
  return AsSet(s.focal) != nullptr || s.shrink_aperture || !s.aperture_scale.empty();
}

// What a renderer produces: linear RGB and the sum of the normalised aperture weights that
// received a sample (1 inside the populated camera surface; < 1 where raw vignetting shows).
struct RenderOutput {
  Image color;   // float RGB, linear light
  Image weight;  // float, one channel
  // Only when the settings choose per ray (ChoosesPerRay), one float channel each: the index of
  // the best focal surface of the set per pixel (-1: none; 0 for a single surface), and the
  // aperture size used per pixel in camera spacings.
  Image surface_index;
  Image aperture_size;
  // Only when settings.sampling is active: the aperture's sampling density used per pixel, in
  // samples per camera spacing (1: the data cameras alone).
  Image density;
};

// The cameras of lf under an aperture centred at st0, with their unnormalised weights, in a
// fixed order (row-major over the lattice for grids, camera order otherwise). fn(i, w) is called
// for each camera i with w > 0 that is not excluded. Returns the raw normaliser: the lattice sum
// for grids, the kernel's integral otherwise.
template <typename Fn>
double ForEachApertureCamera(const LightField& lf, const Vec2& st0, const Aperture& aperture,
                             const std::vector<uint8_t>& excluded, Fn&& fn) {
  const double h = aperture.reach();
  if (lf.grid()) {
    // Walk the grid cells whose lattice position lies in the support square (+1 cell of slack for
    // non-axis-aligned lattices); the weight uses each camera's actual st.
    const Vec2 corners[4] = {lf.grid_from_st(st0 + Vec2(-h, -h)),
                             lf.grid_from_st(st0 + Vec2(h, -h)), lf.grid_from_st(st0 + Vec2(-h, h)),
                             lf.grid_from_st(st0 + Vec2(h, h))};
    Vec2 lo = corners[0], hi = corners[0];
    for (const auto& c : corners) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
    const int c0 = static_cast<int>(std::floor(lo.x())) - 1,
              c1 = static_cast<int>(std::ceil(hi.x())) + 1;
    const int r0 = static_cast<int>(std::floor(lo.y())) - 1,
              r1 = static_cast<int>(std::ceil(hi.y())) + 1;
    double lattice = 0.0;
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        // The normaliser counts every lattice cell, populated or not: at its camera's actual st
        // when there is one (so ties at the support's edge are decided the same way for both
        // sums), at the ideal lattice position otherwise.
        const int i = lf.CameraAt(r, c);
        const Vec2 d = (i >= 0 ? lf.camera(i).st : lf.st_from_grid(c, r)) - st0;
        const double w = aperture.Weight(d.x(), d.y());
        lattice += w;
        if (w > 0 && i >= 0 && (excluded.empty() || !excluded[i])) fn(i, w);
      }
    return lattice;
  }
  for (size_t i = 0; i < lf.size(); ++i) {
    if (!excluded.empty() && excluded[i]) continue;
    const Vec2 d = lf.camera(i).st - st0;
    const double w = aperture.Weight(d.x(), d.y());
    if (w > 0) fn(static_cast<int>(i), w);
  }
  return aperture.Integral();
}

// Number of cameras with non-zero weight for the frame's central pixel (the desired camera's
// pixel (width / 2, height / 2)); 0 when its ray misses C.
int CamerasInAperture(const LightField& lf, const DesiredCamera& camera,
                      const RenderSettings& settings);

// Reconstructs one desired ray (Section 4.1): intersect it with C (aperture centre) and F (focal
// point), project the focal point into every data camera inside the aperture, sample bilinearly,
// weight and sum. Samples off a data image carry no weight. Returns false when the ray misses C
// or F or no sample is found; *weight_sum is the sum of the normalised weights used.
inline bool ReconstructRay(const LightField& lf, const Ray& ray, const FocalSurface& focal,
                           const Aperture& aperture, Vignetting vignetting,
                           const std::vector<uint8_t>& excluded, Vec3f* rgb, float* weight_sum) {
  const auto st0 = lf.surface().Intersect(ray);
  if (!st0) return false;
  const auto x_focal = Intersect(focal, ray);
  if (!x_focal) return false;
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  double used = 0.0;
  const double norm = ForEachApertureCamera(lf, *st0, aperture, excluded, [&](int i, double w) {
    const DataCamera& cam = lf.camera(i);
    const auto uv = cam.projection.Project(*x_focal);  // M(F->D) = P(s,t) T_F
    Vec3f c;
    if (!uv || !cam.image.Bilerp(uv->x(), uv->y(), &c)) return;
    acc += w * c.cast<double>();
    used += w;
  });
  if (used <= 0.0) return false;
  const double divisor = vignetting == Vignetting::kRenormalize ? used : norm;
  *rgb = (acc / divisor).cast<float>();
  *weight_sum = static_cast<float>(used / norm);
  return true;
}

// kRayTrace: RenderRayTraced (Section 7.1); kCoherent: RenderCoherent (render/coherent.h, Section
// 7.2); kGl: the OpenGL renderer of Section 7.3 (drlf::render_gl, render/gl/gl_renderer.h).
enum class RendererKind { kRayTrace, kCoherent, kGl };
std::string ToString(RendererKind k);

// A renderer: one Render() per frame (virtual per frame, never per ray). Each is tested against
// kRayTrace.
class Renderer {
 public:
  virtual ~Renderer() = default;
  virtual RendererKind kind() const = 0;
  // Renders the desired camera. Throws std::invalid_argument for an excluded mask of the wrong
  // size.
  virtual RenderOutput Render(const LightField& lf, const DesiredCamera& camera,
                              const RenderSettings& settings) const = 0;
  // The same into *out; renderers that can reuse out's images of the right size do (a frame
  // loop then allocates nothing per frame), the others replace them.
  virtual void RenderInto(const LightField& lf, const DesiredCamera& camera,
                          const RenderSettings& settings, RenderOutput* out) const {
    *out = Render(lf, camera, settings);
  }
};

// kRayTrace or kCoherent; kGl needs drlf::render_gl (MakeGlRenderer), so std::invalid_argument.
std::unique_ptr<Renderer> MakeRenderer(RendererKind kind);

// The reference per-pixel ray tracer of Section 7.1, parallel over rows with oneTBB; its result
// does not depend on the thread count. With a focal surface set, every ray is reconstructed with
// its best-scoring plane (or the n best, blended), and the aperture may shrink at the edge of the
// camera surface or vary per pixel (Section 4.3). Throws std::invalid_argument for an excluded
// mask of the wrong size, n_best < 1 or an aperture_scale of the wrong size.
RenderOutput RenderRayTraced(const LightField& lf, const DesiredCamera& camera,
                             const RenderSettings& settings);

}  // namespace drlf
