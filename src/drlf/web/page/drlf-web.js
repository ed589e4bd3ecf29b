// drlf export-web: a WebGL2 page that refocuses a dynamically reparameterized light field
// (Isaksen, McMillan and Gortler 2000) with the same ray model as drlf's CPU reference
// (src/drlf/render/render.h, ReconstructRay) and its OpenGL renderer (src/drlf/render/gl).
// Everything it needs comes from scripts beside it (drlf-data.js, drlf-shaders.js, atlas-N.js),
// so it works opened from disk and from any static server, without network access.
//
// The view state is exposed as window.drlf (view(), setView(json), frames); a view file can be
// given in the URL: index.html#view=<url-encoded view.json>. #bench=N renders N frames and
// reports the frame time.
'use strict';
(function () {
  const $ = (id) => document.getElementById(id);
  const body = document.body;

  function showMessage(state, text) {
    body.dataset.state = state;
    const m = $('message');
    m.textContent = text;
    m.hidden = false;
    $('status').textContent = text;
  }

  const D = window.DRLF_DATA;
  const SHADERS = window.DRLF_SHADERS;
  if (!D || !SHADERS) {
    showMessage('error', 'drlf-data.js or drlf-shaders.js is missing beside index.html: this ' +
      'folder is not a complete drlf export.');
    return;
  }

  // ---- Small linear algebra on row-major arrays (double precision, as the CPU reference).
  const dot3 = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const add3 = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const sub3 = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const scale3 = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const norm3 = (a) => Math.sqrt(dot3(a, a));
  const unit3 = (a) => scale3(a, 1 / norm3(a));
  const cross3 = (a, b) =>
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  function matMul(A, B) {  // (n x k) (k x m)
    const n = A.length, k = B.length, m = B[0].length;
    const C = [];
    for (let i = 0; i < n; ++i) {
      const row = new Array(m).fill(0);
      for (let j = 0; j < m; ++j) for (let l = 0; l < k; ++l) row[j] += A[i][l] * B[l][j];
      C.push(row);
    }
    return C;
  }
  const matVec = (A, v) => A.map((row) => row.reduce((s, a, j) => s + a * v[j], 0));
  function inv3(m) {
    const [a, b, c] = m[0], [d, e, f] = m[1], [g, h, i] = m[2];
    const A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
    const det = a * A + b * B + c * C;
    const s = 1 / det;
    return [[A * s, -(b * i - c * h) * s, (b * f - c * e) * s],
      [B * s, (a * i - c * g) * s, -(a * f - c * d) * s],
      [C * s, -(a * h - b * g) * s, (a * e - b * d) * s]];
  }
  const maxAbs = (M) => Math.max(...M.flat().map(Math.abs));

  // ---- The light field.
  const S = D.surface;
  const origin = S.origin, sAxis = S.s_axis, tAxis = S.t_axis, normal = S.normal;
  const spacing = norm3(sAxis);
  const stFromWorld = (p) => [dot3(S.st_from_world[0], p) + S.st_from_world[0][3],
    dot3(S.st_from_world[1], p) + S.st_from_world[1][3]];
  const worldFromSt = (st) => add3(origin, add3(scale3(sAxis, st[0]), scale3(tAxis, st[1])));
  const surfacePlane = [normal[0], normal[1], normal[2], -dot3(normal, origin)];
  const model = D.disparity_model;
  const parallelPlane = (q) =>  // CameraSurface::ParallelPlaneAtInverseDistance
    [q * normal[0], q * normal[1], q * normal[2], -q * dot3(normal, origin) - 1];
  const fromPointNormal = (p, n) => [n[0], n[1], n[2], -dot3(n, p)];
  const stExtent = (() => {
    let lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    for (const c of D.cameras) {
      lo = [Math.min(lo[0], c.st[0]), Math.min(lo[1], c.st[1])];
      hi = [Math.max(hi[0], c.st[0]), Math.max(hi[1], c.st[1])];
    }
    return {lo, hi, span: Math.max(hi[0] - lo[0], hi[1] - lo[1], 1)};
  })();

  // ---- The desired camera: P = [M | -M c].
  function cameraFromP(P, width, height) {
    const M = P.map((r) => r.slice(0, 3));
    const Mi = inv3(M);
    const c = scale3(matVec(Mi, P.map((r) => r[3])), -1);
    return {P, M, c, width, height};
  }
  function cameraAt(cam, c) {
    const p4 = scale3(matVec(cam.M, c), -1);
    const P = cam.M.map((r, i) => [r[0], r[1], r[2], p4[i]]);
    return {P, M: cam.M, c, width: cam.width, height: cam.height};
  }
  // Projection::world_from_pixel: the 4x3 back-projection onto the plane pi.
  function worldFromPixel(cam, pi) {
    const m3 = norm3(cam.M[2]);
    const Dm = inv3(cam.M).map((r) => r.map((v) => v * m3));  // world_direction_from_pixel
    const ch = [cam.c[0], cam.c[1], cam.c[2], 1];
    const piD = [0, 1, 2].map((j) => pi[0] * Dm[0][j] + pi[1] * Dm[1][j] + pi[2] * Dm[2][j]);
    const piC = pi[0] * ch[0] + pi[1] * ch[1] + pi[2] * ch[2] + pi[3];
    const X = [];
    for (let r = 0; r < 4; ++r) X.push([0, 1, 2].map((j) => ch[r] * piD[j] - (r < 3 ? piC * Dm[r][j] : 0)));
    return X;
  }
  const forwardOf = (cam) => unit3(cam.M[2]);

  // ---- State.
  const state = {
    camera: null,
    plane: null,        // homogeneous focal plane
    focusSpec: null,    // the view file's focus as given, until the user changes it
    aperture: null,     // {shape, size, aspect, angle_deg, vignetting}, set from the opening view
  };

  // ---- The schema's ranges (data.ranges, from view/schema.h, keyed by the field's path in
  // view.json): for every field the page reads from a view file or sets with an input, the range
  // the library checks (bounds open or closed, inf, 0) with its words for a value outside it, and
  // the widget range of a slider where the schema gives one.
  const R = D.ranges;
  function inRange(path, v) {
    const r = R[path];
    if (typeof v !== 'number' || isNaN(v)) return false;
    if (v === Infinity) return r.infinity;
    if (r.nonzero && v === 0) return false;
    return (r.lo_open ? v > r.lo : v >= r.lo) && (r.hi_open ? v < r.hi : v <= r.hi);
  }
  // ParameterSpec::Check: the library's refusal, naming the field.
  function checkField(path, v) {
    if (!inRange(path, v)) viewError(`${path}: ${R[path].expected}, got ${v}`);
    return v;
  }
  // An enum field's name as the library's table reads it (any case, aliases: data.names), and a
  // field's default where a view file leaves it out (data.defaults, the schema's).
  function nameOf(path, v) {
    const t = D.names[path];
    const n = typeof v === 'string' ? t.names[v.toLowerCase()] : undefined;
    if (!n) viewError(`${path}: expected ${t.choices}, got '${v}'`);
    return n;
  }
  const given = (v, path) => (v === undefined ? D.defaults[path] : v);

  // The focus as the controls see it: q = 1/z of the plane where the desired camera's principal
  // axis meets it, and its tilt about C's s and t axes.
  const sHat = unit3(sAxis), tHat = unit3(tAxis);
  function focusControls() {
    const pi = state.plane, cam = state.camera;
    const n3 = [pi[0], pi[1], pi[2]];
    if (norm3(n3) === 0) return {q: 0, a: 0, b: 0};
    let nn = unit3(n3);
    if (dot3(nn, normal) < 0) nn = scale3(nn, -1);
    const f = forwardOf(cam);
    const denom = dot3(n3, f);
    const lambda = denom !== 0 ? -(dot3(n3, cam.c) + pi[3]) / denom : Infinity;
    const pivot = add3(cam.c, scale3(f, lambda));
    const z = dot3(normal, sub3(pivot, origin));
    const a = Math.atan2(dot3(sHat, nn), dot3(normal, nn)) * 180 / Math.PI;
    const b = Math.atan2(dot3(tHat, nn), dot3(normal, nn)) * 180 / Math.PI;
    return {q: isFinite(z) && z !== 0 ? 1 / z : 0, a, b};
  }
  function setFocusControls(q, a, b) {
    state.focusSpec = null;
    if (q === 0) { state.plane = [0, 0, 0, 1]; return; }
    if (a === 0 && b === 0) { state.plane = parallelPlane(q); return; }
    const cam = state.camera, f = forwardOf(cam);
    const lambda = (1 / q - dot3(normal, sub3(cam.c, origin))) / dot3(normal, f);
    const pivot = add3(cam.c, scale3(f, lambda));
    const rad = Math.PI / 180;
    const nn = unit3(add3(normal, add3(scale3(sHat, Math.tan(a * rad)), scale3(tHat, Math.tan(b * rad)))));
    state.plane = fromPointNormal(pivot, nn);
  }

  // ---- View files (docs/view.md): read the subset the page draws, write what it shows.
  function viewError(msg) { throw new Error('view: ' + msg); }
  function setView(v) {
    if (typeof v === 'string') v = JSON.parse(v);
    if (!v || v.drlf_view !== 1) viewError('expected "drlf_view": 1');
    const cam = v.camera || {};
    let P = null, w = cam.width, h = cam.height;
    if (cam.P) P = cam.P;
    else if (cam.K && cam.R && cam.t) P = matMul(cam.K, cam.R.map((r, i) => [...r, cam.t[i]]));
    const edits = ['of', 'size', 'fov_deg', 'focal_px', 'principal_point', 'position_stz',
      'rotate_deg', 'look_at'].filter((k) => k in cam);
    if (edits.length) viewError('this page reads a camera as its P (or K, R, t), width and height; ' +
      'it has ' + edits.join(', ') + ' (save the view with drlf render --save-view first)');
    if (!P) { P = D.default_camera.P; w = D.default_camera.width; h = D.default_camera.height; }
    if (!(w > 0 && h > 0)) viewError('camera: expected width and height');
    const camera = cameraFromP(P, w, h);
    const f = v.focus || {type: 'default'};
    let plane;
    switch (f.type) {
      case 'default': plane = D.default_focus_plane; break;
      case 'depth': {
        const z = checkField('focus.depth', f.depth === 'inf' ? Infinity : f.depth);
        plane = z === Infinity ? [0, 0, 0, 1] : parallelPlane(1 / z);
        break;
      }
      case 'disparity':
        plane = parallelPlane((checkField('focus.disparity', f.disparity) - model.beta) / model.alpha);
        break;
      case 'plane': plane = fromPointNormal(f.point, unit3(f.normal)); break;
      case 'points': {
        const [p0, p1, p2] = f.points;
        plane = fromPointNormal(p0, unit3(cross3(sub3(p1, p0), sub3(p2, p0))));
        break;
      }
      default: viewError('focus: the page draws one focal plane, not "' + f.type + '"');
    }
    const ap = v.aperture || {};
    if (ap.image !== undefined) viewError('aperture.image: the page draws the named shapes, not a filter image');
    const shape = nameOf('aperture.shape', given(ap.shape, 'aperture.shape'));
    const size = checkField('aperture.size', given(ap.size, 'aperture.size'));
    // An elliptical, turned aperture (Aperture::Elliptical): height / width, and the angle of its
    // width from the camera surface's s axis towards t.
    const aspect = checkField('aperture.aspect', given(ap.aspect, 'aperture.aspect'));
    const angle = checkField('aperture.angle_deg', given(ap.angle_deg, 'aperture.angle_deg'));
    const vignetting = nameOf('aperture.vignetting', given(ap.vignetting, 'aperture.vignetting'));
    if (v.exclude && v.exclude.length) viewError('exclude: the page draws every exported view');
    state.camera = camera;
    state.plane = plane;
    state.focusSpec = f.type === 'default' ? null : f;
    state.aperture = {shape, size, aspect, angle_deg: angle, vignetting};
    syncControls();
    requestDraw();
  }
  function viewJson() {
    const cam = state.camera;
    let focus = state.focusSpec;
    if (!focus) {
      const pi = state.plane, n3 = [pi[0], pi[1], pi[2]];
      if (norm3(n3) === 0) focus = {type: 'depth', depth: 'inf'};
      else if (norm3(cross3(unit3(n3), normal)) < 1e-12) {
        focus = {type: 'depth', depth: -(dot3(n3, origin) + pi[3]) / dot3(n3, normal)};
      } else {
        const f = forwardOf(cam);
        const lambda = -(dot3(n3, cam.c) + pi[3]) / dot3(n3, f);
        let nn = unit3(n3);
        if (dot3(nn, normal) < 0) nn = scale3(nn, -1);
        focus = {type: 'plane', point: add3(cam.c, scale3(f, lambda)), normal: nn};
      }
    }
    const a = state.aperture;
    const aperture = {shape: a.shape, size: a.size};
    // Each of the ellipse's fields only when not at its default, as view files write them
    // (view_file.cc: rows that files leave out at their default).
    if (a.aspect !== D.defaults['aperture.aspect']) aperture.aspect = a.aspect;
    if (a.angle_deg !== D.defaults['aperture.angle_deg']) aperture.angle_deg = a.angle_deg;
    Object.assign(aperture, {vignetting: a.vignetting, shrink_at_edge: false});
    return {
      drlf_view: 1,
      camera: {P: cam.P, width: cam.width, height: cam.height},
      focus,
      aperture,
      renderer: 'coherent',
    };
  }

  // ---- WebGL2.
  const canvas = $('view');
  const gl = canvas.getContext('webgl2', {antialias: false, preserveDrawingBuffer: true,
    premultipliedAlpha: false, alpha: false});
  if (!gl) {
    showMessage('no-webgl2', 'This light field needs WebGL2, which this browser does not offer ' +
      '(or has turned off). Try a current Firefox, Chrome, Edge or Safari with hardware ' +
      'acceleration enabled.');
    return;
  }
  function compile(type, src) {
    const s = gl.createShader(type);
    gl.shaderSource(s, src);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error('GLSL: ' + gl.getShaderInfoLog(s));
    return s;
  }
  const program = gl.createProgram();
  let U = {};
  try {
    gl.attachShader(program, compile(gl.VERTEX_SHADER, SHADERS['render.vert.glsl']));
    gl.attachShader(program, compile(gl.FRAGMENT_SHADER, SHADERS['render.frag.glsl']));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error('GLSL: ' + gl.getProgramInfoLog(program));
  } catch (e) {
    showMessage('error', String(e));
    return;
  }
  for (const name of ['atlases', 'cells', 'view_size', 'canvas_size', 'mode', 'n_cells',
    'norm_const', 'renormalize', 'grid_cols_rows', 'grid_origin', 'st_from_grid',
    'grid_from_st', 'st_from_pixel', 'ap_shape', 'ap_half', 'ap_neg_inv_two_var', 'ap_elliptical',
    'ap_frame', 'ap_reach'])
    U[name] = gl.getUniformLocation(program, name);
  const vao = gl.createVertexArray();
  const maxLayers = gl.getParameter(gl.MAX_ARRAY_TEXTURE_LAYERS);
  const maxSize = gl.getParameter(gl.MAX_TEXTURE_SIZE);
  if (D.atlas.width > maxSize || D.atlas.height > maxSize || D.atlas.count > maxLayers) {
    showMessage('error', `The atlases (${D.atlas.count} of ${D.atlas.width}x${D.atlas.height}) ` +
      `exceed this GPU's limits (${maxLayers} layers of ${maxSize}); export with a smaller limit.`);
    return;
  }

  // Cells: the grid lattice row-major, or the camera list.
  const G = D.grid;
  const nCells = G ? G.rows * G.cols : D.cameras.length;
  const cellCamera = (k) => (G ? G.cameras[k] : k);
  const cellData = new Float32Array(nCells * 5 * 4);
  const cellTex = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, cellTex);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  for (let k = 0; k < nCells; ++k) {
    const i = cellCamera(k), o = k * 20;
    if (i < 0) { cellData[o + 15] = -1; continue; }
    const c = D.cameras[i];
    cellData.set([c.st[0], c.st[1], c.atlas, 1, c.tile[0], c.tile[1], 0, 0], o + 12);
  }

  const atlasTex = gl.createTexture();
  let atlasesReady = false;

  // Aperture::Integral for camera lists (midpoint rule on 512^2, as aperture.cc), and the ellipse
  // (Aperture::Elliptical: frame_u, frame_v and reach, as gl_renderer.cc passes them).
  function apertureParams() {
    const {shape, size, aspect, angle_deg} = state.aperture;
    // Aperture::MinSize, in spacings of the exported lattice: an aperture too small to hold one
    // of its cameras for every ray becomes bilinear between the nearest (the classic light
    // field); on a full grid exactly the CPU's rule, on a subsampled one its analogue.
    const stride = D.grid_stride || 1;
    const minSize = (shape === 'disc' ? Math.SQRT2 : 1) * stride;
    const degenerate = size < minSize;
    const support = degenerate ? 2 * stride : size, h = support / 2;
    const code = degenerate ? 5 : {box: 0, tent: 1, gaussian: 2, disc: 3}[shape];
    const sigma = size / 6;
    const weight = (x, y) => {
      if (!(x >= -h && x < h && y >= -h && y < h)) return 0;
      switch (code) {
        case 0: return 1;
        case 1: return (1 - Math.abs(x) / h) * (1 - Math.abs(y) / h);
        case 2: return Math.exp(-(x * x + y * y) / (2 * sigma * sigma));
        case 3: return x * x + y * y < h * h ? 1 : 0;
        default: return (1 - Math.abs(x) / h) * (1 - Math.abs(y) / h);
      }
    };
    let integral = 0;
    if (!G) {
      if (code === 0) integral = support * support;
      else if (code === 1 || code === 5) integral = h * h;
      else {
        const n = 512, step = 2 * h / n;
        for (let j = 0; j < n; ++j)
          for (let i = 0; i < n; ++i) integral += weight(-h + (i + 0.5) * step, -h + (j + 0.5) * step);
        integral *= step * step;
      }
      // The round filter's integral times the aspect (Aperture::Elliptical, which scales it for a
      // degenerate aperture too).
      integral *= aspect;
    }
    // A degenerate aperture stays bilinear (Aperture::elliptical()).
    const elliptical = (aspect !== 1 || angle_deg !== 0) && !degenerate;
    const rad = angle_deg * Math.PI / 180;
    const cos = elliptical ? Math.cos(rad) : 1, sin = elliptical ? Math.sin(rad) : 0;
    // The rows of the map from an offset to the round filter's: u = frame_u . d,
    // v / aspect = frame_v . d (Aperture::frame_u, frame_v).
    const frame = [cos, sin, -sin / aspect, cos / aspect];
    // Aperture::reach: the half side of the square that holds the turned support (the disc's
    // ellipse stays inside the round disc).
    const c = Math.abs(cos), s = Math.abs(sin);
    const reach = !elliptical || code === 3 ? h : Math.max(h * c + aspect * h * s, h * s + aspect * h * c);
    return {code, h, negInvTwoVar: -1 / (2 * sigma * sigma), integral, elliptical, frame, reach};
  }

  let frames = 0, pending = false;
  const frameLog = [];
  function requestDraw() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(draw);
  }
  function draw(now) {
    pending = false;
    if (!atlasesReady || !state.camera) return;
    const t0 = performance.now();
    const cam = state.camera;
    if (canvas.width !== cam.width || canvas.height !== cam.height) {
      canvas.width = cam.width;
      canvas.height = cam.height;
      fitCanvas();
    }
    // Per camera, the homography camera pixel from desired pixel through the focal plane.
    const X = worldFromPixel(cam, state.plane);
    for (let k = 0; k < nCells; ++k) {
      const i = cellCamera(k);
      if (i < 0) continue;
      const H = matMul(D.cameras[i].P, X);
      const s = maxAbs(H) || 1;
      const o = k * 20;
      for (let r = 0; r < 3; ++r) cellData.set([H[r][0] / s, H[r][1] / s, H[r][2] / s, 0], o + 4 * r);
    }
    gl.useProgram(program);
    gl.activeTexture(gl.TEXTURE1);
    gl.bindTexture(gl.TEXTURE_2D, cellTex);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, 5, nCells, 0, gl.RGBA, gl.FLOAT, cellData);
    gl.uniform1i(U.cells, 1);
    gl.activeTexture(gl.TEXTURE0);
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, atlasTex);
    gl.uniform1i(U.atlases, 0);
    gl.uniform2i(U.view_size, D.view_size[0], D.view_size[1]);
    gl.uniform2i(U.canvas_size, cam.width, cam.height);
    const ap = apertureParams();
    gl.uniform1i(U.ap_shape, ap.code);
    gl.uniform1f(U.ap_half, ap.h);
    gl.uniform1f(U.ap_neg_inv_two_var, ap.negInvTwoVar);
    gl.uniform1i(U.ap_elliptical, ap.elliptical ? 1 : 0);
    gl.uniformMatrix2fv(U.ap_frame, false, ap.frame);  // columns frame_u, frame_v
    gl.uniform1f(U.ap_reach, ap.reach);
    gl.uniform1i(U.renormalize, state.aperture.vignetting === 'raw' ? 0 : 1);
    const Sm = matMul(S.st_from_world, worldFromPixel(cam, surfacePlane));
    const ss = maxAbs(Sm) || 1;
    gl.uniformMatrix3fv(U.st_from_pixel, false,
      [0, 1, 2].flatMap((c) => [Sm[0][c] / ss, Sm[1][c] / ss, Sm[2][c] / ss]));
    gl.uniform1i(U.n_cells, nCells);
    if (G) {
      gl.uniform1i(U.mode, 2);
      gl.uniform2i(U.grid_cols_rows, G.cols, G.rows);
      gl.uniform2f(U.grid_origin, G.origin[0], G.origin[1]);
      const Gm = [[G.col_step[0], G.row_step[0]], [G.col_step[1], G.row_step[1]]];
      const det = Gm[0][0] * Gm[1][1] - Gm[0][1] * Gm[1][0];
      const Gi = [[Gm[1][1] / det, -Gm[0][1] / det], [-Gm[1][0] / det, Gm[0][0] / det]];
      gl.uniformMatrix2fv(U.st_from_grid, false, [Gm[0][0], Gm[1][0], Gm[0][1], Gm[1][1]]);
      gl.uniformMatrix2fv(U.grid_from_st, false, [Gi[0][0], Gi[1][0], Gi[0][1], Gi[1][1]]);
      gl.uniform1f(U.norm_const, 0);
    } else {
      gl.uniform1i(U.mode, 1);
      gl.uniform1f(U.norm_const, ap.integral);
    }
    gl.viewport(0, 0, cam.width, cam.height);
    gl.bindVertexArray(vao);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    frames += 1;
    const t1 = performance.now();
    frameLog.push({now, cpu: t1 - t0});
    body.dataset.frames = String(frames);
    if (body.dataset.state !== 'error') body.dataset.state = 'ready';
    showViewJson(JSON.stringify(viewJson(), null, 1));
    syncLabels();
    if (bench.remaining > 0) {
      bench.remaining -= 1;
      if (bench.remaining === 0) finishBench(); else requestDraw();
    }
  }

  // The view file, in the text box (its text content too, so that a DOM dump shows it).
  function showViewJson(text) {
    const el = $('view-json');
    el.textContent = text;
    el.value = text;
  }

  // ---- Frame timing (#bench=N): N frames back to back, requestAnimationFrame to
  // requestAnimationFrame, each frame's GPU work included (readPixels waits for it).
  const bench = {remaining: 0, start: 0};
  function finishBench() {
    const px = new Uint8Array(4);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const log = frameLog.slice(-bench.count);
    const intervals = [];
    for (let i = 1; i < log.length; ++i) intervals.push(log[i].now - log[i - 1].now);
    intervals.sort((a, b) => a - b);
    const mean = intervals.reduce((s, v) => s + v, 0) / Math.max(1, intervals.length);
    const median = intervals.length ? intervals[Math.floor(intervals.length / 2)] : NaN;
    const text = `frame time over ${intervals.length} frames of ${canvas.width}x${canvas.height}: ` +
      `mean ${mean.toFixed(1)} ms, median ${median.toFixed(1)} ms (requestAnimationFrame)`;
    $('stats').textContent = text;
    body.dataset.frameMs = mean.toFixed(2);
    console.log('drlf-bench ' + text);
  }

  // ---- Controls. Each input's min, max and step are set here: from the schema's ranges
  // (data.ranges) for the fields it sets, from the data where the range depends on it.
  //
  // The focus slider: 1000 positions, uniform in inverse depth over the light field's suggested
  // focus range and its depth map's range, a quarter wider on each side (data dependent: no schema
  // row bounds it; focus.depth takes any depth, or inf).
  const qRange = (() => {
    let [a, b] = D.focus_range_q;
    if (D.depth_map) { a = Math.min(a, D.depth_map.q_min); b = Math.max(b, D.depth_map.q_max); }
    const lo = Math.min(a, b), hi = Math.max(a, b), pad = 0.25 * (hi - lo || 1);
    return {lo: lo - pad, hi: hi + pad};
  })();
  // The aperture slider: 1000 positions, logarithmic from the schema's widget minimum to twice the
  // camera surface's extent (data dependent), within the schema's maximum.
  const sizeRange = R['aperture.size'];
  const sizeMin = sizeRange.widget.lo;
  const sizeMax = Math.min(sizeRange.hi, Math.max(4, 2 * stExtent.span));
  const sizeFromSlider = (v) => Math.exp(Math.log(sizeMin) + (Math.log(sizeMax) - Math.log(sizeMin)) * v / 1000);
  const sliderFromSize = (s) => 1000 * (Math.log(s) - Math.log(sizeMin)) / (Math.log(sizeMax) - Math.log(sizeMin));
  const setRange = (id, min, max, step) => Object.assign($(id), {min: String(min), max: String(max), step: String(step)});
  setRange('focus', 0, 1000, 1);
  setRange('aperture-size', 0, 1000, 1);
  // The aspect and angle sliders: linear over the schema rows' widget ranges, in steps of a power
  // of ten near a thousandth of the range.
  for (const [id, path] of [['aperture-aspect', 'aperture.aspect'], ['aperture-angle', 'aperture.angle_deg']]) {
    const w = R[path].widget;
    setRange(id, w.lo, w.hi, Math.pow(10, Math.floor(Math.log10((w.hi - w.lo) / 1000))));
  }
  // The tilt and camera distance sliders keep the page's own ranges (index.html): no schema row has
  // one (they set focus.normal and the camera's position, vectors).
  const fmt = (v, d = 3) => (Math.abs(v) < 1e-9 ? (0).toFixed(d)
    : Math.abs(v) >= 1000 || Math.abs(v) < 0.01 ? v.toExponential(2) : v.toFixed(d));
  function cameraStz() {
    const c = state.camera.c;
    return {st: stFromWorld(c), z: dot3(normal, sub3(c, origin)) / spacing};
  }
  function syncLabels() {
    const f = focusControls();
    const depth = f.q === 0 ? '\u221e' : fmt(1 / f.q);
    const disp = model.alpha * f.q + model.beta;
    $('focus-value').textContent = `depth ${depth}, disparity ${fmt(disp)}`;
    $('tilt-s-value').textContent = f.a.toFixed(1);
    $('tilt-t-value').textContent = f.b.toFixed(1);
    $('aperture-size-value').textContent = `${fmt(state.aperture.size, 2)} camera spacings`;
    $('aperture-aspect-value').textContent = fmt(state.aperture.aspect, 2);
    $('aperture-angle-value').textContent = state.aperture.angle_deg.toFixed(1);
    const p = cameraStz();
    $('camera-z-value').textContent = `${fmt(p.z, 2)} (s, t = ${fmt(p.st[0], 2)}, ${fmt(p.st[1], 2)})`;
  }
  function syncControls() {
    const f = focusControls();
    $('focus').value = String(Math.round(1000 * (f.q - qRange.lo) / (qRange.hi - qRange.lo)));
    $('tilt-s').value = String(f.a);
    $('tilt-t').value = String(f.b);
    $('aperture-shape').value = state.aperture.shape;
    $('aperture-size').value = String(Math.round(sliderFromSize(state.aperture.size)));
    $('aperture-aspect').value = String(state.aperture.aspect);
    $('aperture-angle').value = String(state.aperture.angle_deg);
    $('vignetting').value = state.aperture.vignetting;
    $('camera-z').value = String(cameraStz().z);
    syncLabels();
  }
  const sliderQ = () => qRange.lo + (qRange.hi - qRange.lo) * Number($('focus').value) / 1000;
  $('focus').addEventListener('input', () => {
    const f = focusControls();
    setFocusControls(sliderQ(), f.a, f.b);
    requestDraw();
  });
  for (const id of ['tilt-s', 'tilt-t'])
    $(id).addEventListener('input', () => {
      const f = focusControls();
      setFocusControls(f.q === 0 ? sliderQ() : f.q, Number($('tilt-s').value), Number($('tilt-t').value));
      requestDraw();
    });
  $('aperture-shape').addEventListener('change', () => { state.aperture.shape = $('aperture-shape').value; requestDraw(); });
  $('aperture-size').addEventListener('input', () => { state.aperture.size = sizeFromSlider(Number($('aperture-size').value)); requestDraw(); });
  $('aperture-aspect').addEventListener('input', () => { state.aperture.aspect = Number($('aperture-aspect').value); requestDraw(); });
  $('aperture-angle').addEventListener('input', () => { state.aperture.angle_deg = Number($('aperture-angle').value); requestDraw(); });
  $('vignetting').addEventListener('change', () => { state.aperture.vignetting = $('vignetting').value; requestDraw(); });
  $('camera-z').addEventListener('input', () => {
    const p = cameraStz();
    state.camera = cameraAt(state.camera, add3(worldFromSt(p.st), scale3(normal, Number($('camera-z').value) * spacing)));
    requestDraw();
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    const f = focusControls();
    const step = (qRange.hi - qRange.lo) / 200 * (e.deltaY > 0 ? 1 : -1) * Math.min(5, Math.max(1, Math.abs(e.deltaY) / 100));
    setFocusControls(f.q - step, f.a, f.b);
    syncControls();
    requestDraw();
  }, {passive: false});
  $('reset').addEventListener('click', () => setView(D.view));
  $('copy-view').addEventListener('click', async () => {
    const text = JSON.stringify(viewJson(), null, 2) + '\n';
    showViewJson(text);
    try {
      await navigator.clipboard.writeText(text);
      $('status').textContent = 'View copied: save it as view.json.';
    } catch (e) {
      $('view-json').select();
      $('status').textContent = 'The clipboard is not available here: the view is selected below, copy it by hand.';
    }
  });

  // Pointer: drag moves the camera over the camera surface (and beyond it); a click focuses.
  let drag = null;
  const canvasPixel = (e) => {
    const r = canvas.getBoundingClientRect();
    return [(e.clientX - r.left) * canvas.width / r.width - 0.5, (e.clientY - r.top) * canvas.height / r.height - 0.5];
  };
  canvas.addEventListener('pointerdown', (e) => {
    canvas.setPointerCapture(e.pointerId);
    drag = {x: e.clientX, y: e.clientY, moved: false, st: cameraStz().st, z: cameraStz().z};
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    if (Math.abs(dx) + Math.abs(dy) > 4) drag.moved = true;
    if (!drag.moved) return;
    // The canvas width is 1.5 times the camera surface's extent.
    const r = canvas.getBoundingClientRect();
    const k = 1.5 * stExtent.span / r.width;
    const st = [drag.st[0] + dx * k, drag.st[1] + dy * k];
    state.camera = cameraAt(state.camera, add3(worldFromSt(st), scale3(normal, drag.z * spacing)));
    requestDraw();
  });
  canvas.addEventListener('pointerup', (e) => {
    if (drag && !drag.moved) clickToFocus(...canvasPixel(e));
    drag = null;
  });
  canvas.addEventListener('pointercancel', () => { drag = null; });

  // Click-to-focus: march the pixel's ray through planes parallel to C, from near to far, and
  // stop where it passes behind the surface that export-web's depth map (depth from focus of
  // the reference view) puts there; focus on that depth.
  const depthCodes = D.depth_map ? (() => {
    const bin = atob(D.depth_map.codes_u16le_base64);
    const a = new Uint16Array(bin.length / 2);
    for (let i = 0; i < a.length; ++i) a[i] = bin.charCodeAt(2 * i) | (bin.charCodeAt(2 * i + 1) << 8);
    return a;
  })() : null;
  function mapQ(X) {
    const M = D.depth_map, P = D.cameras[M.camera].P;
    const h = matVec(P, [X[0], X[1], X[2], 1]);
    if (h[2] === 0) return NaN;
    const x = Math.round(h[0] / h[2]), y = Math.round(h[1] / h[2]);
    if (x < 0 || y < 0 || x >= M.width || y >= M.height) return NaN;
    const c = depthCodes[y * M.width + x];
    return c === 0 ? NaN : M.q_min + (c - 1) / 65534 * (M.q_max - M.q_min);
  }
  function clickToFocus(x, y) {
    if (!depthCodes) { $('status').textContent = 'This export has no depth map for click-to-focus.'; return; }
    const cam = state.camera;
    const m3 = norm3(cam.M[2]);
    const d = matVec(inv3(cam.M), [x, y, 1]).map((v) => v * m3);
    const zc = dot3(normal, sub3(cam.c, origin)), dn = dot3(normal, d);
    const M = D.depth_map;
    const qa = Math.max(M.q_min, M.q_max) * 1.05, qb = Math.min(M.q_min, M.q_max) * 0.95;
    const steps = 400;
    let prev = null;
    for (let k = 0; k <= steps; ++k) {
      const q = qa + (qb - qa) * k / steps;
      if (!(q > 0) || dn === 0) continue;
      const lambda = (1 / q - zc) / dn;
      if (!(lambda > 0)) continue;
      const mq = mapQ(add3(cam.c, scale3(d, lambda)));
      if (!isFinite(mq)) { prev = null; continue; }
      const diff = q - mq;  // > 0: the ray point is nearer than the surface
      if (diff <= 0) {
        const qHit = prev && prev.diff > 0 ? prev.q + (q - prev.q) * prev.diff / (prev.diff - diff) : q;
        const f = focusControls();
        if (f.a === 0 && f.b === 0) setFocusControls(qHit, 0, 0);
        else {
          const hit = add3(cam.c, scale3(d, (1 / qHit - zc) / dn));
          let nn = unit3([state.plane[0], state.plane[1], state.plane[2]]);
          state.plane = fromPointNormal(hit, nn);
          state.focusSpec = null;
        }
        $('status').textContent = `Focused at depth ${fmt(1 / qHit)}.`;
        syncControls();
        requestDraw();
        return;
      }
      prev = {q, diff};
    }
    $('status').textContent = 'No surface found along that ray.';
  }

  function fitCanvas() {
    // One canvas pixel per CSS pixel when it fits beside the panel, else scaled down.
    const avail = Math.max(160, window.innerWidth - (window.innerWidth > 700 ? 300 : 0));
    const s = Math.min(1, avail / canvas.width);
    canvas.style.width = `${Math.round(canvas.width * s)}px`;
    canvas.style.height = `${Math.round(canvas.height * s)}px`;
  }
  window.addEventListener('resize', fitCanvas);

  // ---- Loading: the atlases are scripts holding data: URLs, decoded as <img> elements.
  function loadAtlases() {
    const jobs = [];
    for (let a = 0; a < D.atlas.count; ++a)
      jobs.push(new Promise((resolve, reject) => {
        const s = document.createElement('script');
        s.src = `atlas-${a}.js`;
        s.onload = () => {
          const img = new Image();
          img.onload = () => resolve(img);
          img.onerror = () => reject(new Error(`atlas-${a}.js does not hold a decodable image`));
          img.src = window.DRLF_ATLASES[a];
        };
        s.onerror = () => reject(new Error(`atlas-${a}.js is missing beside index.html`));
        document.head.appendChild(s);
      }));
    return Promise.all(jobs);
  }

  // The selects' options: the canonical names of the library's tables (data.names).
  for (const [id, path] of [['aperture-shape', 'aperture.shape'], ['vignetting', 'aperture.vignetting']])
    for (const n of new Set(Object.values(D.names[path].names))) $(id).add(new Option(n, n));

  let initial = D.view;
  const params = new URLSearchParams(location.hash.slice(1));
  try {
    if (params.get('view')) initial = JSON.parse(params.get('view'));
    setView(initial);
  } catch (e) {
    showMessage('error', 'The view in the address could not be used: ' + e.message);
    setView(D.view);
  }
  if (params.get('bench')) bench.remaining = bench.count = Math.max(2, Number(params.get('bench')) | 0);
  $('status').textContent = `Loading ${D.atlas.count} atlas${D.atlas.count > 1 ? 'es' : ''}...`;
  loadAtlases().then((images) => {
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, atlasTex);
    gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
    gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
    gl.texStorage3D(gl.TEXTURE_2D_ARRAY, 1, gl.SRGB8, D.atlas.width, D.atlas.height, D.atlas.count);
    images.forEach((img, a) => gl.texSubImage3D(gl.TEXTURE_2D_ARRAY, 0, 0, 0, a, D.atlas.width,
      D.atlas.height, 1, gl.RGB, gl.UNSIGNED_BYTE, img));
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    const err = gl.getError();
    if (err !== gl.NO_ERROR) throw new Error(`uploading the atlases failed (WebGL error ${err})`);
    atlasesReady = true;
    if (body.dataset.state !== 'error') $('status').textContent =
      `${D.cameras.length} views of ${D.view_size[0]}x${D.view_size[1]}` +
      (D.dropped_views.length ? ` (${D.dropped_views.length} left out to fit the download budget)` : '') + '.';
    requestDraw();
  }).catch((e) => showMessage('error', String(e.message || e)));

  window.drlf = {
    state, setView, view: viewJson, render: requestDraw,
    get frames() { return frames; }, frameLog,
  };
})();
