#pragma once
// Sampling the synthetic aperture more densely than the cameras do, and leaving out samples that
// see an occluder (docs/sampling.md).
//
// The thesis' reconstruction (Section 4.1) sums the data cameras under the aperture: the filter
// is sampled only at the camera lattice. Where a scene point lies off the focal surface by d
// pixels of disparity per camera spacing, the sum is a set of copies d pixels apart instead of a
// blur (the "ghosts" of Section 4.1's wide apertures); plenoptic sampling (Chai et al. 2000) says
// the copies merge when they are at most about a pixel apart. Virtual cameras make them so:
//  - the aperture is sampled on a lattice N times finer than the cameras' (N per spacing along
//    each axis), with the same filter and normaliser (real cameras are its whole-number points);
//  - a virtual camera's sample of a desired ray is the colour of the first scene point on the line
//    from its centre through the ray's focal point, found in the two data cameras nearest it
//    (of the four around it) from their depth maps (a fixed-point iteration along that line,
//    else a march of a third of a pixel per step that steps over depth edges) and blended with
//    their bilinear weights, leaving out a camera whose point lies beyond the other's (it sees
//    past an occluder);
//  - per ray, the density is the coarsest one (at most N) at which the copies of what the
//    cameras under the aperture see are at most max_copy_px apart: where the scene is in focus
//    the ray is the thesis' sum, unchanged.
// Occlusion-aware blending: a sample (real or virtual) whose depth map says it sees something
// nearer than the focal point (beyond a relative tolerance) keeps only kOccludedWeight of its
// weight, and the sum is renormalised over the weights kept (Section 4.1's renormalisation). For
// a focal surface on the scene (a novel view focused on a depth map) this removes the occluder's
// colour from the seams.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "drlf/image/image.h"
#include "drlf/math/projection.h"
#include "drlf/util/parameter.h"

namespace drlf {

class LightField;
struct RenderOutput;
struct RenderSettings;
class DesiredCamera;

// What each data camera sees: per camera (indexed like lf.cameras()), one float channel of its
// view's size holding the depth along its principal axis (camera-space z, Projection::Depth) of
// the surface seen at each pixel centre; non-finite: nothing (a miss, the plane at infinity).
struct CameraDepthMaps {
  std::vector<Image> z;
  std::string source;  // where they came from, for messages: "the set's depth/ folder"
};

// The weight a sample keeps when it sees something nearer than the focal point, or, in a virtual
// camera's blend, when its data camera's point lies beyond another's.
inline constexpr double kOccludedWeight = 1e-3;

// The ranges front ends set (view/schema.h names them).
inline constexpr int kMaxVirtualDensity = 8;  // virtual cameras per spacing: cost grows as N^2
inline constexpr int kMaxAutoDensity = 4;     // what `auto` picks at most
inline constexpr ParameterSpec kVirtualDensitySpec{
    "sampling.virtual_cameras", {1, kMaxVirtualDensity}, "", "virtual cameras per spacing", true};
inline constexpr ParameterSpec kOcclusionToleranceSpec{
    "sampling.occlusion_tolerance", {0, 1, kOpen, kClosed}, "a relative depth", ""};
inline constexpr ParameterSpec kMaxCopySpec{
    "sampling.max_copy_px", {0.05, 100}, "a distance", "pixels"};

struct ApertureSampling {
  // N: the aperture is sampled on a lattice N times finer than the cameras' along each axis, at
  // most; per ray the coarsest density whose copies are at most max_copy_px apart. 1: only the
  // data cameras (the thesis' sum). Needs a camera lattice (a grid set).
  int density = 1;
  double max_copy_px = 1.0;
  // Reduce the weight of samples that see something nearer than the focal point.
  bool occlusion = false;
  double occlusion_tolerance = 0.03;  // relative depth: nearer than (1 - tolerance) times
  std::shared_ptr<const CameraDepthMaps> depths;  // needed by both

  bool active() const { return density > 1 || occlusion; }
};

// The one check of the sampling settings: density in [1, kMaxVirtualDensity], the specs above,
// depth maps of every camera's size when active, and a grid set for density > 1.
// ParameterError naming "sampling.virtual_cameras" / "sampling.occlusion_tolerance" /
// "sampling.max_copy_px"; InputError naming the depth maps' source for maps of the wrong size.
void ValidateApertureSampling(const LightField& lf, const ApertureSampling& sampling);

// The reference renderer with ApertureSampling active (RenderRayTraced calls it): one focal
// surface (a plane or a depth map) and one aperture. ParameterError("sampling") for a focal
// surface set or a per-ray aperture.
RenderOutput RenderSampledAperture(const LightField& lf, const DesiredCamera& camera,
                                   const RenderSettings& settings);

// The plenoptic sampling bound: the virtual cameras per spacing at which a scene spanning the
// disparities [d_lo, d_hi] (pixels per camera spacing), seen through focal surfaces spanning
// [f_lo, f_hi], shows copies at most max_copy_px apart: ceil(max |d - f| / max_copy_px), in
// [1, kMaxAutoDensity] (beyond it the cost, N^2 samples per cell, outgrows what the copies
// gain: the rays that need more still get their copies N times closer).
int PlenopticDensity(std::pair<double, double> scene_disparities,
                     std::pair<double, double> focal_disparities, double max_copy_px);

// Disparity (pixels per camera spacing, lf's model) of a homogeneous world point, from its
// distance to C (w = 0: the plane at infinity's).
double DisparityOfPoint(const LightField& lf, const Vec4& x);

// The range of disparities (pixels per camera spacing, lf's disparity model) of the finite depths
// in the maps, from each camera's centre distance to C; nullopt when none is finite.
std::optional<std::pair<double, double>> DisparityRangeOf(const LightField& lf,
                                                          const CameraDepthMaps& depths);

// A depth map seen by `from` (camera-space z per pixel) as seen by `to` (width x height): every
// pixel's point splatted to the nearest pixels of `to` with a z-buffer, then holes (disoccluded
// or cracks) filled from their farthest finite neighbours, repeated a few times. What an
// estimated map of one camera gives the others.
Image WarpDepthMap(const Projection& from, const Image& z_from, const Projection& to, int width,
                   int height);

// Every camera's depth map from one camera's map (WarpDepthMap; the reference camera keeps its
// own), in parallel over the cameras.
CameraDepthMaps CameraDepthsFromOneMap(const LightField& lf, int reference, const Image& z,
                                       std::string source);

}  // namespace drlf
