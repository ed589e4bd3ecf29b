#include "drlf/render/gl/gl_renderer.h"

#include <epoxy/gl.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "drlf/math/homography.h"
#include "drlf/render/coherent.h"
#include "drlf/render/gl/gl_per_ray.h"
#include "drlf/render/gl/gl_shaders.h"
#include "drlf/util/error.h"

namespace drlf {

std::string ToString(GlMethod m) {
  switch (m) {
    case GlMethod::kSinglePass: return "single";
    case GlMethod::kAccumulate: return "accum";
  }
  return "?";
}

std::string ToString(GlViewStorage s) {
  switch (s) {
    case GlViewStorage::kAuto: return "auto";
    case GlViewStorage::kExact: return "exact";
    case GlViewStorage::kSrgb8: return "srgb8";
    case GlViewStorage::kLinear8: return "rgb8";
    case GlViewStorage::kFloat: return "rgb32f";
  }
  return "?";
}

namespace {

void CheckGl(const char* what) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) throw GlError(fmt::format("OpenGL error 0x{:x} in {}", e, what));
}

// The info log of a shader or program that failed, as one line in a GlError.
template <typename GetLog>
[[noreturn]] void ThrowWithLog(GetLog get_log, GLuint object, const std::string& what) {
  std::string log(4096, '\0');
  get_log(object, static_cast<GLsizei>(log.size()), nullptr, log.data());
  log.resize(log.find('\0'));
  std::replace(log.begin(), log.end(), '\n', ' ');
  throw GlError(fmt::format("{}: {}", what, log));
}

GLuint Compile(GLenum type, const std::string& source, const char* name) {
  const GLuint s = glCreateShader(type);
  const char* src = source.c_str();
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok)
    ThrowWithLog(glGetShaderInfoLog, s, fmt::format("GLSL {} shader does not compile", name));
  return s;
}

GLuint Link(const std::string& vs, const std::string& fs, const char* name) {
  const GLuint v = Compile(GL_VERTEX_SHADER, vs, name), f = Compile(GL_FRAGMENT_SHADER, fs, name);
  const GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) ThrowWithLog(glGetProgramInfoLog, p, fmt::format("GLSL {} program does not link", name));
  return p;
}

GLint Loc(GLuint program, const char* name) { return glGetUniformLocation(program, name); }

// One cell of the Cells SSBO (std430: four vec4).
struct GpuCell {
  std::array<float, 4> h0{}, h1{}, h2{}, st{};
};

// M as floats, scaled so its largest entry is 1 (defined up to scale): a homography H in the
// left three columns (the fourth 0), or a per-ray frame's [H_i | e_i] (gl_per_ray.h).
GpuCell MakeCell(const Mat34* M, const Vec2& st, double weight, int layer) {
  GpuCell c;
  if (M) {
    const double s = M->cwiseAbs().maxCoeff();
    const double k = s > 0 ? 1.0 / s : 1.0;
    std::array<float, 4>* rows[3] = {&c.h0, &c.h1, &c.h2};
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < 4; ++j) (*rows[r])[j] = static_cast<float>((*M)(r, j) * k);
  }
  c.st = {static_cast<float>(st.x()), static_cast<float>(st.y()), static_cast<float>(weight),
          static_cast<float>(layer)};
  return c;
}

void SetMat3(GLint loc, const Mat3& M) {
  const double s = M.cwiseAbs().maxCoeff();
  const double k = s > 0 ? 1.0 / s : 1.0;
  float v[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v[3 * r + c] = static_cast<float>(M(r, c) * k);
  glUniformMatrix3fv(loc, 1, GL_TRUE, v);  // row-major
}

bool IsOnSurface(const CameraSurface& surface, const Vec3& p) {
  const double spacing = std::max(surface.s_axis().norm(), surface.t_axis().norm());
  return std::abs(surface.Distance(p)) <= 1e-9 * std::max(1.0, spacing);
}

// The quad of homogeneous desired pixels (x, y, w) that pixel_from_src maps the corners of the
// axis-aligned rectangle [lo, hi] to, in strip order; the whole viewport (plus a pixel) when the
// rectangle crosses the desired camera's line at infinity, where the region is not one convex
// quad.
std::array<std::array<float, 4>, 4> Polygon(const Mat3& pixel_from_src, const Vec2& lo,
                                            const Vec2& hi, int width, int height) {
  const Vec2 corners[4] = {lo, Vec2(hi.x(), lo.y()), Vec2(lo.x(), hi.y()), hi};
  std::array<Vec3, 4> q;
  int positive = 0, negative = 0;
  for (int i = 0; i < 4; ++i) {
    q[i] = pixel_from_src * Vec3(corners[i].x(), corners[i].y(), 1.0);
    const double n = q[i].cwiseAbs().maxCoeff();
    positive += q[i].z() > 1e-9 * n;
    negative += q[i].z() < -1e-9 * n;
  }
  std::array<std::array<float, 4>, 4> out;
  if (positive == 4 || negative == 4) {
    for (int i = 0; i < 4; ++i) {
      const Vec3 v = (negative == 4 ? -q[i] : q[i]) / q[i].cwiseAbs().maxCoeff();
      out[i] = {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()),
                0.0f};
    }
    return out;
  }
  const float x0 = -1.0f, y0 = -1.0f, x1 = static_cast<float>(width),
              y1 = static_cast<float>(height);
  out[0] = {x0, y0, 1.0f, 0.0f};
  out[1] = {x1, y0, 1.0f, 0.0f};
  out[2] = {x0, y1, 1.0f, 0.0f};
  out[3] = {x1, y1, 1.0f, 0.0f};
  return out;
}

