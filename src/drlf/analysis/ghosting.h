#pragma once
// A no-reference measure of ghosting: the energy of the repeated copies that the synthetic-aperture
// sum shows where the cameras sample the aperture too sparsely for the defocus (issue 32).
//
// A scene point off the focal surface reaches the exact sum (Section 4.1) once per camera: its
// copies in the desired image lie apart by its copy displacement, (d_Y - d_F) pixels per camera
// spacing along the image direction of each lattice axis (d_Y: the disparity of the point the
// desired ray sees, d_F: that of the focal point on the same ray). A smooth (thin-lens) blur
// several copies wide barely changes under a box filter as long as one copy displacement, but a
// staircase of copies does: the box's zeros sit exactly on the comb's harmonics, so it leaves the
// staircase's ramp and removes its ripple. Per pixel and axis a (s, then t):
//   R_a = I - Box_{tau_a}(I)               the ripple at the copy period (I: luminance),
//   D_a = I(p + tau_a / 2) - I(p - tau_a / 2)   the change of I over one copy displacement,
// and over the pixels M whose defocus reaches the threshold,
//   G = sum_M (R_s^2 + R_t^2) / sum_M (R_s^2 + R_t^2 + (D_s^2 + D_t^2) / 12).
// G is dimensionless and in [0, 1]: 0 for a smooth blur (and a constant image), 1/2 for the
// staircase of an edge's copies (its ripple is a sawtooth of variance step^2 / 12, as large as its
// slope's term), towards 1 for copies of a thin feature (ripple without slope). Unchanged when I
// is scaled. It cannot tell copies from texture of the scene at the copy period, so where the
// scene surface (and with it the defocus) is wrong, in-focus texture counts as ripple.

#include <memory>
#include <optional>

#include "drlf/analysis/depth_from_focus.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/image/image.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/render/desired_camera.h"
#include "drlf/util/parameter.h"

namespace drlf {

struct GhostingOptions {
  // Pixels whose copy displacement (the longer of the two axes') is at least this many pixels per
  // camera spacing are measured: below about 1, neighbouring copies merge under bilinear sampling.
  double threshold = 1.0;
};
inline constexpr ParameterSpec kGhostThresholdSpec{
    "threshold", {0, 1e4, kOpen, kClosed}, "a defocus", "pixels per camera spacing"};
// ParameterError("threshold") outside kGhostThresholdSpec (NaN too).
void ValidateGhostingOptions(const GhostingOptions& options);

struct GhostingResult {
  double energy = 0;    // G, in [0, 1] (0 when no pixel is measured)
  double fraction = 0;  // share of the image's pixels in M
  size_t pixels = 0;    // pixels in M
  // float, one channel, the image's size: (R_s^2 + R_t^2) over the mean of G's denominator on M,
  // so that its mean over M is G; NaN off M.
  Image map;
};

// G of `image` (linear RGB or grey, luminance measured) with the copy displacements
// `displacements` (float, 4 channels, the image's size: per pixel the image vectors (x, y) of one
// camera step along s, then along t, in pixels; NaN where unknown). A pixel is in M when its
// displacement reaches options.threshold, both ends of each of its boxes lie on the image and its
// value is finite. Throws InputError naming "displacements" when the sizes or channels differ,
// ParameterError as ValidateGhostingOptions.
GhostingResult MeasureGhosting(const Image& image, const Image& displacements,
                               const GhostingOptions& options = {});

// The image vector of one camera step along each axis of lf's camera surface, per pixel of the
// desired camera, for the exact sum focused on `focal` of a scene whose visible surface is
// `scene`: (q_Y - q_F) (M a)_xy / |m3| for axis a (q: inverse distance from C along its normal,
// M: the desired camera's 3x3 block, m3 its last row), the reference view's (d_Y - d_F) for a
// desired camera parallel to C. An axis the cameras do not span (a 1-D set) gets 0. NaN where
// the ray meets either surface nowhere. Format as MeasureGhosting's displacements.
Image CopyDisplacements(const LightField& lf, const DesiredCamera& camera,
                        const FocalSurface& focal, const FocalSurface& scene);

// The data camera whose centre lies nearest the desired camera's.
int NearestDataCamera(const LightField& lf, const DesiredCamera& camera);

// The scene surface the measure uses by default: drlf's depth from focus (options, with its view
// set to the data camera nearest the desired camera; its disparity range, when not given, the
// suggested sweep) as a depth-map surface of that camera. When `disparity` is given it is that
// camera's disparity map (pixels per camera spacing, HCI sign) instead; InputError naming
// "disparity" when its size is not the light field's.
std::shared_ptr<const DepthMapSurface> GhostingSceneSurface(const LightField& lf,
                                                            const DesiredCamera& camera,
                                                            const Image* disparity,
                                                            DepthOptions options = {});

}  // namespace drlf
