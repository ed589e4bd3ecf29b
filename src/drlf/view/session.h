#pragma once
// A view session: one light field and the views rendered of it. Every front end renders through
// it (the CLI's render, sweep, bench, integral and export-web; the viewer and its camera paths;
// Python), so that the rules of how a view becomes a picture live here once:
//  - a view is resolved by ResolveView (its focus by the one default-focus rule,
//    DefaultFocusDisparity), its focal surface kept while the focus, the excluded cameras and the
//    desired camera it depends on stay the same (a plane set is scored once, a depth map read
//    once);
//  - its renderer comes from the registry (render/registry.h) by the view's name, made on first use
//    and kept (an OpenGL context is made once per session);
//  - a plane set (Section 4.3, a plane chosen per ray) is drawn by the coherent renderer (its
//    per-ray path) when the view names an OpenGL renderer (RendererFor).

#include <map>
#include <memory>
#include <optional>

#include "drlf/render/render.h"
#include "drlf/view/view.h"

namespace drlf {

class ViewSession {
 public:
  explicit ViewSession(std::shared_ptr<const LightField> lf);

  const LightField& light_field() const { return *lf_; }
  const std::shared_ptr<const LightField>& shared_light_field() const { return lf_; }

  // The renderer that draws the view: its own, but kCoherent for a plane set named for OpenGL.
  static ViewRenderer RendererFor(const View& view);
  // Whether RendererFor overrides the view's own renderer.
  static bool RendererOverridden(const View& view) { return RendererFor(view) != view.renderer; }

  // ResolveView(light_field(), view), reusing the last focal surface where it still applies.
  // ParameterError / InputError as ResolveView.
  ResolvedView Resolve(const View& view, const ResolveOptions& options = {});

  // The back-end of that name (render/registry.h), made on first use and kept. ParameterError
  // ("renderer") when this build or machine has none.
  const Renderer& renderer(ViewRenderer r);

  // Renders a resolved view with a renderer (reusing *out's images where the renderer can).
  void RenderInto(const ResolvedView& resolved, ViewRenderer r, RenderOutput* out);
  // Resolves and renders a view with RendererFor(view).
  RenderOutput Render(const View& view, const ResolveOptions& options = {});

 private:
  std::shared_ptr<const LightField> lf_;
  std::map<ViewRenderer, std::unique_ptr<Renderer>> renderers_;
  // The last focal surface resolved, and what it depended on.
  struct FocusCache {
    ViewFocus focus;
    std::vector<uint8_t> excluded;
    std::optional<DesiredCamera> camera;  // for a map the desired camera sees
    FocalSurface surface;
    std::string description;
    std::shared_ptr<const ScoredPlaneSet> plane_set;
  };
  std::optional<FocusCache> focus_cache_;
  std::map<CameraDepthSource, std::shared_ptr<const CameraDepthMaps>> depth_cache_;
};

}  // namespace drlf
