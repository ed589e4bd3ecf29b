#version 300 es
// One triangle over the viewport (as gl_shaders.cc's FullScreenVertexShader).
void main() {
  vec2 v = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID >> 1) * 4 - 1));
  gl_Position = vec4(v, 0.0, 1.0);
}
