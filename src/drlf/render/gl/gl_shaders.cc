#include "drlf/render/gl/gl_shaders.h"

#include <algorithm>
#include <iterator>
#include <string_view>

#include "drlf/render/gl/gl_glsl_files.h"  // generated at build time: bilerp.glsl, aperture.glsl
#include "drlf/util/error.h"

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
// and interpolated in float here, as Image::Bilerp does (bilerp.glsl).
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
  ivec2 i0, i1;
  vec2 f;
  if (!BilerpTaps(uv, view_size, i0, i1, f)) return false;
  rgb = Bilinear(Texel(ivec3(i0, layer)), Texel(ivec3(i1.x, i0.y, layer)),
                 Texel(ivec3(i0.x, i1.y, layer)), Texel(ivec3(i1, layer)), f);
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
  if (!OnImage(uv, vec2(view_size))) return false;
  rgb = textureLod(views, vec3((uv + 0.5) * inv_view_size, float(layer)), 0.0).rgb;
  return true;
}
#endif

#ifdef PER_RAY
// The focal point on the ray through p as its parallax (gl_per_ray.h): cell c's view sees it at
// H_i p + q e_i, h0..h2 holding H_i's rows in xyz and e_i in w. Set per focal point.
float focal_q = 0.0;
bool SampleCell(Cell c, vec3 p, out vec3 rgb) {
  vec4 pq = vec4(p, focal_q);
  vec3 h = vec3(dot(c.h0, pq), dot(c.h1, pq), dot(c.h2, pq));
  if (h.z == 0.0) return false;
  return Bilerp(int(c.st.w), h.xy / h.z, rgb);
}
#else
// The sample of cell c's view for desired pixel p = (x, y, 1): M(C->D) p, projected.
bool SampleCell(Cell c, vec3 p, out vec3 rgb) {
  vec3 h = vec3(dot(c.h0.xyz, p), dot(c.h1.xyz, p), dot(c.h2.xyz, p));
  if (h.z == 0.0) return false;
  return Bilerp(int(c.st.w), h.xy / h.z, rgb);
}
#endif

// Which Aperture::Weight the shared aperture text evaluates (aperture.glsl).
const int ap_shape = AP_SHAPE;  // gl::ApertureCode, compiled in (one program per shape)
)glsl";

// A GLSL text shared with the web page, as compiled in (gl_glsl_files.h).
std::string Shared(std::string_view name) {
  const auto* f = std::find_if(std::begin(gl_glsl::kFiles), std::end(gl_glsl::kFiles),
                               [&](const auto& e) { return name == e.name; });
  DRLF_CHECK(f != std::end(gl_glsl::kFiles));
  return {reinterpret_cast<const char*>(f->data), f->size};
}