// A colour render target of the given internal format with its own framebuffer.
struct Target {
  GLuint texture = 0;
  GLenum format = GL_RGBA32F;
  void Resize(int w, int h) {
    if (texture) glDeleteTextures(1, &texture);
    glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    glTexStorage2D(GL_TEXTURE_2D, 1, format, w, h);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
};

struct StorageFormat {
  GLenum internal, pixel_format, type;
  int channels;
};

// GL_RGB32F for the float storages: the exact path's float views and kFloat.
StorageFormat Format(GlViewStorage st, bool u8_codes) {
  switch (st) {
    case GlViewStorage::kExact:
      return u8_codes ? StorageFormat{GL_RGB8UI, GL_RGB_INTEGER, GL_UNSIGNED_BYTE, 3}
                      : StorageFormat{GL_RGB32F, GL_RGB, GL_FLOAT, 3};
    case GlViewStorage::kSrgb8: return {GL_SRGB8, GL_RGB, GL_UNSIGNED_BYTE, 3};
    case GlViewStorage::kLinear8: return {GL_RGB8, GL_RGB, GL_UNSIGNED_BYTE, 3};
    case GlViewStorage::kAuto:
    case GlViewStorage::kFloat: break;
  }
  return {GL_RGB32F, GL_RGB, GL_FLOAT, 3};
}

void SetFilter(GLenum target, GLint filter) {
  glTexParameteri(target, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(target, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(target, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

// How far GL's bilinear filter of storage st is from the CPU's Image::Bilerp over the given
// decode table (linear light, largest difference): a 256x2 layer of every code (row 0) and of
// alternating codes 0 / 255 (row 1), sampled by the views' shader code at every quarter texel
// of row 0 and at 1024 fractions between the first two texels of row 1. This catches a driver's
// approximate sRGB decode, a decode after filtering, 8-bit filter results and coarse sub-texel
// weights. Leaves no GL object behind.
double FilterError(GlViewStorage st, const float* table) {
  const StorageFormat f = Format(st, false);
  constexpr int kW = 256, kOutW = 1024;
  std::vector<uint8_t> codes(kW * 2 * 3);
  std::vector<float> values(codes.size());
  for (int x = 0; x < kW; ++x)
    for (int c = 0; c < 3; ++c) {
      codes[3 * x + c] = static_cast<uint8_t>(x);
      codes[3 * (kW + x) + c] = (x & 1) ? 255 : 0;
    }
  for (size_t i = 0; i < codes.size(); ++i) values[i] = table[codes[i]];
  GLuint tex = 0, out = 0, fbo = 0, vao = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D_ARRAY, tex);
  glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, f.internal, kW, 2, 1);
  SetFilter(GL_TEXTURE_2D_ARRAY, GL_LINEAR);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, 0, kW, 2, 1, f.pixel_format, f.type,
                  f.type == GL_FLOAT ? static_cast<const void*>(values.data()) : codes.data());
  glGenTextures(1, &out);
  glBindTexture(GL_TEXTURE_2D, out);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, kOutW, 2);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, out, 0);
  const GLuint program =
      Link(gl::FullScreenVertexShader(), gl::FilterProbeFragmentShader(), "probe");
  glUseProgram(program);
  glUniform1i(Loc(program, "views"), gl::kViewsUnit);
  glUniform2i(Loc(program, "view_size"), kW, 2);
  glUniform2f(Loc(program, "inv_view_size"), 1.0f / kW, 0.5f);
  glActiveTexture(GL_TEXTURE0 + gl::kViewsUnit);
  glBindTexture(GL_TEXTURE_2D_ARRAY, tex);
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glViewport(0, 0, kOutW, 2);
  glDisable(GL_BLEND);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  std::vector<float> rgba(kOutW * 2 * 4);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, kOutW, 2, GL_RGBA, GL_FLOAT, rgba.data());
  glBindVertexArray(0);
  glUseProgram(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteVertexArrays(1, &vao);
  glDeleteProgram(program);
  glDeleteFramebuffers(1, &fbo);
  glDeleteTextures(1, &out);
  glDeleteTextures(1, &tex);
  CheckGl("the view filter probe");
  double worst = 0;
  for (int x = 0; x < kOutW; ++x) {
    // Row 0 at u = x / 4 (clamped at the last texel), row 1 at u = x / 1024.
    const double u0 = std::min(x / 4.0, kW - 1.0), u1 = x / 1024.0;
    const int i0 = static_cast<int>(u0);
    const double f0 = u0 - i0;
    const double e0 = (1 - f0) * table[i0] + f0 * table[std::min(i0 + 1, kW - 1)];
    const double e1 = (1 - u1) * table[0] + u1 * table[255];
    for (int c = 0; c < 3; ++c) {
      const double d0 = std::abs(rgba[4 * x + c] - e0),
                   d1 = std::abs(rgba[4 * (kOutW + x) + c] - e1);
      worst = std::max({worst, d0, d1});
      if (!(d0 == d0) || !(d1 == d1)) worst = 1;  // NaN
    }
  }
  return worst;
}

// The frames the OpenGL renderer draws: every focal surface and aperture of RenderSettings (what
// it cannot draw is refused here, as a ParameterError naming "renderer").
void CheckFrameSettings(const LightField& lf, const RenderSettings& settings) {
  if (!settings.excluded.empty() && settings.excluded.size() != lf.size())
    ThrowInvalidArgument("excluded mask has {} entries for {} cameras", settings.excluded.size(),
                         lf.size());
  if (settings.n_best < 1) ThrowInvalidArgument("n_best must be >= 1, got {}", settings.n_best);
  if (settings.sampling.active())
    ThrowParameterError("renderer",
                        "virtual cameras and the occlusion test are drawn by the CPU renderers "
                        "(coherent or raytrace), not by OpenGL");
}

