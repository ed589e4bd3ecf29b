#pragma once
// The OpenGL renderer's per-ray inputs (internal to drlf::render_gl): for a focal surface that is
// not one plane (a depth map, a scored plane set) or an aperture chosen per ray (Section 4.3), the
// CPU finds every desired ray's focal point(s) and aperture size once, in double precision,
// exactly as the reference ray tracer does (RenderPerRay, ReconstructRay), and the single-pass
// shader reads them per pixel.
//
// A focal point X on the ray through desired pixel p goes to the shader as one number, its
// parallax q: X = alpha (o, 1) + beta (D p, 0), q = alpha / beta (o the desired centre, D p the
// ray's direction). Data camera i sees X at P_i X ~ H_i p + q e_i with H_i = M_i D and
// e_i = P_i (o, 1): a cell's three rows (h0..h2) hold H_i and e_i (the plane-plus-parallax form
// the coherent renderer's per-ray path uses too).

#include <cstdint>
#include <optional>
#include <vector>

#include "drlf/render/render.h"

namespace drlf::gl {

// One aperture size's parameters as the shader's Aperture::Weight mirror reads them (texel
// (k, 0) and (k, 1) of the aperture table): the resized aperture's half_width(), the Gaussian's
// -1 / (2 sigma^2), reach(), Integral(); whether it is degenerate (bilinear) and turned.
struct PerRayAperture {
  float half = 0, neg_inv_two_var = 0, reach = 0, integral = 0;
  float degenerate = 0, elliptical = 0;
};

struct PerRayFrame {
  int width = 0, height = 0;
  int n_focal = 1;  // focal points per ray: n_best (at most the set's size), 1 for one surface
  bool set = false;
  bool varies = false;  // aperture sizes vary per ray
  // n_focal layers of width x height RGBA texels: (q, blend weight (0: no focal point), aperture
  // table index (-1 in layer 0: the ray misses C), 0).
  std::vector<float> rays;
  // Per layer and pixel, the plane of the set that focal point is on (-1: none).
  std::vector<int16_t> plane;
  // The aperture size of each pixel's ray (RenderOutput::aperture_size).
  std::vector<float> size;
  // The aperture table: entry k for the table index k.
  std::vector<PerRayAperture> apertures;
  // Where sizes vary but every ray of the frame took the same one (a shrinking aperture seen
  // from C): the aperture of that size.
  std::optional<Aperture> one_size;
};

struct PerRayApertureCache {
  // The base aperture the entries were made for (shape, size, aspect, angle, filter).
  int shape = -1;
  double size = 0, aspect = 0, angle = 0;
  const void* filter = nullptr;
  // By quantised size index (PerRayApertures::kQuantum steps); made[k] whether entry k is made.
  std::vector<PerRayAperture> entries;
  std::vector<uint8_t> made;
};

// Fills *f for the frame (ParallelFor over rows). Aperture parameters of the sizes a frame
// uses are kept in *cache (by size; cleared when the base aperture differs from the one they were
// made for), so a shape that is integrated numerically is made once per size, not every frame.
// Throws std::invalid_argument like RenderRayTraced (n_best < 1, an aperture_scale of the wrong
// size).
void PreparePerRay(const LightField& lf, const DesiredCamera& camera,
                   const RenderSettings& settings, PerRayApertureCache* cache, PerRayFrame* f);

}  // namespace drlf::gl
