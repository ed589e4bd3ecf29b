#pragma once
// drlf-view's frame on screen: a linear-light or sRGB-code texture drawn full-window, encoded to
// sRGB in the shader (docs/conventions.md: blend linear, encode on output). Needs the window's
// GL context current.

#include <epoxy/gl.h>

#include <cstdint>

namespace drlf::viewer {

class Display {
 public:
  // Compiles the display program and makes the frame texture (GlError when the shader fails).
  void Init();
  // Frees the GL objects (call with the context current, before the window goes).
  void Release();
  // The CPU renderer's frame: w x h RGBA8 sRGB codes into the display's own texture.
  void Upload(int w, int h, const uint8_t* rgba);
  // The gl renderers' frame: their texture of linear light (owned by the renderer), w x h.
  void ShowGlTexture(GLuint texture, int w, int h);
  // Clears the window's window_w x window_h framebuffer and draws the frame, when show is set, into
  // its w x h pixels from column x (the docked panel's right edge).
  void Draw(int x, int w, int h, int window_w, int window_h, bool show);

  int width() const { return tex_w_; }
  int height() const { return tex_h_; }

 private:
  GLuint texture_ = 0, program_ = 0, vao_ = 0;
  int tex_w_ = 0, tex_h_ = 0;
  GLuint gl_texture_ = 0;  // the GL renderer's frame (owned by it)
};

}  // namespace drlf::viewer
