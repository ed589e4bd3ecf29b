#pragma once
// The flags that describe a view (view/view.h), in groups: the view file (--view, --save-view),
// the desired camera, the focus (one surface or a scored plane set, Section 4.3), the aperture, the
// excluded cameras and the renderer. Every command that renders takes the groups it needs through
// ViewFlags, so the same flag parses and checks the same way everywhere (`--aperture Disc`,
// `--focus-depth inf`, the size limits). The flags fill a drlf::View (after the file given with
// --view, whose fields they override); ranges are checked once, by drlf::ValidateView, and its
// errors are reported here in flag terms.

#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis_flags.h"
#include "cli_common.h"
#include "drlf/view/session.h"
#include "drlf/view/view.h"
#include "flags_schema.h"

namespace drlf::cli {

// Which renderer draws the frames (--renderer).
struct RendererFlags {
  std::string name = "coherent";
  void Add(CLI::App* app);
  void Validate();     // UsageError for an unknown name
  bool given() const;  // --renderer was on the command line
  // From a view file, when --renderer was not given.
  void Set(ViewRenderer r);
  ViewRenderer choice() const { return choice_; }
  RendererKind kind() const { return KindOf(choice_); }
  bool gl_accumulate() const { return choice_ == ViewRenderer::kGlAccumulate; }

 private:
  ViewRenderer choice_ = ViewRenderer::kCoherent;
  CLI::Option* option_ = nullptr;
};

// The flag groups a command takes.
struct ViewGroups {
  bool view_file = true;   // --view FILE
  bool save_view = false;  // --save-view FILE
  bool camera = true;      // --position, --rotate, --look-at, --fov, --focal-length, --size, ...
                           // and --data-focal-scale
  bool focus = true;       // --focus-depth, --focus-disparity, --focus-plane, ... maps
  bool plane_set = false;  // --focus-planes, --squash-to, --n-best, --shrink-aperture, scores
  bool aperture = true;    // --aperture, --aperture-size, --vignetting
  bool exclude = true;     // --exclude
  bool renderer = true;    // --renderer
  bool sampling = false;   // --virtual-cameras, --occlusion, --camera-depth, ... (commands that
                           // render through ResolveView)
};

// The groups of the commands that render a view as `drlf render` does (render, ghosting): the
// view file written back, plane sets and the aperture sampling.
inline ViewGroups RenderViewGroups() {
  ViewGroups g;
  g.save_view = true;
  g.plane_set = true;
  g.sampling = true;
  return g;
}

struct ViewFlags {
  // --view, --save-view
  std::string view_file, save_view;
  // Desired camera.
  std::string position, rotate, look_at, fov, focal_length, size, camera_file, camera_of;
  // Data cameras (Section 9.2).
  std::string data_focal_scale;
  // Focus.
  std::string depth, disparity, depthmap, disparitymap, depthmap_camera;
  std::vector<std::string> plane, points;
  // Scored plane set (Section 4.3).
  // Defaults: the schema rows' (view/schema.h).
  std::string planes, squash_to, scores_camera;
  std::string squash_function = ViewField("focus.squash_function").default_text;
  std::string n_best = ViewField("focus.n_best").default_text;
  ScoreFlags scores;  // --cost, --keep, --tolerance
  bool planes_disparity = false, shrink = false;
  // Aperture and views.
  std::string aperture = ViewField("aperture.shape").default_text;
  std::string aperture_size = ViewField("aperture.size").default_text;
  std::string vignetting = ViewField("aperture.vignetting").default_text;
  std::string aperture_aspect, aperture_angle;
  std::vector<std::string> exclude;
  RendererFlags renderer;
  // Aperture sampling (render/aperture_sampling.h); empty: the view file's or the default.
  std::string virtual_cameras, occlusion, camera_depth, max_copy, occlusion_tolerance;

