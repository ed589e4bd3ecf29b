#pragma once
// A headless OpenGL context through EGL (thesis Section 7.3's renderer without a window): a
// hardware EGL device first, then Mesa's surfaceless platform (llvmpipe on a machine without a
// GPU), then software EGL devices, then the default display. The renderer
// (gl_renderer.h) only needs some current OpenGL 4.3 core context, so the interactive viewer can
// pass its own (GLFW) context instead of this one.

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace drlf {

// No OpenGL here: no EGL display, no OpenGL 4.3 core context, or a GL call failed. what() is one
// line saying which step failed.
class GlError : public std::runtime_error {
 public:
  explicit GlError(const std::string& message) : std::runtime_error(message) {}
};

class GlContext {
 public:
  // Makes an OpenGL 4.3+ core-profile context with no window and no default framebuffer (draws go
  // to framebuffer objects) and makes it current on this thread. Throws GlError when no EGL
  // display or context can be made.
  static std::unique_ptr<GlContext> CreateHeadless();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes the context current on the calling thread (a no-op when it already is).
  void MakeCurrent() const;
  // Where the context came from and what it runs on, e.g. "EGL surfaceless: llvmpipe (LLVM 15.0.6,
  // 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6".
  const std::string& description() const { return description_; }

 private:
  GlContext() = default;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  void* surface_ = nullptr;  // EGLSurface: a 1x1 pbuffer when surfaceless contexts are missing
  std::string description_;
};

// Whether an OpenGL GL_RENDERER string names a software rasteriser (Mesa's llvmpipe, softpipe,
// swrast ("Software Rasterizer"), lavapipe under zink, SwiftShader, Windows' "GDI Generic" and
// "Microsoft Basic Render Driver"), where the CPU coherent renderer beats the GL paths; false for
// a hardware GPU ("NVIDIA H100 80GB HBM3/PCIe/SSE2", "AMD Radeon RX 6800 XT (navi21, LLVM 15.0.6,
// DRM 3.49, ...)", "Mesa Intel(R) UHD Graphics 630 (CFL GT2)"). Case-insensitive; "LLVM" alone
// is not software (radeonsi compiles with LLVM too).
bool IsSoftwareRasterizer(std::string_view gl_renderer);

// GL_RENDERER of the OpenGL context current on this thread (EGL, GLX or any other: there must be
// one); empty when the driver gives none.
std::string CurrentGlRenderer();

}  // namespace drlf