// A fragment shader: Image::Bilerp's rule (bilerp.glsl), the views' sampling (kCommon) and the
// aperture (aperture.glsl), with `defines` before them and `hooks` (what aperture.glsl's walks
// read the cells through) before the aperture, then `body`.
std::string Fragment(ViewSampling views, ApertureCode shape, const std::string& body,
                     const std::string& defines = "", const std::string& hooks = "") {
  return std::string(kVersion) + "#define VIEWS " + std::to_string(static_cast<int>(views)) +
         "\n#define AP_SHAPE " + std::to_string(static_cast<int>(shape)) +
         "\n#define APERTURE_FILTER\n" + defines + Shared("bilerp.glsl") + kCommon + hooks +
         Shared("aperture.glsl") + body;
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

namespace {

// What the single-pass shaders' walks need: the mode and where the cells come from.
std::string WalkDefines(SinglePassMode mode, int uniform_cells) {
  return "#define APERTURE_WALK\n#define MODE " + std::to_string(static_cast<int>(mode)) +
         "\n#define UNIFORM_CELLS " + std::to_string(uniform_cells) + "\n";
}

// What aperture.glsl's walks read the cells through.
constexpr const char* kWalkHooks = R"glsl(
#if UNIFORM_CELLS > 0
// The cells as a uniform block: llvmpipe reads a uniform block at a loop index once for all the
// pixels it shades together, where it reads the storage buffer pixel by pixel.
layout(std140, binding = 0) uniform CellBlock { Cell ucells[UNIFORM_CELLS]; };
Cell GetCell(int k) { return ucells[k]; }
#else
Cell GetCell(int k) { return cells[k]; }
#endif
// What aperture.glsl's walks read: a cell off the grid is an empty lattice position; the grid's
// own cells carry their st (the camera's, or the lattice position for an empty one) and a layer
// < 0 where there is nothing to sample.
Cell ListCell(int k) { return GetCell(k); }
Cell GridCell(int k, vec2 lattice) {
  Cell c = GetCell(max(k, 0));
  if (k < 0) c.st = vec4(lattice, 0.0, -1.0);
  return c;
}
vec2 CellSt(Cell c) { return c.st.xy; }
bool HasCamera(Cell c) { return c.st.w >= 0.0; }

#ifdef PER_RAY
// Each focal point's sums (focal_on: the pixel has it; focal_qs: its parallax).
vec3 focal_acc[N_FOCAL];
float focal_used[N_FOCAL], focal_qs[N_FOCAL];
bool focal_on[N_FOCAL];
#endif
// How the walks (aperture.glsl) add each cell's sample.
#define APERTURE_ADD_SAMPLE
#if defined(PER_RAY) && N_FOCAL > 1
// One walk for every focal point: each cell under the aperture is sampled once per focal point,
// with the weight found once (the walk's own acc and used stay unused).
void AddSample(Cell c, vec3 p, float w, inout vec3 acc, inout float used) {
  vec3 rgb;
  for (int j = 0; j < N_FOCAL; ++j) {
    focal_q = focal_qs[j];
    if (focal_on[j] && SampleCell(c, p, rgb)) {
      focal_acc[j] += w * rgb;
      focal_used[j] += w;
    }
  }
}
#else
// Adds cell c's sample at p with weight w to acc (w rgb) and used (w), where its view has one.
void AddSample(Cell c, vec3 p, float w, inout vec3 acc, inout float used) {
  vec3 rgb;
  if (SampleCell(c, p, rgb)) {
    acc += w * rgb;
    used += w;
  }
}
#endif
)glsl";

// The start of the single-pass shaders' bodies (after aperture.glsl).
constexpr const char* kReconstruct = R"glsl(
const int mode = MODE;  // gl::SinglePassMode
uniform float norm_const;  // kConstantWeights, kCameraList: the normaliser
uniform int renormalize;

// One reconstruction (ReconstructRay after its intersections) at desired pixel p with aperture
// centre st0: the walk of the mode into acc and used; returns the normaliser.
float Reconstruct(vec3 p, vec2 st0, inout vec3 acc, inout float used) {
  if (mode == 2) return WalkGrid(p, st0, acc, used);
  if (mode == 0) {
    // Constant weights: no aperture function per pixel (a loop of its own, so that llvmpipe
    // does not evaluate both sides of a select).
    for (int k = 0; k < n_cells; ++k) {
      Cell cell = GetCell(k);
      float w = cell.st.z;
      if (w > 0.0) AddSample(cell, p, w, acc, used);
    }
  } else {
    WalkCameraList(p, st0, acc, used);
  }
  return norm_const;
}
)glsl";

}  // namespace

std::string SinglePassFragmentShader(ViewSampling views, SinglePassMode mode, ApertureCode shape,
                                     int uniform_cells) {
  // ReconstructRay per pixel, with ForEachApertureCamera's lattice walk (aperture.glsl). The mode
  // is compiled in: llvmpipe runs every side of a branch on a uniform, so one program per mode is
  // faster.
  return Fragment(views, shape, kReconstruct + std::string(R"glsl(
out vec4 result;

void main() {
  vec3 p = vec3(gl_FragCoord.xy - 0.5, 1.0);
  result = vec4(0.0);
  vec3 acc = vec3(0.0);
  float used = 0.0;
  vec2 st0 = vec2(0.0);
  if (mode != 0 && !ApertureCentre(p, st0)) return;
  float norm = Reconstruct(p, st0, acc, used);
  if (!(used > 0.0) || !(norm > 0.0)) return;
  result = vec4(acc / (renormalize != 0 ? used : norm), used / norm);
}
)glsl"),
                  WalkDefines(mode, uniform_cells), kWalkHooks);
}

