#pragma once
// Auto-focus (thesis Chapter 10) and click-to-focus (Section 7.4, the focal surface as a user
// interface).
//
// Auto-focus renders a sweep of focal planes with a wide aperture, so that only structure very
// near each plane is sharp, and measures the high-frequency energy (gradient magnitude) of each
// image or of a region of it (image/metrics.h's GradientEnergy, Sobel stencil): the plane with
// the most energy is the auto-focus plane, and the n best (local maxima of the energy) are the
// planes for a multi-focal render (Section 4.3).
//
// Click-to-focus finds, for one pixel of the desired view, the plane on which the cameras agree
// best about the colour seen through a small window around the pixel (the score of Section 4.3
// along that pixel's ray), refines it between planes, and returns its depth and the 3-D point.

#include <optional>
#include <vector>

#include "drlf/analysis/sampling.h"
#include "drlf/analysis/scores.h"
#include "drlf/image/metrics.h"
#include "drlf/render/render.h"
#include "drlf/util/parameter.h"

namespace drlf {

// The planes a front end sweeps when none are given (over the suggested focus range), and the
// ranges of the options (view/schema.h's Schema::kAutofocus rows; AutoFocus and ClickToFocus
// check them).
inline constexpr int kAutoFocusPlanes = 32;
inline constexpr ParameterSpec kAutoFocusNBestSpec{
    "autofocus.n_best", {1, 4096}, "", "planes", true};
inline constexpr ParameterSpec kClickFocusWindowSpec{
    "autofocus.window_radius", {0, 64}, "", "pixels", true};

// A faster sweep (the viewer's F on the whole view): the energy of a subsample of the view, tiles
// of tile x tile pixels on a tiles_x x tiles_y lattice spread over it at full resolution (the
// high frequencies are what is measured), first on every coarse_step-th plane; then, near the best
// of those, refined on that lattice and a denser one (refine_tiles_x x refine_tiles_y tiles of
// refine_tile pixels) together: every plane within refine_radius of it, and on outwards while the
// best refined plane is the last one refined on its side (a few tiles can favour another plane
// than the whole view does: the denser estimate climbs to its own peak). Its best plane is the
// exhaustive sweep's within a plane (tested on the sample, the knights and the Lytro set), for
// a few percent of its pixels and about half its planes.
struct AutoFocusSubsample {
  int tiles_x = 6, tiles_y = 4;
  int tile = 24;  // pixels
  int coarse_step = 4;
  int refine_tiles_x = 12, refine_tiles_y = 9;
  int refine_tile = 16;
  int refine_radius = 1;
};

struct AutoFocusOptions {
  Aperture aperture = Aperture(ApertureShape::kDisc, 6.0);  // wide: a shallow depth of field
  Vignetting vignetting = Vignetting::kRenormalize;
  std::vector<uint8_t> excluded;
  std::optional<PixelRegion> region;  // nullopt: the whole view
  int n_best = 4;
  // nullopt: every plane over every pixel (of the region).
  std::optional<AutoFocusSubsample> subsample;
  bool show_progress = false;
};

struct AutoFocusResult {
  PlaneStack planes;
  // Per plane (NaN: not scored). With a subsample: the refined estimate on the planes refined,
  // the coarse lattice's elsewhere; best is the best refined plane.
  std::vector<double> energy;
  int best = -1;  // plane of most energy
  // Up to n_best planes, most energy first: the local maxima of the energy curve, then (when too
  // few) the remaining planes by energy.
  std::vector<int> n_best;
};

// Sweeps the planes (only the region is rendered when one is given; with a subsample, only its
// tiles and the planes it scores: n_best then ranks the scored planes). Throws
// std::invalid_argument for an empty stack or a region outside the view, ParameterError for an
// n_best outside kAutoFocusNBestSpec.
AutoFocusResult AutoFocus(const LightField& lf, const DesiredCamera& camera,
                          const PlaneStack& planes, const AutoFocusOptions& options);

struct ClickFocusOptions {
  ScoreOptions scores;    // colour cost and voting cameras (excluded views, aperture)
  int window_radius = 3;  // the colour costs of a (2 r + 1)^2 window are summed
};

struct ClickFocus {
  bool found = false;           // false when no plane had any vote
  int plane = -1;               // index of the best plane of the stack
  double inverse_depth = 0;     // refined q = 1/z of the focus plane
  double disparity = 0;         // its disparity (pixels per unit camera spacing, HCI sign)
  double depth = 0;             // its distance from C along the normal (inf at q = 0)
  Vec3 p_world = Vec3::Zero();  // where the pixel's ray meets it (finite q only)
  std::vector<double> cost;     // window cost per plane (NaN: no votes)
  FocalPlane focal_plane;       // the plane to focus on (parallel to C at inverse_depth)
};

// The focus that brings pixel (x, y) of the desired camera into focus. Throws
// std::invalid_argument for a pixel outside the view or fewer than 3 planes, ParameterError for a
// window radius outside kClickFocusWindowSpec.
ClickFocus ClickToFocus(const LightField& lf, const DesiredCamera& camera, double x, double y,
                        const PlaneStack& planes, const ClickFocusOptions& options = {});

}  // namespace drlf
