// Image::Bilerp's rule in GLSL, for images with pixel centres at integer coordinates: no sample
// off [-0.5, W-0.5] x [-0.5, H-0.5] (tested on the unnormalised position), the edge pixels
// repeated within the outer half pixel. One text for the OpenGL renderer (gl_shaders.cc splices
// it in before its views' sampling; aperture.glsl's image filter uses it too) and the web page
// (web_export.cc splices it into page/render.frag.glsl before the atlases' sampling), GLSL 4.30
// core and GLSL ES 3.00 alike.

// Whether uv lies on an image of size pixels.
bool OnImage(vec2 uv, vec2 size) {
  return uv.x >= -0.5 && uv.y >= -0.5 && uv.x <= size.x - 0.5 && uv.y <= size.y - 0.5;
}

// The texels around uv on an image of size pixels, i0 (lower) and i1 (upper, the same as i0 at
// the last row or column), and uv's fraction f between them; false off the image.
bool BilerpTaps(vec2 uv, ivec2 size, out ivec2 i0, out ivec2 i1, out vec2 f) {
  if (!OnImage(uv, vec2(size))) return false;
  ivec2 last = size - 1;
  vec2 c = clamp(uv, vec2(0.0), vec2(last));
  i0 = min(ivec2(c), last);
  i1 = min(i0 + 1, last);
  f = c - vec2(i0);
  return true;
}

// The bilinear blend of the taps at (i0.x, i0.y), (i1.x, i0.y), (i0.x, i1.y) and (i1.x, i1.y).
vec3 Bilinear(vec3 a, vec3 b, vec3 d, vec3 e, vec2 f) {
  return (1.0 - f.y) * ((1.0 - f.x) * a + f.x * b) + f.y * ((1.0 - f.x) * d + f.x * e);
}
float Bilinear(float a, float b, float d, float e, vec2 f) {
  return (1.0 - f.y) * ((1.0 - f.x) * a + f.x * b) + f.y * ((1.0 - f.x) * d + f.x * e);
}
