#pragma once
// The built-in sample: a deep procedural scene ray cast exactly (the analogue of the thesis' 16x16
// ray-traced tree set at 320x240). Textured planes, boxes and spheres from near to far, an
// occluder in front, one tilted textured plane. Every view comes with ground-truth depth and the
// id of the object seen at each pixel, so tests can compare renders against exact views.
//
// World frame: x right, y down, z forward (OpenCV); one world unit is one camera spacing. Data
// cameras sit on the plane z = 0 at (col - c0, row - r0, 0) and look down +z; they share the
// intrinsics of SyntheticOptions. With the defaults (320x240, 50 degrees) f_px is about 343, so a
// surface at depth z has a disparity of about 343 / z pixels per camera step.
//
// The scene, nearest first (where the default centre view sees it):
//   "occluder"      thin vertical post, z 14.8-15.2, in front of the middle panel's left half
//   "box 2"         z 22-26, bottom right
//   "tilted panel"  normal rotated 55 degrees about y, depths 25 to 70, the left third
//   "sphere 1"      z 27.5-32.5, top right
//   "middle panel"  fronto-parallel at z = 40, the centre, about 45% of the width
//   "box 1"         z 51-58, right
//   "sphere 2"      z 74-86, top centre
//   "back wall"     fronto-parallel at z = 110, the whole background of every view
// Radiance is view-independent: each object's colour is a smooth, band-limited albedo texture
// (sums of sinusoids in the object's own coordinates), times, for boxes and spheres only, a fixed
// Lambertian factor of the surface normal, which depends on the point and not on the viewer.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "drlf/image/image.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/util/enum_names.h"

namespace drlf {

// The scenes the ray caster knows. kDefault is the sample described above; the others are test
// scenes for depth estimation, unlike it and unlike each other (synthetic.cc describes each):
//   kSlanted        large smooth slanted surfaces and a big sphere, depths 18 to 190
//   kWeakTexture    low-contrast surfaces (a few 8-bit codes of variation) and one textured panel
//   kFineOccluders  a fence of thin bars and rails and a thin post over a slanted panel and a wall
enum class SceneKind { kDefault, kSlanted, kWeakTexture, kFineOccluders };
inline constexpr EnumNames<SceneKind, 4> kSceneKindNames{
    "scene",
    {{{SceneKind::kDefault, "default"},
      {SceneKind::kSlanted, "slanted"},
      {SceneKind::kWeakTexture, "weak-texture"},
      {SceneKind::kFineOccluders, "fine-occluders"}}}};
std::string ToString(SceneKind kind);  // its name in kSceneKindNames

// One object of the scene, as the tests need to know it.
struct SceneObject {
  enum class Kind { kPlane, kBox, kSphere };
  Kind kind = Kind::kPlane;
  std::string name;  // "back wall", "tilted panel", "occluder", ...
  int id = 0;        // value written to the object-id maps (0 is the background / nothing hit)
  // Planes: the finite panel's centre and its unit normal, which faces the cameras (n.z < 0).
  // Boxes and spheres: the centre, and normal (0, 0, -1) (the front face's normal).
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  // Planes: unit in-plane axes (u along the image's x, v along its y) and half sizes
  // (half_size.x() along u, half_size.y() along v). Boxes: half sizes along x, y and z.
  Vec3 u_axis = Vec3::UnitX();
  Vec3 v_axis = Vec3::UnitY();
  Vec3 half_size = Vec3::Zero();
  double radius = 0;  // spheres
};

std::string ToString(SceneObject::Kind kind);  // "plane", "box", "sphere"

// The procedural scene. Colours are albedo only (no view-dependent lighting), so a refocus at an
// object's true depth can reproduce a held-out view exactly up to resampling.
class SyntheticScene {
 public:
  // An empty scene: every ray misses.
  SyntheticScene() = default;
  // The default deep scene (see the top of this file); its depth range is 14.8 to 110.
  static SyntheticScene Default();
  // One of the built-in scenes.
  static SyntheticScene Make(SceneKind kind);

