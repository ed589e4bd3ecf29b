#pragma once
// The renderer back-ends by name (Ch. 7), in the manner of pbrt-v4's Filter::Create: "coherent"
// (Section 7.2) and "raytrace" (Section 7.1) are always there; "gl" and "gl-accum" (Section 7.3)
// once drlf::render_gl has registered them (RegisterGlRenderers in render/gl/gl_registry.h, which
// every front end that links it calls at start). A new back-end registers a factory under its
// name; view/session.h makes renderers through this table only.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "drlf/render/render.h"

namespace drlf {

using RendererFactory = std::function<std::unique_ptr<Renderer>()>;

// Adds (or replaces) the factory of a name. Thread-safe.
void RegisterRenderer(const std::string& name, RendererFactory factory);
// Whether a factory is registered under the name.
bool IsRendererRegistered(const std::string& name);
// The registered names, in the order they were first registered.
std::vector<std::string> RegisteredRenderers();
// A new renderer of that name. ParameterError("renderer") when none is registered (a build
// without OpenGL) or the factory cannot make one here (no OpenGL context): the message says why.
std::unique_ptr<Renderer> MakeRendererNamed(const std::string& name);

}  // namespace drlf
