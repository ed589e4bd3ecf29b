#pragma once
// The light field of thesis Ch. 3: a 2-D array of data cameras D(s,t) on a camera surface C, each
// with its own image and projection P(s,t) = pixel_from_world.

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drlf/image/image.h"
#include "drlf/math/projection.h"
#include "drlf/util/parameter.h"

namespace drlf {

struct GridIndex {
  int row = 0;
  int col = 0;
  bool operator==(const GridIndex&) const = default;
};

// One data camera D(s,t). Each may have its own orientation and intrinsics.
struct DataCamera {
  Image image;                    // the captured view (any pixel format; sampled as linear light)
  std::optional<GridIndex> grid;  // (row, col) when the set is a grid
  Vec2 st = Vec2::Zero();         // position on the camera surface, in camera spacings
  Projection projection;          // pixel_from_world
  std::string name;               // source file or label, for messages

  const Mat34& pixel_from_world() const { return projection.pixel_from_world(); }
  const Vec3& centre() const { return projection.centre(); }
};

// The camera surface C: the plane origin + s * s_axis + t * t_axis. |s_axis| and |t_axis| are the
// camera spacing, so (s, t) are in units of camera spacing (thesis Ch. 3).
class CameraSurface {
 public:
  CameraSurface() = default;
  // Throws std::invalid_argument for degenerate (parallel or zero) axes.
  CameraSurface(const Vec3& origin, const Vec3& s_axis, const Vec3& t_axis);

  const Vec3& origin() const { return origin_; }
  const Vec3& s_axis() const { return s_axis_; }
  const Vec3& t_axis() const { return t_axis_; }
  // Unit normal: s_axis x t_axis normalised, or its opposite after OrientNormalToward(). The
  // LightField orients it towards the scene, so depths in front of the cameras are positive.
  Vec3 normal() const { return normal_; }
  void OrientNormalToward(const Vec3& direction);

  Vec3 world_from_st(const Vec2& st) const { return origin_ + st.x() * s_axis_ + st.y() * t_axis_; }
  // Coordinates of the orthogonal projection of a world point onto C.
  Vec2 st_from_world(const Vec3& p_world) const;
  // Signed distance of a world point from C along normal().
  double Distance(const Vec3& p_world) const { return normal_.dot(p_world - origin_); }

  // Intersection of the line of a ray with C: (s, t), and the ray parameter in *lambda. nullopt
  // when the ray is parallel to C.
  std::optional<Vec2> Intersect(const Ray& ray, double* lambda = nullptr) const;

  // The plane parallel to C at signed distance z along normal() (z = inf: plane at infinity),
  // parameterised by inverse distance q = 1/z so that q = 0 is the plane at infinity.
  HPlane ParallelPlaneAtInverseDistance(double q) const;

  // Least-squares fit through camera centres. With grid indices the s axis follows the columns
  // and t the rows, and a unit step is one grid step; the origin is the centre of the grid. Without
  // grid indices: a PCA plane, spacing from the median nearest-neighbour distance.
  static CameraSurface Fit(const std::vector<Vec3>& centres,
                           const std::vector<std::optional<GridIndex>>& grid);
  // The camera spacing of centres off any grid: the median distance from a centre to its nearest
  // neighbour (1 for fewer than two centres or coinciding ones).
  static double MedianSpacing(const std::vector<Vec3>& centres);

