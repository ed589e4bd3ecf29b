#pragma once
// Multiple focal surfaces (thesis Section 4.3, Fig. 4-9 to 4-15): the pipeline that builds a
// scored set of focal planes from a light field (scores on many planes at a reference camera's
// pixels, squashed to a few), for any front end. The set is a FocalSurface
// (focal/focal_surface.h), so it renders through the one render path: RenderSettings::focal set to
// it, with RenderSettings::n_best and shrink_aperture (render/render.h).

#include <memory>
#include <string>

#include "drlf/analysis/scores.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/render/render.h"

namespace drlf {

// The planes and score textures of a (usually squashed) score volume as a focal surface set.
// Throws std::invalid_argument for an empty volume.
FocalSurfaceSet MakeFocalSurfaceSet(const ScoreVolume& volume);

// How a scored plane set is built from a light field.
struct MultiFocalOptions {
  PlaneStack planes;          // the planes scored, nearest first (scores.h: PlanesByDepth, ...)
  int reference_camera = -1;  // data camera whose pixels carry the score textures; -1: the centre
  ScoreOptions scores;        // the colour cost, its tolerance and the cameras that vote
  int squash_to = 0;          // squash to this many planes (Fig. 4-13); 0 keeps every plane
  SquashLambda lambda = SquashLambda::kMax;
  SquashPlacement placement = SquashPlacement::kMostLikely;
};

// A built set with the scores it came from.
struct ScoredPlaneSet {
  std::shared_ptr<const FocalSurfaceSet> set;
  ScoreVolume volume;                        // the (squashed) volume the set was made from
  int scored_planes = 0;                     // planes scored before the squash
  SquashLambda lambda = SquashLambda::kMax;  // the squash's combining function
  DisparityModel model;                      // the light field's (its depths may be unknown)
  // "4 planes (squashed from 16 with max) at depths 15.2, 24.1, 40.3, 90.9"; "at disparities
  // ..." (pixels per camera spacing) where the model knows no depth (depth_known()).
  std::string Describe() const;
};

// Scores options.planes at the reference camera (skipping options.scores.excluded), squashes them
// to squash_to planes, and makes the set. Throws std::invalid_argument for an empty plane stack, a
// squash_to larger than the stack, or a reference camera that does not exist.
ScoredPlaneSet BuildFocalSurfaceSet(const LightField& lf, const MultiFocalOptions& options);

}  // namespace drlf