// Whether the frame takes the per-ray single pass (gl_per_ray.h): a focal surface that is not
// one plane, or an aperture chosen per ray.
bool PerRayFrameNeeded(const RenderSettings& settings) {
  return !std::holds_alternative<FocalPlane>(settings.focal) || ChoosesPerRay(settings);
}

// One frame's cells, as RenderCoherent prepares them: constant weights when the desired camera
// sits on C (every ray has the same aperture centre), per-pixel weights otherwise.
struct FrameCells {
  std::vector<GpuCell> cells;
  // kAccumulate: each cell's polygon R_K (homogeneous desired pixels, strip order).
  std::vector<std::array<std::array<float, 4>, 4>> polygons;
  bool constant = false;  // the desired camera on C
  gl::SinglePassMode mode = gl::kCameraList;
  double norm_const = 0;      // 0: per pixel (lattice walk)
  Mat3 S = Mat3::Identity();  // st from desired pixel (identity when constant)
};

// ap: the frame's aperture (the settings', or the one size a per-ray frame's rays all take);
// per_ray: the cells hold [H_i | e_i] (gl_per_ray.h) instead of the focal plane's homographies;
// varies: the aperture varies per ray, so no constant weights even on C (the aperture centre is
// then constant: S maps every pixel to it).
FrameCells PrepareCells(const LightField& lf, const DesiredCamera& camera,
                        const RenderSettings& settings, const Aperture& ap, bool accumulate,
                        bool per_ray, bool varies) {
  const int wd = camera.width(), hd = camera.height();
  const auto excluded = [&](int i) { return !settings.excluded.empty() && settings.excluded[i]; };
  const Mat3& D = camera.projection().world_direction_from_pixel();
  const Vec4 centre = Homogeneous(camera.projection().centre());
  const auto homography = [&](int i) {
    Mat34 M = Mat34::Zero();
    if (per_ray) {
      const Mat34& P = lf.camera(i).projection.pixel_from_world();
      M.leftCols<3>() = P.leftCols<3>() * D;
      M.col(3) = P * centre;
    } else {
      M.leftCols<3>() = PlaneInducedHomography(lf.camera(i).projection, camera.projection(),
                                               std::get<FocalPlane>(settings.focal).plane());
    }
    return M;
  };
  FrameCells f;
  std::vector<GpuCell>& cells = f.cells;
  std::vector<std::array<std::array<float, 4>, 4>>& polygons = f.polygons;
  const bool on_c = IsOnSurface(lf.surface(), camera.projection().centre());
  f.constant = on_c && !varies;
  if (!on_c) {
    f.S = StFromDesiredPixel(camera, lf.surface());
  } else if (varies) {
    const Vec2 st0 = lf.surface().st_from_world(camera.projection().centre());
    f.S << 0, 0, st0.x(), 0, 0, st0.y(), 0, 0, 1;
  }
  const Mat3 pixel_from_st = on_c ? Mat3::Identity() : Mat3(f.S.inverse());
  const double h = ap.reach();  // the square that holds the (turned) support
  // Polygons a little larger than R_K: the shader decides each pixel with the exact weight.
  const double grow = 1e-4 * (1 + h);
  const auto add_general = [&](int i, const Vec2& st) {
    const bool sampled = i >= 0 && !excluded(i);
    Mat34 H;
    if (sampled) H = homography(i);
    cells.push_back(MakeCell(sampled ? &H : nullptr, st, 0.0, sampled ? i : -1));
    if (accumulate)
      polygons.push_back(Polygon(pixel_from_st, (st.array() - (h + grow)).matrix(),
                                 (st.array() + (h + grow)).matrix(), wd, hd));
  };
  if (f.constant) {
    f.mode = gl::kConstantWeights;
    const Vec2 st0 = lf.surface().st_from_world(camera.projection().centre());
    f.norm_const = ForEachApertureCamera(lf, st0, ap, settings.excluded, [&](int i, double w) {
      const Mat34 H = homography(i);
      cells.push_back(MakeCell(&H, lf.camera(i).st, w, i));
      if (accumulate) {
        // R_K is the whole image; the view's footprint in it bounds the pixels it reaches.
        const double e = 1e-3;
        const Mat3 Hinv = H.leftCols<3>().inverse();
        polygons.push_back(Hinv.allFinite()
                               ? Polygon(Hinv, Vec2(-0.5 - e, -0.5 - e),
                                         Vec2(lf.width() - 0.5 + e, lf.height() - 0.5 + e), wd, hd)
                               : Polygon(Mat3::Zero(), Vec2::Zero(), Vec2::Zero(), wd, hd));
      }
    });
  } else if (lf.grid() && !accumulate) {
    f.mode = gl::kGridWalk;
    for (int r = 0; r < lf.grid()->rows; ++r)
      for (int c = 0; c < lf.grid()->cols; ++c) {
        const int i = lf.CameraAt(r, c);
        add_general(i, i >= 0 ? lf.camera(i).st : lf.st_from_grid(c, r));
      }
  } else if (lf.grid()) {
    // Every lattice cell that can weigh on a pixel with a sample (RenderCoherent's argument: a
    // border of 2h + 1 cells around the grid); unpopulated ones add only to the normaliser.
    const int border = static_cast<int>(std::ceil(2 * h)) + 1;
    for (int r = -border; r < lf.grid()->rows + border; ++r)
      for (int c = -border; c < lf.grid()->cols + border; ++c) {
        const int i = lf.CameraAt(r, c);
        add_general(i, i >= 0 ? lf.camera(i).st : lf.st_from_grid(c, r));
      }
  } else {
    f.norm_const = ap.Integral();
    for (size_t i = 0; i < lf.size(); ++i)
      if (!excluded(static_cast<int>(i))) add_general(static_cast<int>(i), lf.camera(i).st);
  }
  return f;
}

}  // namespace

