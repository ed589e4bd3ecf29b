#pragma once
// drlf-view's view model: the state that says what the window shows (the light field, the view:
// camera, focus, aperture, renderer, data cameras) and the operations on it that the panels, the
// key map, the mouse and the camera path share. No window, no GL drawing.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera_path.h"
#include "drlf/analysis/multifocal.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/lightfield/focus_range.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/render/render.h"
#include "drlf/view/view.h"
#include "navigation.h"
#include "viewer.h"

namespace drlf::viewer {

// What the focus controls set (docs/viewer.md, "Focus"): a plane parallel to C at the slider's
// disparity (tilted by two angles when tilted), the plane through three clicked points
// (Fig. 4-7), a scored plane set (multi-focal, Section 4.3), a depth or disparity map, or a view
// file's focal surface that the controls cannot express (kept until the focus changes).
enum class FocusMode { kPlane, kPoints, kPlaneSet, kMap, kFile };

// The name of a view's focus type, as view.json writes it.
const char* FocusTypeName(const ViewFocus& f);

// The aperture shapes of the keys 1 2 3 4 and the panel's list, and their names (the library's,
// kApertureShapeNames).
inline constexpr ApertureShape kShapes[] = {ApertureShape::kBox, ApertureShape::kTent,
                                            ApertureShape::kGaussian, ApertureShape::kDisc};
const char* const* ShapeNames();
// The renderers G steps through and the panel lists.
inline constexpr ViewRenderer kRenderers[] = {ViewRenderer::kCoherent, ViewRenderer::kGl,
                                              ViewRenderer::kGlAccumulate};

// The centre data camera's focal length and horizontal field of view (Section 9.2's panel).
struct DataFocal {
  double px = 0, fov_deg = 0;
};
DataFocal CentreDataFocal(const LightField& lf);

// A preview with fewer cameras: with camera_stride > 1, the grid's cameras off the stride's
// lattice through the camera nearest the aperture centre are added to *excluded (after the focal
// surface, which a plane set scores with them all), so the centre of the aperture keeps its
// camera.
void ExcludeOffStride(const LightField& lf, const DesiredCamera& camera, int camera_stride,
                      std::vector<uint8_t>* excluded);

// The status line and every message shown (scripted mode saves them).
struct StatusLog {
  // Shows s; an error is also printed on stderr.
  void Set(const std::string& s, bool error = false);
  std::string text;
  bool error = false;
  std::vector<std::string> messages;
};

struct ViewModel {
  // options: the command line's view flags (they override a view file's fields); status: where
  // the operations' messages go. Both outlive the model.
  ViewModel(const ViewerOptions& o, StatusLog* log) : options(o), status(log) {}