  void Add(CLI::App* app, ViewGroups groups = {});
  // Reads the --view file and parses every flag into the view (before the light field is loaded,
  // so errors come fast); checks --save-view can be written. UsageError / InputError.
  void Validate();
  // Loads the light field (LoadInput) as the view's data cameras describe it: their focal lengths
  // scaled by --data-focal-scale or the view file's data_cameras.focal_scale.
  LightField Load(const std::string& path, const LoaderFlags& loader) const;
  // The view with what lf states for what the command line left open: the data set's default
  // aperture (light-field-renderer's f-stop) when neither a flag nor a view file gave one.
  View ViewFor(const LightField& lf) const;
  // The view the command line describes (after Validate).
  const View& view() const { return view_; }
  // Whether a focus was given, by a flag or by the view file.
  bool focus_given() const;
  bool plane_set() const { return std::holds_alternative<FocusPlaneSet>(view_.focus); }
  // The renderer the view is drawn with (ViewSession::RendererFor: a plane set is not drawn by
  // OpenGL),
  // with a warning when that is not the one --renderer named.
  void UseSessionRenderer();

  // Parts of the view for lf, for commands that do not render it (CliViewSession resolves and
  // renders a view). Errors name the flag or the view file that gave the bad value.
  DesiredCamera MakeCamera(const LightField& lf) const;
  Aperture MakeAperture() const;
  Vignetting vignetting_mode() const { return view_.aperture.vignetting; }
  std::vector<uint8_t> MakeExcluded(const LightField& lf) const;

  // Writes --save-view (when given): the view with its camera as resolved (exactly), and the
  // default focus made explicit, so `--view` of the file renders the same frame bit for bit.
  void SaveView(const LightField& lf, const ResolvedView& resolved) const;

 private:
  friend class CliViewSession;
  bool Given(const char* flag) const;
  // A ParameterError from the library in the terms of whoever gave the value: the flag, or the
  // view file when no flag gave that field.
  [[noreturn]] void Rethrow(const ParameterError& e, bool usage) const;
  void ApplyCamera();
  void ApplySampling();
  void ApplyFocus();
  void ApplyAperture();

  CLI::App* app_ = nullptr;
  ViewGroups groups_;
  View view_;
  bool aperture_defaulted_ = false;  // no aperture flag and no view file
};

// The session a command renders its views through (view/session.h), one per run: the light field
// the flags loaded, its focal surface kept while a view's focus stays the same and the renderer
// made once (an OpenGL context once per command), with the library's errors in flag terms.
class CliViewSession {
 public:
  CliViewSession(const ViewFlags& flags, std::shared_ptr<const LightField> lf);

  const LightField& light_field() const { return session_.light_field(); }
  ViewSession& session() { return session_; }

  // The view the command line describes for the light field (ViewFlags::ViewFor), resolved: camera,
  // excluded mask, focal surface (scoring a plane set with a progress bar) and aperture. Errors
  // name the flag or the view file that gave the bad value.
  ResolvedView Resolve();
  // Another view of the command's (a sweep's frame: the command line's view with its own focus).
  ResolvedView Resolve(const View& view);

  // The renderer the flags chose (--renderer or the view file's; coherent for a plane set named
  // for OpenGL, after ViewFlags::UseSessionRenderer), made on first use and kept. InputError
  // naming --renderer when it cannot be made here (no OpenGL).
  const Renderer& renderer();
  // Renders a resolved view with it (reusing *out's images). InputError naming --renderer when the
  // OpenGL renderer cannot get an EGL context or cannot draw these settings.
  void RenderInto(const ResolvedView& view, RenderOutput* out);
  RenderOutput Render(const ResolvedView& view);

 private:
  const ViewFlags& flags_;
  ViewSession session_;
};

// --focus-depth and --focus-disparity for commands that take only a plane parallel to C (epi):
// the same parsing and the same range check (ValidateView) as every other command.
double ParseFocusDepth(const std::string& text);
double ParseFocusDisparity(const std::string& text);

}  // namespace drlf::cli
