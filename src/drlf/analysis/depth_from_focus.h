#pragma once
// Depth from focus (thesis Chapter 10): a per-pixel disparity (or depth) map of one view from the
// score volume of a plane sweep. Robust, occlusion-aware colour costs (scores.h), then either
//  - kSemiGlobal (the default): semi-global matching over the cost volume with colour-adaptive
//    penalties (sgm.h), which propagates confident choices into weakly textured areas and keeps
//    slanted surfaces smooth, a parabola through the aggregated cost for the sub-plane
//    disparity, a per-pixel confidence, and a small edge-aware weighted median; or
//  - kWinnerTakeAll: the plane of least cost per pixel, the parabola, and the weighted median
//    (OpenCV ximgproc) that removes the isolated wrong choices (the method before SGM).

#include <optional>
#include <vector>

#include "drlf/analysis/scores.h"
#include "drlf/analysis/sgm.h"
#include "drlf/image/image.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/render/aperture_sampling.h"
#include "drlf/util/parameter.h"

namespace drlf {

// Local plane fit: per pixel, a weighted least-squares plane d = a + b u + c v through the
// disparities of its (2 radius + 1)^2 window, weighted by their confidence and their colour
// similarity to the pixel (Gaussian of sigma colour_sigma on sRGB values), refit once with
// Gaussian residual weights of sigma residual_sigma; the pixel gets a. Unlike a median or a mean it
// keeps slanted surfaces slanted while averaging the noise of the per-pixel choices.
struct PlaneFitOptions {
  int radius = 5;  // 0: none
  double colour_sigma = 0.05;
  double residual_sigma = 1.5;  // in plane steps (DepthFromFocus scales it)
};
// In place; pixels with non-finite disparity are left out and left alone. Throws
// std::invalid_argument when the sizes differ.
void LocalPlaneFit(Image* disparity, const Image& confidence, const Image& guide,
                   const PlaneFitOptions& options);

enum class DepthMethod { kSemiGlobal, kWinnerTakeAll };
inline constexpr EnumNames<DepthMethod, 2> kDepthMethodNames{
    "depth method", {{{DepthMethod::kSemiGlobal, "sgm"}, {DepthMethod::kWinnerTakeAll, "wta"}}}};
std::string ToString(DepthMethod m);                      // "sgm", "wta"
DepthMethod DepthMethodFromString(const std::string& s);  // ParameterError("method") otherwise

struct DepthOptions {
  int view = -1;  // camera whose depth is estimated; -1: the centre camera
  DepthMethod method = DepthMethod::kSemiGlobal;
  // Disparity range swept (pixels per unit camera spacing, HCI sign); nullopt: the light field's
  // depth range widened by 10% of its span, or, when it states none, the range estimated from the
  // data (lightfield/disparity_range.h) widened the same way (InputError when too few points
  // match).
  std::optional<std::pair<double, double>> disparity_range;
  int planes = 64;
  // Cost measure and voting cameras. Defaults for depth maps: the trimmed variance keeping the
  // best 30% of the cameras (HCI backgammon: a gap between occluders is seen by few views).
  // Catmull-Rom sampling (SampleFilter::kCubic): no pull to whole-pixel shifts.
  ScoreOptions scores = [] {
    ScoreOptions s;
    s.keep_fraction = 0.3;
    s.filter = SampleFilter::kCubic;
    // 3x3 windows of deviations where the view's texture is weak (ScoreOptions: without them the
    // trimmed cost locks weakly textured surfaces of 8-bit views to integer disparities).
    s.deviation_window = 1;
    return s;
  }();
  // Deviations are measured from the view's own colour (ScoreOptions::centre_camera = view)
  // unless scores.centre_camera is set: the view sees the surface it is estimating.
  bool centre_on_view = true;
  // Off by default: on HCI backgammon any window aggregation before the choice fattens the
  // foreground into the narrow background gaps more than it removes noise; the weighted median
  // after the choice does better (docs/focus.md has the figures).
  CostAggregation aggregation = {CostAggregation::Kind::kNone, 0, 1e-2};
  bool refine = true;  // sub-plane parabola refinement
  // kSemiGlobal: the matching cost of a plane is 1 - score (in [0, 1]); the penalties are in
  // those units.
  SgmOptions sgm;
  PlaneFitOptions plane_fit;  // kSemiGlobal, after the weighted median
  // Weighted median filter (Zhang et al. 2014, ximgproc::weightedMedianFilter) guided by the view:
  // radius in pixels (0: none) and sigma of its colour weights on 8-bit values. -1: the method's
  // default (kWinnerTakeAll: 12; kSemiGlobal: 4).
  int median_radius = -1;
  double median_sigma = 12.0;
  // kSemiGlobal: the median replaces only the outliers, the disparities more than
  // median_keep_steps plane steps from it; the others keep their own value (a median shifts a
  // slanted surface by its slope times the offset of the window's weighted centre). 0: every
  // pixel takes the median (kWinnerTakeAll always does).
  double median_keep_steps = 2.0;
  // The focus cue (Chapter 10, kSemiGlobal only): the share, in [0, 1], of the matching cost
  // taken from the sharpness of the image refocused on each plane through the voting cameras
  // (FocusMeasure: gradient energy over a (2 focus_radius + 1)^2 window), as 1 - its ratio to the
  // pixel's sharpest plane; the rest is the correspondence cue 1 - sigma of the same sweep. 0: the
  // correspondence cue alone.
  double focus_weight = 0.0;
  int focus_radius = 3;
};

// The ranges of the options front ends set (util/parameter.h; view/schema.h names them).
inline constexpr ParameterSpec kDepthPlanesSpec{"planes", {3, 4096}, "", "planes", true};
inline constexpr ParameterSpec kDepthDisparitySpec{
    "disparity_range", {-1e6, 1e6}, "finite disparities", ""};
inline constexpr ParameterSpec kAggregationRadiusSpec{
    "aggregation.radius", {0, 100}, "", "pixels", true};
inline constexpr ParameterSpec kMedianRadiusSpec{"median_radius", {0, 100}, "", "pixels", true};
inline constexpr ParameterSpec kMedianKeepSpec{
    "median_keep_steps", {0, 1000}, "a distance", "plane steps"};
inline constexpr ParameterSpec kSgmPenaltySpec{"sgm.p1", {0, 1e6, kOpen, kClosed}, "a penalty", ""};
inline constexpr ParameterSpec kFocusWeightSpec{"focus_weight", {0, 1}, "a share", ""};
inline constexpr ParameterSpec kFocusRadiusSpec{"focus_radius", {0, 64}, "", "pixels", true};

// The one check of the options a front end sets: the ranges above, the scores' keep and
// tolerance (scores.h), a range of two different disparities, and the focus cue only with
// kSemiGlobal. ParameterError naming the member ("planes", "sgm.p1", "scores.keep_fraction").
void ValidateDepthOptions(const DepthOptions& options);

// The disparities the front ends (`drlf depth`, Python's lf.depth) sweep when none are given: the
// suggested focus range (SuggestFocusRange, `drlf info`) widened by 10% of its span on both sides.
std::pair<double, double> SuggestedDepthSweep(const LightField& lf);

struct DepthMap {
  Image disparity;  // float, one channel: pixels per unit camera spacing (HCI sign)
  Image depth;      // float, one channel: distance from C along its normal (world units)
  // float, one channel in [0, 1]. kWinnerTakeAll: the chosen plane's score. kSemiGlobal: how
  // clearly the aggregated cost picks its plane, 1 - S(best) / S(second best), where the second
  // best is the least cost at least two planes away.
  Image confidence;
  PlaneStack planes;  // the planes swept
};

// Every camera's depth map for the aperture sampling (render/aperture_sampling.h) when the set
// has none: the centre camera's depth from focus (the library's defaults over the front ends'
// sweep, SuggestedDepthSweep) as camera-space z, warped to the others (CameraDepthsFromOneMap).
// Throws as DepthFromFocus does.
CameraDepthMaps CameraDepthsFromFocus(const LightField& lf);

// Estimates the disparity map of opts.view. Throws InputError for a light field without a depth
// range when none is given and none can be estimated, std::invalid_argument for fewer than 3 planes
// or an empty range.
DepthMap DepthFromFocus(const LightField& lf, const DepthOptions& options);

// Chapter 10's focus measure of a refocused image (one-channel float, e.g. the sweep's mean
// luminance of a plane): the squared gradient magnitude (3x3 Sobel, scaled to a difference per
// pixel) summed over a (2 radius + 1)^2 window (a mean, OpenCV). Pixels with no value (NaN) and
// their 8 neighbours add nothing. Throws std::invalid_argument for other images.
Image FocusMeasure(const Image& refocused, int radius);

// Mixes the focus cue into a matching cost volume (costs in [0, 1]): cost = (1 - weight) cost +
// weight (1 - F_k / max_k F_k), F_k the FocusMeasure of plane k's refocused luminance
// (refocused: the planes' images, plane-major, each width x height values).
void AddFocusCue(CostVolume* volume, const float* refocused, double weight, int radius);

// The winner-take-all disparity of a score volume over planes uniform in disparity: per pixel the
// plane of least cost, refined (when refine) by the vertex of the parabola through it and its two
// neighbours, clamped to half a step. Also writes the chosen plane's score to *confidence when not
// null. Pixels without any cost get NaN.
Image DisparityFromCosts(const ScoreVolume& volume, bool refine, Image* confidence = nullptr);

// The disparity of an aggregated cost volume (sgm.h) over planes uniform in disparity
// (disparities[k] of plane k): per pixel the plane of least cost, refined by the parabola through
// it and its neighbours when refine, and the confidence of DepthMap::confidence.
Image DisparityFromCostVolume(const CostVolume& volume, const std::vector<double>& disparities,
                              bool refine, Image* confidence = nullptr);

// The edge-aware weighted median filter of DepthFromFocus, in place: guide is the view (its size),
// radius in pixels, sigma on 8-bit colour values. Non-finite disparities are replaced by fallback
// first.
void WeightedMedianFilter(Image* disparity, const Image& guide, int radius, double sigma,
                          float fallback);

// Disparity -> depth along C's normal with lf's disparity model (inf at q = 0, NaN where
// non-finite or behind the cameras).
Image DepthFromDisparity(const LightField& lf, const Image& disparity);

// The HCI benchmark's metrics (Honauer et al. 2016): percentage of pixels whose disparity is off by
// more than `threshold`, and the mean squared error times 100, over the image without a `border`
// pixel frame; pixels whose ground truth or estimate is not finite count as bad and are left out
// of the MSE. Throws InputError when the sizes differ.
struct DisparityErrors {
  double bad_pixel_percent = 0;
  double mse_x100 = 0;
  size_t pixels = 0;
};
DisparityErrors EvaluateDisparity(const Image& estimate, const Image& truth,
                                  double threshold = 0.07, int border = 15);

}  // namespace drlf
