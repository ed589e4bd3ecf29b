#pragma once
// The memory-coherent CPU renderer of thesis Section 7.2, with the planar homographies of 7.3.
//
// Instead of tracing every desired ray through every camera of its aperture (RenderRayTraced), it
// makes one pass per data camera over the region R_K of the desired image that the camera's
// aperture footprint covers, so each view is read once per frame. With a planar focal surface the
// sample position in view (s, t) is the composed homography M(C->D) = M(F->D) H(K->F) P(C->K) of
// Section 7.3 (math's PlaneInducedHomography, as in the OpenGL renderer), and the aperture centre
// of each desired ray is the homography of C into the desired image. The inner loops are SIMD
// (Highway, dispatched at run time) over 8-bit views with arithmetic in float; tiles of the desired
// image run in parallel (oneTBB), each camera added in a fixed order, so the result does not depend
// on the thread count.
//
// Paths, chosen per frame (CoherentPathFor):
//  - kShiftAdd: the desired camera lies on the camera surface, so every ray has the same aperture
//    centre and each camera one weight; when its homography is a pure translation (focal plane
//    parallel to C, desired image plane parallel too) the frame is a weighted shift-and-add.
//    Cameras whose homography is not a translation use the general kernel with that weight.
//  - kScaledShiftAdd: as kShiftAdd, but every homography is a scale and a translation (the
//    desired image plane parallel to C at another focal length or size than the views': the
//    viewer's window-sized frames). Bilinear interpolation stays separable: each camera's source
//    rows are decoded once per tile and interpolated vertically into its grid column's buffer,
//    and each column (cameras sharing the horizontal map) is resampled horizontally once.
//  - kHomography: the general planar case (desired camera anywhere, tilted focal plane).
//  - kPlaneSet: a scored plane set (Section 4.3) with one aperture for every ray. Each ray's
//    planes (its n best and their blend weights) are ranked first, as the reference ranks them;
//    then band by band each plane some pixel of the band chose is rendered by the planar paths on
//    that band, and each pixel blends its planes' results with the reference's weights.
//  - A shrinking aperture (Section 4.3) with a planar focus and the desired camera on C: every
//    ray crosses C at the desired centre and takes the same size, so the frame is the planar one
//    with the aperture resized (CoherentPathFor names that frame's planar path).
//  - kPerRay: focal surfaces and apertures chosen per ray (depth and disparity maps, scored plane
//    sets with n-best blending, shrinking and per-pixel apertures; Sections 4.2, 4.3). Per tile,
//    each ray's aperture centre, focal point(s) and aperture size are found once as the reference
//    finds them; each camera's pass is the general kernel with the focal point as a per-pixel
//    parallax (plane plus parallax: H_i p + q e_i) and the aperture's half width per pixel. A
//    plane set's n best planes are n passes, blended per pixel with the reference's weights.
//  - kReference: what kPerRay does not cover (image apertures, views that are not 8-bit with 3
//    or more channels, per-ray aperture sizes off a lattice) falls back to RenderRayTraced.
// Views that are not 8-bit with 3 or more channels, and image apertures, are sampled per pixel in
// double precision (Image::Bilerp, Aperture::Weight) inside the same camera-by-camera loop.

#include <string>

#include "drlf/render/render.h"

namespace drlf {

enum class CoherentPath { kShiftAdd, kScaledShiftAdd, kHomography, kPlaneSet, kPerRay, kReference };
std::string ToString(CoherentPath p);

// Which path RenderCoherent takes for this frame.
CoherentPath CoherentPathFor(const LightField& lf, const DesiredCamera& camera,
                             const RenderSettings& settings);

// Renders like RenderRayTraced (same weights, normalisation and vignetting) camera by camera.
// Agrees with it to float precision: see docs/performance.md for the tolerances the tests check.
// Throws std::invalid_argument for an excluded mask of the wrong size.
RenderOutput RenderCoherent(const LightField& lf, const DesiredCamera& camera,
                            const RenderSettings& settings);
// The same into *out, reusing its images when they already have the frame's size (float RGB and
// float weight), so a frame loop (the viewer, `drlf bench`) allocates nothing per frame.
void RenderCoherent(const LightField& lf, const DesiredCamera& camera,
                    const RenderSettings& settings, RenderOutput* out);

// The homography from desired pixels to homogeneous (s, t) on the camera surface: where each
// desired ray crosses C, i.e. its aperture centre.
Mat3 StFromDesiredPixel(const DesiredCamera& camera, const CameraSurface& surface);

}  // namespace drlf
