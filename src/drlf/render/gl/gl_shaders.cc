#include "drlf/render/gl/gl_shaders.h"

namespace drlf::gl {
namespace {

constexpr const char* kVersion = "#version 430 core\n";

// The per-ray math shared by the single-pass and accumulation shaders.
constexpr const char* kCommon = R"glsl(
// One lattice cell or data camera. h0..h2: rows of the homography camera pixel from desired pixel
// (M(C->D) of Section 7.3, scaled so its largest entry is 1); st.xy: position on C; st.z: the
// weight when it is constant over the frame; st.w: texture layer, < 0 for a cell that only adds
// to the lattice normaliser (no camera, or an excluded one).
struct Cell { vec4 h0; vec4 h1; vec4 h2; vec4 st; };
layout(std430, binding = 0) readonly buffer Cells { Cell cells[]; };

uniform ivec2 view_size;
#if VIEWS != 2
// The exact path: texels fetched (8-bit codes decoded through the CPU's table, or linear float)
// and interpolated in float here, as Image::Bilerp does: no sample off [-0.5, W-0.5] x
// [-0.5, H-0.5]; edge pixels repeated within the outer half pixel.
#if VIEWS == 0
uniform usampler2DArray views;
uniform float lut[256];  // code -> linear: the CPU's decode table
vec3 Texel(ivec3 p) {
  uvec3 c = texelFetch(views, p, 0).rgb;
  return vec3(lut[c.r], lut[c.g], lut[c.b]);
}
#else
uniform sampler2DArray views;
vec3 Texel(ivec3 p) { return texelFetch(views, p, 0).rgb; }
#endif
bool Bilerp(int layer, vec2 uv, out vec3 rgb) {
  if (!(uv.x >= -0.5 && uv.y >= -0.5 && uv.x <= float(view_size.x) - 0.5 &&
        uv.y <= float(view_size.y) - 0.5))
    return false;
  ivec2 last = view_size - 1;
  vec2 c = clamp(uv, vec2(0.0), vec2(last));
  ivec2 i0 = min(ivec2(c), last);
  ivec2 i1 = min(i0 + 1, last);
  vec2 f = c - vec2(i0);
  vec3 a = Texel(ivec3(i0.x, i0.y, layer)), b = Texel(ivec3(i1.x, i0.y, layer));
  vec3 d = Texel(ivec3(i0.x, i1.y, layer)), e = Texel(ivec3(i1.x, i1.y, layer));
  rgb = (1.0 - f.y) * ((1.0 - f.x) * a + f.x * b) + f.y * ((1.0 - f.x) * d + f.x * e);
  return true;
}
#else
// Image::Bilerp through GL's bilinear filter: the views are linear-light textures (GL_SRGB8*
// decodes each texel before filtering; float and linear 8-bit are linear already) with
// GL_LINEAR and clamp-to-edge, which repeats the edge pixels within the outer half pixel as the
// CPU does. The border test is on the unnormalised position, as on the CPU; texel centres sit at
// (i + 0.5) / size in GL's coordinates (pixel centres at integers in drlf's).
uniform sampler2DArray views;
uniform vec2 inv_view_size;
bool Bilerp(int layer, vec2 uv, out vec3 rgb) {
  if (!(uv.x >= -0.5 && uv.y >= -0.5 && uv.x <= float(view_size.x) - 0.5 &&
        uv.y <= float(view_size.y) - 0.5))
    return false;
  rgb = textureLod(views, vec3((uv + 0.5) * inv_view_size, float(layer)), 0.0).rgb;
  return true;
}
#endif

// The sample of cell c's view for desired pixel p = (x, y, 1): M(C->D) p, projected.
bool SampleCell(Cell c, vec3 p, out vec3 rgb) {
  vec3 h = vec3(dot(c.h0.xyz, p), dot(c.h1.xyz, p), dot(c.h2.xyz, p));
  if (h.z == 0.0) return false;
  return Bilerp(int(c.st.w), h.xy / h.z, rgb);
}

// Aperture::Weight, unnormalised, at offset d from the aperture centre (camera spacings).
const int ap_shape = AP_SHAPE;  // gl::ApertureCode, compiled in (one program per shape)
uniform float ap_half, ap_support, ap_neg_inv_two_var;
uniform sampler2D ap_filter;  // kApImage: the filter's first channel, linear, R32F
float FilterWeight(vec2 d) {
  ivec2 size = textureSize(ap_filter, 0);
  vec2 uv = (d / ap_support + 0.5) * vec2(size) - 0.5;
  if (!(uv.x >= -0.5 && uv.y >= -0.5 && uv.x <= float(size.x) - 0.5 &&
        uv.y <= float(size.y) - 0.5))
    return 0.0;
  ivec2 last = size - 1;
  vec2 c = clamp(uv, vec2(0.0), vec2(last));
  ivec2 i0 = min(ivec2(c), last);
  ivec2 i1 = min(i0 + 1, last);
  vec2 f = c - vec2(i0);
  float a = texelFetch(ap_filter, i0, 0).r, b = texelFetch(ap_filter, ivec2(i1.x, i0.y), 0).r;
  float e = texelFetch(ap_filter, ivec2(i0.x, i1.y), 0).r, g = texelFetch(ap_filter, i1, 0).r;
  return (1.0 - f.y) * ((1.0 - f.x) * a + f.x * b) + f.y * ((1.0 - f.x) * e + f.x * g);
}
// The same through GL's bilinear filter (GL_LINEAR, clamp-to-edge): kApImageFiltered, used where
// this driver's float filter is exact (gl_renderer.cc's probe).
float FilterWeightFiltered(vec2 d) {
  vec2 size = vec2(textureSize(ap_filter, 0));
  vec2 uv = (d / ap_support + 0.5) * size - 0.5;
  if (!(uv.x >= -0.5 && uv.y >= -0.5 && uv.x <= size.x - 0.5 && uv.y <= size.y - 0.5)) return 0.0;
  return textureLod(ap_filter, (uv + 0.5) / size, 0.0).r;
}
float ApertureWeight(vec2 d) {
  float h = ap_half;
  // The box is half-open, [-h, h), like the CPU's.
  if (!(d.x >= -h && d.x < h && d.y >= -h && d.y < h)) return 0.0;
  switch (ap_shape) {
    case 0: return 1.0;
    case 1: return (1.0 - abs(d.x) / h) * (1.0 - abs(d.y) / h);
    case 2: return exp(dot(d, d) * ap_neg_inv_two_var);
    case 3: return dot(d, d) < h * h ? 1.0 : 0.0;
    case 4: return FilterWeight(d);
    case 5: return (1.0 - abs(d.x)) * (1.0 - abs(d.y));
    case 6: return FilterWeightFiltered(d);
  }
  return 0.0;
}

// Where desired pixel p's ray crosses C: the aperture centre (homography st from pixel).
uniform mat3 st_from_pixel;
bool ApertureCentre(vec3 p, out vec2 st0) {
  vec3 g = st_from_pixel * p;
  if (g.z == 0.0) return false;
  st0 = g.xy / g.z;
  return true;
}
)glsl";

std::string Fragment(ViewSampling views, ApertureCode shape, const std::string& body) {
  return std::string(kVersion) + "#define VIEWS " + std::to_string(static_cast<int>(views)) +
         "\n#define AP_SHAPE " + std::to_string(static_cast<int>(shape)) + "\n" + kCommon + body;
}

}  // namespace

