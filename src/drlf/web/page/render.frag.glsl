#version 300 es
// drlf's per-ray reconstruction (ReconstructRay, src/drlf/render/render.h; Section 4.1) in WebGL2,
// mirroring the OpenGL renderer's single pass (src/drlf/render/gl/gl_shaders.cc): for desired
// pixel p, the aperture centre st0 where its ray crosses the camera surface C, then for every data
// camera under the aperture the sample at H_i p, H_i the homography camera pixel from desired
// pixel through the focal plane (math/homography.h, PlaneInducedHomography), weighted by the
// aperture, summed in linear light and divided by the weights used (renormalize) or by the
// lattice sum (raw). Output sRGB-encoded.
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp sampler2DArray;

// The views, packed into atlases: SRGB8 layers, so texelFetch returns linear light.
uniform sampler2DArray atlases;
// One row per cell (grid cell, or camera of a camera list), five RGBA32F texels: the rows of H_i
// (scaled so the largest entry is 1), (s, t, atlas layer, 1 when a camera is there else -1),
// (tile x, tile y, 0, 0).
uniform sampler2D cells;
uniform ivec2 view_size;    // a view's size in the atlases
uniform ivec2 canvas_size;  // the desired camera's image size
uniform int mode;           // 1: camera list; 2: grid walk (ForEachApertureCamera)
uniform int n_cells;
uniform float norm_const;   // mode 1: the aperture's integral
uniform int renormalize;
uniform ivec2 grid_cols_rows;
uniform vec2 grid_origin;   // st of grid (0, 0)
uniform mat2 st_from_grid;  // columns: st per column step, per row step
uniform mat2 grid_from_st;
uniform mat3 st_from_pixel;  // where the desired pixel's ray meets C (homogeneous st)
uniform int ap_shape;        // 0 box, 1 tent, 2 gaussian, 3 disc, 5 the degenerate bilinear tent
uniform float ap_half, ap_neg_inv_two_var;
out vec4 result;

vec3 Texel(ivec2 tile, int layer, ivec2 q) { return texelFetch(atlases, ivec3(tile + q, layer), 0).rgb; }

// Image::Bilerp: no sample off [-0.5, W-0.5] x [-0.5, H-0.5]; the edge repeated in the outer half
// pixel.
bool Bilerp(ivec2 tile, int layer, vec2 uv, out vec3 rgb) {
  if (!(uv.x >= -0.5 && uv.y >= -0.5 && uv.x <= float(view_size.x) - 0.5 &&
        uv.y <= float(view_size.y) - 0.5))
    return false;
  ivec2 last = view_size - 1;
  vec2 c = clamp(uv, vec2(0.0), vec2(last));
  ivec2 i0 = min(ivec2(c), last);
  ivec2 i1 = min(i0 + 1, last);
  vec2 f = c - vec2(i0);
  vec3 a = Texel(tile, layer, i0), b = Texel(tile, layer, ivec2(i1.x, i0.y));
  vec3 d = Texel(tile, layer, ivec2(i0.x, i1.y)), e = Texel(tile, layer, i1);
  rgb = (1.0 - f.y) * ((1.0 - f.x) * a + f.x * b) + f.y * ((1.0 - f.x) * d + f.x * e);
  return true;
}

bool SampleCell(int k, vec3 p, out vec3 rgb) {
  vec3 h0 = texelFetch(cells, ivec2(0, k), 0).xyz;
  vec3 h1 = texelFetch(cells, ivec2(1, k), 0).xyz;
  vec3 h2 = texelFetch(cells, ivec2(2, k), 0).xyz;
  vec4 meta = texelFetch(cells, ivec2(3, k), 0);
  vec4 tile = texelFetch(cells, ivec2(4, k), 0);
  vec3 h = vec3(dot(h0, p), dot(h1, p), dot(h2, p));
  if (h.z == 0.0) return false;
  return Bilerp(ivec2(tile.xy), int(meta.z), h.xy / h.z, rgb);
}

// Aperture::Weight, unnormalised, at offset d from the aperture centre (camera spacings).
float ApertureWeight(vec2 d) {
  float h = ap_half;
  // The box is half-open, [-h, h), like the CPU's.
  if (!(d.x >= -h && d.x < h && d.y >= -h && d.y < h)) return 0.0;
  if (ap_shape == 0) return 1.0;
  if (ap_shape == 1) return (1.0 - abs(d.x) / h) * (1.0 - abs(d.y) / h);
  if (ap_shape == 2) return exp(dot(d, d) * ap_neg_inv_two_var);
  if (ap_shape == 3) return dot(d, d) < h * h ? 1.0 : 0.0;
  // The degenerate aperture: bilinear between the nearest cameras of the exported lattice (h is
  // its spacing: 1, or the stride of a subsampled grid).
  return (1.0 - abs(d.x) / h) * (1.0 - abs(d.y) / h);
}

vec3 EncodeSrgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
  // Desired pixel centres at integer coordinates, y down (conventions.md).
  vec3 p = vec3(gl_FragCoord.x - 0.5, float(canvas_size.y) - gl_FragCoord.y - 0.5, 1.0);
  result = vec4(0.0, 0.0, 0.0, 1.0);
  vec3 g = st_from_pixel * p;
  if (g.z == 0.0) return;
  vec2 st0 = g.xy / g.z;
  vec3 acc = vec3(0.0), rgb;
  float used = 0.0, norm = norm_const;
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
        vec4 meta = on_grid ? texelFetch(cells, ivec2(3, k), 0) : vec4(0.0, 0.0, 0.0, -1.0);
        vec2 st = meta.w > 0.0 ? meta.xy : grid_origin + st_from_grid * vec2(c, r);
        float w = ApertureWeight(st - st0);
        norm += w;
        if (w > 0.0 && meta.w > 0.0 && SampleCell(k, p, rgb)) {
          acc += w * rgb;
          used += w;
        }
      }
  } else {
    for (int k = 0; k < n_cells; ++k) {
      vec4 meta = texelFetch(cells, ivec2(3, k), 0);
      float w = ApertureWeight(meta.xy - st0);
      if (w > 0.0 && SampleCell(k, p, rgb)) {
        acc += w * rgb;
        used += w;
      }
    }
  }
  if (!(used > 0.0) || !(norm > 0.0)) return;
  result = vec4(EncodeSrgb(acc / (renormalize != 0 ? used : norm)), 1.0);
}
