#include "flags_view.h"

#include <algorithm>
#include <cmath>

#include "drlf/render/camera_file.h"
#include "drlf/render/gl/gl_context.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/log.h"
#include "drlf/view/session.h"
#include "drlf/view/view_file.h"
#include "flags_schema.h"

namespace drlf::cli {

// ---- RendererFlags.

void RendererFlags::Add(CLI::App* app) {
  option_ = AddFieldOption(app, ViewField("renderer"), &name);
}

bool RendererFlags::given() const { return option_ && option_->count() > 0; }

void RendererFlags::Validate() {
  try {
    choice_ = ParseFieldEnum(ViewField("renderer"), kViewRendererNames, name);
  } catch (const ParameterError& e) {
    throw UsageError(InFlagTerms(e));
  }
}

void RendererFlags::Set(ViewRenderer r) {
  choice_ = r;
  name = ToString(r);
}

// ---- ViewFlags: the command line.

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
    AddFieldOption(app, ViewField("aperture.shape"), &aperture);
    AddFieldOption(app, ViewField("aperture.size"), &aperture_size);
    AddFieldOption(app, ViewField("aperture.aspect"), &aperture_aspect);
    AddFieldOption(app, ViewField("aperture.angle_deg"), &aperture_angle);
    AddFieldOption(app, ViewField("aperture.vignetting"), &vignetting);
  }
  if (g.camera) {
    auto* pos = AddFieldOption(app, ViewField("camera.position_stz"), &position);
    auto* rot = AddFieldOption(app, ViewField("camera.rotate_deg"), &rotate);
    auto* look = AddFieldOption(app, ViewField("camera.look_at"), &look_at);
    auto* fovo = AddFieldOption(app, ViewField("camera.fov_deg"), &fov);
    auto* fl = AddFieldOption(app, ViewField("camera.focal_px"), &focal_length);
    fovo->excludes(fl);
    auto* sz = AddFieldOption(app, ViewField("camera.size"), &size);
    auto* of = AddFieldOption(app, ViewField("camera.of"), &camera_of);
    auto* cam = AddFieldOption(app, ViewField("camera"), &camera_file);
    for (CLI::Option* o : {pos, rot, look, fovo, fl, sz, of}) cam->excludes(o);
    AddFieldOption(app, ViewField("data_cameras.focal_scale"), &data_focal_scale)->default_str("");
  }
  if (g.exclude)
    AddFieldOption(app, ViewField("exclude"), &exclude)
        ->expected(1)
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  if (g.focus) {
    AddFieldOption(app, ViewField("focus.depth"), &depth);
    AddFieldOption(app, ViewField("focus.disparity"), &disparity);
    AddFieldOption(app, ViewField("focus.point"), &plane)->expected(2)->allow_extra_args(false);
    AddFieldOption(app, ViewField("focus.points"), &points)->expected(3)->allow_extra_args(false);
    AddFieldOption(app, ViewField("focus.file"), &depthmap, "--focus-depthmap");
    AddFieldOption(app, *FieldForFlag(Schema::kView, "--focus-disparitymap"), &disparitymap);
    AddFieldOption(app, ViewField("focus.camera"), &depthmap_camera);
  }
  if (g.plane_set) {
    AddFieldOption(app, ViewField("focus.depths"), &planes);
    AddFieldFlag(app, *FieldForFlag(Schema::kView, "--focus-planes-disparity"), &planes_disparity);
    AddFieldOption(app, ViewField("focus.squash_to"), &squash_to)->default_str("");
    AddFieldOption(app, ViewField("focus.squash_function"), &squash_function);
    AddFieldOption(app, ViewField("focus.n_best"), &n_best);
    AddFieldFlag(app, ViewField("aperture.shrink_at_edge"), &shrink);
    AddFieldOption(app, ViewField("focus.scores_camera"), &scores_camera);
    scores.Add(app);
  }
  if (g.sampling) {
    AddFieldOption(app, ViewField("sampling.virtual_cameras"), &virtual_cameras);
    AddFieldOption(app, ViewField("sampling.occlusion"), &occlusion);
    AddFieldOption(app, ViewField("sampling.depth"), &camera_depth);
    AddFieldOption(app, ViewField("sampling.max_copy_px"), &max_copy);
    AddFieldOption(app, ViewField("sampling.occlusion_tolerance"), &occlusion_tolerance);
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
  try {
    if (groups_.aperture) ApplyAperture();
    if (groups_.camera) ApplyCamera();
    if (groups_.exclude && Given("--exclude")) {
      view_.exclude.clear();
      for (const auto& e : exclude) view_.exclude.push_back(ParseCameraRef("--exclude", e));
    }
    if (groups_.focus || groups_.plane_set) ApplyFocus();
    if (groups_.sampling) ApplySampling();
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
    try {
      SetViewApertureFilter(&a, aperture);
    } catch (const ParameterError& e) {
      throw InputError(InFlagTerms(e));  // no such shape and no such file: bad input, status 1
    }
  }
  if (Given("--aperture-size") || view_file.empty())
    a.size = ParseFieldNumber("--aperture-size", aperture_size);
  if (!aperture_aspect.empty()) a.aspect = ParseFieldNumber("--aperture-aspect", aperture_aspect);
  if (!aperture_angle.empty()) a.angle_deg = ParseFieldNumber("--aperture-angle", aperture_angle);
  if (Given("--vignetting") || view_file.empty())
    a.vignetting = ParseFieldEnum(ViewField("aperture.vignetting"), kVignettingNames, vignetting);
  if (shrink) a.shrink_at_edge = true;
}

