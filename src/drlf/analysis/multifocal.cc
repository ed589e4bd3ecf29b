#include "drlf/analysis/multifocal.h"

#include <cmath>

#include "drlf/math/format.h"
#include "drlf/render/desired_camera.h"
#include "drlf/util/error.h"

namespace drlf {

FocalSurfaceSet MakeFocalSurfaceSet(const ScoreVolume& volume) {
  if (volume.size() == 0) ThrowInvalidArgument("MakeFocalSurfaceSet: the score volume is empty");
  return FocalSurfaceSet(volume.planes, volume.reference, volume.score);
}

ScoredPlaneSet BuildFocalSurfaceSet(const LightField& lf, const MultiFocalOptions& options) {
  const int n = static_cast<int>(options.planes.size());
  if (n == 0) ThrowInvalidArgument("BuildFocalSurfaceSet: no planes to score");
  if (options.squash_to < 0 || options.squash_to > n)
    ThrowInvalidArgument("BuildFocalSurfaceSet: squash_to {} for {} planes", options.squash_to, n);
  const int ref = options.reference_camera < 0 ? lf.CentreCamera() : options.reference_camera;
  if (ref >= static_cast<int>(lf.size()))
    ThrowInvalidArgument("BuildFocalSurfaceSet: no reference camera {} (the light field has {})",
                         ref, lf.size());
  ScoredPlaneSet out;
  out.scored_planes = n;
  out.lambda = options.lambda;
  out.model = lf.disparity_model();
  out.volume =
      ComputeScores(lf, DesiredCamera::OfDataCamera(lf, ref), options.planes, options.scores);
  const int k = options.squash_to > 0 ? options.squash_to : n;
  if (k < n) out.volume = SquashScores(lf, out.volume, k, options.lambda, options.placement);
  out.set = std::make_shared<const FocalSurfaceSet>(MakeFocalSurfaceSet(out.volume));
  return out;
}

std::string ScoredPlaneSet::Describe() const {
  std::string depths;
  const bool known = model.depth_known();
  for (size_t i = 0; i < volume.size(); ++i) {
    const double q = i < volume.inverse_depths.size() ? volume.inverse_depths[i] : 0;
    const std::string z = i >= volume.inverse_depths.size() ? fmt::format("plane {}", i)
                          : known                           ? FormatDepth(1.0 / q)
                                  : fmt::format("{:.4g}", model.DisparityFromInverseDistance(q));
    depths += (i ? ", " : "") + z;
  }
  const int k = static_cast<int>(volume.size());
  return fmt::format("{} planes{} at {} {}", k,
                     k < scored_planes ? fmt::format(" (squashed from {} with {})", scored_planes,
                                                     ToString(lambda))
                                       : "",
                     known ? "depths" : "disparities", depths);
}

}  // namespace drlf
