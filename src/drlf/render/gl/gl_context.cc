#include "drlf/render/gl/gl_context.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <vector>

namespace drlf {
namespace {

std::string EglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: return fmt::format("EGL error 0x{:x}", e);
  }
}

struct Candidate {
  EGLDisplay display;
  std::string name;
};

// The displays to try, best first: hardware EGL devices (a GPU, even where Mesa's software
// rasteriser is installed beside its driver), Mesa's surfaceless platform, software EGL devices,
// the default display. Client extensions are queried on EGL_NO_DISPLAY.
std::vector<Candidate> CandidateDisplays() {
  std::vector<Candidate> hardware, software, out;
  const bool platform_base = epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_platform_base");
  if (platform_base && epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_device_enumeration") &&
      epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[16];
    EGLint n = 0;
    if (eglQueryDevicesEXT(16, devices, &n))
      for (EGLint i = 0; i < n; ++i) {
        EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        if (d == EGL_NO_DISPLAY) continue;
        const char* ext = eglQueryDeviceStringEXT(devices[i], EGL_EXTENSIONS);
        const bool soft =
            ext && std::string(ext).find("EGL_MESA_device_software") != std::string::npos;
        (soft ? software : hardware).push_back({d, fmt::format("EGL device {}", i)});
      }
  }
  out = hardware;
  if (platform_base && epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d =
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY) out.push_back({d, "EGL surfaceless"});
  }
  out.insert(out.end(), software.begin(), software.end());
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (d != EGL_NO_DISPLAY) out.push_back({d, "EGL default display"});
  return out;
}

const char* GlString(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s ? s : "?";
}

}  // namespace

std::unique_ptr<GlContext> GlContext::CreateHeadless() {
  std::string why = "no EGL display";
  for (const Candidate& c : CandidateDisplays()) {
    EGLint major = 0, minor = 0;
    if (!eglInitialize(c.display, &major, &minor)) {
      why = fmt::format("{}: eglInitialize failed ({})", c.name, EglErrorName(eglGetError()));
      continue;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      why = fmt::format("{}: no desktop OpenGL API", c.name);
      eglTerminate(c.display);
      continue;
    }
    const bool surfaceless = epoxy_has_egl_extension(c.display, "EGL_KHR_surfaceless_context");
    // A pbuffer-capable config; configless contexts where there is none (surfaceless Mesa).
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                     EGL_PBUFFER_BIT,
                                     EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT,
                                     EGL_RED_SIZE,
                                     8,
                                     EGL_GREEN_SIZE,
                                     8,
                                     EGL_BLUE_SIZE,
                                     8,
                                     EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n_configs = 0;
    if (!eglChooseConfig(c.display, config_attribs, &config, 1, &n_configs) || n_configs < 1) {
      config = EGL_NO_CONFIG_KHR;
      if (!surfaceless || !epoxy_has_egl_extension(c.display, "EGL_KHR_no_config_context")) {
        why = fmt::format("{}: no OpenGL pbuffer config", c.name);
        eglTerminate(c.display);
        continue;
      }
    }
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                      4,
                                      EGL_CONTEXT_MINOR_VERSION,
                                      3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                      EGL_NONE};
    EGLContext ctx = eglCreateContext(c.display, config, EGL_NO_CONTEXT, context_attribs);
    if (ctx == EGL_NO_CONTEXT) {
      why = fmt::format("{}: no OpenGL 4.3 core context ({})", c.name, EglErrorName(eglGetError()));
      eglTerminate(c.display);
      continue;
    }
    EGLSurface surface = EGL_NO_SURFACE;
    if (!surfaceless && config != EGL_NO_CONFIG_KHR) {
      const EGLint pbuffer_attribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
      surface = eglCreatePbufferSurface(c.display, config, pbuffer_attribs);
    }
    if (!eglMakeCurrent(c.display, surface, surface, ctx)) {
      why = fmt::format("{}: eglMakeCurrent failed ({})", c.name, EglErrorName(eglGetError()));
      if (surface != EGL_NO_SURFACE) eglDestroySurface(c.display, surface);
      eglDestroyContext(c.display, ctx);
      eglTerminate(c.display);
      continue;
    }
    std::unique_ptr<GlContext> g(new GlContext());
    g->display_ = c.display;
    g->context_ = ctx;
    g->surface_ = surface;
    g->description_ =
        fmt::format("{}: {}, OpenGL {}", c.name, GlString(GL_RENDERER), GlString(GL_VERSION));
    return g;
  }
  throw GlError(why);
}

GlContext::~GlContext() {
  if (!display_) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (surface_) eglDestroySurface(display_, surface_);
  eglDestroyContext(display_, context_);
  // No eglTerminate: the display handle is shared by every context of the process on it.
}

void GlContext::MakeCurrent() const {
  if (eglGetCurrentContext() == context_) return;
  if (!eglMakeCurrent(display_, surface_, surface_, context_))
    throw GlError(fmt::format("eglMakeCurrent failed ({})", EglErrorName(eglGetError())));
}

bool IsSoftwareRasterizer(std::string_view gl_renderer) {
  std::string r(gl_renderer);
  std::transform(r.begin(), r.end(), r.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* name : {"llvmpipe", "softpipe", "swrast", "software rasterizer", "lavapipe",
                           "swiftshader", "gdi generic", "basic render driver"})
    if (r.find(name) != std::string::npos) return true;
  return false;
}

std::string CurrentGlRenderer() {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "";
}

}  // namespace drlf