void ViewFlags::ApplySampling() {
  ViewSampling& s = view_.sampling;
  if (!virtual_cameras.empty())
    s.virtual_cameras =
        ParseFieldEnum(ViewField("sampling.virtual_cameras"), kVirtualCameraNames, virtual_cameras);
  if (!occlusion.empty())
    s.occlusion = ParseFieldEnum(ViewField("sampling.occlusion"), kOcclusionTestNames, occlusion);
  if (!camera_depth.empty())
    s.depth = ParseFieldEnum(ViewField("sampling.depth"), kCameraDepthSourceNames, camera_depth);
  if (!max_copy.empty()) s.max_copy_px = ParseFieldNumber("--max-copy-px", max_copy);
  if (!occlusion_tolerance.empty())
    s.occlusion_tolerance = ParseFieldNumber("--occlusion-tolerance", occlusion_tolerance);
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
    e.fov_deg = ParseFieldNumber("--fov", fov);
    e.focal_px.reset();
  }
  if (!focal_length.empty()) {
    e.focal_px = ParseFieldNumber("--focal-length", focal_length);
    e.fov_deg.reset();
  }
  if (!size.empty()) e.size = ParseSize("--size", size, 1 << 30);
  if (!data_focal_scale.empty())
    view_.data_cameras.focal_scale = ParseFieldNumber("--data-focal-scale", data_focal_scale);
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
    view_.focus = FocusDepth{ParseFieldNumber("--focus-depth", depth)};
  } else if (!disparity.empty()) {
    view_.focus = FocusDisparity{ParseFieldNumber("--focus-disparity", disparity)};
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
    f.count = ParseFieldInteger("--focus-planes", parts[2], kPlaneCountSpec);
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
  if (!squash_to.empty())
    set->squash_to = ParseFieldInteger("--squash-to", squash_to, kSquashToSpec);
  if (Given("--squash-function") || set_given)
    set->lambda =
        ParseFieldEnum(ViewField("focus.squash_function"), kSquashLambdaNames, squash_function);
  if (Given("--n-best") || set_given)
    set->n_best = ParseFieldInteger("--n-best", n_best, kNBestSpec);
  if (!scores_camera.empty()) set->scores_camera = ParseCameraRef("--scores-camera", scores_camera);
  if (Given("--cost") || set_given)
    set->cost = ParseFieldEnum(ViewField("focus.cost"), kColorCostNames, scores.cost);
  if (!scores.keep.empty()) set->keep = ParseFieldNumber("--keep", scores.keep);
  if (Given("--tolerance") || set_given)
    set->tolerance = ParseFieldNumber("--tolerance", scores.tolerance);
}

void ViewFlags::UseSessionRenderer() {
  const ViewRenderer r = ViewSession::RendererFor(view_);
  if (r != view_.renderer && (renderer.given() || renderer.kind() == RendererKind::kGl))
    DRLF_LOG_WARN("--renderer {} is not used: --focus-planes renders with the coherent renderer",
                  renderer.name);
  renderer.Set(r);
}

bool ViewFlags::focus_given() const { return !std::holds_alternative<FocusDefault>(view_.focus); }

View ViewFlags::ViewFor(const LightField& lf) const {
  if (!aperture_defaulted_ || !lf.default_aperture_diameter) return view_;
  DRLF_LOG_INFO("aperture: the data set's default, a disc of {:.4g} camera spacings",
                *lf.default_aperture_diameter);
  return WithDataSetAperture(view_, lf);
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

void ViewFlags::SaveView(const LightField& lf, const ResolvedView& resolved) const {
  if (save_view.empty()) return;
  WriteViewFile(save_view, ViewToSave(lf, ViewFor(lf), resolved.camera), Globals().force);
  DRLF_LOG_INFO("wrote the view to {}", save_view);
}

// ---- CliViewSession.

CliViewSession::CliViewSession(const ViewFlags& flags, std::shared_ptr<const LightField> lf)
    : flags_(flags), session_(std::move(lf)) {}

ResolvedView CliViewSession::Resolve() { return Resolve(flags_.ViewFor(light_field())); }

ResolvedView CliViewSession::Resolve(const View& view) {
  try {
    ResolveOptions o;
    o.show_progress = !Globals().quiet;
    return session_.Resolve(view, o);
  } catch (const ParameterError& e) {
    flags_.Rethrow(e, false);
  }
}

const Renderer& CliViewSession::renderer() {
  const ViewRenderer r = flags_.renderer.choice();
  try {
    return session_.renderer(r);  // the registry (render/registry.h)
  } catch (const ParameterError& e) {
    ThrowInputError("--renderer {}: {}", ToString(r), e.message());
  }
}

void CliViewSession::RenderInto(const ResolvedView& view, RenderOutput* out) {
  renderer();  // made, or refused naming --renderer
  try {
    session_.RenderInto(view, flags_.renderer.choice(), out);
  } catch (const GlError& e) {  // e.g. views beyond the GPU's texture limits
    ThrowInputError("--renderer {}: {}", flags_.renderer.name, e.what());
  } catch (const ParameterError& e) {
    if (e.parameter() != "renderer") throw;
    ThrowInputError("--renderer {}: {} (use --renderer coherent or raytrace)", flags_.renderer.name,
                    e.message());
  }
}

RenderOutput CliViewSession::Render(const ResolvedView& view) {
  RenderOutput out;
  RenderInto(view, &out);
  return out;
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
  const double z = ParseFieldNumber("--focus-depth", text);
  ValidateFocusInFlagTerms(FocusDepth{z});
  return z;
}

double ParseFocusDisparity(const std::string& text) {
  const double d = ParseFieldNumber("--focus-disparity", text);
  ValidateFocusInFlagTerms(FocusDisparity{d});
  return d;
}

}  // namespace drlf::cli
