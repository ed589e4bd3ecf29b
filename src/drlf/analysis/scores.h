#pragma once
// Focus scores sigma(f, g)_F (thesis Section 4.3): the likelihood that a visible surface lies near
// a point of a focal surface, from the smoothness of the radiance function there (how much the
// colours that the data cameras see at that point agree). Computed as a preprocessing step at the
// pixels of a reference camera on many planes, squashed to a few planes with a combining function
// lambda, and kept as one score texture per plane.
//
// Score textures are indexed by the reference camera's pixel coordinates: texel (x, y) of plane k
// holds the score of the point where the reference camera's ray through (x, y) meets plane k. A
// ray of any other desired camera looks its score up by projecting its intersection with plane k
// into the reference camera (a plane-to-image homography, so this is the thesis' (f, g) texture
// with (f, g) chosen as reference pixels).

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "drlf/aperture/aperture.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/image/image.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/render/desired_camera.h"
#include "drlf/util/enum_names.h"
#include "drlf/util/parameter.h"

namespace drlf {

// A sweep of planes parallel to the camera surface, nearest first, uniform in disparity (and so in
// inverse depth q = 1/z, Section 4.2). q = 0 is the plane at infinity; q < 0 lies beyond it.
struct PlaneStack {
  std::vector<FocalPlane> planes;
  std::vector<double> disparities;     // pixels per unit camera spacing (HCI sign)
  std::vector<double> inverse_depths;  // q = 1/z, z along C's normal in world units
  size_t size() const { return planes.size(); }
  // Depth of plane k along C's normal (+inf for q = 0, negative beyond infinity).
  double depth(size_t k) const;
};

// count planes from disparity d_near to d_far inclusive (count >= 1; one plane sits at d_near).
// Throws std::invalid_argument for count < 1 or non-finite disparities.
PlaneStack PlanesByDisparity(const LightField& lf, double d_near, double d_far, int count);
// count planes from depth z_near to z_far (> 0, may be +inf), uniform in 1/z.
PlaneStack PlanesByDepth(const LightField& lf, double z_near, double z_far, int count);
// A stack of any planes parallel to C given by inverse depth q (as PlanesByDisparity makes them).
PlaneStack PlanesByInverseDepth(const LightField& lf, const std::vector<double>& inverse_depths);

// How the colours of the cameras at one focal point are turned into a cost (low = consistent).
enum class ColorCost {
  // Mean squared deviation from the mean colour: the thesis' "lowest variance" (Fig. 4-12). Any
  // occluded camera drags it up.
  kVariance,
  // Robust: squared deviations from the per-channel median colour, of which only the smallest
  // keep_fraction are averaged (a least-trimmed-squares variance). Near an occluding edge a
  // minority of the cameras see the occluder instead of the surface; they deviate most from the
  // median and are trimmed away, so the surface still scores as consistent. The median (not the
  // mean) is the centre because it is itself unmoved by up to half the cameras being outliers.
  kTrimmedVariance,
  // Median absolute deviation from the per-channel median (summed over channels, squared so it has
  // the units of a variance): the most robust (50% breakdown), but noisier on few cameras.
  kMedianAbsoluteDeviation,
  // Robust mean over every camera: the mean of rho(e) = tau e / (e + tau) over the squared
  // deviations e from the centre (the median, or the centre camera's colour), tau = 3 tolerance^2
  // (a spread of `tolerance` per channel). Small deviations count fully, so every unoccluded
  // camera, the outermost ones too, sharpens the minimum (a trimmed variance keeps only the
  // cameras that agree best, which at a slightly wrong plane are the ones nearest the centre, and
  // so locates the minimum less precisely); an occluded or mismatched camera adds at most tau.
  kRobust,
};
inline constexpr EnumNames<ColorCost, 4> kColorCostNames{
    "colour cost",
    {{{ColorCost::kVariance, "variance"},
      {ColorCost::kTrimmedVariance, "trimmed"},
      {ColorCost::kMedianAbsoluteDeviation, "mad"},
      {ColorCost::kRobust, "robust"}}}};
std::string ToString(ColorCost c);
// "variance", "trimmed", "mad" or "robust" (any case); ParameterError("cost") otherwise.
ColorCost ColorCostFromString(const std::string& s);

// Values the colour cost is computed in.
enum class CostSpace {
  kEncoded,  // the files' sRGB code values / 255: dark textures count as much as bright ones
  kLinear,   // linear light, as the renderer blends
};

// How views are sampled between pixels.
enum class SampleFilter {
  kBilinear,
  // Catmull-Rom (Keys' cubic convolution, a = -1/2), separable 4x4 taps; bilinear within 1 px of
  // a view's edge. Bilinear interpolation blurs a texture most at half-pixel shifts and not at all
  // at whole-pixel ones, so a plane whose shifts are whole pixels in every view (integer
  // disparities on a rectified grid) looks more consistent than its neighbours and pulls the
  // estimates of weakly textured surfaces to it ("pixel locking"); the cubic keeps far more of
  // the texture's contrast at every shift.
  kCubic,
};
inline constexpr EnumNames<SampleFilter, 2> kSampleFilterNames{
    "sample filter", {{{SampleFilter::kCubic, "cubic"}, {SampleFilter::kBilinear, "bilinear"}}}};

inline constexpr int kMaxDeviationWindow = 8;
// The ranges of the options front ends set (util/parameter.h; view/schema.h names them).
inline constexpr ParameterSpec kKeepFractionSpec{"keep", {0, 1, kOpen, kClosed}, "a fraction", ""};
inline constexpr ParameterSpec kToleranceSpec{
    "tolerance", {0, 10, kOpen, kClosed}, "a colour spread", ""};
inline constexpr ParameterSpec kDeviationWindowSpec{
    "scores.deviation_window", {0, kMaxDeviationWindow}, "", "", true};

struct ScoreOptions {
  // Cameras that vote: those under this aperture centred at the foot of the reference camera's
  // centre on C (weights only select; every selected camera counts equally). nullopt: every
  // camera of the light field.
  std::optional<Aperture> aperture;
  std::vector<uint8_t> excluded;  // cameras left out, indexed like lf.cameras(); empty: none
  ColorCost cost = ColorCost::kTrimmedVariance;
  double keep_fraction = 0.5;  // kTrimmedVariance: fraction of cameras kept, in (0, 1]
  CostSpace space = CostSpace::kEncoded;
  SampleFilter filter = SampleFilter::kBilinear;
  // sigma = exp(-cost / (2 tolerance^2)): a colour spread of `tolerance` (in the cost space's
  // units, per channel) scores exp(-1.5) ~ 0.22 (3 channels).
  double tolerance = 0.03;
  int min_cameras = 2;  // fewer valid samples than this: cost NaN, score 0
  // kTrimmedVariance and kMedianAbsoluteDeviation: when the reference camera is this data camera,
  // deviations are taken from its own colour at the pixel instead of the median. It sees the
  // surface it looks at by definition, so this centre is right even where most other cameras are
  // occluded (the occlusion-aware choice for depth maps of a data view). -1: the median.
  int centre_camera = -1;
  bool show_progress = false;
  // Also give ComputeScoreRows' sink the luminance (Rec. 709, in the cost space) of the voters'
  // mean colour at each pixel and plane: the image refocused on the plane through the voting
  // cameras, all weighted alike (Chapter 10's wide-aperture image, whose sharpness is the focus
  // cue). NaN where nothing votes.
  bool mean_luminance = false;
  // kTrimmedVariance about a centre camera: where the centre view's texture is weak, each voter's
  // squared deviation is replaced by its mean over a (2 deviation_window + 1)^2 window of
  // reference pixels before the voters are ranked. Why: in an 8-bit view a weak texture changes
  // by less than a code per pixel, so at a whole-pixel shift many samples copy the centre's code
  // exactly, their deviations are 0, and the smallest of them (what the trimmed cost keeps) pull
  // weakly textured surfaces to integer disparities ("quantisation locking": a pale wall at
  // disparity 1.14 is estimated at 1.0 per pixel). Window means are rarely 0. Weak: the centre's
  // largest central difference (over channels and both axes) g, in 8-bit codes per pixel, with
  // the window's share 1 for g <= window_gradient[0], 0 for g >= window_gradient[1], linear
  // between, so strong edges (thin structures) keep per-pixel deviations. 0: per pixel
  // everywhere.
  int deviation_window = 0;  // in [0, kMaxDeviationWindow]
  std::array<double, 2> window_gradient = {1.0, 3.0};
};

// Costs and scores on a stack of planes, as textures over the reference camera's pixels.
struct ScoreVolume {
  int width = 0, height = 0;
  Projection reference;  // pixel_from_world of the reference camera
  std::vector<FocalPlane> planes;
  std::vector<double> disparities;     // per plane, when the planes are parallel to C
  std::vector<double> inverse_depths;  // per plane, when the planes are parallel to C
  std::vector<Image> cost;   // per plane: one-channel float colour cost, NaN where unknown
  std::vector<Image> score;  // per plane: one-channel float sigma in [0, 1] (white = likely)
  size_t size() const { return planes.size(); }
};

// Costs and scores of every plane of the stack at every pixel of the reference camera: each pixel's
// ray is intersected with the plane (a homography per data camera), every voting camera is sampled
// there (options.filter), and the colours' cost is taken (samples off a data image do not vote).
// When every homography is a pure shift (planes parallel to C over rectified views), a plane's
// samples of a view are rows of the view blended with constant weights, and the sampling and the
// variance and the trimmed variance about a centre camera run in SIMD lanes of pixels (Highway,
// sweep_kernels.h); other cases sample per pixel. Parallel over planes and rows; the result does
// not depend on the thread count. Throws std::invalid_argument for an
// empty stack, a bad keep_fraction or an excluded mask of the wrong size.
ScoreVolume ComputeScores(const LightField& lf, const DesiredCamera& reference,
                          const PlaneStack& planes, const ScoreOptions& options);

// Receives one row of a sweep: the colour costs and scores of row y of plane k (the reference's
// width values each; the pointers are valid during the call only), and the mean luminance of the
// samples when ScoreOptions::mean_luminance is set (else nullptr). Called from worker threads,
// once per (plane, row), in no particular order.
using ScoreRowSink = std::function<void(int k, int y, const float* cost, const float* score,
                                        const float* mean_luminance)>;

// ComputeScores without the volume: each (plane, row) goes to sink as it is done, so a caller
// that wants the costs in another layout (the depth map's pixel-major cost volume) stores nothing
// twice. Same checks, samples and values as ComputeScores.
void ComputeScoreRows(const LightField& lf, const DesiredCamera& reference,
                      const PlaneStack& planes, const ScoreOptions& options,
                      const ScoreRowSink& sink);

// The colour cost of a set of samples (linear or encoded RGB, as given); NaN when fewer than
// min_count. scratch is reused storage. Exposed for the radiance images and the tests.
// centre: the colour deviations are measured from (nullptr: the per-channel median).
// tolerance: ScoreOptions::tolerance, for kRobust.
float ColorSampleCost(std::vector<Vec3f>& samples, ColorCost cost, double keep_fraction,
                      int min_count, std::vector<float>* scratch, const Vec3f* centre = nullptr,
                      double tolerance = 0.03);

// Score from cost: exp(-cost / (2 tolerance^2)); 0 for NaN.
inline float ScoreFromCost(float cost, double tolerance) {
  if (!(cost == cost)) return 0.0f;
  return static_cast<float>(std::exp(-cost / (2.0 * tolerance * tolerance)));
}

// How each cost slice is aggregated over a window of the reference image before the planes are
// compared (local evidence of one pixel is noisy; its neighbours on the same surface agree).
struct CostAggregation {
  enum class Kind {
    kNone,
    kBox,     // plain mean over a (2 radius + 1)^2 window: the classic plane sweep
    kGuided,  // guided filter (He et al. 2010, OpenCV ximgproc) with the reference view as guide:
              // a mean over neighbours of similar colour, so depth edges stay sharp
  };
  Kind kind = Kind::kGuided;
  int radius = 4;     // pixels
  double eps = 1e-4;  // guided filter regulariser, on sRGB values in [0, 1]
};
inline constexpr EnumNames<CostAggregation::Kind, 3> kCostAggregationNames{
    "cost aggregation",
    {{{CostAggregation::Kind::kNone, "none"},
      {CostAggregation::Kind::kBox, "box"},
      {CostAggregation::Kind::kGuided, "guided"}}}};

// Aggregates every cost slice (CostAggregation) and recomputes the scores from the aggregated
// costs with `tolerance`. guide: the reference view, the volume's size (unused by kBox/kNone).
// NaN costs (no votes) are first set to the slice's largest finite cost so they do not spread.
// Throws std::invalid_argument for a guide of the wrong size.
void AggregateCosts(ScoreVolume* volume, const Image& guide, const CostAggregation& aggregation,
                    double tolerance);

// Combining function lambda of the squashing step.
enum class SquashLambda {
  kMax,   // the thesis' choice: the best score in the group
  kMean,  // the average score in the group
  kSum,   // the total, clipped to 1 (rewards surfaces seen by several planes of a group)
};
inline constexpr EnumNames<SquashLambda, 3> kSquashLambdaNames{
    "squash function",
    {{{SquashLambda::kMax, "max"}, {SquashLambda::kMean, "mean"}, {SquashLambda::kSum, "sum"}}}};
std::string ToString(SquashLambda l);
// "max", "mean" or "sum" (any case); ParameterError("squash_function") otherwise.
SquashLambda SquashLambdaFromString(const std::string& s);

// Where the plane that stands for a group of squashed planes is put.
enum class SquashPlacement {
  // The group's plane with the largest total score over the texture: the depth in the group where
  // most visible surface lies (a group holding the back wall is represented at the wall).
  kMostLikely,
  // The group's mean inverse depth (planes parallel to C) or its middle plane (other planes).
  kGroupMean,
};

// Squashes the volume to k planes (Section 4.3, Fig. 4-13): plane i of the result stands for the
// consecutive group [i n / k, (i + 1) n / k) of the input planes, is placed as `placement` says,
// and has the score lambda(sigma_j for j in the group). Costs of the result are the group's
// minimum. Throws std::invalid_argument for k < 1 or k > size().
ScoreVolume SquashScores(const LightField& lf, const ScoreVolume& volume, int k,
                         SquashLambda lambda,
                         SquashPlacement placement = SquashPlacement::kMostLikely);

// Per reference pixel: the index of the best-scoring plane (-1 where every score is 0), as an int
// vector of width * height.
std::vector<int> BestPlanePerPixel(const ScoreVolume& volume);

}  // namespace drlf