std::string PerRayFragmentShader(ViewSampling views, SinglePassMode mode, ApertureCode shape,
                                 int uniform_cells, int n_focal, bool first_focal) {
  // RenderPerRay per pixel: each ray's focal points (as parallaxes, with their blend weights) and
  // its aperture size come from the CPU (gl_per_ray.h); Section 4.1's reconstruction with each
  // focal point, normalised, then blended by the scores.
  const std::string defines = WalkDefines(mode, uniform_cells) +
                              "#define PER_RAY\n#define APERTURE_PER_RAY\n#define N_FOCAL " +
                              std::to_string(n_focal) + "\n#define FIRST_FOCAL " +
                              (first_focal ? "1" : "0") + "\n";
  return Fragment(views, shape, kReconstruct + std::string(R"glsl(
// Layer j: focal point j of the pixel's ray (q: its parallax; blend: its weight, 0 where there is
// none; in layer 0, the entry of ap_table of the ray's aperture, < 0 where the ray misses C).
uniform sampler2DArray rays;
// Entry k: texel (k, 0) = (half width, -1 / (2 sigma^2), reach, integral); (k, 1).x degenerate,
// .y elliptical.
uniform sampler2D ap_table;
layout(location = 0) out vec4 result;
#if FIRST_FOCAL
layout(location = 1) out float first_focal;  // the first focal point with samples, -1: none
#else
float first_focal;
#endif

void main() {
  ivec2 q = ivec2(gl_FragCoord.xy);
  vec3 p = vec3(gl_FragCoord.xy - 0.5, 1.0);
  result = vec4(0.0);
  first_focal = -1.0;
  vec4 r0 = texelFetch(rays, ivec3(q, 0), 0);
  if (r0.z < 0.0) return;
  ivec2 entry = ivec2(int(r0.z), 0);
  vec4 t0 = texelFetch(ap_table, entry, 0), t1 = texelFetch(ap_table, entry + ivec2(0, 1), 0);
  ap_half = t0.x;
  ap_neg_inv_two_var = t0.y;
  ap_reach = t0.z;
  ap_degenerate = t1.x > 0.5;
  ap_elliptical = t1.y > 0.5;
  vec2 st0 = vec2(0.0);
  if (mode != 0 && !ApertureCentre(p, st0)) return;
  float blend[N_FOCAL];
  bool any = false;
  for (int j = 0; j < N_FOCAL; ++j) {
    vec4 rj = j == 0 ? r0 : texelFetch(rays, ivec3(q, j), 0);
    focal_on[j] = rj.y > 0.0;
    focal_qs[j] = rj.x;
    blend[j] = rj.y;
    focal_acc[j] = vec3(0.0);
    focal_used[j] = 0.0;
    any = any || focal_on[j];
  }
  if (!any) return;
  vec3 acc = vec3(0.0);
  float used = 0.0;
  focal_q = focal_qs[0];
  float norm = Reconstruct(p, st0, acc, used);
#if N_FOCAL == 1
  focal_acc[0] = acc;
  focal_used[0] = used;
#endif
  if (mode == 1) norm = t0.w;  // off a lattice: the resized aperture's integral
  vec3 total = vec3(0.0);
  float blend_sum = 0.0, coverage = 0.0;
  for (int j = 0; j < N_FOCAL; ++j) {
    float u = focal_used[j];
    if (!focal_on[j] || !(u > 0.0) || !(norm > 0.0)) continue;
    float wj = N_FOCAL > 1 ? blend[j] : 1.0;
    total += wj * (focal_acc[j] / (renormalize != 0 ? u : norm));
    coverage += wj * (u / norm);
    blend_sum += wj;
    if (first_focal < 0.0) first_focal = float(j);
  }
  if (!(blend_sum > 0.0)) return;
  result = vec4(total / blend_sum, coverage / blend_sum);
}
)glsl"),
                  defines, kWalkHooks);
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