std::string FullScreenVertexShader() {
  // One triangle over the viewport.
  return std::string(kVersion) + R"glsl(
void main() {
  vec2 v = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID >> 1) * 4 - 1));
  gl_Position = vec4(v, 0.0, 1.0);
}
)glsl";
}

std::string SinglePassFragmentShader(ViewSampling views, SinglePassMode mode, ApertureCode shape,
                                     int uniform_cells) {
  // ReconstructRay per pixel, with ForEachApertureCamera's lattice walk. The mode is compiled
  // in: llvmpipe runs every side of a branch on a uniform, so one program per mode is faster.
  return Fragment(views, shape,
                  "#define MODE " + std::to_string(static_cast<int>(mode)) +
                      "\n#define UNIFORM_CELLS " + std::to_string(uniform_cells) + "\n" +
                      R"glsl(
#if UNIFORM_CELLS > 0
// The cells as a uniform block: llvmpipe reads a uniform block at a loop index once for all the
// pixels it shades together, where it reads the storage buffer pixel by pixel.
layout(std140, binding = 0) uniform CellBlock { Cell ucells[UNIFORM_CELLS]; };
Cell GetCell(int k) { return ucells[k]; }
#else
Cell GetCell(int k) { return cells[k]; }
#endif
const int mode = MODE;  // gl::SinglePassMode
uniform int n_cells;
uniform float norm_const;  // kConstantWeights, kCameraList: the normaliser
uniform int renormalize;
// kGridWalk: cells[] holds the grid row-major (rows x cols); cells off the grid are empty lattice
// positions at st_from_grid.
uniform ivec2 grid_cols_rows;
uniform vec2 grid_origin;   // st of grid (0, 0)
uniform mat2 st_from_grid;  // columns: st per column step, per row step
uniform mat2 grid_from_st;
out vec4 result;

void main() {
  vec3 p = vec3(gl_FragCoord.xy - 0.5, 1.0);
  result = vec4(0.0);
  vec3 acc = vec3(0.0);
  float used = 0.0, norm = norm_const;
  vec2 st0 = vec2(0.0);
  if (mode != 0 && !ApertureCentre(p, st0)) return;
  vec3 rgb;
  if (mode == 2) {
    norm = 0.0;
    float h = ap_half;
    vec2 c00 = grid_from_st * (st0 + vec2(-h, -h) - grid_origin);
    vec2 c10 = grid_from_st * (st0 + vec2(h, -h) - grid_origin);
    vec2 c01 = grid_from_st * (st0 + vec2(-h, h) - grid_origin);
    vec2 c11 = grid_from_st * (st0 + vec2(h, h) - grid_origin);
    vec2 lo = min(min(c00, c10), min(c01, c11)), hi = max(max(c00, c10), max(c01, c11));
    int col0 = int(floor(lo.x)) - 1, col1 = int(ceil(hi.x)) + 1;
    int row0 = int(floor(lo.y)) - 1, row1 = int(ceil(hi.y)) + 1;
    for (int r = row0; r <= row1; ++r)
      for (int c = col0; c <= col1; ++c) {
        bool on_grid = c >= 0 && r >= 0 && c < grid_cols_rows.x && r < grid_cols_rows.y;
        int k = on_grid ? r * grid_cols_rows.x + c : -1;
        Cell cell = GetCell(max(k, 0));
        vec2 st = on_grid ? cell.st.xy : grid_origin + st_from_grid * vec2(c, r);
        float w = ApertureWeight(st - st0);
        norm += w;
        if (w > 0.0 && on_grid && cell.st.w >= 0.0 && SampleCell(cell, p, rgb)) {
          acc += w * rgb;
          used += w;
        }
      }
  } else if (mode == 0) {
    // Constant weights: no aperture function per pixel (a loop of its own, so that llvmpipe
    // does not evaluate both sides of a select).
    for (int k = 0; k < n_cells; ++k) {
      Cell cell = GetCell(k);
      float w = cell.st.z;
      if (w > 0.0 && SampleCell(cell, p, rgb)) {
        acc += w * rgb;
        used += w;
      }
    }
  } else {
    for (int k = 0; k < n_cells; ++k) {
      Cell cell = GetCell(k);
      float w = ApertureWeight(cell.st.xy - st0);
      if (w > 0.0 && SampleCell(cell, p, rgb)) {
        acc += w * rgb;
        used += w;
      }
    }
  }
  if (!(used > 0.0) || !(norm > 0.0)) return;
  result = vec4(acc / (renormalize != 0 ? used : norm), used / norm);
}
)glsl");
}

