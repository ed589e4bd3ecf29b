#include "flags_view.h"

#include <algorithm>
#include <cmath>

#include "drlf/render/camera_file.h"
#include "drlf/render/gl/gl_renderer.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/log.h"
#include "drlf/view/view_file.h"

namespace drlf::cli {

// ---- RendererFlags.

void RendererFlags::Add(CLI::App* app) {
  option_ = app->add_option(
                   "--renderer", name,
                   "coherent: the memory-coherent SIMD renderer (default; the reference's result "
                   "to float precision); raytrace: the per-pixel reference (Section 7.1); gl: "
                   "OpenGL (Section 7.3), one fragment-shader pass per frame; gl-accum: OpenGL, "
                   "each camera's polygon added into a float accumulation buffer. Both gl "
                   "methods run headless through EGL (Mesa's llvmpipe when there is no GPU) and "
                   "need a planar focal surface")
                ->type_name("NAME")
                ->default_str("coherent")
                ->group("Rendering");
}

bool RendererFlags::given() const { return option_ && option_->count() > 0; }

void RendererFlags::Validate() {
  const auto r = ViewRendererFromString(name);
  if (!r)
    ThrowUsageError("--renderer: expected coherent, raytrace, gl or gl-accum, got '{}'", name);
  choice_ = *r;
}

void RendererFlags::Set(ViewRenderer r) {
  choice_ = r;
  name = ToString(r);
  renderer_.reset();
}

const Renderer& RendererFlags::Get() const {
  if (!renderer_) renderer_ = MakeCliRenderer(kind(), gl_accumulate());
  return *renderer_;
}

RenderOutput RendererFlags::Render(const LightField& lf, const DesiredCamera& camera,
                                   const RenderSettings& settings) const {
  RenderOutput out;
  RenderInto(lf, camera, settings, &out);
  return out;
}

void RendererFlags::RenderInto(const LightField& lf, const DesiredCamera& camera,
                               const RenderSettings& settings, RenderOutput* out) const {
  try {
    Get().RenderInto(lf, camera, settings, out);
  } catch (const GlError& e) {  // e.g. views beyond the GPU's texture limits
    ThrowInputError("--renderer {}: {}", name, e.what());
  } catch (const ParameterError& e) {
    if (e.parameter() != "renderer") throw;
    ThrowInputError("--renderer {}: {} (use --renderer coherent or raytrace)", name, e.message());
  }
}

std::unique_ptr<Renderer> MakeCliRenderer(RendererKind kind, bool gl_accumulate) {
  if (kind != RendererKind::kGl) return MakeRenderer(kind);
  try {
    return MakeGlRenderer(gl_accumulate ? GlMethod::kAccumulate : GlMethod::kSinglePass);
  } catch (const GlError& e) {
    ThrowInputError("--renderer gl: no OpenGL here ({}); use --renderer coherent or raytrace",
                    e.what());
  }
}

// ---- ViewFlags: the command line.

namespace {

bool IsApertureName(const std::string& s) {
  const std::string l = Lower(s);
  return l == "box" || l == "tent" || l == "gaussian" || l == "disc";
}

ApertureShape ShapeNamed(const std::string& s) {
  const std::string l = Lower(s);
  return l == "box"        ? ApertureShape::kBox
         : l == "tent"     ? ApertureShape::kTent
         : l == "gaussian" ? ApertureShape::kGaussian
                           : ApertureShape::kDisc;
}

}  // namespace

void ViewFlags::Add(CLI::App* app, ViewGroups g) {
  app_ = app;
  groups_ = g;
  if (g.view_file)
    app->add_option("--view", view_file,
                    "Start from a view file (docs/view.md): its desired camera, focus, aperture, "
                    "excluded views and renderer; the flags given with it override its fields")
        ->type_name("FILE")
        ->group("View");
  if (g.save_view)
    app->add_option("--save-view", save_view,
                    "Also write the view this command line describes as a view file, so that "
                    "`drlf render LF --view FILE` renders the same picture")
        ->type_name("FILE")
        ->group("View");
  if (g.renderer) renderer.Add(app);
  if (g.aperture) {
    app->add_option("--aperture", aperture,
                    "Aperture filter: box|tent|gaussian|disc, or a grayscale image file whose "
                    "first channel (read as linear values) is the filter")
        ->type_name("SHAPE|FILE")
        ->default_str("tent")
        ->group("Aperture");
    app->add_option("--aperture-size", aperture_size,
                    "Aperture support width in camera spacings (the disc's diameter, at most "
                    "1000); the default tent of width 2 is bilinear interpolation between the 4 "
                    "nearest cameras")
        ->type_name("D")
        ->default_str("2")
        ->group("Aperture");
    app->add_option(
           "--vignetting", vignetting,
           "Where the aperture reaches past the cameras: raw (image darkens) or renormalize")
        ->type_name("MODE")
        ->default_str("renormalize")
        ->group("Aperture");
  }
  if (g.camera) {
    auto* pos =
        app->add_option("--position", position,
                        "Desired camera position S,T,Z: (S, T) on the camera surface in camera "
                        "spacings (0,0 = centre), Z along its normal (negative: behind the "
                        "cameras, positive: towards the scene)")
            ->type_name("S,T,Z")
            ->group("Desired camera");
    auto* rot =
        app->add_option("--rotate", rotate, "Rotate the desired camera by YAW,PITCH,ROLL degrees")
            ->type_name("Y,P,R")
            ->group("Desired camera");
    auto* look = app->add_option("--look-at", look_at,
                                 "Turn the desired camera to look at world point X,Y,Z")
                     ->type_name("X,Y,Z")
                     ->group("Desired camera");
    auto* fovo = app->add_option("--fov", fov, "Horizontal field of view in degrees (0..180)")
                     ->type_name("DEG")
                     ->group("Desired camera");
    auto* fl = app->add_option("--focal-length", focal_length, "Focal length in pixels")
                   ->type_name("PX")
                   ->group("Desired camera");
    fovo->excludes(fl);
    auto* sz = app->add_option("--size", size,
                               "Output size WxH in pixels (scales the intrinsics; at most 16384 "
                               "a side and 64 megapixels)")
                   ->type_name("WxH")
                   ->group("Desired camera");
    auto* of = app->add_option("--camera-of", camera_of,
                               "Start from data camera R,C (grid row, column) or I (index): its "
                               "pose, intrinsics and size")
                   ->type_name("R,C")
                   ->group("Desired camera");
    auto* cam = app->add_option("--camera", camera_file,
                                "Desired camera from a JSON file: {\"P\": 3x4 rows, \"width\": W, "
                                "\"height\": H}, or K, R, t (x_cam = R x_world + t) instead of P")
                    ->type_name("FILE")
                    ->group("Desired camera");
    for (CLI::Option* o : {pos, rot, look, fovo, fl, sz, of}) cam->excludes(o);
    app->add_option("--data-focal-scale", data_focal_scale,
                    "Multiply every data camera's focal length by F about its principal point "
                    "(Section 9.2: for sets whose focal length is a guess, such as plain grids; "
                    "adjust it in drlf-view until the images look undistorted)")
        ->type_name("F")
        ->group("Data cameras");
  }
  if (g.exclude)
    app->add_option("--exclude", exclude,
                    "Leave data camera R,C (or index I) out of the reconstruction; repeatable")
        ->type_name("R,C")
        ->group("Views")
        ->expected(1)
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  if (g.focus) {
    app->add_option("--focus-depth", depth,
                    "Focus on the plane parallel to the camera surface at distance Z (world "
                    "units; 'inf' for infinity)")
        ->type_name("Z")
        ->group("Focus");
    app->add_option("--focus-disparity", disparity,
                    "Focus on the plane parallel to the camera surface with disparity D (pixels "
                    "per unit camera spacing in the reference view)")
        ->type_name("D")
        ->group("Focus");
    app->add_option("--focus-plane", plane,
                    "Focus on the plane through point PX,PY,PZ with normal NX,NY,NZ")
        ->expected(2)
        ->allow_extra_args(false)
        ->type_name("X,Y,Z")
        ->group("Focus");
    app->add_option("--focus-points", points, "Focus on the plane through three world points x,y,z")
        ->expected(3)
        ->allow_extra_args(false)
        ->type_name("X,Y,Z")
        ->group("Focus");
    app->add_option("--focus-depthmap", depthmap,
                    "Focus on a depth map: float image of camera-space z for the desired camera "
                    "(or the --depthmap-camera)")
        ->type_name("FILE")
        ->group("Focus");
    app->add_option("--focus-disparitymap", disparitymap,
                    "Focus on a disparity map (pixels per unit camera spacing, HCI sign) for the "
                    "desired camera (or the --depthmap-camera)")
        ->type_name("FILE")
        ->group("Focus");
    app->add_option("--depthmap-camera", depthmap_camera,
                    "The depth or disparity map belongs to data camera R,C (or index I), not to "
                    "the desired camera")
        ->type_name("R,C")
        ->group("Focus");
  }
  if (g.plane_set) {
    const char* group = "Multiple focal surfaces";
    app->add_option("--focus-planes", planes,
                    "Multi-focal rendering (Section 4.3): score COUNT planes from depth NEAR to "
                    "FAR (uniform in 1/z; FAR may be inf) and render every ray with its "
                    "best-scoring plane")
        ->type_name("NEAR:FAR:COUNT")
        ->group(group);
    app->add_flag("--focus-planes-disparity", planes_disparity,
                  "Read --focus-planes as disparities (pixels per camera step) instead of depths")
        ->group(group);
    app->add_option("--squash-to", squash_to,
                    "Squash the scores of the COUNT planes to K planes (Fig. 4-13) before "
                    "rendering")
        ->type_name("K")
        ->group(group);
    app->add_option("--squash-function", squash_function,
                    "Combining function lambda of the squash: max (the thesis), mean or sum")
        ->type_name("NAME")
        ->default_str("max")
        ->group(group);
    app->add_option("--n-best", n_best,
                    "Blend the N best-scoring planes per ray, weighted by score")
        ->type_name("N")
        ->default_str("1")
        ->group(group);
    app->add_flag("--shrink-aperture", shrink,
                  "Shrink the aperture near the edge of the camera surface so it stays inside")
        ->group(group);
    app->add_option("--scores-camera", scores_camera,
                    "Data camera R,C whose pixels carry the score textures (default: the centre)")
        ->type_name("R,C")
        ->group(group);
    scores.Add(app);
  }
}

bool ViewFlags::Given(const char* flag) const {
  try {
    return app_ && app_->count(flag) > 0;
  } catch (const CLI::OptionNotFound&) {
    return false;
  }
}

void ViewFlags::Rethrow(const ParameterError& e, bool usage) const {
  const std::string flag = FlagForParameter(e.parameter());
  // A value no flag of this command gave came from the view file.
  const bool from_flag = !flag.empty() && Given(flag.c_str());
  if (!from_flag && !view_file.empty())
    ThrowInputError("{}: {}: {}", view_file, e.parameter(), e.message());
  const std::string text = InFlagTerms(e);
  if (usage) throw UsageError(text);
  throw InputError(text);
}

void ViewFlags::Validate() {
  view_ = View{};
  if (!view_file.empty()) {
    RequireExists(view_file, "--view");
    view_ = ReadViewFile(view_file);
  }
  if (groups_.renderer) {
    if (renderer.given() || view_file.empty()) {
      renderer.Validate();
      view_.renderer = renderer.choice();
    } else {
      renderer.Set(view_.renderer);
    }
  }
  if (groups_.aperture) ApplyAperture();
  if (groups_.camera) ApplyCamera();
  if (groups_.exclude && Given("--exclude")) {
    view_.exclude.clear();
    for (const auto& e : exclude) view_.exclude.push_back(ParseCameraRef("--exclude", e));
  }
  if (groups_.focus || groups_.plane_set) ApplyFocus();
  try {
    ValidateView(view_);
  } catch (const ParameterError& e) {
    Rethrow(e, true);
  }
  if (!save_view.empty()) {
    if (fs::path(save_view).lexically_normal() == fs::path(view_file).lexically_normal())
      ThrowUsageError("--save-view {}: the same file as --view", save_view);
    CheckWritable(save_view, Globals().force);
  }
}

void ViewFlags::ApplyAperture() {
  ViewAperture& a = view_.aperture;
  aperture_defaulted_ = view_file.empty() && !Given("--aperture") && !Given("--aperture-size");
  if (Given("--aperture") || view_file.empty()) {
    if (IsApertureName(aperture)) {
      a.shape = ShapeNamed(aperture);
      a.image.clear();
    } else {
      std::error_code ec;
      if (aperture.empty() || !fs::is_regular_file(aperture, ec))
        ThrowInputError("--aperture {}: not box, tent, gaussian or disc, and no such image file",
                        aperture);
      a.shape = ApertureShape::kImage;
      a.image = aperture;
    }
  }
  if (Given("--aperture-size") || view_file.empty())
    a.size = ParseNumber("--aperture-size", aperture_size);
  if (Given("--vignetting") || view_file.empty()) {
    const std::string v = Lower(vignetting);
    if (v == "raw")
      a.vignetting = Vignetting::kRaw;
    else if (v == "renormalize" || v == "renormalise")
      a.vignetting = Vignetting::kRenormalize;
    else
      ThrowUsageError("--vignetting: expected raw or renormalize, got '{}'", vignetting);
  }
  if (shrink) a.shrink_at_edge = true;
}

void ViewFlags::ApplyCamera() {
  ViewCamera& c = view_.camera;
  if (!camera_file.empty()) {
    RequireExists(camera_file, "--camera");
    c = ViewCamera{ReadCameraFile(camera_file), std::nullopt, {}};
  }
  if (!camera_of.empty())
    c = ViewCamera{std::nullopt, ParseCameraRef("--camera-of", camera_of), {}};
  DesiredCameraEdit& e = c.edit;
  if (!position.empty()) e.position_stz = ParseVec3("--position", position);
  if (!rotate.empty()) e.rotate_deg = ParseVec3("--rotate", rotate);
  if (!look_at.empty()) e.look_at = ParseVec3("--look-at", look_at);
  if (!fov.empty()) {
    e.fov_deg = ParseNumber("--fov", fov);
    e.focal_px.reset();
  }
  if (!focal_length.empty()) {
    e.focal_px = ParseNumber("--focal-length", focal_length);
    e.fov_deg.reset();
  }
  if (!size.empty()) e.size = ParseSize("--size", size, 1 << 30);
  if (!data_focal_scale.empty())
    view_.data_cameras.focal_scale = ParseNumber("--data-focal-scale", data_focal_scale);
}

LightField ViewFlags::Load(const std::string& path, const LoaderFlags& loader) const {
  LightField lf = LoadInput(path, loader);
  try {
    return ApplyViewDataCameras(std::move(lf), view_.data_cameras);
  } catch (const ParameterError& e) {
    Rethrow(e, false);
  }
}

void ViewFlags::ApplyFocus() {
  std::vector<std::string> named;
  const std::pair<const char*, bool> single[] = {
      {"--focus-depth", !depth.empty()},       {"--focus-disparity", !disparity.empty()},
      {"--focus-plane", !plane.empty()},       {"--focus-points", !points.empty()},
      {"--focus-depthmap", !depthmap.empty()}, {"--focus-disparitymap", !disparitymap.empty()}};
  for (const auto& [flag, given] : single)
    if (given) named.push_back(flag);
  if (named.size() > 1)
    ThrowUsageError("{} and {} exclude each other: give one focus", named[0], named[1]);
  const bool set_given = !planes.empty();
  if (set_given && !named.empty())
    ThrowUsageError("--focus-planes and the --focus-* flags exclude each other: give one focus");

  if (!depth.empty()) {
    view_.focus = FocusDepth{ParseNumberOrInfinity("--focus-depth", depth)};
  } else if (!disparity.empty()) {
    view_.focus = FocusDisparity{ParseNumber("--focus-disparity", disparity)};
  } else if (!plane.empty()) {
    if (plane.size() != 2)
      ThrowUsageError("--focus-plane: expected a point and a normal, 'PX,PY,PZ NX,NY,NZ'");
    view_.focus =
        FocusPlane{ParseVec3("--focus-plane", plane[0]), ParseVec3("--focus-plane", plane[1])};
  } else if (!points.empty()) {
    if (points.size() != 3)
      ThrowUsageError("--focus-points: expected three points 'x,y,z x,y,z x,y,z'");
    FocusPoints f;
    for (int i = 0; i < 3; ++i) f.points[i] = ParseVec3("--focus-points", points[i]);
    view_.focus = f;
  } else if (!depthmap.empty() || !disparitymap.empty()) {
    FocusMap f;
    f.disparity = depthmap.empty();
    f.file = f.disparity ? disparitymap : depthmap;
    RequireExists(f.file, f.disparity ? "--focus-disparitymap" : "--focus-depthmap");
    if (!depthmap_camera.empty()) f.camera = ParseCameraRef("--depthmap-camera", depthmap_camera);
    view_.focus = f;
  } else if (!depthmap_camera.empty()) {
    if (auto* m = std::get_if<FocusMap>(&view_.focus))
      m->camera = ParseCameraRef("--depthmap-camera", depthmap_camera);
    else
      DRLF_LOG_WARN(
          "--depthmap-camera is ignored without --focus-depthmap or --focus-disparitymap");
  }
  if (!groups_.plane_set) return;

  if (set_given) {
    FocusPlaneSet f;
    const auto parts = Split(planes, ':');
    if (parts.size() != 3)
      ThrowUsageError("--focus-planes: expected NEAR:FAR:COUNT, got '{}'", planes);
    f.by_disparity = planes_disparity;
    f.range = f.by_disparity ? std::pair(ParseNumber("--focus-planes", parts[0]),
                                         ParseNumber("--focus-planes", parts[1]))
                             : std::pair(ParseNumber("--focus-planes", parts[0]),
                                         ParseNumberOrInfinity("--focus-planes", parts[1]));
    f.count = ParseInt("--focus-planes", parts[2], 1, 4096);
    view_.focus = f;
  }
  // The set's own flags change the set of --focus-planes or of the view file.
  auto* set = std::get_if<FocusPlaneSet>(&view_.focus);
  if (!set) {
    for (const char* flag : {"--squash-to", "--scores-camera", "--squash-function", "--n-best",
                             "--cost", "--keep", "--tolerance"})
      if (Given(flag)) ThrowUsageError("{} needs --focus-planes", flag);
    if (planes_disparity) ThrowUsageError("--focus-planes-disparity needs --focus-planes");
    return;
  }
  if (!squash_to.empty()) set->squash_to = ParseInt("--squash-to", squash_to, 1, 4096);
  if (Given("--squash-function") || set_given) {
    try {
      set->lambda = SquashLambdaFromString(squash_function);
    } catch (const InputError& e) {
      ThrowUsageError("--squash-function: {}", e.what());
    }
  }
  if (Given("--n-best") || set_given) set->n_best = ParseInt("--n-best", n_best, 1, 4096);
  if (!scores_camera.empty()) set->scores_camera = ParseCameraRef("--scores-camera", scores_camera);
  if (Given("--cost") || set_given) {
    try {
      set->cost = ColorCostFromString(scores.cost);
    } catch (const InputError& e) {
      ThrowUsageError("--cost: {}", e.what());
    }
  }
  if (!scores.keep.empty()) set->keep = ParseNumber("--keep", scores.keep);
  if (Given("--tolerance") || set_given)
    set->tolerance = ParseNumber("--tolerance", scores.tolerance);
}

bool ViewFlags::focus_given() const { return !std::holds_alternative<FocusDefault>(view_.focus); }

View ViewFlags::ViewFor(const LightField& lf) const {
  if (!aperture_defaulted_ || !lf.default_aperture_diameter) return view_;
  DRLF_LOG_INFO("aperture: the data set's default, a disc of {:.4g} camera spacings",
                *lf.default_aperture_diameter);
  return WithDataSetAperture(view_, lf);
}

ResolvedView ViewFlags::Resolve(const LightField& lf) const {
  try {
    ResolveOptions o;
    o.show_progress = !Globals().quiet;
    return ResolveView(lf, ViewFor(lf), o);
  } catch (const ParameterError& e) {
    Rethrow(e, false);
  }
}

DesiredCamera ViewFlags::MakeCamera(const LightField& lf) const {
  try {
    return ResolveViewCamera(lf, view_.camera);
  } catch (const ParameterError& e) {
    Rethrow(e, false);
  }
}

Aperture ViewFlags::MakeAperture() const {
  try {
    return ResolveViewAperture(view_.aperture);
  } catch (const ParameterError& e) {
    Rethrow(e, false);
  }
}

std::vector<uint8_t> ViewFlags::MakeExcluded(const LightField& lf) const {
  try {
    return ResolveViewExcluded(lf, view_);
  } catch (const ParameterError& e) {
    Rethrow(e, false);
  }
}

FocalSurface ViewFlags::MakeFocus(const LightField& lf, const DesiredCamera& camera,
                                  std::string* description) const {
  try {
    ResolveOptions o;
    o.show_progress = !Globals().quiet;
    return ResolveViewFocus(lf, camera, view_.focus, MakeExcluded(lf), description, nullptr, o);
  } catch (const ParameterError& e) {
    Rethrow(e, false);
  }
}

std::string ViewFlags::DescribeAperture() const {
  const ViewAperture& a = view_.aperture;
  const std::string shape =
      a.shape != ApertureShape::kImage ? ToString(a.shape) : "image " + a.image.filename().string();
  return fmt::format("{} aperture of size {:g}, {} vignetting", shape, a.size,
                     ToString(a.vignetting));
}

void ViewFlags::SaveView(const LightField& lf, const ResolvedView& resolved) const {
  if (save_view.empty()) return;
  WriteViewFile(save_view, ViewToSave(lf, ViewFor(lf), resolved.camera), Globals().force);
  DRLF_LOG_INFO("wrote the view to {}", save_view);
}

namespace {

void ValidateFocusInFlagTerms(ViewFocus focus) {
  View v;
  v.focus = std::move(focus);
  try {
    ValidateView(v);
  } catch (const ParameterError& e) {
    throw UsageError(InFlagTerms(e));
  }
}

}  // namespace

double ParseFocusDepth(const std::string& text) {
  const double z = ParseNumberOrInfinity("--focus-depth", text);
  ValidateFocusInFlagTerms(FocusDepth{z});
  return z;
}

double ParseFocusDisparity(const std::string& text) {
  const double d = ParseNumber("--focus-disparity", text);
  ValidateFocusInFlagTerms(FocusDisparity{d});
  return d;
}

}  // namespace drlf::cli
