#pragma once
// Section 4.3's apertures chosen per ray (RenderSettings::shrink_aperture and aperture_scale): one
// definition of each ray's aperture size, shared by the reference ray tracer (render.cc) and the
// coherent renderer's per-ray path (coherent_per_ray.cc), so that both pick the same cameras.

#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "drlf/render/render.h"

namespace drlf {

class PerRayApertures {
 public:
  // Throws std::invalid_argument for an aperture_scale that is not the camera's size.
  PerRayApertures(const LightField& lf, const DesiredCamera& camera,
                  const RenderSettings& settings);

  // Whether sizes vary per ray (a shrinking or per-pixel aperture); if not, every ray takes
  // settings.aperture.
  bool varies() const { return varies_; }
  // The aperture size of the ray through pixel (x, y) that crosses C at st0: the settings' size,
  // scaled by aperture_scale, shrunk to 2 m + 1 at m spacings from the populated rectangle's edge,
  // and, when sizes vary, quantised down to kQuantum (so a shrunk support never grows past the
  // edge).
  double SizeAt(int x, int y, const Vec2& st0) const;
  // The aperture of that size (settings.aperture when sizes do not vary). Each size is made on
  // its first use (thread-safe): making a disc or Gaussian integrates it numerically.
  const Aperture& For(double size) const;
  // The largest size any ray can take.
  double max_size() const { return max_size_; }

  static constexpr double kQuantum = 0.125;

 private:
  const RenderSettings* settings_;
  bool varies_ = false, per_pixel_ = false;
  Vec2 lo_, hi_;  // the populated rectangle of C
  double max_size_ = 0;
  // Sizes kQuantum, 2 kQuantum, ... when they vary, each made on its first use.
  mutable std::vector<std::optional<Aperture>> apertures_;
  std::unique_ptr<std::once_flag[]> made_;
};

}  // namespace drlf