struct GlRenderer::State {
  GlViewStorage storage = GlViewStorage::kExact;
  bool u8_codes = false;
  std::string storage_note;
  // The probe found this driver's filter of float textures exact (kFloat passed, or an 8-bit
  // storage, whose filter is at least as fine): the image aperture's R32F filter uses it too.
  bool exact_float_filter = false;
  GLuint views = 0, filter = 0, vao = 0, cells = 0, corners = 0, cell_block = 0;
  // The programs, made on first use, by ProgramKey: single-pass per mode, with the cells from
  // the uniform block (up to block_cells of them) or the storage buffer; accumulation with
  // per-pixel or constant weights; each per aperture shape.
  std::map<int, GLuint> programs;
  GLuint resolve = 0;
  int block_cells = 0;
  gl::ViewSampling sampling = gl::kFiltered;
  std::array<float, 256> table{};
  int view_w = 0, view_h = 0;
  GLuint acc_fbo = 0, out_fbo = 0;
  // out_fbo's second attachment: the per-ray pass's first focal point with samples.
  Target acc{0, GL_RGBA32F}, norm{0, GL_R32F}, out{0, GL_RGBA32F}, first_focal{0, GL_R32F};
  int width = 0, height = 0;
  // The per-ray pass's inputs: the last frame's (Render reads its planes and sizes), the
  // aperture parameters made so far, and their textures.
  gl::PerRayFrame per_ray;
  gl::PerRayApertureCache aperture_cache;
  GLuint rays = 0, ap_table = 0;
  std::array<int, 3> rays_size{};  // the rays texture's width, height and layers

  State() = default;
  State(const State&) = delete;
  State& operator=(const State&) = delete;
  // Deletes what was made (names left at 0 are ignored), also when the constructor threw.
  ~State() {
    for (const auto& [key, p] : programs) glDeleteProgram(p);
    glDeleteProgram(resolve);
    const GLuint textures[] = {
        views, filter, acc.texture, norm.texture, out.texture, first_focal.texture, rays, ap_table};
    glDeleteTextures(8, textures);
    const GLuint buffers[] = {cells, corners, cell_block};
    glDeleteBuffers(3, buffers);
    const GLuint fbos[] = {acc_fbo, out_fbo};
    glDeleteFramebuffers(2, fbos);
    glDeleteVertexArrays(1, &vao);
  }

