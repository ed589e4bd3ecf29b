// The synthetic aperture of thesis Section 4.1 in GLSL: the weight w(x, y) of every shape
// (Aperture::Weight), the aperture centre where a desired ray crosses the camera surface C
// (CameraSurface::Intersect) and the walks over the cameras under the aperture
// (ForEachApertureCamera). One text for the OpenGL renderer (gl_shaders.cc splices it into its
// fragment shaders, GLSL 4.30 core) and the web page (web_export.cc splices it into
// page/render.frag.glsl, GLSL ES 3.00 under the page's highp defaults), so it uses only what both
// languages have.
//
// The including shader splices bilerp.glsl in first and defines before this text:
//   ap_shape         int, a gl::ApertureCode: 0 box, 1 tent, 2 gaussian, 3 disc, 4 image (four
//                    taps), 5 the degenerate bilinear tent, 6 image through GL's filter (a
//                    constant in GL, one program per shape; a uniform on the page);
//   APERTURE_FILTER  (GL only) for the image apertures: ap_support and the ap_filter sampler;
//   APERTURE_PER_RAY (GL only) the aperture's parameters are globals set per ray, not uniforms;
//   APERTURE_WALK    for WalkCameraList and WalkGrid, which read the cells through
//     struct Cell;
//     Cell ListCell(int k);              cell k < n_cells of the camera list;
//     Cell GridCell(int k, vec2 lattice);  grid cell k (row-major), k < 0 off the grid, lattice
//                                        its place on C computed here (for cells that hold none);
//     vec2 CellSt(Cell c);               where the cell sits on C;
//     bool HasCamera(Cell c);            whether it holds a camera to sample;
//     bool SampleCell(Cell c, vec3 p, out vec3 rgb);  its view at desired pixel p (x, y, 1);
//   APERTURE_ADD_SAMPLE (GL only) the walks add each sample through the including shader's
//     void AddSample(Cell c, vec3 p, float w, inout vec3 acc, inout float used).

// Aperture::Weight's parameters: half the support (1 for the degenerate aperture; the page's
// subsampled lattice passes its spacing) and the Gaussian's -1 / (2 sigma^2), sigma = delta / 6.
// An elliptical aperture (Aperture::Elliptical): an offset d is first mapped to the round
// filter's, (frame_u . d, frame_v . d) (ap_frame's columns), and the walks reach ap_reach
// (Aperture::reach). ap_elliptical false (a uniform's default): the round filter.
#ifdef APERTURE_PER_RAY
// (GL only) An aperture chosen per ray (Section 4.3): the including shader sets these for each
// ray, from the aperture resized to that ray's size; ap_degenerate: it is the bilinear tent.
float ap_half, ap_neg_inv_two_var, ap_reach;
bool ap_elliptical, ap_degenerate;
#else
uniform float ap_half, ap_neg_inv_two_var;
uniform bool ap_elliptical;
uniform float ap_reach;
#endif
uniform mat2 ap_frame;

#ifdef APERTURE_FILTER
// The image filter (Aperture::ImageWeight): its first channel, linear, as an R32F texture
// stretched over the support square, bilinear (bilerp.glsl), no weight off it.
uniform float ap_support;
uniform sampler2D ap_filter;
float FilterWeight(vec2 d) {
  ivec2 size = textureSize(ap_filter, 0);
  vec2 uv = (d / ap_support + 0.5) * vec2(size) - 0.5;
  ivec2 i0, i1;
  vec2 f;
  if (!BilerpTaps(uv, size, i0, i1, f)) return 0.0;
  return Bilinear(texelFetch(ap_filter, i0, 0).r, texelFetch(ap_filter, ivec2(i1.x, i0.y), 0).r,
                  texelFetch(ap_filter, ivec2(i0.x, i1.y), 0).r, texelFetch(ap_filter, i1, 0).r, f);
}
// The same through GL's bilinear filter (GL_LINEAR, clamp-to-edge): ap_shape 6, used where the
// driver's float filter is exact (gl_renderer.cc's probe).
float FilterWeightFiltered(vec2 d) {
  vec2 size = vec2(textureSize(ap_filter, 0));
  vec2 uv = (d / ap_support + 0.5) * size - 0.5;
  if (!OnImage(uv, size)) return 0.0;
  return textureLod(ap_filter, (uv + 0.5) / size, 0.0).r;
}
#endif

