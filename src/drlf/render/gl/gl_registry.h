#pragma once
// Registers the OpenGL renderers of Section 7.3 in the renderer registry (render/registry.h):
// "gl" (one fragment-shader pass) and "gl-accum" (an accumulation buffer). Front ends that link
// drlf::render_gl call it once at start; calling it again does nothing new.

namespace drlf {

// A factory that cannot get an OpenGL context throws ParameterError("renderer", "no OpenGL here
// (...)") when a renderer is made.
void RegisterGlRenderers();

}  // namespace drlf