  // Sets a views program's constant uniforms.
  GLuint Init(GLuint p) const {
    glUseProgram(p);
    glUniform1i(Loc(p, "views"), gl::kViewsUnit);
    if (sampling == gl::kCodesFetched) glUniform1fv(Loc(p, "lut"), 256, table.data());
    if (sampling == gl::kFiltered)
      glUniform2f(Loc(p, "inv_view_size"), 1.0f / view_w, 1.0f / view_h);
    glUniform1i(Loc(p, "ap_filter"), gl::kFilterUnit);
    glUniform2i(Loc(p, "view_size"), view_w, view_h);
    glUseProgram(0);
    return p;
  }
  GLuint Single(gl::SinglePassMode mode, bool in_block, gl::ApertureCode shape) {
    GLuint& p = programs[((0 * 3 + mode) * 2 + in_block) * 8 + shape];
    if (!p)
      p = Init(Link(gl::FullScreenVertexShader(),
                    gl::SinglePassFragmentShader(sampling, mode, shape, in_block ? block_cells : 0),
                    "single-pass"));
    return p;
  }
  GLuint PerRay(gl::SinglePassMode mode, bool in_block, gl::ApertureCode shape, int n_focal,
                bool first_focal) {
    GLuint& p =
        programs[2000 + ((((n_focal * 2 + first_focal) * 3 + mode) * 2 + in_block) * 8 + shape)];
    if (!p) {
      p = Init(Link(gl::FullScreenVertexShader(),
                    gl::PerRayFragmentShader(sampling, mode, shape, in_block ? block_cells : 0,
                                             n_focal, first_focal),
                    "per-ray"));
      glUseProgram(p);
      glUniform1i(Loc(p, "rays"), gl::kRaysUnit);
      glUniform1i(Loc(p, "ap_table"), gl::kApTableUnit);
      glUseProgram(0);
    }
    return p;
  }
  // Uploads the per-ray frame's rays and aperture table and binds them.
  void UploadPerRay() {
    const gl::PerRayFrame& f = per_ray;
    if (!rays) glGenTextures(1, &rays);
    if (!ap_table) glGenTextures(1, &ap_table);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glActiveTexture(GL_TEXTURE0 + gl::kRaysUnit);
    glBindTexture(GL_TEXTURE_2D_ARRAY, rays);
    // The storage is kept while the frame's size and focal points stay the same.
    if (rays_size != std::array<int, 3>{f.width, f.height, f.n_focal}) {
      glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RGBA32F, f.width, f.height, f.n_focal, 0, GL_RGBA,
                   GL_FLOAT, nullptr);
      SetFilter(GL_TEXTURE_2D_ARRAY, GL_NEAREST);
      rays_size = {f.width, f.height, f.n_focal};
    }
    glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, 0, f.width, f.height, f.n_focal, GL_RGBA,
                    GL_FLOAT, f.rays.data());
    const int n = static_cast<int>(f.apertures.size());
    std::vector<float> table(static_cast<size_t>(n) * 8, 0.0f);
    for (int k = 0; k < n; ++k) {
      const gl::PerRayAperture& a = f.apertures[k];
      const float row0[4] = {a.half, a.neg_inv_two_var, a.reach, a.integral};
      std::copy_n(row0, 4, table.begin() + 4 * k);
      table[4 * (n + k)] = a.degenerate;
      table[4 * (n + k) + 1] = a.elliptical;
    }
    glActiveTexture(GL_TEXTURE0 + gl::kApTableUnit);
    glBindTexture(GL_TEXTURE_2D, ap_table);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, n, 2, 0, GL_RGBA, GL_FLOAT, table.data());
    SetFilter(GL_TEXTURE_2D, GL_NEAREST);
    CheckGl("uploading the per-ray inputs");
  }
  GLuint Accumulate(bool constant_weight, gl::ApertureCode shape) {
    GLuint& p = programs[1000 + constant_weight * 8 + shape];
    if (!p)
      p = Init(Link(gl::AccumulateVertexShader(),
                    gl::AccumulateFragmentShader(sampling, constant_weight, shape),
                    "accumulation"));
    return p;
  }

  void ResizeTargets(int w, int h) {
    if (w == width && h == height) return;
    width = w;
    height = h;
    acc.Resize(w, h);
    norm.Resize(w, h);
    out.Resize(w, h);
    first_focal.Resize(w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, acc_fbo);
    glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, acc.texture, 0);
    glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, norm.texture, 0);
    const GLenum both[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, both);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw GlError("OpenGL: the RGBA32F + R32F accumulation framebuffer is incomplete");
    glBindFramebuffer(GL_FRAMEBUFFER, out_fbo);
    glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, out.texture, 0);
    glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, first_focal.texture, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw GlError("OpenGL: the RGBA32F + R32F output framebuffer is incomplete");
    CheckGl("render targets");
  }

  // Uploads the frame's cells into the storage buffer and, for a single pass of at most
  // block_cells cells, the uniform block, which it returns whether it used.
  bool UploadCells(const std::vector<GpuCell>& frame_cells, bool accumulate) {
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, cells);
    glBufferData(GL_SHADER_STORAGE_BUFFER,
                 static_cast<GLsizeiptr>(std::max<size_t>(1, frame_cells.size()) * sizeof(GpuCell)),
                 frame_cells.empty() ? nullptr : frame_cells.data(), GL_STREAM_DRAW);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gl::kCellsBinding, cells);
    const bool in_block = !accumulate && frame_cells.size() <= static_cast<size_t>(block_cells);
    if (in_block && !frame_cells.empty()) {
      glBindBuffer(GL_UNIFORM_BUFFER, cell_block);
      glBufferSubData(GL_UNIFORM_BUFFER, 0,
                      static_cast<GLsizeiptr>(frame_cells.size() * sizeof(GpuCell)),
                      frame_cells.data());
      glBindBufferBase(GL_UNIFORM_BUFFER, gl::kCellsBinding, cell_block);
    }
    return in_block;
  }

  // The aperture's code in the shaders, with the filter image of an image aperture uploaded
  // (filters are small: on every frame that uses one) and bound to kFilterUnit.
  // per_ray: the shape as it is where it is not degenerate (the per-ray pass takes the bilinear
  // tent per ray, from its aperture table).
  gl::ApertureCode BindAperture(const Aperture& ap, bool per_ray) {
    gl::ApertureCode shape = gl::kApBilinear;
    if (!ap.degenerate() || per_ray) switch (ap.shape()) {
        case ApertureShape::kBox: shape = gl::kApBox; break;
        case ApertureShape::kTent: shape = gl::kApTent; break;
        case ApertureShape::kGaussian: shape = gl::kApGaussian; break;
        case ApertureShape::kDisc: shape = gl::kApDisc; break;
        case ApertureShape::kImage:
          shape = exact_float_filter ? gl::kApImageFiltered : gl::kApImage;
          break;
      }
    glActiveTexture(GL_TEXTURE0 + gl::kFilterUnit);
    glBindTexture(GL_TEXTURE_2D, filter);
    if (shape == gl::kApImage || shape == gl::kApImageFiltered) {
      const Image& f = *ap.filter_image();
      std::vector<float> v(static_cast<size_t>(f.width()) * f.height());
      for (int y = 0; y < f.height(); ++y)
        for (int x = 0; x < f.width(); ++x)
          v[static_cast<size_t>(y) * f.width() + x] = f.LinearAt(x, y, 0);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, f.width(), f.height(), 0, GL_RED, GL_FLOAT, v.data());
      SetFilter(GL_TEXTURE_2D, shape == gl::kApImageFiltered ? GL_LINEAR : GL_NEAREST);
    }
    return shape;
  }

  // The single pass: one full-screen triangle into out_fbo (program in use); first_focal: also
  // into its second attachment.
  void DrawSinglePass(GLuint program, const LightField& lf, const FrameCells& f, int renormalize,
                      bool first_focal) {
    glUniform1i(Loc(program, "n_cells"), static_cast<int>(f.cells.size()));
    glUniform1f(Loc(program, "norm_const"), static_cast<float>(f.norm_const));
    glUniform1i(Loc(program, "renormalize"), renormalize);
    if (f.mode == gl::kGridWalk) {
      const Vec2 o = lf.st_from_grid(0, 0);
      const Vec2 col = lf.st_from_grid(1, 0) - o, row = lf.st_from_grid(0, 1) - o;
      Eigen::Matrix2d G;
      G << col, row;
      const Eigen::Matrix2d Gi = G.inverse();
      const float st_from_grid[4] = {static_cast<float>(G(0, 0)), static_cast<float>(G(1, 0)),
                                     static_cast<float>(G(0, 1)), static_cast<float>(G(1, 1))};
      const float grid_from_st[4] = {static_cast<float>(Gi(0, 0)), static_cast<float>(Gi(1, 0)),
                                     static_cast<float>(Gi(0, 1)), static_cast<float>(Gi(1, 1))};
      glUniform2i(Loc(program, "grid_cols_rows"), lf.grid()->cols, lf.grid()->rows);
      glUniform2f(Loc(program, "grid_origin"), static_cast<float>(o.x()),
                  static_cast<float>(o.y()));
      glUniformMatrix2fv(Loc(program, "st_from_grid"), 1, GL_FALSE, st_from_grid);  // columns
      glUniformMatrix2fv(Loc(program, "grid_from_st"), 1, GL_FALSE, grid_from_st);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, out_fbo);
    const GLenum targets[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(first_focal ? 2 : 1, targets);
    glDisable(GL_BLEND);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }

  // The accumulation buffer: every cell's polygon added into acc_fbo (program in use), then the
  // resolve pass into out_fbo.
  void DrawAccumulated(GLuint program, const FrameCells& f, int renormalize, int wd, int hd) {
    const auto& polygons = f.polygons;
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, corners);
    glBufferData(
        GL_SHADER_STORAGE_BUFFER,
        static_cast<GLsizeiptr>(std::max<size_t>(1, polygons.size()) * sizeof(polygons[0])),
        polygons.empty() ? nullptr : polygons.data(), GL_STREAM_DRAW);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gl::kCornersBinding, corners);
    glUniform2f(Loc(program, "viewport"), static_cast<float>(wd), static_cast<float>(hd));
    glUniform1i(Loc(program, "accumulate_norm"), f.norm_const > 0 ? 0 : 1);
    glBindFramebuffer(GL_FRAMEBUFFER, acc_fbo);
    // The normaliser target only when the normaliser varies per pixel: blending a second float
    // target costs llvmpipe about as much as the first.
    const bool per_pixel_norm = !(f.norm_const > 0);
    const GLenum targets[2] = {GL_COLOR_ATTACHMENT0,
                               per_pixel_norm ? GLenum(GL_COLOR_ATTACHMENT1) : GLenum(GL_NONE)};
    glDrawBuffers(2, targets);
    const float zero[4] = {0, 0, 0, 0};
    glClearBufferfv(GL_COLOR, 0, zero);
    if (per_pixel_norm) glClearBufferfv(GL_COLOR, 1, zero);
    // Every camera's polygon added in a fixed order (instance order).
    glEnable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFunc(GL_ONE, GL_ONE);
    if (!polygons.empty())
      glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(polygons.size()));
    glDisable(GL_BLEND);
    // Resolve: Section 4.1's normalisation.
    glUseProgram(resolve);
    glUniform1f(Loc(resolve, "norm_const"), static_cast<float>(f.norm_const));
    glUniform1i(Loc(resolve, "renormalize"), renormalize);
    glActiveTexture(GL_TEXTURE0 + gl::kAccUnit);
    glBindTexture(GL_TEXTURE_2D, acc.texture);
    glActiveTexture(GL_TEXTURE0 + gl::kNormUnit);
    glBindTexture(GL_TEXTURE_2D, norm.texture);
    glBindFramebuffer(GL_FRAMEBUFFER, out_fbo);
    glDrawBuffers(1, targets);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
};