std::string AccumulateVertexShader() {
  // Cell gl_InstanceID's polygon R_K: four homogeneous desired pixels (x, y, w) as a strip,
  // mapped to clip space so GL clips and rasterises them projectively.
  return std::string(kVersion) + R"glsl(
struct Cell { vec4 h0; vec4 h1; vec4 h2; vec4 st; };
layout(std430, binding = 0) readonly buffer Cells { Cell cells[]; };
layout(std430, binding = 1) readonly buffer Corners { vec4 corners[]; };
uniform vec2 viewport;
// The cell goes to the fragments as flat varyings: no buffer reads per fragment.
flat out vec4 cell_h0, cell_h1, cell_h2, cell_st;
void main() {
  vec4 q = corners[4 * gl_InstanceID + gl_VertexID];
  Cell c = cells[gl_InstanceID];
  cell_h0 = c.h0;
  cell_h1 = c.h1;
  cell_h2 = c.h2;
  cell_st = c.st;
  gl_Position = vec4((2.0 * q.x + q.z) / viewport.x - q.z, (2.0 * q.y + q.z) / viewport.y - q.z,
                     0.0, q.z);
}
)glsl";
}

std::string AccumulateFragmentShader(ViewSampling views, bool constant_weight, ApertureCode shape) {
  // One camera's contribution: its view, modulated by its aperture weight, added (GL_ONE, GL_ONE)
  // into RGBA32F (rgb: weighted colour, a: weight) and, per-pixel apertures on a grid, the
  // lattice normaliser into R32F.
  // constant_weight is compiled in: llvmpipe shades every fragment the slow way when the
  // program holds a discard, even one on a branch that is never taken.
  return Fragment(
      views, shape,
      std::string("#define CONSTANT_WEIGHT ") + (constant_weight ? "1" : "0") + "\n" + R"glsl(
uniform int accumulate_norm;
flat in vec4 cell_h0, cell_h1, cell_h2, cell_st;
layout(location = 0) out vec4 acc_used;
layout(location = 1) out float norm_out;
void main() {
  vec3 p = vec3(gl_FragCoord.xy - 0.5, 1.0);
  Cell cell = Cell(cell_h0, cell_h1, cell_h2, cell_st);
#if CONSTANT_WEIGHT
  float w = cell.st.z;
#else
  // No discard (see above): a fragment outside the aperture adds zeros.
  vec2 st0;
  float w = ApertureCentre(p, st0) ? ApertureWeight(cell.st.xy - st0) : 0.0;
  if (!(w > 0.0)) w = 0.0;
#endif
  norm_out = accumulate_norm != 0 ? w : 0.0;
  vec3 rgb;
  acc_used = w > 0.0 && cell.st.w >= 0.0 && SampleCell(cell, p, rgb) ? vec4(w * rgb, w) : vec4(0.0);
}
)glsl");
}

