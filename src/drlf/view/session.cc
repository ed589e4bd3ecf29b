#include "drlf/view/session.h"

#include "drlf/render/registry.h"

namespace drlf {

namespace {

// Whether the focal surface of `focus` depends on the desired camera: a map without a camera
// of its own is seen by the desired camera.
bool FocusNeedsCamera(const ViewFocus& focus) {
  const auto* map = std::get_if<FocusMap>(&focus);
  return map && !map->camera;
}

// The focus as its focal surface depends on it: a plane set's n_best blends the same scores
// (RenderSettings::n_best), so it is left out.
ViewFocus SurfaceKey(ViewFocus focus) {
  if (auto* set = std::get_if<FocusPlaneSet>(&focus)) set->n_best = 1;
  return focus;
}

}  // namespace

ViewSession::ViewSession(std::shared_ptr<const LightField> lf) : lf_(std::move(lf)) {
  if (!lf_) ThrowInvalidArgument("ViewSession: no light field");
}

ViewRenderer ViewSession::RendererFor(const View& view) {
  // A plane set named for OpenGL stays on the coherent renderer's per-ray path (the front ends'
  // rule from before the GL renderers drew plane sets; the viewer draws them through GL).
  const bool gl =
      view.renderer == ViewRenderer::kGl || view.renderer == ViewRenderer::kGlAccumulate;
  // Nor do they sample the aperture beyond the cameras (render/aperture_sampling.h).
  return (std::holds_alternative<FocusPlaneSet>(view.focus) ||
          SamplingNeedsDepths(view.sampling)) &&
                 gl
             ? ViewRenderer::kCoherent
             : view.renderer;
}

ResolvedView ViewSession::Resolve(const View& view, const ResolveOptions& options) {
  const LightField& lf = *lf_;
  ResolvedView r = ResolveViewExceptFocus(lf, view);
  const std::optional<DesiredCamera> camera =
      FocusNeedsCamera(view.focus) ? std::optional(r.camera) : std::nullopt;
  const ViewFocus key = SurfaceKey(view.focus);
  if (!(focus_cache_ && focus_cache_->focus == key &&
        focus_cache_->excluded == r.settings.excluded && focus_cache_->camera == camera)) {
    focus_cache_.reset();
    FocusCache c{key, r.settings.excluded, camera, {}, {}, {}};
    std::optional<ScoredPlaneSet> plane_set;
    c.surface = ResolveViewFocus(lf, r.camera, view.focus, r.settings.excluded, &c.description,
                                 &plane_set, options);
    if (plane_set) c.plane_set = std::make_shared<const ScoredPlaneSet>(std::move(*plane_set));
    focus_cache_ = std::move(c);
  }
  r.settings.focal = focus_cache_->surface;
  r.focus_description = focus_cache_->description + NBestNote(view.focus);
  r.plane_set = focus_cache_->plane_set;
  // The cameras' depth maps, loaded or estimated once per source.
  std::shared_ptr<const CameraDepthMaps> depths;
  if (SamplingNeedsDepths(view.sampling)) {
    auto& slot = depth_cache_[view.sampling.depth];
    if (!slot) slot = ResolveCameraDepths(lf, view.sampling.depth);
    depths = slot;
  }
  r.settings.sampling = ResolveViewSampling(lf, view.sampling, r.camera, r.settings.focal,
                                            &r.sampling_description, depths);
  return r;
}

const Renderer& ViewSession::renderer(ViewRenderer r) {
  auto& slot = renderers_[r];
  if (!slot) slot = MakeRendererNamed(ToString(r));
  return *slot;
}

void ViewSession::RenderInto(const ResolvedView& resolved, ViewRenderer r, RenderOutput* out) {
  renderer(r).RenderInto(*lf_, resolved.camera, resolved.settings, out);
}

RenderOutput ViewSession::Render(const View& view, const ResolveOptions& options) {
  const ResolvedView resolved = Resolve(view, options);
  RenderOutput out;
  RenderInto(resolved, RendererFor(view), &out);
  return out;
}

}  // namespace drlf
