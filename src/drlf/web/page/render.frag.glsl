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
uniform float norm_const;   // mode 1: the aperture's integral
uniform int renormalize;
uniform int ap_shape;       // 0 box, 1 tent, 2 gaussian, 3 disc, 5 the degenerate bilinear tent
out vec4 result;

// Image::Bilerp's border rule, taps and blend, shared with the OpenGL renderer: web_export.cc
// splices src/drlf/render/gl/bilerp.glsl in here (GLSL has no #include).
#include "bilerp.glsl"

vec3 Texel(ivec2 tile, int layer, ivec2 q) { return texelFetch(atlases, ivec3(tile + q, layer), 0).rgb; }

// The view in its atlas tile, bilinear in linear light (Image::Bilerp).
bool Bilerp(ivec2 tile, int layer, vec2 uv, out vec3 rgb) {
  ivec2 i0, i1;
  vec2 f;
  if (!BilerpTaps(uv, view_size, i0, i1, f)) return false;
  rgb = Bilinear(Texel(tile, layer, i0), Texel(tile, layer, ivec2(i1.x, i0.y)),
                 Texel(tile, layer, ivec2(i0.x, i1.y)), Texel(tile, layer, i1), f);
  return true;
}

// A cell of the camera list or the grid: its row k of the cells texture and the row's texel 3,
// (s, t, atlas layer, 1 when a camera is there else -1), with st the lattice position where it
// holds no camera.
struct Cell {
  int k;
  vec4 meta;
};
Cell ListCell(int k) { return Cell(k, texelFetch(cells, ivec2(3, k), 0)); }
Cell GridCell(int k, vec2 lattice) {
  vec4 meta = k >= 0 ? texelFetch(cells, ivec2(3, k), 0) : vec4(0.0, 0.0, 0.0, -1.0);
  if (!(meta.w > 0.0)) meta.xy = lattice;
  return Cell(k, meta);
}
vec2 CellSt(Cell c) { return c.meta.xy; }
bool HasCamera(Cell c) { return c.meta.w > 0.0; }

bool SampleCell(Cell c, vec3 p, out vec3 rgb) {
  vec3 h0 = texelFetch(cells, ivec2(0, c.k), 0).xyz;
  vec3 h1 = texelFetch(cells, ivec2(1, c.k), 0).xyz;
  vec3 h2 = texelFetch(cells, ivec2(2, c.k), 0).xyz;
  vec4 tile = texelFetch(cells, ivec2(4, c.k), 0);
  vec3 h = vec3(dot(h0, p), dot(h1, p), dot(h2, p));
  if (h.z == 0.0) return false;
  return Bilerp(ivec2(tile.xy), int(c.meta.z), h.xy / h.z, rgb);
}

// The aperture weight, the aperture centre and the walks over the cameras, shared with the
// OpenGL renderer: web_export.cc splices src/drlf/render/gl/aperture.glsl in here (GLSL has no
// #include).
#define APERTURE_WALK
#include "aperture.glsl"

vec3 EncodeSrgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
  // Desired pixel centres at integer coordinates, y down (conventions.md).
  vec3 p = vec3(gl_FragCoord.x - 0.5, float(canvas_size.y) - gl_FragCoord.y - 0.5, 1.0);
  result = vec4(0.0, 0.0, 0.0, 1.0);
  vec2 st0;
  if (!ApertureCentre(p, st0)) return;
  vec3 acc = vec3(0.0);
  float used = 0.0, norm = norm_const;
  if (mode == 2)
    norm = WalkGrid(p, st0, acc, used);
  else
    WalkCameraList(p, st0, acc, used);
  if (!(used > 0.0) || !(norm > 0.0)) return;
  result = vec4(EncodeSrgb(acc / (renormalize != 0 ? used : norm)), 1.0);
}