  const std::vector<SceneObject>& objects() const { return objects_; }
  // The object with this name; throws std::invalid_argument if none.
  const SceneObject& Object(const std::string& name) const;
  // Nearest and farthest distance of scene surfaces from the z = 0 camera plane (bounds of the
  // objects' geometry, whether or not a view sees them).
  double min_depth() const { return min_depth_; }
  double max_depth() const { return max_depth_; }

  // Casts one ray: the nearest hit with lambda > 0. Returns false on a miss (rgb is then the
  // background colour, mid grey; lambda inf; id 0); otherwise linear RGB albedo, the ray parameter
  // lambda of the hit (o + lambda d) and the object id. Any output pointer may be null.
  bool Trace(const Ray& ray, Vec3f* rgb, double* lambda, int* id) const;

  // Renders one exact view: linear RGB (float) with supersample x supersample samples per pixel
  // at the centres of a regular grid of strata over the pixel's square (a box filter), averaged in
  // linear light. depth (optional): camera-space z of the surface at the pixel centre (inf on a
  // miss); ids (optional): object id at the pixel centre, as a one-channel float image. Throws
  // std::invalid_argument for non-positive sizes or supersample.
  Image RenderView(const Projection& camera, int width, int height, int supersample,
                   Image* depth = nullptr, Image* ids = nullptr) const;

  // A true thin lens focused on a plane: what a synthetic aperture approximates with its data
  // cameras (Section 4.1), with the aperture sampled densely (lens.samples^2 strata over its
  // support, each with its own point of the pixel, so the pixel is box filtered as RenderView's
  // are). For each desired ray the pupil is centred where the ray crosses lens.surface, and each
  // pupil point's ray through the ray's focal point is weighted by lens.weight at its (s, t)
  // offset. Linear RGB. std::invalid_argument for a non-positive size, no samples or a weight
  // that is zero on the support.
  struct ThinLens {
    CameraSurface surface;                         // the pupil's plane; (s, t) in its spacings
    HPlane focus;                                  // the focal plane (may be at infinity)
    std::function<double(double, double)> weight;  // e.g. Aperture::Weight
    double half_width = 1;                         // the support: |s|, |t| <= half_width
    int samples = 24;                              // strata per axis over the support
  };
  Image RenderThinLens(const Projection& camera, int width, int height, const ThinLens& lens) const;

  // Implementation detail of the ray caster (defined in synthetic.cc).
  struct Primitive;