 private:
  Vec3 origin_ = Vec3::Zero();
  Vec3 s_axis_ = Vec3::UnitX();
  Vec3 t_axis_ = Vec3::UnitY();
  Vec3 normal_ = Vec3::UnitZ();
  Mat3 solve_ = Mat3::Identity();  // inverse of [s_axis t_axis normal]
};

struct GridShape {
  int rows = 0;
  int cols = 0;
};

// Relation between disparity d (pixels per unit camera spacing, HCI sign: a point at disparity d
// in the reference view moves by -d pixels per unit step in s) and the inverse distance q = 1/z of
// the plane parallel to C: d = alpha q + beta. Uncalibrated (shift-only) sets have beta = 0.
//
// Where a set states no calibration (Stanford's rectified grids, decoded Lytro views, plain grids:
// cameras assumed on a unit grid with f_px = max(width, height)), alpha and beta are a guess: the
// set's plane at infinity is unknown (its beta is not 0 in general), so the depths and inverse
// distances this model gives are invented and may even come out in the wrong order. Only
// disparity (pixels per camera spacing) and st (camera spacings) mean anything there.
// depth_known() is the one rule that says which: every depth shown, printed or used to place a
// pivot goes through it. Disparity is signed either way: a negative disparity is a plane beyond
// the model's plane at infinity, which the renderers reach homogeneously.
struct DisparityModel {
  double alpha = 1.0;
  double beta = 0.0;
  // False for a set that states no calibration (LightField::set_calibrated(false)).
  bool metric = true;
  bool depth_known() const { return metric; }
  double InverseDistanceFromDisparity(double d) const { return (d - beta) / alpha; }
  double DisparityFromInverseDistance(double q) const { return alpha * q + beta; }
  // Depth z (distance from C along its normal, world units) of the plane of disparity d: +inf for
  // the plane at infinity (q = 0), negative for planes beyond it (behind the camera surface).
  double DepthFromDisparity(double d) const {
    const double q = InverseDistanceFromDisparity(d);
    return q == 0 ? std::numeric_limits<double>::infinity() : 1.0 / q;
  }
  // Disparity of the plane at depth z; z = +-inf is the plane at infinity.
  double DisparityFromDepth(double z) const {
    return DisparityFromInverseDistance(std::isfinite(z) ? 1.0 / z : 0.0);
  }
};

// " (depth Z)" for the plane of disparity d where the model knows depths, "" where it does not:
// how a message names a plane's depth beside its disparity.
std::string DepthNote(const DisparityModel& model, double d);

// Where one quantity of a loaded light field came from, for `drlf info`.
enum class Origin {
  kUnknown,    // nothing states it (the quantity is absent or left to defaults)
  kFileNames,  // the views' file names
  kConfig,     // a configuration file beside the views (parameters.cfg, config.cfg, *.cfg)
  kManifest,   // a drlf lightfield.json or cache
  kHdf5,       // the attributes of an HDF5 file
  kGiven,      // given by the caller (a load option such as the grid shape)
  kGuessed,    // assumed by the loader (a convention, a default), not stated by the files
};
std::string ToString(Origin origin);  // "unknown", "file names", "config", ...

struct Provenance {
  Origin origin = Origin::kUnknown;
  std::string detail;  // what exactly, e.g. "parameters.cfg [extrinsics] baseline_mm"
};

// Where each quantity the loaders may know came from. A loader fills what it knows.
struct LightFieldProvenance {
  Provenance grid;                 // the grid shape and each view's place in it
  Provenance positions;            // the camera centres
  Provenance intrinsics;           // focal length (and sensor size) of the views
  Provenance baseline;             // the metric camera spacing
  Provenance disparity_range;      // the scene's depth or disparity range (depth_range)
  Provenance default_focus;        // the default focus and aperture
  std::vector<std::string> notes;  // caveats, e.g. "the metric scale is unknown"
};

// A loaded light field. Cameras are stored in row-major grid order when the set is a grid; a grid
// may have empty cells (absent cameras: CameraAt returns -1 there).
class LightField {
 public:
  LightField() = default;
  // Takes the cameras; computes st for each from the surface (fitted when not given), the grid
  // lookup, and the disparity model. Throws InputError when views differ in size, grid indices
  // repeat or fall outside the grid.
  LightField(std::vector<DataCamera> cameras, std::optional<GridShape> grid,
             std::optional<CameraSurface> surface = std::nullopt);

  const std::vector<DataCamera>& cameras() const { return cameras_; }
  std::vector<DataCamera>& mutable_cameras() { return cameras_; }
  const DataCamera& camera(size_t i) const { return cameras_[i]; }
  size_t size() const { return cameras_.size(); }
  const CameraSurface& surface() const { return surface_; }
  const std::optional<GridShape>& grid() const { return grid_; }
  // Index of the camera at grid (row, col), or -1 when absent or not a grid.
  int CameraAt(int row, int col) const;
  // Index of the camera nearest the centre of the camera surface (the reference view).
  int CentreCamera() const { return centre_camera_; }
  int width() const { return width_; }
  int height() const { return height_; }

