#pragma once
// Integral photographs from a light field (thesis Ch. 8, Fig. 8-4): one sub-image per lenslet,
// rendered from the lenslet's principal point with the image plane parallel to the array's face
// and the focal surface through the object of interest, composited into one print at the print
// resolution. Placed under the lens array, the print shows the scene in 3-D without glasses.
//
// Geometry. The print pixel at offset d (mm, in the sheet's x and y) from a lenslet's principal
// point lies f mm behind it; the lenslet sends its colour along the line through that pixel and
// the principal point (paraxial model). So the sub-image is a pinhole camera at the principal
// point whose pixel grid is the print's, with focal length f * dpi / 25.4 pixels, and each print
// pixel holds the light field's radiance along its line. Where the scene lies behind the sheet
// (seen from the viewer; the array "in front of the object") it appears behind the display; where
// it lies on the viewer's side (the array "behind the object", as the thesis printed) it floats in
// front of it. Both come out of the same lines; the side only orients the sub-cameras.

#include <filesystem>
#include <optional>
#include <string>

#include "drlf/integral/lens_array.h"
#include "drlf/render/render.h"

namespace drlf {

// The width of a print's sheet in world units, where a caller gives it (PlacementForView's
// width_world); its row in Schema::kIntegral.
inline constexpr ParameterSpec kArrayWidthSpec{
    "integral.array_width", {0, 1e9, kOpen, kClosed}, "a width", "world units"};

// Where the scene of interest lies relative to the sheet, seen from the viewer.
enum class SceneSide {
  kBehind,   // the array is in front of the object: the object appears behind the display
  kInFront,  // the array is behind the object: the object floats in front of the display
};
std::string ToString(SceneSide side);

// The side of the sheet on which the focal surface meets the sheet's axis (the line through the
// sheet centre along its normal). A plane at infinity, or a plane parallel to the axis, counts as
// kBehind.
SceneSide FindSceneSide(const FocalSurface& focal, const ArrayPlacement& placement);

// The default placement: facing the camera surface with the orientation of the default desired
// camera (DesiredCamera::Default), centred at (s, t) on C and `distance` camera spacings along C's
// normal (position_stz, as --position), and as large as the default camera's field of view at that
// depth (the whole sheet inside it) unless width_world gives the sheet's width in world units.
// ParameterError("integral.place") for a zero distance or a non-finite position, and
// kArrayWidthSpec's for a width outside it.
ArrayPlacement DefaultPlacement(const LightField& lf, const LensArray& array,
                                const Vec3& position_stz, std::optional<double> width_world);

// The placement that prints what a desired camera sees (thesis Section 9.3: the viewer's current
// camera feeds the autostereoscopic renderer): facing the camera with its orientation, centred on
// its principal axis at `distance` world units of depth along it, and as large as its field of view
// there unless width_world gives the sheet's width. InputError for a non-positive or non-finite
// distance; kArrayWidthSpec's ParameterError for a width outside it.
ArrayPlacement PlacementFromCamera(const LensArray& array, const DesiredCamera& camera,
                                   double distance, std::optional<double> width_world);

// Distance along C's normal, in camera spacings, at which the focal surface meets the central ray
// of the default desired camera (DesiredCamera::Default, through pixel (width / 2, height / 2)):
// where a print's sheet and a quilt's convergence plane go by default. nullopt when the focus
// meets that ray at infinity, on the camera surface or not at all.
std::optional<double> FocusDistanceOnAxis(const LightField& lf, const FocalSurface& focal);

// Where a print's sheet goes for a view resolved on lf (as drlf integral places it): at
// position_stz when given (DefaultPlacement); else, given the view's camera (a view that names its
// camera, Section 9.3: the viewer's camera feeds the print), facing it and centred where its
// principal axis meets the focal surface (PlacementFromCamera); else facing C where the focal
// surface meets the default camera's central ray (FocusDistanceOnAxis), so objects in focus appear
// on the print's surface. ParameterError("focus") when the focus meets that axis at infinity, on C
// or behind the camera; InputError as DefaultPlacement and PlacementFromCamera.
ArrayPlacement PlacementForView(const LightField& lf, const LensArray& array,
                                const FocalSurface& focal, const DesiredCamera* view_camera,
                                std::optional<Vec3> position_stz,
                                std::optional<double> width_world);

// The sub-image camera of lenslet i: a pinhole at its principal point, image plane parallel to the
// sheet, pixel grid = the print's, covering the bounding box of the lenslet's cell (clipped to the
// print), whose top-left print pixel is returned in *x0, *y0. It looks towards `side`.
DesiredCamera LensletCamera(const LensArray& array, const ArrayPlacement& placement, int i,
                            SceneSide side, int* x0, int* y0);

struct IntegralOptions {
  bool show_progress = true;
  // Render lenslets concurrently (each sub-image is small). Turn off for renderers that must not
  // be called from several threads at once.
  bool parallel_lenslets = true;
};

struct IntegralStats {
  int lenslets = 0;
  int64_t pixels_rendered = 0;  // rays asked of the renderer (cell bounding boxes)
  double coverage = 0;          // fraction of the lenslets' pixels that met data cameras
  double seconds = 0;
  SceneSide side = SceneSide::kBehind;
};

// Renders the integral photograph: a linear float RGB image of array.print_width() x
// print_height() pixels; pixels of no lenslet (the sheet's margin) and rays that meet no data
// camera are black. The result does not depend on the thread count. Throws InputError for a
// lenticular array (use InterlaceLenticular) and std::invalid_argument for a bad excluded mask.
Image RenderIntegral(const LightField& lf, const LensArray& array, const ArrayPlacement& placement,
                     const RenderSettings& settings, const Renderer& renderer,
                     const IntegralOptions& options = {}, IntegralStats* stats = nullptr);

// ---- Files.

// What drlf knows about a print, kept beside it as <print>.json so integral-view can find it.
struct PrintInfo {
  LensArraySpec lens;
  ArrayPlacement placement;
  SceneSide side = SceneSide::kBehind;
};
std::filesystem::path PrintInfoPath(const std::filesystem::path& print);
// Writes / reads the sidecar. Write is atomic; InputError for a write failure, a missing or
// malformed file (naming it and the field).
void WritePrintInfo(const std::filesystem::path& json, const PrintInfo& info, bool overwrite);
PrintInfo ReadPrintInfo(const std::filesystem::path& json);

// The resolution stored in an image file, dots per inch; nullopt when the file says none.
// InputError for an unreadable file.
std::optional<double> ReadImageDpi(const std::filesystem::path& path);

// Writes the print as a one-page PDF at true size (the page is the sheet, the image drawn at the
// print's dpi) through Cairo. Atomic; InputError for an existing file without overwrite or a write
// failure.
void WritePrintPdf(const std::filesystem::path& path, const Image& print, double dpi,
                   bool overwrite);

}  // namespace drlf
