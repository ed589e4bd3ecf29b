#pragma once
// The per-camera set-up of the coherent renderer's SIMD jobs (coherent_kernels.h), shared by its
// planar paths (coherent.cc) and its per-ray paths (coherent_per_ray.cc). Internal to
// drlf::render.

#include <cmath>
#include <optional>

#include "drlf/aperture/aperture.h"
#include "drlf/image/image.h"
#include "drlf/math/math.h"
#include "drlf/render/coherent_kernels.h"
#include "drlf/render/render.h"

namespace drlf::coherent {

// H as floats, scaled so its largest entry is 1 (a homography is defined up to scale).
void ToFloat(const Mat3& H, float* out);

// The cells of a frame whose aperture centres vary per pixel, for an aperture of reach h: on a
// grid every lattice cell of the grid and of a border of 2h + 1 cells around it (a pixel with any
// sample lies within h of a camera, and the cells weighing on it within h of that pixel), fn(i,
// st) with the camera index i (-1 where no camera sits) at the camera's st or the ideal lattice
// position; off a lattice every camera.
template <typename Fn>
void ForEachFrameCell(const LightField& lf, double h, Fn&& fn) {
  if (lf.grid()) {
    const int border = static_cast<int>(std::ceil(2 * h)) + 1;
    for (int r = -border; r < lf.grid()->rows + border; ++r)
      for (int c = -border; c < lf.grid()->cols + border; ++c) {
        const int i = lf.CameraAt(r, c);
        fn(i, i >= 0 ? lf.camera(i).st : lf.st_from_grid(c, r));
      }
  } else {
    for (size_t i = 0; i < lf.size(); ++i) fn(static_cast<int>(i), lf.camera(i).st);
  }
}

// Whether p lies on the camera surface (to rounding).
bool IsOnSurface(const CameraSurface& surface, const Vec3& p);

// Whether the kernels can sample the view: 8-bit with 3 or more interleaved channels.
bool SimdCapable(const Image& image);

// The aperture's fields of job (shape, half width, turned frame). Returns false for an image
// aperture, which has no SIMD form.
bool FillAperture(const Aperture& aperture, SpanJob* job);

// The view's fields of job (null: a cell that only adds to the normaliser). Returns whether the
// kernels can sample it (always for null).
bool FillView(const Image* image, SpanJob* job);

// Whether the per-ray path (CoherentPath::kPerRay, coherent_per_ray.cc) renders frames of these
// settings: analytic apertures, 8-bit views with 3 or more channels, and per-ray aperture sizes
// only on a lattice.
bool PerRayPathCovers(const LightField& lf, const RenderSettings& settings);

// Renders a frame whose focal surface or aperture is chosen per ray, camera by camera, into *out
// (reusing its images of the right shape). The caller has checked PerRayPathCovers and the
// excluded mask.
void RenderPerRayCoherent(const LightField& lf, const DesiredCamera& camera,
                          const RenderSettings& settings, RenderOutput* out);

// A scored plane set with one aperture for every ray (CoherentPath::kPlaneSet): band by band, the
// planes the band's pixels chose rendered by the planar paths, then blended per pixel.
void RenderPlaneSetCoherent(const LightField& lf, const DesiredCamera& camera,
                            const RenderSettings& settings, RenderOutput* out);

// When every ray of the frame takes the same aperture size although the settings shrink it at the
// edge (a planar focus, no per-pixel scale, the desired camera on C: every ray crosses C at its
// centre), that size (PerRayApertures::SizeAt); nullopt otherwise.
std::optional<double> SharedApertureSize(const LightField& lf, const DesiredCamera& camera,
                                         const RenderSettings& settings);
// The settings of the planar frame with that aperture size for every ray.
RenderSettings WithSharedAperture(const RenderSettings& settings, double size);
// The per-ray outputs of such a frame, after its colour and weight (surface 0 where a sample was
// found, else -1; the size where the ray meets C).
void FillSharedApertureOutputs(const LightField& lf, const DesiredCamera& camera, double size,
                               RenderOutput* out);

}  // namespace drlf::coherent
