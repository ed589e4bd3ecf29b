#pragma once
// Multiple focal surfaces and apertures (thesis Section 4.3, Fig. 4-9 to 4-15): every desired ray
// is intersected with each surface of a set, the score sigma(f, g)_F of each intersection is looked
// up in the surface's score texture, and the ray is reconstructed with the best-scoring surface
// (or a score-weighted blend of the n best). The aperture may vary per pixel, and shrinks near the
// edge of the camera surface so that it stays inside the populated cameras.

#include <memory>
#include <vector>

#include "drlf/analysis/scores.h"
#include "drlf/render/render.h"

namespace drlf {

// A focal-surface set: planes with score textures over a reference camera's pixels (scores.h).
class FocalSurfaceSet {
 public:
  // Takes the planes and scores of a (usually squashed) score volume. Throws
  // std::invalid_argument for an empty volume.
  explicit FocalSurfaceSet(ScoreVolume volume);
  // A set without scores: every surface scores 1 everywhere (n_best then blends the first n).
  static FocalSurfaceSet Unscored(std::vector<FocalPlane> planes);

  size_t size() const { return surfaces_.size(); }
  const FocalSurface& surface(size_t k) const { return surfaces_[k]; }
  const ScoreVolume& volume() const { return volume_; }

  // Score of surface k at the homogeneous world point x: bilinear lookup in its texture at the
  // reference pixel the point projects to; 0 off the texture or behind the reference camera.
  float ScoreAt(size_t k, const Vec4& x_world) const;
  // The surface that scores best where the ray meets it (ties to the lower index), as the
  // renderer picks it per ray; -1 when the ray meets none.
  int BestFor(const Ray& ray) const;

 private:
  ScoreVolume volume_;
  std::vector<FocalSurface> surfaces_;
  bool scored_ = true;
};

struct MultiFocalSettings {
  Aperture aperture;
  Vignetting vignetting = Vignetting::kRenormalize;
  std::vector<uint8_t> excluded;  // as RenderSettings::excluded
  // 1: the best-scoring surface per ray; n > 1: the n best, blended with weights proportional to
  // their scores.
  int n_best = 1;
  // Shrinks each ray's aperture so its support stays inside the rectangle of populated cameras on
  // C (to width 2 m + 1, m the distance in camera spacings from the aperture centre to the
  // rectangle's edge; never below the bilinear minimum), instead of reaching past it.
  bool shrink_at_edge = false;
  // Per-pixel aperture: a one-channel image of the desired camera's size whose value scales the
  // aperture size at that pixel (per-region apertures are a piecewise-constant map). Empty: none.
  Image aperture_scale;
};

struct MultiFocalOutput {
  RenderOutput render;
  Image surface_index;  // float, one channel: index of the best surface per pixel (-1: none)
  Image aperture_size;  // float, one channel: aperture size used per pixel (camera spacings)
};

// Renders the desired camera with the focal-surface set (ray tracing, Section 7.1, reusing
// ReconstructRay per chosen surface). Parallel over rows; independent of the thread count. Throws
// std::invalid_argument for n_best < 1, an aperture_scale of the wrong size or an excluded mask of
// the wrong size.
MultiFocalOutput RenderMultiFocal(const LightField& lf, const DesiredCamera& camera,
                                  const FocalSurfaceSet& set, const MultiFocalSettings& settings);

// RenderMultiFocal behind the Renderer interface, so code that takes any renderer (integral
// prints, quilts) can focus with a focal-surface set: Render() takes the aperture, vignetting and
// excluded cameras from its RenderSettings and ignores their focal surface. kind() is kRayTrace
// (it is the ray tracer of Section 7.1 with a per-ray surface). Safe to call from several threads.
class MultiFocalRenderer final : public Renderer {
 public:
  // n_best, shrink_at_edge and aperture_scale come from `options` (its aperture, vignetting and
  // excluded are replaced per call).
  MultiFocalRenderer(std::shared_ptr<const FocalSurfaceSet> set, MultiFocalSettings options);
  RendererKind kind() const override { return RendererKind::kRayTrace; }
  RenderOutput Render(const LightField& lf, const DesiredCamera& camera,
                      const RenderSettings& settings) const override;
  const FocalSurfaceSet& set() const { return *set_; }

 private:
  std::shared_ptr<const FocalSurfaceSet> set_;
  MultiFocalSettings options_;
};

}  // namespace drlf