  // A loaded light field becomes the one shown (with its default view: SetDefaultView).
  void SetLightField(std::shared_ptr<const LightField> loaded);
  // The data set's default view with the command line's flags, from the centre of C.
  void SetDefaultView();
  // Takes a view (a file's): its camera becomes the navigation camera, its focus the focus.
  void AdoptView(const View& view);
  // Shows a key view: its camera and view; a plane focus by disparity becomes the slider's.
  void ApplyKey(const KeyView& k);
  // view.focus from the focus controls (focus_mode and its parameters).
  void UpdateFocusFromUi();
  void SetFocusDisparity(double d);
  void SetFocusMode(FocusMode mode);
  // Focus nearer (notches > 0) or farther, 1/64 of the suggested focus range a notch.
  void FocusStep(double notches);
  // A new frame is due. (The render worker's ViewSession resolves the focal surface again when
  // the focus, the excluded cameras or the camera a map depends on differ.)
  void Changed();
  // After the camera moved: a tilted plane follows it.
  void CameraMoved();
  // The keys' steps: a move by `step` camera spacings in the camera's own frame (x right, y
  // down, z forward), a turn by yaw and pitch degrees.
  void Move(const Vec3& step);
  void Turn(double yaw_deg, double pitch_deg);
  // Right-drag about the focal surface's point under the cursor where the drag starts (Section
  // 7.4), or about the eye.
  void ToggleRotateAboutPoint();
  // The point where the frame's ray through pixel (x, y) meets the focal surface (focal: the
  // exact frame's; nullptr: the plane at the slider's disparity); nullopt where it meets none or
  // meets it at infinity. A plane beyond the model's plane at infinity (a negative disparity in
  // a set without calibration) meets it behind the camera, which an orbit keeps at its pixel.
  std::optional<Vec3> FocalPointUnder(double x, double y, const FocalSurface* focal) const;
  // The distance from the camera to the slider's focal plane along C's normal, in camera
  // spacings (the set's own units; with the disparity model's guess where it states no
  // calibration, which is what the frames are rendered with). Infinite at the plane at infinity.
  double FocusDistanceSpacings() const;
  // W / S: one press's move into the scene (KeyDollySpacings of the distance to the focus).
  double KeyDollySpacings() const;
  // Cameras with weight in the aperture at the frame's central ray (0: the camera has left the
  // data); -1 when the view's aperture or excluded cameras do not resolve.
  int CamerasInApertureNow() const;
  // Back over the data after the camera left it: moved parallel to C until the frame's central
  // ray crosses C within the cameras' box (at the nearest camera if the aperture still holds
  // none), its orientation kept; reset when the ray is parallel to C.
  void BackToData();
  // Section 9.2: the data cameras' focal lengths times `scale` (the loaded set's, base_lf's).
  void SetDataFocalScale(double scale);
  void UseDataCameras(const ViewDataCameras& d);
  // The data cameras' focal length times kDataFocalStep^steps.
  void StepDataFocal(int steps);
  void SnapTo(int camera);
  // Snaps to the data camera after (by > 0) or before the nearest one, cyclically.
  void SnapStep(int by);
  // The camera back at the centre of C, keeping the field of view.
  void ResetCamera();
  // The data camera nearest the camera's centre.
  int NearestCamera() const;
  void SetApertureShape(ApertureShape shape);
  // The aperture's size times factor, within [0.5, 1000] spacings.
  void ScaleAperture(double factor);
  void ToggleVignetting();
  // The aperture as a lens's f-number, where the set knows depths (DisparityModel::depth_known)
  // and the focus is a plane parallel to C at a finite distance z: N = z / A, A the aperture's
  // width in world units (the focal cone's N: a lens of width A focused at z). nullopt elsewhere.
  std::optional<double> FNumber() const;
  // The aperture sized to f-number n; false (nothing changed) where FNumber has none, n <= 0 or
  // the width falls outside ScaleAperture's 0.5 to 1000 spacings.
  bool SetFNumber(double n);
  // The next of kRenderers.
  void NextRenderer();
  // The focus keys: the tilted plane on or off, multi-focal on or off, the next n-best (1..4).
  void ToggleTiltedPlane();
  void ToggleMultiFocal();
  void StepNBest();
  // An image aperture from file, read once (quiet: no message on success).
  void SetImageAperture(const std::filesystem::path& file, bool quiet = false);
  // Three-point mode (Fig. 4-7) on or off; PickedPoint takes each click-to-focus result.
  void StartPickingPoints();
  void PickedPoint(const Vec3& p_world, double disparity, double x, double y, bool finite);
  // Focuses on a map once the library accepts it for this light field (read, sized to its
  // camera); FocusOnMapFile takes a PFM or EXR file as the panel says (disparity or depth, seen
  // by the panel's camera).
  void FocusOnMap(FocusMap map);
  void FocusOnMapFile(const std::filesystem::path& file);

  // The frame's camera at `scale` times the window's frame size, and the view with it.
  DesiredCamera FrameCamera(double scale = 1) const;
  View ViewOfFrame(double scale = 1) const;
  // The view's excluded cameras as a mask into *excluded; false (the reason on screen) when the
  // view names a camera the light field lacks.
  bool ExcludedOrReport(std::vector<uint8_t>* excluded);

  const ViewerOptions& options;
  StatusLog* status;

  // The light field and the view.
  std::shared_ptr<const LightField> lf;
  // The light field as loaded; lf is it with the view's data cameras (ScaleDataFocalLengths),
  // sharing its pixels, scaled by lf_scale.
  std::shared_ptr<const LightField> base_lf;
  double lf_scale = 1.0;
  DataFocal data_focal;  // lf's centre camera, for the panel
  std::string lf_path;
  View view;
  NavCamera nav;
  FocusRange range;
  int fb_w = 0, fb_h = 0;  // the window's frame size
  uint64_t generation = 1;

  // The focus controls.
  bool tilted = false;
  double focus_disparity = 0, tilt_s_deg = 0, tilt_t_deg = 0;
  FocusMode focus_mode = FocusMode::kPlane;
  std::array<Vec3, 3> points;     // kPoints: the plane's three points
  std::vector<Vec3> picking;      // three-point mode: the points clicked so far
  bool picking_points = false;    // the next clicks pick the plane's points
  FocusPlaneSet plane_set = [] {  // kPlaneSet: the multi-focal parameters
    FocusPlaneSet s;
    s.count = 16;
    s.squash_to = 4;  // Fig. 4-13: 16 planes squashed to 4
    // Section 4.3's score, the radiance variance: its sweep runs in SIMD lanes (a 16-plane set of
    // 81 views of 512x512 in about 0.1 s); the trimmed cost about the median (the view file's
    // default) takes seconds per set.
    s.cost = ColorCost::kVariance;
    return s;
  }();
  FocusMap map;  // kMap
  // The map panel: a file, what it holds, and the data camera that sees it (empty: the desired
  // camera); the default camera is the centre camera, which `drlf depth` estimates by default.
  char map_field[1024] = "";
  char map_camera_field[64] = "";
  bool map_is_disparity = true;
  char aperture_field[1024] = "";  // the image aperture's file

  bool rotate_about_point = false;  // right-drag orbits pivot (Fig. 9-1's "Rotate About...")
  std::optional<Vec3> pivot;  // the focal surface's point under the cursor at the drag's start
};

}  // namespace drlf::viewer