GlRenderer::GlRenderer(const LightField& lf, GlViewStorage storage)
    : lf_(&lf), state_(std::make_unique<State>()) {
  State& s = *state_;
  if (lf.size() == 0) ThrowInvalidArgument("GlRenderer: the light field has no views");
  const int w = lf.width(), h = lf.height(), n = static_cast<int>(lf.size());
  GLint max_size = 0, max_layers = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &max_layers);
  if (w > max_size || h > max_size || n > max_layers)
    throw GlError(fmt::format(
        "OpenGL: {} views of {}x{} exceed this GPU's texture array limits ({} layers of {}^2)", n,
        w, h, max_layers, max_size));

  // 8-bit views of one encoding can stay 8-bit on the GPU; anything else goes up as linear float.
  const ColorEncoding enc = lf.camera(0).image.encoding();
  bool u8 = true;
  for (const DataCamera& cam : lf.cameras())
    u8 = u8 && cam.image.format() == PixelFormat::kU8 && cam.image.encoding() == enc;
  const bool srgb = enc == ColorEncoding::kSRGB;
  const float* lut = u8 && srgb ? SrgbU8ToLinearTable() : LinearU8ToLinearTable();
  const GlViewStorage eight_bit = srgb ? GlViewStorage::kSrgb8 : GlViewStorage::kLinear8;
  if ((storage == GlViewStorage::kSrgb8 || storage == GlViewStorage::kLinear8) &&
      (!u8 || storage != eight_bit))
    ThrowInvalidArgument("GlRenderer: storage {} needs 8-bit {} views", ToString(storage),
                         storage == GlViewStorage::kSrgb8 ? "sRGB" : "linear");
  if (storage == GlViewStorage::kAuto) {
    // The first storage whose filter this driver gets within the tolerance: the 8-bit texture
    // (3 bytes a pixel), then exact linear float (12 bytes a pixel, within a memory budget),
    // else the shader's own filter.
    std::vector<GlViewStorage> candidates;
    if (u8) candidates.push_back(eight_bit);
    const double float_bytes = 12.0 * w * h * n;
    if (!u8 || float_bytes <= kMaxFloatViewBytes) candidates.push_back(GlViewStorage::kFloat);
    storage = GlViewStorage::kExact;
    for (GlViewStorage c : candidates) {
      const double e = FilterError(c, lut);
      s.storage_note += fmt::format("{}{}: filter off by {:.1e}",
                                    s.storage_note.empty() ? "" : "; ", ToString(c), e);
      if (e <= kMaxFilterError) {
        storage = c;
        s.exact_float_filter = true;
        break;
      }
    }
  }
  s.storage = storage;
  s.u8_codes = u8;
  const StorageFormat fmt_ = Format(storage, u8);
  const bool exact = storage == GlViewStorage::kExact;

  glGenTextures(1, &s.views);
  glBindTexture(GL_TEXTURE_2D_ARRAY, s.views);
  glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, fmt_.internal, w, h, n);
  SetFilter(GL_TEXTURE_2D_ARRAY, exact ? GL_NEAREST : GL_LINEAR);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  CheckGl("view texture array");
  std::vector<uint8_t> rgb8;
  std::vector<float> rgbf;
  const size_t npx = static_cast<size_t>(w) * h;
  for (int i = 0; i < n; ++i) {
    const Image& img = lf.camera(i).image;
    // Row y of the view is texel row y (texel centre (x + 0.5, y + 0.5) / size): no flip.
    if (fmt_.type == GL_FLOAT) {
      rgbf.resize(npx * 3);
      if (u8) {
        // 8-bit views through the decode table LinearRgbAt uses, without its per-pixel dispatch.
        const auto* src = img.data<uint8_t>();
        const int ch = img.channels();
        for (size_t p = 0; p < npx; ++p)
          for (int c = 0; c < 3; ++c) rgbf[3 * p + c] = lut[src[p * ch + (ch >= 3 ? c : 0)]];
      } else {
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            const Vec3f v = img.LinearRgbAt(x, y);
            for (int c = 0; c < 3; ++c) rgbf[(static_cast<size_t>(y) * w + x) * 3 + c] = v[c];
          }
      }
      glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, i, w, h, 1, fmt_.pixel_format, GL_FLOAT,
                      rgbf.data());
    } else if (img.channels() == 3) {
      glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, i, w, h, 1, fmt_.pixel_format, GL_UNSIGNED_BYTE,
                      img.raw());
    } else {
      // Grey replicated to RGB, extra channels dropped, as LinearRgbAt does.
      rgb8.resize(npx * 3);
      const auto* src = img.data<uint8_t>();
      const int ch = img.channels();
      for (size_t p = 0; p < npx; ++p)
        for (int c = 0; c < 3; ++c) rgb8[3 * p + c] = src[p * ch + (ch >= 3 ? c : 0)];
      glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, i, w, h, 1, fmt_.pixel_format, GL_UNSIGNED_BYTE,
                      rgb8.data());
    }
  }
  CheckGl("uploading the views");

  // The CPU's decode table, as a uniform array of the exact path's shaders.
  std::copy_n(lut, 256, s.table.begin());
  // A 1x1 placeholder filter until an image aperture is used.
  const float one = 1.0f;
  glGenTextures(1, &s.filter);
  glBindTexture(GL_TEXTURE_2D, s.filter);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, 1, 1, 0, GL_RED, GL_FLOAT, &one);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);

  s.sampling = !exact ? gl::kFiltered : (u8 ? gl::kCodesFetched : gl::kFloatFetched);
  s.view_w = w;
  s.view_h = h;
  GLint block_bytes = 0;
  glGetIntegerv(GL_MAX_UNIFORM_BLOCK_SIZE, &block_bytes);
  s.block_cells = std::clamp(block_bytes / static_cast<int>(sizeof(GpuCell)), 1, 4096);
  s.resolve = Link(gl::FullScreenVertexShader(), gl::ResolveFragmentShader(), "resolve");
  glUseProgram(s.resolve);
  glUniform1i(Loc(s.resolve, "acc_tex"), gl::kAccUnit);
  glUniform1i(Loc(s.resolve, "norm_tex"), gl::kNormUnit);
  glUseProgram(0);

  glGenVertexArrays(1, &s.vao);  // core profile: draws need a VAO, even without attributes
  glGenBuffers(1, &s.cells);
  glGenBuffers(1, &s.corners);
  // The uniform block is always backed in full (the GL leaves a shorter one undefined).
  glGenBuffers(1, &s.cell_block);
  glBindBuffer(GL_UNIFORM_BUFFER, s.cell_block);
  glBufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(s.block_cells * sizeof(GpuCell)), nullptr,
               GL_STREAM_DRAW);
  glBindBuffer(GL_UNIFORM_BUFFER, 0);
  glGenFramebuffers(1, &s.acc_fbo);
  glGenFramebuffers(1, &s.out_fbo);
  CheckGl("renderer set-up");
}

