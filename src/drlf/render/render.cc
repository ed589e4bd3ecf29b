#include "drlf/render/render.h"

#include "drlf/render/coherent.h"

#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {

std::string ToString(RendererKind k) {
  switch (k) {
    case RendererKind::kRayTrace: return "raytrace";
    case RendererKind::kCoherent: return "coherent";
    case RendererKind::kGl: return "gl";
  }
  return "?";
}

RenderOutput RenderRayTraced(const LightField& lf, const DesiredCamera& camera,
                             const RenderSettings& settings) {
  if (!settings.excluded.empty() && settings.excluded.size() != lf.size())
    ThrowInvalidArgument("excluded mask has {} entries for {} cameras", settings.excluded.size(),
                         lf.size());
  RenderOutput out{MakeRgbImage(camera.width(), camera.height()),
                   Image(camera.width(), camera.height(), 1)};
  // Section 7.1: for each pixel, the ray through o and (x, y), reconstructed from the cameras in
  // its aperture. Each pixel writes only its own output, so threads cannot change the result.
  ParallelFor2D(camera.width(), camera.height(), [&](int x, int y) {
    const Ray ray = camera.RayThroughPixel(x, y);
    Vec3f rgb;
    float weight = 0;
    if (!ReconstructRay(lf, ray, settings.focal, settings.aperture, settings.vignetting,
                        settings.excluded, &rgb, &weight))
      return;
    for (int c = 0; c < 3; ++c) out.color.at(x, y, c) = rgb[c];
    out.weight.at(x, y, 0) = weight;
  });
  return out;
}

namespace {

class RayTraceRenderer final : public Renderer {
 public:
  RendererKind kind() const override { return RendererKind::kRayTrace; }
  RenderOutput Render(const LightField& lf, const DesiredCamera& camera,
                      const RenderSettings& settings) const override {
    return RenderRayTraced(lf, camera, settings);
  }
};

class CoherentRenderer final : public Renderer {
 public:
  RendererKind kind() const override { return RendererKind::kCoherent; }
  RenderOutput Render(const LightField& lf, const DesiredCamera& camera,
                      const RenderSettings& settings) const override {
    return RenderCoherent(lf, camera, settings);
  }
  void RenderInto(const LightField& lf, const DesiredCamera& camera, const RenderSettings& settings,
                  RenderOutput* out) const override {
    RenderCoherent(lf, camera, settings, out);
  }
};

}  // namespace

std::unique_ptr<Renderer> MakeRenderer(RendererKind kind) {
  switch (kind) {
    case RendererKind::kRayTrace: return std::make_unique<RayTraceRenderer>();
    case RendererKind::kCoherent: return std::make_unique<CoherentRenderer>();
    case RendererKind::kGl:
      ThrowInvalidArgument("the OpenGL renderer is in drlf::render_gl: call drlf::MakeGlRenderer");
  }
  ThrowInvalidArgument("unknown renderer");
}

}  // namespace drlf