// Aperture::Weight, unnormalised, at offset d from the aperture centre (camera spacings).
float ApertureWeight(vec2 d) {
  if (ap_elliptical) d = d * ap_frame;
  float h = ap_half;
  // The box is half-open, [-h, h), like the CPU's.
  if (!(d.x >= -h && d.x < h && d.y >= -h && d.y < h)) return 0.0;
#ifdef APERTURE_PER_RAY
  if (ap_degenerate) return (1.0 - abs(d.x)) * (1.0 - abs(d.y));
#endif
  switch (ap_shape) {
    case 0: return 1.0;
    // The degenerate aperture (5) is bilinear between the nearest cameras: a tent of half-width
    // h = 1 (the CPU's (1 - |x|) (1 - |y|)), or the page's lattice spacing.
    case 1:
    case 5: return (1.0 - abs(d.x) / h) * (1.0 - abs(d.y) / h);
    case 2: return exp(dot(d, d) * ap_neg_inv_two_var);
    case 3: return dot(d, d) < h * h ? 1.0 : 0.0;
#ifdef APERTURE_FILTER
    case 4: return FilterWeight(d);
    case 6: return FilterWeightFiltered(d);
#endif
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

#ifdef APERTURE_WALK
uniform int n_cells;
// The grid walk: the cells are the grid row-major (rows x cols); cells off the grid are empty
// lattice positions at st_from_grid.
uniform ivec2 grid_cols_rows;
uniform vec2 grid_origin;   // st of grid (0, 0)
uniform mat2 st_from_grid;  // columns: st per column step, per row step
uniform mat2 grid_from_st;

// Every cell of the list, weighted by the aperture centred at st0, added to acc (w rgb) and used
// (w); the normaliser is the caller's (the kernel's integral).
void WalkCameraList(vec3 p, vec2 st0, inout vec3 acc, inout float used) {
  vec3 rgb;
  for (int k = 0; k < n_cells; ++k) {
    Cell cell = ListCell(k);
    float w = ApertureWeight(CellSt(cell) - st0);
#ifdef APERTURE_ADD_SAMPLE
    if (w > 0.0) AddSample(cell, p, w, acc, used);
#else
    if (w > 0.0 && SampleCell(cell, p, rgb)) {
      acc += w * rgb;
      used += w;
    }
#endif
  }
}

// ForEachApertureCamera: the grid cells in the bounding box of the support square centred at st0
// (+1 cell of slack), populated or not, in a fixed order. Adds the sampled ones to acc and used
// and returns the lattice normaliser, the weights of every cell.
float WalkGrid(vec3 p, vec2 st0, inout vec3 acc, inout float used) {
  float norm = 0.0;
  float h = ap_elliptical ? ap_reach : ap_half;
  vec2 c00 = grid_from_st * (st0 + vec2(-h, -h) - grid_origin);
  vec2 c10 = grid_from_st * (st0 + vec2(h, -h) - grid_origin);
  vec2 c01 = grid_from_st * (st0 + vec2(-h, h) - grid_origin);
  vec2 c11 = grid_from_st * (st0 + vec2(h, h) - grid_origin);
  vec2 lo = min(min(c00, c10), min(c01, c11)), hi = max(max(c00, c10), max(c01, c11));
  int col0 = int(floor(lo.x)) - 1, col1 = int(ceil(hi.x)) + 1;
  int row0 = int(floor(lo.y)) - 1, row1 = int(ceil(hi.y)) + 1;
  vec3 rgb;
  for (int r = row0; r <= row1; ++r)
    for (int c = col0; c <= col1; ++c) {
      bool on_grid = c >= 0 && r >= 0 && c < grid_cols_rows.x && r < grid_cols_rows.y;
      Cell cell = GridCell(on_grid ? r * grid_cols_rows.x + c : -1,
                           grid_origin + st_from_grid * vec2(c, r));
      float w = ApertureWeight(CellSt(cell) - st0);
      norm += w;
#ifdef APERTURE_ADD_SAMPLE
      if (w > 0.0 && HasCamera(cell)) AddSample(cell, p, w, acc, used);
#else
      if (w > 0.0 && HasCamera(cell) && SampleCell(cell, p, rgb)) {
        acc += w * rgb;
        used += w;
      }
#endif
    }
  return norm;
}
#endif
