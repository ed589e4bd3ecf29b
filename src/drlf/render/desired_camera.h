#pragma once
// The desired camera K (thesis Section 7.1): a pinhole with a projection and a resolution.

#include <cstdint>
#include <optional>

#include "drlf/lightfield/lightfield.h"
#include "drlf/util/parameter.h"

namespace drlf {

class DesiredCamera {
 public:
  DesiredCamera() = default;
  // From a given 3x4 P and an image size. Throws std::invalid_argument for a singular P or a
  // non-positive size.
  DesiredCamera(const Projection& projection, int width, int height);

  // The default view, with the reference (centre) data camera's intrinsics and resolution: on a
  // grid, at the centre of the camera surface with the reference camera's orientation; for posed
  // cameras (no grid), at their mean pose (mean centre, chordal mean rotation).
  static DesiredCamera Default(const LightField& lf);
  // The pose, intrinsics and size of data camera i.
  static DesiredCamera OfDataCamera(const LightField& lf, int i);

  const Projection& projection() const { return projection_; }
  int width() const { return width_; }
  int height() const { return height_; }
  Ray RayThroughPixel(int x, int y) const { return projection_.RayThrough(x, y); }
  // The same projection matrix, exactly, and the same size.
  bool operator==(const DesiredCamera& o) const {
    return width_ == o.width_ && height_ == o.height_ &&
           projection_.pixel_from_world() == o.projection_.pixel_from_world();
  }

 private:
  Projection projection_;
  int width_ = 0, height_ = 0;
};

// Edits of a desired camera, applied in this order by MakeDesiredCamera: size (scales the
// intrinsics), focal length or field of view, position, rotation (then look-at).
struct DesiredCameraEdit {
  std::optional<std::pair<int, int>> size;  // width, height in pixels
  std::optional<double> fov_deg;            // horizontal field of view
  std::optional<double> focal_px;           // focal length in pixels (exclusive with fov)
  std::optional<Vec2> principal_point;      // pixels
  // Position: on the camera surface (s, t) and distance along C's normal (negative: behind C,
  // away from the scene; positive: in front of it, towards the scene).
  std::optional<Vec3> position_stz;
  std::optional<Vec3> rotate_deg;  // yaw (about camera y), pitch (about x), roll (about z)
  std::optional<Vec3> look_at;     // world point to look at (keeps the up direction)
  bool empty() const;              // no edit at all
  bool operator==(const DesiredCameraEdit&) const = default;
};

// The largest desired image drlf renders: kMaxImageSide pixels a side, kMaxImagePixels in all.
inline constexpr int kMaxImageSide = 16384;
inline constexpr int64_t kMaxImagePixels = int64_t{64} << 20;

// The ranges of the edits (util/parameter.h; view/schema.h names them for every front end).
inline constexpr ParameterSpec kFovSpec{
    "camera.fov_deg", {0, 180, kOpen, kOpen}, "an angle", "degrees"};
inline constexpr ParameterSpec kFocalLengthSpec{
    "camera.focal_px", {0, 1e7, kOpen, kClosed}, "a positive length", "pixels"};
inline constexpr ParameterSpec kPositionSpec{
    "camera.position_stz", {-1e6, 1e6}, "finite values", "camera spacings"};
inline constexpr ParameterSpec kRotateSpec{
    "camera.rotate_deg", {-360, 360}, "finite angles", "degrees"};
inline constexpr ParameterSpec kLookAtSpec{"camera.look_at", {-1e12, 1e12}, "a finite point", ""};

// The one range check of the edits: sizes 1..kMaxImageSide a side and at most kMaxImagePixels, fov
// strictly inside (0, 180) degrees and not together with a focal length, focal length in (0, 1e7]
// pixels, finite positions (|.| <= 1e6 camera spacings), angles (|.| <= 360) and points.
// ParameterError naming the field ("fov_deg", "size", ...).
void ValidateDesiredCameraEdit(const DesiredCameraEdit& edit);

// Applies edits to a base camera (usually DesiredCamera::Default), after
// ValidateDesiredCameraEdit. ParameterError("look_at") when the point to look at is the centre.
DesiredCamera MakeDesiredCamera(const LightField& lf, const DesiredCamera& base,
                                const DesiredCameraEdit& edit);

}  // namespace drlf
