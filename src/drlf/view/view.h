#pragma once
// A view: everything one render needs, as one value that every front end (the CLI, the viewer,
// Python) builds, saves and hands to the same library calls. It names the desired camera (Section
// 7.1), the focal surface (Section 4.2, or a scored plane set, Section 4.3), the synthetic aperture
// (Section 4.1), the cameras left out and the renderer (Ch. 7). It is a description: ResolveView
// turns it into a DesiredCamera and RenderSettings for one light field (loading a depth map,
// scoring a plane set). view_file.h reads and writes it as view.json (docs/view.md).
//
// Every range check of a view lives in ValidateView; its errors are ParameterErrors naming the
// field by its path in view.json ("camera.fov_deg", "aperture.size", "focus.count").

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "drlf/analysis/multifocal.h"
#include "drlf/analysis/scores.h"
#include "drlf/aperture/aperture.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/lightfield/camera_ref.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/render/desired_camera.h"
#include "drlf/render/render.h"

namespace drlf {

// The desired camera: an explicit camera, or a data camera's, or the default (DesiredCamera::
// Default: the centre of the camera surface); then the edits, in MakeDesiredCamera's order.
struct ViewCamera {
  std::optional<DesiredCamera> given;  // an explicit projection and size
  std::optional<CameraRef> of;         // else the pose, intrinsics and size of this data camera
  DesiredCameraEdit edit;
  bool operator==(const ViewCamera&) const = default;
};

// Focal surfaces, as a view names them (ResolveView makes the FocalSurface).
struct FocusDefault {  // the data set's stated default focus, else the middle of SuggestFocusRange
  bool operator==(const FocusDefault&) const = default;
};
struct FocusDepth {  // the plane parallel to C at this depth (+inf: the plane at infinity)
  double depth = 0;
  bool operator==(const FocusDepth&) const = default;
};
struct FocusDisparity {  // the plane parallel to C with this disparity (px per camera spacing)
  double disparity = 0;
  bool operator==(const FocusDisparity&) const = default;
};
struct FocusPlane {  // the plane through a point with a normal (a tilted plane, Fig. 4-7)
  Vec3 point = Vec3::Zero(), normal = Vec3::UnitZ();
  bool operator==(const FocusPlane&) const = default;
};
struct FocusPoints {  // the plane through three points
  std::array<Vec3, 3> points;
  bool operator==(const FocusPoints&) const = default;
};
struct FocusMap {              // a depth or disparity map (the lumigraph's depth correction)
  std::filesystem::path file;  // PFM or EXR, read as linear values
  std::shared_ptr<const Image> image;  // or the map in memory (one float channel)
  bool disparity = false;              // disparity (px per camera spacing, HCI sign), not depth
  std::optional<CameraRef> camera;     // the map is seen by this data camera; else the desired one
  bool operator==(const FocusMap&) const = default;  // an image in memory: the same image
};
struct FocusPlaneSet {  // Section 4.3: many planes scored, squashed to few, one chosen per ray
  // Planes parallel to C from near to far, uniform in 1/z: depths, or disparities when
  // by_disparity. nullopt: SuggestFocusRange.
  std::optional<std::pair<double, double>> range;
  bool by_disparity = false;
  int count = 16;
  int squash_to = 0;  // 0: keep every plane
  SquashLambda lambda = SquashLambda::kMax;
  ColorCost cost = ColorCost::kTrimmedVariance;
  double keep = 0.5;        // kTrimmedVariance: fraction of the cameras kept, in (0, 1]
  double tolerance = 0.03;  // colour spread scoring exp(-1.5), in (0, 10]
  std::optional<CameraRef> scores_camera;  // whose pixels carry the scores; else the centre camera
  int n_best = 1;                          // blend the n best-scoring planes per ray
  bool operator==(const FocusPlaneSet&) const = default;
};
using ViewFocus = std::variant<FocusDefault, FocusDepth, FocusDisparity, FocusPlane, FocusPoints,
                               FocusMap, FocusPlaneSet>;

struct ViewAperture {
  ApertureShape shape = ApertureShape::kTent;  // kImage: the filter is `image` or `filter`
  double size = 2.0;                           // support width in camera spacings
  // An elliptical, turned filter (Aperture::Elliptical): height / width in (0, 1], and the angle
  // of its width from the s axis towards t, in degrees. 1 and 0: the round filter.
  double aspect = 1.0, angle_deg = 0.0;
  std::filesystem::path image;          // kImage: a grayscale image file, read as linear
  std::shared_ptr<const Image> filter;  // kImage: or the filter in memory
  Vignetting vignetting = Vignetting::kRenormalize;
  bool shrink_at_edge = false;  // Section 4.3: stay inside the populated cameras
  bool operator==(const ViewAperture&) const = default;  // a filter in memory: the same image
};

// Adjustments of the data cameras the view was judged with (Section 9.2): a front end applies
// them to the light field (ApplyViewDataCameras) before resolving the view.
struct ViewDataCameras {
  // Every data camera's focal length times this, about its principal point
  // (ScaleDataFocalLengths): for sets whose focal length is a guess, "modifying the focal length
  // using the real-time viewer until the images look undistorted".
  double focal_scale = 1.0;
  bool operator==(const ViewDataCameras&) const = default;
};

// How the aperture is sampled beyond the data cameras (render/aperture_sampling.h,
// docs/sampling.md). Virtual cameras per spacing: off (the thesis' sum), auto (the plenoptic
// sampling bound for the scene's disparities against the focal surface's, PlenopticDensity), or
// a number 2..8; per ray the coarsest density that leaves copies at most max_copy_px apart.
enum class VirtualCameras { kOff = 1, kAuto = 0, k2 = 2, k3, k4, k5, k6, k7, k8 };
inline constexpr EnumNames<VirtualCameras, 9> kVirtualCameraNames{"virtual cameras",
                                                                  {{{VirtualCameras::kOff, "off"},
                                                                    {VirtualCameras::kAuto, "auto"},
                                                                    {VirtualCameras::k2, "2"},
                                                                    {VirtualCameras::k3, "3"},
                                                                    {VirtualCameras::k4, "4"},
                                                                    {VirtualCameras::k5, "5"},
                                                                    {VirtualCameras::k6, "6"},
                                                                    {VirtualCameras::k7, "7"},
                                                                    {VirtualCameras::k8, "8"}}}};
// The occlusion test of the samples: auto is on with virtual cameras and a depth-map focus (a
// novel view on a depth surface), off otherwise (a plane's defocused occluders keep their blur,
// as a lens shows it).
enum class OcclusionTest { kAuto, kOn, kOff };
inline constexpr EnumNames<OcclusionTest, 3> kOcclusionTestNames{
    "occlusion test",
    {{{OcclusionTest::kAuto, "auto"}, {OcclusionTest::kOn, "on"}, {OcclusionTest::kOff, "off"}}}};
// Where the cameras' depth maps come from: given (the set's depth/ folder beside its views, as
// `drlf synth` writes it), focus (depth from focus of the centre camera, warped to the others),
// or auto (given when the set has them, else focus).
enum class CameraDepthSource { kAuto, kGiven, kFocus };
inline constexpr EnumNames<CameraDepthSource, 3> kCameraDepthSourceNames{
    "camera depth",
    {{{CameraDepthSource::kAuto, "auto"},
      {CameraDepthSource::kGiven, "given"},
      {CameraDepthSource::kFocus, "focus"}}}};

struct ViewSampling {
  VirtualCameras virtual_cameras = VirtualCameras::kOff;
  OcclusionTest occlusion = OcclusionTest::kAuto;
  CameraDepthSource depth = CameraDepthSource::kAuto;
  double max_copy_px = ApertureSampling{}.max_copy_px;
  double occlusion_tolerance = ApertureSampling{}.occlusion_tolerance;
  bool operator==(const ViewSampling&) const = default;
};

// Which renderer draws the view (Ch. 7).
enum class ViewRenderer { kCoherent, kRayTrace, kGl, kGlAccumulate };
inline constexpr EnumNames<ViewRenderer, 5> kViewRendererNames{
    "renderer",
    {{{ViewRenderer::kCoherent, "coherent"},
      {ViewRenderer::kRayTrace, "raytrace"},
      {ViewRenderer::kGl, "gl"},
      {ViewRenderer::kGl, "gl-single"},
      {ViewRenderer::kGlAccumulate, "gl-accum"}}}};
std::string ToString(ViewRenderer r);  // "coherent", "raytrace", "gl", "gl-accum"
// The names ToString gives (case-insensitive; "gl-single" is "gl"); nullopt otherwise.
std::optional<ViewRenderer> ViewRendererFromString(const std::string& name);
RendererKind KindOf(ViewRenderer r);

struct View {
  ViewCamera camera;
  ViewFocus focus;
  ViewAperture aperture;
  std::vector<CameraRef> exclude;  // data cameras left out of the reconstruction
  ViewRenderer renderer = ViewRenderer::kCoherent;
  ViewDataCameras data_cameras;
  ViewSampling sampling;
  // Field by field; images in memory (a map, a filter) compare by identity.
  bool operator==(const View&) const = default;
};

// The aperture's filter from a name or a file, as the command line, Python and the viewer take it:
// a shape's name (kApertureShapeNames: any case, "disk" too) or the path of an existing grayscale
// image. ParameterError("aperture.shape", "expected box, tent, gaussian or disc, or an image
// file, got 'x'") for neither.
void SetViewApertureFilter(ViewAperture* aperture, const std::string& shape_or_file);
// That message, for readers that take shapes alone (view files).
std::string ApertureShapeRefusal(const std::string& name);

// The light field as the view's data cameras describe it (ViewDataCameras): lf itself when the
// view changes nothing. ParameterError("data_cameras.focal_scale") out of [0.01, 100].
LightField ApplyViewDataCameras(LightField lf, const ViewDataCameras& data_cameras);
std::shared_ptr<const LightField> ApplyViewDataCameras(std::shared_ptr<const LightField> lf,
                                                       const ViewDataCameras& data_cameras);

// The one range check of a view: the camera edits (ValidateDesiredCameraEdit, under "camera."),
// the aperture size in (0, 1000] camera spacings, a non-zero finite focus depth (or +inf), a
// disparity of magnitude <= 1e6, a non-zero plane normal, three points that span a plane, 1..4096
// planes squashed to at most as many, keep in (0, 1], tolerance in (0, 10], n_best >= 1, a
// filter for image apertures, and a data-camera focal scale in [0.01, 100]. ParameterError naming
// the field ("camera.fov_deg").
void ValidateView(const View& view);

// A view made concrete for one light field.
struct ResolvedView {
  DesiredCamera camera;
  RenderSettings settings;
  std::string focus_description;     // "plane at depth 40 (disparity 3.2)"
  std::string aperture_description;  // "disc aperture of size 8, renormalize vignetting"
  std::string sampling_description;  // "4 virtual cameras per spacing (auto) ..."; "" when off
  // For a FocusPlaneSet: the scores it was built from (shared: a session keeps it for its frames).
  std::shared_ptr<const ScoredPlaneSet> plane_set;
};

struct ResolveOptions {
  bool show_progress = false;  // a progress bar while a plane set is scored
};

// The aperture sampling of the view for lf, its desired camera and focal surface: the density
// (auto: PlenopticDensity of the cameras' depth maps against the focal surface's disparities
// over the frame), the occlusion test and the cameras' depth maps, loaded or estimated only when
// the sampling is active; *description says what it chose ("" when inactive). InputError for
// `given` on a set without depth maps (naming the folder looked in) or maps of the wrong size.
// depths: the maps to use when the caller keeps them (view/session.h), else resolved here.
ApertureSampling ResolveViewSampling(const LightField& lf, const ViewSampling& sampling,
                                     const DesiredCamera& camera, const FocalSurface& focal,
                                     std::string* description,
                                     std::shared_ptr<const CameraDepthMaps> depths = nullptr);
// Whether the view's sampling may need the cameras' depth maps (virtual cameras or the occlusion
// test on): what keeps a frame off the OpenGL renderers.
bool SamplingNeedsDepths(const ViewSampling& sampling);
// The cameras' depth maps from `source` (the set's own, or depth from focus of the centre camera
// warped to the others). InputError for kGiven on a set without them.
std::shared_ptr<const CameraDepthMaps> ResolveCameraDepths(const LightField& lf,
                                                           CameraDepthSource source);
// The cameras' depth maps of a set that has them: depth/<view stem>.pfm or, on a grid,
// depth/depth_RR_CC.pfm in the folder above each view's own (what `drlf synth` writes); nullopt
// when the first camera's is not there. InputError naming a file that is missing after the
// first, unreadable or of the wrong size.
std::optional<CameraDepthMaps> LoadCameraDepthMaps(const LightField& lf);

// The desired camera of the view for lf. ParameterError for a bad edit or camera reference.
DesiredCamera ResolveViewCamera(const LightField& lf, const ViewCamera& camera);
// The focal surface of the view for lf and its desired camera; *description says which. Reads a
// depth map file (InputError naming it: missing, wrong size) or scores a plane set.
FocalSurface ResolveViewFocus(const LightField& lf, const DesiredCamera& camera,
                              const ViewFocus& focus, const std::vector<uint8_t>& excluded,
                              std::string* description,
                              std::optional<ScoredPlaneSet>* plane_set = nullptr,
                              const ResolveOptions& options = {});
// The aperture filter of the view (reads an image aperture's file).
Aperture ResolveViewAperture(const ViewAperture& aperture);
// The same filter before its ellipse (aspect and angle): what the shape and size alone give.
Aperture ResolveRoundAperture(const ViewAperture& aperture);
// The excluded-camera mask (empty when none). ParameterError("exclude") for a camera that does not
// exist, or when every camera is excluded.
std::vector<uint8_t> ResolveViewExcluded(const LightField& lf, const View& view);
// ", 3 best blended" for a plane set that blends its n best planes, else "".
std::string NBestNote(const ViewFocus& focus);
// "disc aperture of size 8, renormalize vignetting".
std::string DescribeViewAperture(const ViewAperture& aperture);
// ValidateView, then the camera, the excluded mask, the aperture and its description: everything
// but the focal surface (settings.focal is left empty), for a caller that keeps focal surfaces
// (view/session.h).
ResolvedView ResolveViewExceptFocus(const LightField& lf, const View& view);
// All of it: ValidateView, then the camera, the excluded mask, the focal surface and the aperture.
ResolvedView ResolveView(const LightField& lf, const View& view,
                         const ResolveOptions& options = {});

// The view of an already resolved camera: `view` with its camera replaced by `camera` exactly
// (what a front end saves, so the file reproduces the same frame bit for bit).
View WithCamera(View view, const DesiredCamera& camera);

// The view with the data set's default aperture (a disc of lf.default_aperture_diameter camera
// spacings: light-field-renderer's f-stop) in place of its own; unchanged when lf states none.
// Front ends apply it when neither the user nor a view file gave an aperture.
View WithDataSetAperture(View view, const LightField& lf);

// The one default-focus rule (a view whose focus is FocusDefault): the plane of the data set's
// stated default focus depth (a light-field-renderer folder's config.cfg, a manifest's
// default_focus_depth), else the middle in disparity of SuggestFocusRange. Every front end
// resolves and saves a default focus through it.
double DefaultFocusDisparity(const LightField& lf);

// The view as a front end saves it after resolving it for lf: its camera replaced by `camera`
// exactly (WithCamera) and a default focus made explicit as the disparity of the plane it chose,
// so reading the file back renders the same frame on any reader.
View ViewToSave(const LightField& lf, View view, const DesiredCamera& camera);

}  // namespace drlf