GlRenderer::~GlRenderer() = default;

GlViewStorage GlRenderer::storage() const { return state_->storage; }

GlMethod GlRenderer::MethodFor(const RenderSettings& settings, GlMethod method) {
  return PerRayFrameNeeded(settings) ? GlMethod::kSinglePass : method;
}
const std::string& GlRenderer::storage_note() const { return state_->storage_note; }

uint32_t GlRenderer::RenderToTexture(const DesiredCamera& camera, const RenderSettings& settings,
                                     GlMethod method) const {
  State& s = *state_;
  const LightField& lf = *lf_;
  CheckFrameSettings(lf, settings);
  const bool per_ray = PerRayFrameNeeded(settings);
  const bool accumulate = MethodFor(settings, method) == GlMethod::kAccumulate;
  if (per_ray) gl::PreparePerRay(lf, camera, settings, &s.aperture_cache, &s.per_ray);
  // A frame whose rays all take one aperture size (a shrinking aperture seen from C) is drawn
  // with that aperture, as a planar frame is: constant weights on C.
  const bool one_size = per_ray && s.per_ray.one_size.has_value();
  const FrameCells f =
      PrepareCells(lf, camera, settings, one_size ? *s.per_ray.one_size : settings.aperture,
                   accumulate, per_ray, per_ray && s.per_ray.varies && !one_size);
  const int wd = camera.width(), hd = camera.height();

  s.ResizeTargets(wd, hd);
  const bool in_block = s.UploadCells(f.cells, accumulate);
  if (per_ray) s.UploadPerRay();
  glActiveTexture(GL_TEXTURE0 + gl::kViewsUnit);
  glBindTexture(GL_TEXTURE_2D_ARRAY, s.views);
  const Aperture& ap = settings.aperture;
  const gl::ApertureCode code = s.BindAperture(ap, per_ray);
  const GLuint program =
      accumulate ? s.Accumulate(f.constant, code)
      : per_ray  ? s.PerRay(f.mode, in_block, code, s.per_ray.n_focal, ChoosesPerRay(settings))
                 : s.Single(f.mode, in_block, code);
  glUseProgram(program);
  // Aperture::Weight's parameters (aperture.glsl).
  const double sigma = ap.size() / 6.0;
  glUniform1f(Loc(program, "ap_half"), static_cast<float>(ap.half_width()));
  glUniform1i(Loc(program, "ap_elliptical"), ap.elliptical() ? 1 : 0);
  const float frame[4] = {
      static_cast<float>(ap.frame_u().x()), static_cast<float>(ap.frame_u().y()),
      static_cast<float>(ap.frame_v().x()), static_cast<float>(ap.frame_v().y())};
  glUniformMatrix2fv(Loc(program, "ap_frame"), 1, GL_FALSE, frame);  // columns frame_u, frame_v
  glUniform1f(Loc(program, "ap_reach"), static_cast<float>(ap.reach()));
  glUniform1f(Loc(program, "ap_support"), static_cast<float>(ap.support()));
  glUniform1f(Loc(program, "ap_neg_inv_two_var"), static_cast<float>(-1.0 / (2 * sigma * sigma)));
  SetMat3(Loc(program, "st_from_pixel"), f.S);
  const int renormalize = settings.vignetting == Vignetting::kRenormalize;

  glBindVertexArray(s.vao);
  glViewport(0, 0, wd, hd);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  if (!accumulate)
    s.DrawSinglePass(program, lf, f, renormalize, per_ray && ChoosesPerRay(settings));
  else
    s.DrawAccumulated(program, f, renormalize, wd, hd);
  glBindVertexArray(0);
  glUseProgram(0);
  CheckGl(accumulate ? "the accumulation pass" : "the single pass");
  return s.out.texture;
}