 private:
  std::vector<SceneObject> objects_;
  // Immutable after Default(); shared so that copies of the scene are cheap.
  std::shared_ptr<const std::vector<Primitive>> primitives_;
  double min_depth_ = 0, max_depth_ = 0;
};

// Where the cameras stand (thesis Ch. 3: each data camera has its own projection; a grid is one
// case). Units are camera spacings; the scene is the same for all (synthetic.cc, SyntheticPoses):
//   kGrid      rows x cols on the plane z = 0, one unit apart, all looking down +z (the sample)
//   kJittered  the grid's cameras moved by up to 0.3 units across and 0.1 along z, each turned by
//              up to 3 degrees about a random axis (a hand-placed rig)
//   kHandheld  a forward-facing arc, as a phone moved by hand: the grid's extent bent onto a sphere
//              about the scene's middle depth (in disparity), each camera looking at its centre,
//              then shaken by up to 0.25 units and 2 degrees
//   kFlight    a drone's survey: rows passes of cols cameras one unit apart (serpentine order),
//              looking down +z at the scene, the altitude wobbling by 0.15 units, the heading by
//              4 degrees and pitch and roll by 1.5 (rows = 1: one straight line)
// Only kGrid has grid indices; the others are posed sets (written as LLFF and COLMAP).
enum class CameraLayout { kGrid, kJittered, kHandheld, kFlight };
inline constexpr EnumNames<CameraLayout, 4> kCameraLayoutNames{
    "camera layout",
    {{{CameraLayout::kGrid, "grid"},
      {CameraLayout::kJittered, "jittered"},
      {CameraLayout::kHandheld, "handheld"},
      {CameraLayout::kFlight, "flight"}}}};

struct SyntheticOptions {
  CameraLayout layout = CameraLayout::kGrid;
  uint32_t seed = 1;  // the posed layouts' random offsets (std::mt19937)
  int rows = 16, cols = 16;
  int width = 320, height = 240;
  double fov_deg = 50.0;  // horizontal field of view of every camera
  int supersample = 3;
  bool show_progress = true;
  SceneKind scene = SceneKind::kDefault;
};

struct SyntheticLightField {
  LightField lf;             // views stored as 8-bit sRGB like a file set, grid rows x cols
  std::vector<Image> depth;  // per camera, camera-space z (float, one channel)
  std::vector<Image> ids;    // per camera, object id (float, one channel)
  SyntheticScene scene;
  SyntheticOptions options;
};

// The intrinsics every synthetic camera uses: f_px = (W/2) / tan(fov/2) for both axes, principal
// point ((W-1)/2, (H-1)/2), no skew.
Mat3 SyntheticIntrinsics(const SyntheticOptions& options);
// Projection of the synthetic camera at world centre c, looking down +z (identity rotation).
Projection SyntheticCamera(const SyntheticOptions& options, const Vec3& centre);

// One camera's pose: R world to camera (drlf's frame: x right, y down, z forward) and its centre.
struct SyntheticPose {
  Mat3 R = Mat3::Identity();
  Vec3 centre = Vec3::Zero();
};
// The layout's rows x cols poses, in the order of the set's cameras (row-major; kFlight in flight
// order). Deterministic for a given options.seed.
std::vector<SyntheticPose> SyntheticPoses(const SyntheticOptions& options);

// Renders the whole set in parallel (progress on stderr when show_progress). Camera (row, col)
// sits at (col - (cols-1)/2, row - (rows-1)/2, 0) and is named "synth RR_CC". The result does
// not depend on the thread count. Throws std::invalid_argument for non-positive rows, cols,
// sizes or supersample, or a field of view outside (0, 180) degrees. A posed layout's cameras
// (named "view_NNN") have no grid and sit on the surface the posed loaders fit
// (FitPosedSurface); its depth range is that of the surfaces the views see.
SyntheticLightField MakeSyntheticLightField(const SyntheticOptions& options = {});

// Writes the set as a drlf folder (lightfield.json + views/) plus depth/depth_RR_CC.pfm (camera-
// space z, one channel) and a scene.json naming the objects (name, kind, id, point, normal and
// extents) and the depth range. A posed layout is written as a capture is: images/view_NNN.png,
// LLFF's poses_bounds.npy (each view's nearest and farthest depth as its bounds) and a COLMAP
// text model in sparse/0 (points sampled from the depth maps), with depth/view_NNN.pfm and
// scene.json (the layout and each camera's centre and rotation besides). Refuses an existing
// non-empty dir unless overwrite (InputError). Everything is written to a temporary sibling folder
// first and renamed, so a failure leaves no partial folder behind.
void WriteSyntheticLightField(const SyntheticLightField& s, const std::filesystem::path& dir,
                              bool overwrite = false);

// A rows x cols grid of shift-only views (ShiftOnlyProjection) of width x height 8-bit sRGB RGB
// filled with uniform random codes from std::mt19937(seed): incompressible data for benchmarks
// and memory tests, where no cache or compression trick can help. Throws std::invalid_argument
// for non-positive sizes.
LightField MakeNoiseLightField(int rows, int cols, int width, int height, uint32_t seed = 1);

}  // namespace drlf