std::string FilterProbeFragmentShader() {
  // Row 0 of the output samples row 0 of layer 0 at every quarter texel (clamped to the last
  // texel), row 1 samples row 1 at x / 1024 texels: what the views' filter gives there.
  return Fragment(kFiltered, kApBox, R"glsl(
out vec4 result;
void main() {
  vec2 q = gl_FragCoord.xy - 0.5;
  vec2 uv = q.y < 0.5 ? vec2(min(q.x / 4.0, float(view_size.x - 1)), 0.0)
                      : vec2(q.x / 1024.0, 1.0);
  vec3 rgb = vec3(-1.0);
  Bilerp(0, uv, rgb);
  result = vec4(rgb, 1.0);
}
)glsl");
}

std::string ResolveFragmentShader() {
  // Section 4.1's normalisation of the accumulated sums, and the weight image.
  return std::string(kVersion) + R"glsl(
uniform sampler2D acc_tex;
uniform sampler2D norm_tex;
uniform float norm_const;  // > 0: the normaliser is constant; otherwise read norm_tex
uniform int renormalize;
out vec4 result;
void main() {
  ivec2 q = ivec2(gl_FragCoord.xy);
  vec4 a = texelFetch(acc_tex, q, 0);
  float n = norm_const > 0.0 ? norm_const : texelFetch(norm_tex, q, 0).r;
  result = vec4(0.0);
  if (!(a.a > 0.0) || !(n > 0.0)) return;
  result = vec4(a.rgb / (renormalize != 0 ? a.a : n), a.a / n);
}
)glsl";
}

}  // namespace drlf::gl