RenderOutput GlRenderer::Render(const DesiredCamera& camera, const RenderSettings& settings,
                                GlMethod method) const {
  RenderToTexture(camera, settings, method);
  const int w = camera.width(), h = camera.height();
  std::vector<float> rgba(static_cast<size_t>(w) * h * 4);
  glBindFramebuffer(GL_FRAMEBUFFER, state_->out_fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  // Waits for the frame: the read-back is part of every timed frame.
  glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
  CheckGl("reading the frame back");
  RenderOutput out;
  out.color = MakeRgbImage(w, h);
  out.weight = Image(w, h, 1);
  float* color = out.color.data<float>();
  float* weight = out.weight.data<float>();
  // GL's row 0 is image row 0 (pixel centres at gl_FragCoord - 0.5), so rows copy straight.
  const size_t npx = static_cast<size_t>(w) * h;
  for (size_t p = 0; p < npx; ++p) {
    for (int c = 0; c < 3; ++c) color[3 * p + c] = rgba[4 * p + c];
    weight[p] = rgba[4 * p + 3];
  }
  if (!ChoosesPerRay(settings)) return out;
  // RenderPerRay's outputs: the plane of the first focal point that found samples, and the
  // aperture size of each ray.
  const gl::PerRayFrame& f = state_->per_ray;
  std::vector<float> first(npx);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, first.data());
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  CheckGl("reading the frame's focal surfaces back");
  out.surface_index = Image(w, h, 1);
  out.aperture_size = Image(w, h, 1);
  float* index = out.surface_index.data<float>();
  std::copy(f.size.begin(), f.size.end(), out.aperture_size.data<float>());
  for (size_t p = 0; p < npx; ++p) {
    const int j = static_cast<int>(first[p]);
    index[p] = j >= 0 && j < f.n_focal ? (f.set ? f.plane[j * npx + p] : 0) : -1;
  }
  return out;
}

namespace {

class GlRendererAdapter final : public Renderer {
 public:
  GlRendererAdapter(GlMethod method, std::shared_ptr<GlContext> context)
      : method_(method), context_(std::move(context)) {}
  ~GlRendererAdapter() override {
    if (!renderer_) return;
    context_->MakeCurrent();
    renderer_.reset();
  }
  RendererKind kind() const override { return RendererKind::kGl; }
  RenderOutput Render(const LightField& lf, const DesiredCamera& camera,
                      const RenderSettings& settings) const override {
    context_->MakeCurrent();
    // Uploaded once per light field; a different one (or the same address with other views)
    // replaces it.
    if (!renderer_ || &renderer_->lightfield() != &lf || lf.size() != uploaded_size_ ||
        lf.camera(0).image.raw() != uploaded_pixels_) {
      renderer_.reset();
      renderer_ = std::make_unique<GlRenderer>(lf);
      uploaded_size_ = lf.size();
      uploaded_pixels_ = lf.camera(0).image.raw();
    }
    return renderer_->Render(camera, settings, method_);
  }

 private:
  GlMethod method_;
  std::shared_ptr<GlContext> context_;
  mutable std::unique_ptr<GlRenderer> renderer_;
  mutable size_t uploaded_size_ = 0;
  mutable const void* uploaded_pixels_ = nullptr;
};

}  // namespace

std::unique_ptr<Renderer> MakeGlRenderer(GlMethod method, std::shared_ptr<GlContext> context) {
  if (!context) context = GlContext::CreateHeadless();
  return std::make_unique<GlRendererAdapter>(method, std::move(context));
}

}  // namespace drlf
