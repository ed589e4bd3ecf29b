#include "display.h"

#include <string>

#include "drlf/render/gl/gl_context.h"

namespace drlf::viewer {
namespace {

const char* kDisplayVs = R"(#version 410 core
out vec2 uv;
void main() {
  vec2 p = vec2((gl_VertexID & 1) != 0 ? 1.0 : -1.0, (gl_VertexID & 2) != 0 ? 1.0 : -1.0);
  uv = vec2(0.5 * p.x + 0.5, 0.5 - 0.5 * p.y);  // image row 0 at the top of the window
  gl_Position = vec4(p, 0.0, 1.0);
})";
const char* kDisplayFs = R"(#version 410 core
in vec2 uv;
out vec4 color;
uniform sampler2D frame;
uniform bool encode;  // linear light (the gl renderers' frames); else sRGB codes already
float Encode(float c) {
  c = clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}
void main() {
  vec3 c = texture(frame, uv).rgb;
  color = encode ? vec4(Encode(c.r), Encode(c.g), Encode(c.b), 1.0) : vec4(c, 1.0);
})";

GLuint CompileProgram(const char* vs, const char* fs) {
  auto compile = [](GLenum type, const char* src) {
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[1024];
      glGetShaderInfoLog(s, sizeof log, nullptr, log);
      throw GlError(std::string("display shader: ") + log);
    }
    return s;
  };
  GLuint p = glCreateProgram();
  GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  return p;
}

}  // namespace

void Display::Init() {
  program_ = CompileProgram(kDisplayVs, kDisplayFs);
  glGenVertexArrays(1, &vao_);
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

void Display::Release() {
  if (texture_) glDeleteTextures(1, &texture_);
  if (program_) glDeleteProgram(program_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
}

void Display::Upload(int w, int h, const uint8_t* rgba) {
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  if (tex_w_ != w || tex_h_ != h || gl_texture_ != 0) {
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    tex_w_ = w;
    tex_h_ = h;
  } else {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
  }
  gl_texture_ = 0;
}

void Display::ShowGlTexture(GLuint texture, int w, int h) {
  gl_texture_ = texture;
  tex_w_ = w;
  tex_h_ = h;
}

void Display::Draw(int x, int w, int h, int window_w, int window_h, bool show) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, window_w, window_h);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0.08f, 0.08f, 0.09f, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  // GL's rows count from the bottom: the frame fills the window's height.
  glViewport(x, window_h - h, w, h);
  if (show && tex_w_ > 0) {
    glUseProgram(program_);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, gl_texture_ ? gl_texture_ : texture_);
    if (gl_texture_) {
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    }
    glUniform1i(glGetUniformLocation(program_, "frame"), 0);
    glUniform1i(glGetUniformLocation(program_, "encode"), gl_texture_ ? 1 : 0);
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glBindVertexArray(0);
  }
}

}  // namespace drlf::viewer
