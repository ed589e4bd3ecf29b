#pragma once
// The viewer's desired camera and how input moves it (thesis Section 9.3, Fig. 9-1): a pinhole
// with a pose (orientation and centre) and intrinsics held independently of the window size, so
// the frame follows the window while the view stays put. Every amount is in camera spacings (the
// length of the camera surface's s axis in world units) or degrees; docs/viewer.md states them.
//
// Movements are in the camera's own frame (x right, y down, z forward, as the loaders' OpenCV
// frames): a drag moves the camera perpendicular to its view direction, a dolly along it, and a
// rotation turns it about its eye. Left-handed data sets (a reflection in the pose) work the same,
// since every edit is composed in the camera frame.

#include <cmath>

#include "drlf/lightfield/lightfield.h"
#include "drlf/render/desired_camera.h"

namespace drlf::viewer {

// How far input moves the camera. The documented amounts (docs/viewer.md).
inline constexpr double kPanSpacingsPerPixel = 0.02;   // left-drag: 50 pixels per camera spacing
inline constexpr double kRotateDegreesPerPixel = 0.2;  // right-drag about the eye
// Shift + vertical drag: a drag over the window's height moves the camera this fraction of the
// distance to the focus (DollySpacingsPerPixel).
inline constexpr double kDollyFocusFractionPerWindow = 0.5;
inline constexpr double kKeyStepSpacings = 0.25;  // A D Q E, one press; W S at least this
// W / S: a press moves as a shift-drag over 1/kKeyDollyPressesPerWindow of the window's height
// (KeyDollySpacings).
inline constexpr double kKeyDollyPressesPerWindow = 20;
inline constexpr double kKeyStepDegrees = 2.0;  // arrow keys, one press
// , and . : the data cameras' focal length (Section 9.2) times 2^(-1/8) or 2^(1/8), one press.
inline const double kDataFocalStep = std::exp2(1.0 / 8);

class NavCamera {
 public:
  NavCamera() = default;
  // The pose and intrinsics of a resolved camera (its horizontal field of view and principal
  // point are kept relative to its width).
  explicit NavCamera(const DesiredCamera& camera);

  // The desired camera at a frame of width x height pixels: same horizontal field of view, square
  // pixels scaled as the source camera's, principal point at the same place relative to the frame.
  DesiredCamera At(int width, int height) const;

  // Moves the camera by (dx, dy, dz) camera spacings along its own right, down and forward axes.
  void MoveInCameraFrame(const Vec3& d_cam, double spacing);
  // Turns the camera about its eye: yaw about its y axis (positive turns the view right), then
  // pitch about its x axis (positive turns it up), in degrees.
  void Rotate(double yaw_deg, double pitch_deg);
  // The same turn about a world point instead of the eye (Fig. 9-1's "Rotate About...", with the
  // point that click-to-focus found, Section 7.4): the camera orbits the point, which stays at the
  // same pixel and the same distance.
  void RotateAbout(const Vec3& pivot_world, double yaw_deg, double pitch_deg);

  // The input mappings of Section 9.3, for a drag of (dx, dy) pixels (x right, y down on screen):
  // the scene follows the cursor.
  //  - Pan: the camera moves by -kPanSpacingsPerPixel * (dx, dy) spacings along its right and down
  //    axes (drag right: the camera moves left).
  //  - Dolly: dragging up (dy < 0) moves it forward by spacings_per_pixel * -dy spacings.
  //  - Rotate: yaw -kRotateDegreesPerPixel * dx and pitch +kRotateDegreesPerPixel * dy degrees
  //    (drag right: the view turns left).
  //  - Rotate about a point: the same at degrees_per_pixel (OrbitDegreesPerPixel).
  void Pan(double dx, double dy, double spacing);
  void Dolly(double dy, double spacings_per_pixel, double spacing);
  void RotateByDrag(double dx, double dy);
  void RotateAboutByDrag(const Vec3& pivot_world, double dx, double dy, double degrees_per_pixel);

  // The camera a fraction f in [0, 1] of the way from a to b: the centre, field of view and the
  // other intrinsics linearly, the orientation by spherical linear interpolation (a reflection
  // of a left-handed set, the same in both, is kept).
  static NavCamera Interpolate(const NavCamera& a, const NavCamera& b, double f);

  // The orientation as yaw, pitch and roll in degrees from `reference` (a cam_from_world, e.g. the
  // default camera's): cam_from_world = (R_y(yaw) R_x(pitch) R_z(roll))^T reference, yaw and
  // pitch as Rotate turns them (right, up), roll about the view axis (positive: clockwise on
  // screen). SetYawPitchRoll sets it so (the handedness of reference kept).
  Vec3 YawPitchRoll(const Mat3& reference) const;
  void SetYawPitchRoll(const Mat3& reference, const Vec3& ypr_deg);
  void set_centre(const Vec3& c) { centre_ = c; }

  double fov_deg() const { return fov_deg_; }
  void set_fov_deg(double fov);  // clamped to [1, 170]
  const Vec3& centre() const { return centre_; }
  const Mat3& rotation() const { return R_; }  // cam_from_world (rows: right, down, forward)

 private:
  Mat3 R_ = Mat3::Identity();
  Vec3 centre_ = Vec3::Zero();
  double fov_deg_ = 60;
  double aspect_ = 1;      // fy / fx
  double ppx_frac_ = 0.5;  // (cx + 0.5) / width
  double ppy_offset_ = 0;  // (cy + 0.5 - height / 2) / width
};

// The camera spacing of lf in world units (the length of C's s axis).
double CameraSpacing(const LightField& lf);
// The extent of the data cameras on C, in camera spacings: the larger side of the box of their
// (s, t); at least 1.
double GridExtent(const LightField& lf);

// Section 7.4's rotation about a point: the degrees per pixel at which a drag across the window
// (width pixels) swings a camera `distance` spacings from the pivot across `extent` spacings (the
// camera grid), so that the camera stays over the data however far away the pivot is.
double OrbitDegreesPerPixel(double distance, double extent, int width);
// Into the scene (shift + vertical drag): the spacings per pixel at which a drag over the
// window's height (pixels) moves kDollyFocusFractionPerWindow of the distance to the focus
// (spacings; its absolute value: in a set without calibration a plane beyond the model's plane
// at infinity has a negative one). The distance is clamped to [extent, 100 extent], and taken
// as 10 extents when it is not finite (focus at infinity).
double DollySpacingsPerPixel(double focus_distance, double extent, int height);
// Into the scene by a key (W, S): the spacings one press moves, as a shift-drag over
// 1/kKeyDollyPressesPerWindow of the window's height (so 20 presses go half the way to the
// focus), and at least kKeyStepSpacings.
double KeyDollySpacings(double focus_distance, double extent);
// Where a camera centre lies relative to C: (s, t) and the distance along the normal, all in
// camera spacings (the `position_stz` of a view file).
Vec3 PositionStz(const LightField& lf, const Vec3& centre);
// The world point at (s, t) on C and z spacings along its normal (PositionStz's inverse).
Vec3 WorldFromStz(const LightField& lf, const Vec3& stz);
// The data camera nearest to the point (s, t) on C.
int NearestDataCamera(const LightField& lf, const Vec2& st);

}  // namespace drlf::viewer
