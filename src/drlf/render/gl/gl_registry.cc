#include "drlf/render/gl/gl_registry.h"

#include "drlf/render/gl/gl_renderer.h"
#include "drlf/render/registry.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {

RendererFactory GlFactory(GlMethod method) {
  return [method]() -> std::unique_ptr<Renderer> {
    try {
      return MakeGlRenderer(method);
    } catch (const GlError& e) {
      ThrowParameterError("renderer", "no OpenGL here ({}); use coherent or raytrace", e.what());
    }
  };
}

}  // namespace

void RegisterGlRenderers() {
  RegisterRenderer("gl", GlFactory(GlMethod::kSinglePass));
  RegisterRenderer("gl-accum", GlFactory(GlMethod::kAccumulate));
}

}  // namespace drlf