  // Affine map between grid index space (col, row) and st, fitted over the cameras (grid sets).
  // Used to walk the camera lattice inside an aperture.
  Vec2 st_from_grid(double col, double row) const {
    return grid_origin_ + col * grid_col_ + row * grid_row_;
  }
  Vec2 grid_from_st(const Vec2& st) const { return grid_inv_ * (st - grid_origin_); }

  const DisparityModel& disparity_model() const { return disparity_; }
  // The plane parallel to C that has disparity d in the reference view.
  HPlane PlaneAtDisparity(double d) const;
  // The plane parallel to C at distance z (world units) along the normal.
  HPlane PlaneAtDepth(double z) const;

  // Whether the cameras come from a calibration (metric) or were assumed (shift-only grid): the
  // disparity model's depth_known(), the one rule for whether depths mean anything.
  bool calibrated() const { return disparity_.depth_known(); }
  void set_calibrated(bool c) { disparity_.metric = c; }
  // Free-form description of where the data came from ("stanford", "hci", "grid", "manifest").
  const std::string& source_format() const { return source_format_; }
  void set_source_format(std::string s) { source_format_ = std::move(s); }
  // Range of scene distances from C that the loader knows (e.g. HCI disparity range, synthetic
  // scene extent), used to suggest focus ranges; nullopt when unknown.
  std::optional<std::pair<double, double>> depth_range;
  // The view the data set asks to be shown first (e.g. a viewer's config): the focal plane's
  // distance from C along its normal (world units) and a disc aperture's diameter in camera
  // spacings; nullopt when the files state none. Used when no focus or aperture is asked for.
  std::optional<double> default_focus_depth;
  std::optional<double> default_aperture_diameter;
  // Where the grid, positions, intrinsics, baseline, depth range and default view came from.
  LightFieldProvenance provenance;

  // Bytes held by the view images.
  size_t MemoryBytes() const;

 private:
  void Finish(std::optional<CameraSurface> surface);

  std::vector<DataCamera> cameras_;
  std::optional<GridShape> grid_;
  std::vector<int> grid_lookup_;
  CameraSurface surface_;
  int centre_camera_ = 0;
  int width_ = 0, height_ = 0;
  Vec2 grid_origin_ = Vec2::Zero(), grid_col_ = Vec2::UnitX(), grid_row_ = Vec2::UnitY();
  Eigen::Matrix2d grid_inv_ = Eigen::Matrix2d::Identity();
  DisparityModel disparity_;
  std::string source_format_ = "memory";
};

// Projection for an uncalibrated (shift-only) grid camera at (row, col): identity rotation, focal
// length f_px = max(width, height), principal point at the image centre, centre at
// (col - c0, row - r0, 0) in a frame with x right, y down, z forward (unit = camera spacing).
// A point at depth z then has disparity f_px / z in the HCI sign.
Projection ShiftOnlyProjection(int row, int col, const GridShape& grid, int width, int height);

// The projection with its focal length multiplied by `scale` about its principal point: K's fx, fy
// and skew times scale; the centre, the orientation and the principal point kept. P' = S P with
// S = [s 0 (1-s)cx; 0 s (1-s)cy; 0 0 1].
Projection ScaleFocalLength(const Projection& p, double scale);

// Section 9.2: the light field with every data camera's focal length scaled (ScaleFocalLength), for
// sets whose focal length is a guess (shift-only grids, whose f_px = max(width, height) is only a
// convention). The thesis finds it "by modifying the focal length using the real-time viewer until
// the images look undistorted". Camera positions, the surface C and depths are kept, so a plane's
// disparity scales with the focal length. Scale 1 returns lf unchanged. ParameterError
// ("focal_scale") unless 0.01 <= scale <= 100.
LightField ScaleDataFocalLengths(LightField lf, double scale);
// The same without copying pixels: the result's images are views of lf's and keep lf alive.
std::shared_ptr<const LightField> ScaleDataFocalLengths(std::shared_ptr<const LightField> lf,
                                                        double scale);
inline constexpr double kMinDataFocalScale = 0.01, kMaxDataFocalScale = 100.0;
inline constexpr ParameterSpec kDataFocalScaleSpec{
    "data_cameras.focal_scale", {kMinDataFocalScale, kMaxDataFocalScale}, "a factor", ""};

}  // namespace drlf
