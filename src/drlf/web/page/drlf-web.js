// drlf export-web: a WebGL2 page that refocuses a dynamically reparameterized light field
// (Isaksen, McMillan and Gortler 2000) with the same ray model as drlf's CPU reference
// (src/drlf/render/render.h, ReconstructRay) and its OpenGL renderer (src/drlf/render/gl).
// Everything it needs comes from scripts beside it (drlf-data.js, drlf-shaders.js, atlas-N.js),
// so it works opened from disk and from any static server, without network access.
//
// The view state is exposed as window.drlf (view(), setView(json), frames); the address holds
// the view file (index.html#view=<url-encoded view.json>) and follows what is shown; #px=1 draws
// the view's own pixels one per device pixel; #bench=N times N frames (#bench=N&preview=1: the
// drag preview), each from its draw call to the end of its GPU work.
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
  if (!D || !SHADERS || !window.DRLF_UTIL) {
    showMessage('error', 'drlf-data.js, drlf-shaders.js or drlf-web-util.js is missing beside ' +
      'index.html: this folder is not a complete drlf export.');
    return;
  }
  const {dot3, add3, sub3, scale3, norm3, unit3, cross3, matMul, matVec, inv3, maxAbs, cameraFromP,
    cameraAt, worldFromPixel, forwardOf, apertureParams, atlasUrl, decode, miniMap, meanMedian, fmt,
    fmt3} = window.DRLF_UTIL;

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



  // ---- Units. Disparity d (pixels of the source views per camera spacing, signed: a negative
  // disparity is a plane beyond the model's plane at infinity) is what every set knows; q = 1/z
  // is what the planes are built from (d = alpha q + beta). A depth is shown only where the set
  // states its calibration (D.depth_known, the library's DisparityModel::depth_known): on a
  // rectified set without one the page speaks in disparity and never shows an invented depth.
  const depthKnown = D.depth_known !== false;
  const qFromD = (d) => (d - model.beta) / model.alpha;
  const dFromQ = (q) => model.alpha * q + model.beta;
  const dRange = (() => {
    const r = D.disparity_range || (() => {
      const a = dFromQ(D.focus_range_q[0]), b = dFromQ(D.focus_range_q[1]);
      return {lo: Math.min(a, b), hi: Math.max(a, b)};
    })();
    const pad = 0.15 * (r.hi - r.lo || 1);
    return {lo: r.lo - pad, hi: r.hi + pad, dataLo: r.lo, dataHi: r.hi};
  })();

  // ---- State.
  const state = {
    camera: null,       // the view's camera (its own width and height; the canvas scales it)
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
  // axis meets it (0: the plane at infinity, negative: beyond it), and its tilt about C's s and t
  // axes.
  const sHat = unit3(sAxis), tHat = unit3(tAxis);
  function focusControls() {
    const pi = state.plane, cam = state.camera;
    const n3 = [pi[0], pi[1], pi[2]];
    if (norm3(n3) === 0) return {q: 0, a: 0, b: 0};
    let nn = unit3(n3);
    if (dot3(nn, normal) < 0) nn = scale3(nn, -1);
    const a = Math.atan2(dot3(sHat, nn), dot3(normal, nn)) * 180 / Math.PI;
    const b = Math.atan2(dot3(tHat, nn), dot3(normal, nn)) * 180 / Math.PI;
    if (norm3(cross3(unit3(n3), normal)) < 1e-12) {
      // Parallel to C: q straight from the plane (n . x + w = 0, n along the normal).
      const s = dot3(n3, normal);
      return {q: -(dot3(n3, origin) + pi[3]) === 0 ? 0 : -s / (dot3(n3, origin) + pi[3]), a: 0, b: 0};
    }
    const f = forwardOf(cam);
    const denom = dot3(n3, f);
    const lambda = denom !== 0 ? -(dot3(n3, cam.c) + pi[3]) / denom : Infinity;
    const pivot = add3(cam.c, scale3(f, lambda));
    const z = dot3(normal, sub3(pivot, origin));
    return {q: isFinite(z) && z !== 0 ? 1 / z : 0, a, b};
  }
  function setFocusControls(q, a, b) {
    state.focusSpec = null;
    // A tilted plane pivots where the principal axis meets the parallel plane q: only for a
    // plane in front of the camera surface (q > 0); beyond infinity the plane stays parallel.
    if ((a === 0 && b === 0) || !(q > 0)) { state.plane = parallelPlane(q); return; }
    const cam = state.camera, f = forwardOf(cam);
    const lambda = (1 / q - dot3(normal, sub3(cam.c, origin))) / dot3(normal, f);
    const pivot = add3(cam.c, scale3(f, lambda));
    const rad = Math.PI / 180;
    const nn = unit3(add3(normal, add3(scale3(sHat, Math.tan(a * rad)), scale3(tHat, Math.tan(b * rad)))));
    state.plane = fromPointNormal(pivot, nn);
  }
  const focusDisparity = () => dFromQ(focusControls().q);

  // ---- View files (docs/view.md): read the subset the page draws, write what it shows.
  function viewError(msg) { throw new Error('view: ' + msg); }
  function parseView(v) {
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
        plane = parallelPlane(qFromD(checkField('focus.disparity', f.disparity)));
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
    return {camera, plane, focusSpec: f.type === 'default' ? null : f,
      aperture: {shape, size, aspect, angle_deg: angle, vignetting}};
  }
  function setView(v) {
    Object.assign(state, parseView(v));
    syncControls();
    requestDraw();
  }
  function viewJson() {
    const cam = state.camera;
    let focus = state.focusSpec;
    if (!focus) {
      const pi = state.plane, n3 = [pi[0], pi[1], pi[2]];
      if (norm3(n3) === 0 || norm3(cross3(unit3(n3), normal)) < 1e-12) {
        // Parallel to C: a depth where the set knows depths and the plane is in front of the
        // cameras, else its disparity (the only thing an uncalibrated set knows).
        const q = focusControls().q;
        if (depthKnown && q > 0) focus = {type: 'depth', depth: 1 / q};
        else if (depthKnown && q === 0) focus = {type: 'depth', depth: 'inf'};
        else focus = {type: 'disparity', disparity: dFromQ(q)};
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

  // ---- WebGL2: everything made from the context, again after a lost context is restored.
  const canvas = $('view');
  const gl = canvas.getContext('webgl2', {antialias: false, preserveDrawingBuffer: true,
    premultipliedAlpha: false, alpha: false});
  if (!gl) {
    showMessage('no-webgl2', 'This light field needs WebGL2, which this browser does not offer ' +
      '(or has turned off). Try a current Firefox, Chrome, Edge or Safari with hardware ' +
      'acceleration enabled.');
    return;
  }
  const G = D.grid;
  const nCells = G ? G.rows * G.cols : D.cameras.length;
  const cellCamera = (k) => (G ? G.cameras[k] : k);
  const GL = {program: null, U: {}, vao: null, cellTex: null, cellTex2: null, atlasTex: null};
  const loaded = new Uint8Array(D.atlas.count);  // atlases uploaded into the current context
  let atlasesReady = false;                       // all of them
  function compile(type, src) {
    const s = gl.createShader(type);
    gl.shaderSource(s, src);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error('GLSL: ' + gl.getShaderInfoLog(s));
    return s;
  }
  function initGl() {
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl.VERTEX_SHADER, SHADERS['render.vert.glsl']));
    gl.attachShader(program, compile(gl.FRAGMENT_SHADER, SHADERS['render.frag.glsl']));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error('GLSL: ' + gl.getProgramInfoLog(program));
    GL.program = program;
    GL.U = {};
    for (const name of ['atlases', 'cells', 'view_size', 'canvas_size', 'mode', 'n_cells',
      'norm_const', 'renormalize', 'grid_cols_rows', 'grid_origin', 'st_from_grid',
      'grid_from_st', 'st_from_pixel', 'ap_shape', 'ap_half', 'ap_neg_inv_two_var', 'ap_elliptical',
      'ap_frame', 'ap_reach'])
      GL.U[name] = gl.getUniformLocation(program, name);
    GL.vao = gl.createVertexArray();
    const maxLayers = gl.getParameter(gl.MAX_ARRAY_TEXTURE_LAYERS);
    const maxSize = gl.getParameter(gl.MAX_TEXTURE_SIZE);
    if (D.atlas.width > maxSize || D.atlas.height > maxSize || D.atlas.count > maxLayers)
      throw new Error(`The atlases (${D.atlas.count} of ${D.atlas.width}x${D.atlas.height}) ` +
        `exceed this GPU's limits (${maxLayers} layers of ${maxSize}); export with a smaller limit.`);
    const cellTexture = () => {
      const t = gl.createTexture();
      gl.bindTexture(gl.TEXTURE_2D, t);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
      return t;
    };
    GL.cellTex = cellTexture();
    GL.cellTex2 = cellTexture();
    GL.atlasTex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, GL.atlasTex);
    gl.texStorage3D(gl.TEXTURE_2D_ARRAY, 1, gl.SRGB8, D.atlas.width, D.atlas.height, D.atlas.count);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    loaded.fill(0);
  }
  try {
    initGl();
  } catch (e) {
    showMessage('error', String(e.message || e));
    return;
  }

  // Cells: the grid lattice row-major, or the camera list; a camera counts only once its atlas
  // is in (the early preview draws the centre views, which come first).
  function makeCells(stride) {
    // stride 2: every other row and column of the grid (the preview while the pointer moves).
    const rows = G ? Math.ceil(G.rows / stride) : 0, cols = G ? Math.ceil(G.cols / stride) : 0;
    const n = G ? rows * cols : nCells;
    const cam = (k) => (G ? G.cameras[Math.floor(k / cols) * stride * G.cols + (k % cols) * stride] : k);
    return {stride, rows, cols, n, cam, data: new Float32Array(n * 5 * 4)};
  }
  const cellSets = {1: makeCells(1), 2: G ? makeCells(2) : null};
  function fillCellMeta(cells) {
    for (let k = 0; k < cells.n; ++k) {
      const i = cells.cam(k), o = k * 20;
      if (i < 0 || !loaded[D.cameras[i].atlas]) {
        cells.data.set([0, 0, 0, -1, 0, 0, 0, 0], o + 12);
        continue;
      }
      const c = D.cameras[i];
      cells.data.set([c.st[0], c.st[1], c.atlas, 1, c.tile[0], c.tile[1], 0, 0], o + 12);
    }
  }


  // ---- Drawing. The canvas fills the width it is given, at devicePixelRatio: the view's camera
  // scaled by k (kx, ky: its pixels u' = k (u + 0.5) - 0.5, as drlf scales a view). While a
  // pointer moves, a preview: fewer pixels (a scale adapted so a frame takes about 30 ms) and,
  // for wide apertures on a grid, every other row and column of cameras; the refined frame
  // follows when the pointer rests. #px=1 draws the view's own pixels, one per device pixel.
  const params = new URLSearchParams(location.hash.slice(1));
  const nativePixels = params.get('px') === '1';
  if (nativePixels) body.classList.add('native');
  let displayScale = 1;        // canvas pixels per view pixel for the refined frame
  let previewScale = 0.5;      // of displayScale, adapted from the preview frames' times
  const kPreviewTargetMs = 40;
  let moving = false, restTimer = 0;
  let frames = 0, pending = false, lastDraw = null;
  const frameLog = [];
  function requestDraw() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; draw(); });
  }
  // The pointer (or an animation, or a slider) is moving: previews until it rests for 150 ms.
  function markMoving() {
    moving = true;
    body.dataset.refined = '0';
    clearTimeout(restTimer);
    restTimer = setTimeout(() => { moving = false; requestDraw(); }, 150);
  }
  function scaledCamera(cam, k) {
    const W = Math.max(1, Math.round(cam.width * k)), H = Math.max(1, Math.round(cam.height * k));
    const kx = W / cam.width, ky = H / cam.height;
    const A = [[kx, 0, 0.5 * (kx - 1)], [0, ky, 0.5 * (ky - 1)], [0, 0, 1]];
    return cameraFromP(matMul(A, cam.P), W, H);
  }
  function uploadCells(cells, cam, tex) {
    const X = worldFromPixel(cam, state.plane);
    for (let k = 0; k < cells.n; ++k) {
      const i = cells.cam(k);
      if (i < 0) continue;
      const H = matMul(D.cameras[i].P, X);
      const s = maxAbs(H) || 1;
      const o = k * 20;
      for (let r = 0; r < 3; ++r) cells.data.set([H[r][0] / s, H[r][1] / s, H[r][2] / s, 0], o + 4 * r);
    }
    gl.activeTexture(gl.TEXTURE1);
    gl.bindTexture(gl.TEXTURE_2D, tex);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, 5, cells.n, 0, gl.RGBA, gl.FLOAT, cells.data);
  }
  // One frame: the preview when `preview`, else the refined one. Returns what it drew.
  function render(preview) {
    const base = state.camera;
    const k = nativePixels ? 1 : displayScale * (preview ? previewScale : 1);
    const cam = k === 1 ? base : scaledCamera(base, k);
    if (canvas.width !== cam.width || canvas.height !== cam.height) {
      canvas.width = cam.width;
      canvas.height = cam.height;
    }
    // Fewer cameras for the preview where the aperture holds many: every other grid row and
    // column once it spans 4 lattice steps or more.
    const stride = preview && G && state.aperture.size >= 4 * (D.grid_stride || 1) ? 2 : 1;
    const cells = cellSets[stride];
    fillCellMeta(cells);
    const U = GL.U;
    gl.useProgram(GL.program);
    uploadCells(cells, cam, stride === 1 ? GL.cellTex : GL.cellTex2);
    gl.uniform1i(U.cells, 1);
    gl.activeTexture(gl.TEXTURE0);
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, GL.atlasTex);
    gl.uniform1i(U.atlases, 0);
    gl.uniform2i(U.view_size, D.view_size[0], D.view_size[1]);
    gl.uniform2i(U.canvas_size, cam.width, cam.height);
    const ap = apertureParams(state.aperture, (D.grid_stride || 1) * stride, !!G);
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
    gl.uniform1i(U.n_cells, cells.n);
    if (G) {
      gl.uniform1i(U.mode, 2);
      gl.uniform2i(U.grid_cols_rows, cells.cols, cells.rows);
      gl.uniform2f(U.grid_origin, G.origin[0], G.origin[1]);
      const m = stride;
      const Gm = [[G.col_step[0] * m, G.row_step[0] * m], [G.col_step[1] * m, G.row_step[1] * m]];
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
    gl.bindVertexArray(GL.vao);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    return {preview, width: cam.width, height: cam.height, stride};
  }
  // Waits for the frame's GPU work (gl.finish does not wait in every browser; a one-pixel
  // readPixels does).
  const finishPx = new Uint8Array(4);
  function finishGpu() { gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, finishPx); }

  function draw() {
    if (!state.camera || !loaded.some((v) => v) || gl.isContextLost()) return;
    fitCanvas();
    const preview = moving || !atlasesReady;
    const t0 = performance.now();
    lastDraw = render(moving);
    if (moving) {
      // Adapt the preview's pixel count to the time a frame took, draw and finish.
      finishGpu();
      const ms = performance.now() - t0;
      previewScale = Math.min(1, Math.max(0.2, previewScale * Math.sqrt(kPreviewTargetMs / Math.max(1, ms))));
    }
    frames += 1;
    frameLog.push({ms: performance.now() - t0, preview: moving, width: lastDraw.width});
    if (frameLog.length > 500) frameLog.splice(0, 250);
    body.dataset.frames = String(frames);
    // "ready" once every atlas is in and the frame is the refined one; "preview" before.
    body.dataset.refined = preview ? '0' : '1';
    if (body.dataset.state !== 'error' && body.dataset.state !== 'lost')
      body.dataset.state = preview ? (atlasesReady ? 'moving' : 'preview') : 'ready';
    showViewJson(JSON.stringify(viewJson(), null, 1));
    syncLabels();
    drawMiniMap();
    if (!preview) scheduleHash();
    if (bench.remaining > 0 && atlasesReady && !bench.started) {
      bench.started = true;
      requestAnimationFrame(benchFrame);
    }
  }

  // The view file, in the text box (its text content too, so that a DOM dump shows it).
  function showViewJson(text) {
    const el = $('view-json');
    el.textContent = text;
    el.value = text;
  }

  // ---- Frame timing (#bench=N, and #bench=N&preview=1 for the drag preview): N frames, each
  // timed from the start of its draw call to the end of its GPU work (a one-pixel readPixels),
  // after one untimed frame; the median and the mean of those times.
  const bench = {remaining: 0, count: 0, warm: 1, preview: params.get('preview') === '1', times: []};
  function benchFrame() {
    if (bench.remaining <= 0) return;
    if (bench.preview) moving = true;
    const t0 = performance.now();
    const d = render(bench.preview);
    finishGpu();
    bench.last = d;
    const ms = performance.now() - t0;
    // The first frames are a warm-up; the preview's adapt its scale there, then keep it.
    if (bench.remaining <= bench.count) bench.times.push(ms);
    else if (bench.preview)
      previewScale = Math.min(1, Math.max(0.2, previewScale * Math.sqrt(kPreviewTargetMs / Math.max(1, ms))));
    bench.remaining -= 1;
    if (bench.remaining > 0) { requestAnimationFrame(benchFrame); return; }
    moving = false;
    const t = bench.times.slice().sort((a, b) => a - b);
    const {mean, median} = meanMedian(t);
    const text = `${bench.preview ? 'drag preview' : 'refined'} frame, draw + finish (readPixels), ` +
      `over ${t.length} frames of ${d.width}x${d.height}` + (d.stride > 1 ? ' (every other camera row and column)' : '') +
      `: median ${median.toFixed(1)} ms, mean ${mean.toFixed(1)} ms, min ${t[0].toFixed(1)}, max ${t[t.length - 1].toFixed(1)}`;
    $('stats').textContent = text;
    body.dataset.benchMedian = median.toFixed(2);
    body.dataset.benchMean = mean.toFixed(2);
    body.dataset.frameMs = mean.toFixed(2);  // bench/web_frame_time.mjs reads it
    body.dataset.benchDone = '1';
    console.log('drlf-bench ' + text);
    requestDraw();
  }

  // ---- Controls. Each input's min, max and step are set here: from the schema's ranges
  // (data.ranges) for the fields it sets, from the data where the range depends on it. Every
  // slider has about a hundred steps, so the arrow keys move it by a visible amount, and tells a
  // screen reader its value in the data's units (aria-valuetext).
  //
  // The focus slider: signed disparity over the data's range (the suggested focus range joined
  // with the depth map's, data.disparity_range) and 15% beyond each end.
  const dStep = (dRange.hi - dRange.lo) / 100;
  // The aperture slider: 100 steps, logarithmic from the schema's widget minimum to twice the
  // camera surface's extent (data dependent), within the schema's maximum.
  const sizeRange = R['aperture.size'];
  const sizeMin = sizeRange.widget.lo;
  const sizeMax = Math.min(sizeRange.hi, Math.max(4, 2 * stExtent.span));
  const sizeFromSlider = (v) => Math.exp(Math.log(sizeMin) + (Math.log(sizeMax) - Math.log(sizeMin)) * v / 100);
  const sliderFromSize = (s) => 100 * (Math.log(s) - Math.log(sizeMin)) / (Math.log(sizeMax) - Math.log(sizeMin));
  const setRange = (id, min, max, step) => Object.assign($(id), {min: String(min), max: String(max), step: String(step)});
  setRange('focus', dRange.lo, dRange.hi, dStep);
  setRange('aperture-size', 0, 100, 1);
  // The aspect and angle sliders: linear over the schema rows' widget ranges, in 100 steps or
  // so (a power of ten near a hundredth of the range).
  for (const [id, path] of [['aperture-aspect', 'aperture.aspect'], ['aperture-angle', 'aperture.angle_deg']]) {
    const w = R[path].widget;
    setRange(id, w.lo, w.hi, Math.pow(10, Math.round(Math.log10((w.hi - w.lo) / 100))));
  }
  // The tilt and camera distance sliders keep the page's own ranges (index.html): no schema row has
  // one (they set focus.normal and the camera's position, vectors).
  function cameraStz() {
    const c = state.camera.c;
    return {st: stFromWorld(c), z: dot3(normal, sub3(c, origin)) / spacing};
  }
  // The focus in words a photographer reads: the focus distance where the set knows depths (in
  // its own units), else the disparity of the focal plane, and always the disparity (the thesis'
  // term) beside it.
  function focusWords(q) {
    const d = dFromQ(q);
    const disp = `disparity ${fmt(d, 3)} px`;
    if (!depthKnown) return {short: `${disp} per camera step`, aria: `disparity ${fmt(d, 3)} pixels per camera spacing`};
    if (q === 0) return {short: `infinity (${disp})`, aria: `focused at infinity, ${disp}`};
    if (q < 0) return {short: `beyond infinity (${disp})`, aria: `beyond infinity, ${disp}`};
    return {short: `${fmt3(1 / q)} away (${disp})`, aria: `focus distance ${fmt3(1 / q)}, ${disp}`};
  }
  function syncLabels() {
    const f = focusControls();
    const words = focusWords(f.q);
    $('focus-value').textContent = f.a || f.b ? `${words.short}, tilted` : words.short;
    $('focus').setAttribute('aria-valuetext', words.aria);
    $('tilt-s-value').textContent = f.a.toFixed(1) + '\u00b0';
    $('tilt-t-value').textContent = f.b.toFixed(1) + '\u00b0';
    for (const id of ['tilt-s', 'tilt-t']) $(id).setAttribute('aria-valuetext', $(id + '-value').textContent + ' degrees');
    const size = `${fmt(state.aperture.size, 2)} camera spacings`;
    $('aperture-size-value').textContent = size;
    $('aperture-size').setAttribute('aria-valuetext', `aperture ${size} wide`);
    $('aperture-aspect-value').textContent = fmt(state.aperture.aspect, 2);
    $('aperture-angle-value').textContent = state.aperture.angle_deg.toFixed(1) + '\u00b0';
    const p = cameraStz();
    $('camera-z-value').textContent = `${fmt(p.z, 2)} camera spacings`;
    $('camera-z').setAttribute('aria-valuetext', `${fmt(p.z, 2)} camera spacings from the cameras`);
    canvas.setAttribute('aria-label', `The light field seen from camera position ${fmt(p.st[0], 2)}, ` +
      `${fmt(p.st[1], 2)} (camera spacings), focused at ${words.aria}, aperture ${size}. ` +
      'Arrow keys move the camera, plus and minus focus, Enter focuses on the middle.');
  }
  function syncControls() {
    const f = focusControls();
    $('focus').value = String(dFromQ(f.q));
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
  const changed = () => { markMoving(); hideHint(); syncLabels(); requestDraw(); };
  function setFocusDisparity(d) {
    const f = focusControls();
    setFocusControls(qFromD(d), f.a, f.b);
  }
  $('focus').addEventListener('input', () => { setFocusDisparity(Number($('focus').value)); changed(); });
  for (const id of ['tilt-s', 'tilt-t'])
    $(id).addEventListener('input', () => {
      setFocusControls(focusControls().q, Number($('tilt-s').value), Number($('tilt-t').value));
      changed();
    });
  $('aperture-shape').addEventListener('change', () => { state.aperture.shape = $('aperture-shape').value; changed(); });
  const setSize = (s) => { state.aperture.size = Math.min(sizeMax, Math.max(sizeMin, s)); };
  $('aperture-size').addEventListener('input', () => { setSize(sizeFromSlider(Number($('aperture-size').value))); changed(); });
  $('aperture-aspect').addEventListener('input', () => { state.aperture.aspect = Number($('aperture-aspect').value); changed(); });
  $('aperture-angle').addEventListener('input', () => { state.aperture.angle_deg = Number($('aperture-angle').value); changed(); });
  $('vignetting').addEventListener('change', () => { state.aperture.vignetting = $('vignetting').value; changed(); });
  $('camera-z').addEventListener('input', () => {
    const p = cameraStz();
    state.camera = cameraAt(state.camera, add3(worldFromSt(p.st), scale3(normal, Number($('camera-z').value) * spacing)));
    changed();
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    if (e.ctrlKey) {  // a touchpad's pinch
      zoomAbout(canvasPixel(e), Math.exp(-e.deltaY / 200));
    } else {
      const step = dStep * (e.deltaY > 0 ? -1 : 1) * Math.min(5, Math.max(1, Math.abs(e.deltaY) / 100));
      setFocusDisparity(Math.min(dRange.hi, Math.max(dRange.lo, focusDisparity() + step)));
    }
    syncControls();
    changed();
  }, {passive: false});
  function setStatus(text) { $('status').textContent = text; }
  $('reset').addEventListener('click', () => {
    stopFocusAnimation();
    setView(openingView);
    setStatus('Back to the opening view.');
  });
  $('copy-view').addEventListener('click', async () => {
    const text = JSON.stringify(viewJson(), null, 2) + '\n';
    showViewJson(text);
    try {
      await navigator.clipboard.writeText(text);
      setStatus('View copied: save it as view.json.');
    } catch (e) {
      $('view-json').select();
      setStatus('The clipboard is not available here: the view is selected below, copy it by hand.');
    }
  });
  // Save image: the refined frame, as a PNG download.
  $('save-image').addEventListener('click', () => {
    clearTimeout(restTimer);
    moving = false;
    render(false);
    canvas.toBlob((blob) => {
      const a = document.createElement('a');
      a.href = URL.createObjectURL(blob);
      a.download = 'drlf-view.png';
      document.body.appendChild(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(a.href), 10000);
      setStatus(`Image saved (${canvas.width}x${canvas.height}, drlf-view.png).`);
    }, 'image/png');
  });

  // ---- The camera on the array: positions are kept within the cameras' extent on the camera
  // surface (beyond it every ray would leave the cameras and the frame go black); the mini-map
  // shows the cameras, where the view is and the aperture's reach.
  function clampSt(st) {
    const c = [Math.min(stExtent.hi[0], Math.max(stExtent.lo[0], st[0])),
      Math.min(stExtent.hi[1], Math.max(stExtent.lo[1], st[1]))];
    return {st: c, clamped: c[0] !== st[0] || c[1] !== st[1]};
  }
  function moveCameraTo(st, z) {
    const c = clampSt(st);
    state.camera = cameraAt(state.camera, add3(worldFromSt(c.st), scale3(normal, z * spacing)));
    if (c.clamped) setStatus('That is the edge of the camera array: the view stays on it.');
    $('minimap').classList.toggle('edge', c.clamped);
    return c.clamped;
  }
  const drawMiniMap = () => miniMap($('minimap'), D.cameras, loaded, stExtent, cameraStz().st,
    state.aperture);

  // ---- Zoom and pan (two fingers, a touchpad pinch): the view's camera's image scaled by z
  // about a pixel and moved, P' = A P, A = [z 0 u1 - z u0; 0 z v1 - z v0; 0 0 1]: the camera
  // stays where it is, its focal length and principal point change (a view file keeps them).
  function zoomAbout(px, z, moveTo = px, from = state.camera) {
    const base = focalOf(baseCameraOf()), now = focalOf(from);
    const zc = Math.min(8 * base, Math.max(0.25 * base, z * now)) / now;
    const A = [[zc, 0, moveTo[0] - zc * px[0]], [0, zc, moveTo[1] - zc * px[1]], [0, 0, 1]];
    state.camera = cameraFromP(matMul(A, from.P), from.width, from.height);
  }
  const focalOf = (cam) => norm3(cam.M[0]) / norm3(cam.M[2]);
  const baseCameraOf = () => openingParsed.camera;

  // ---- Pointer: one finger or the mouse drags the camera over the array; two fingers pinch
  // to zoom and move the picture; a click or tap focuses where it lands.
  const pointers = new Map();
  let drag = null, pinch = null;
  // The pointer's position in the view camera's pixels.
  const canvasPixel = (e) => {
    const r = canvas.getBoundingClientRect();
    return [(e.clientX - r.left) * state.camera.width / r.width - 0.5,
      (e.clientY - r.top) * state.camera.height / r.height - 0.5];
  };
  function startPinch() {
    const [a, b] = [...pointers.values()];
    const mid = [(a.x + b.x) / 2, (a.y + b.y) / 2];
    pinch = {dist: Math.hypot(a.x - b.x, a.y - b.y) || 1, mid: canvasPixel({clientX: mid[0], clientY: mid[1]}),
      camera: state.camera};
  }
  canvas.addEventListener('pointerdown', (e) => {
    canvas.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, {x: e.clientX, y: e.clientY});
    hideHint();
    stopFocusAnimation();
    if (pointers.size === 2) { drag = null; startPinch(); return; }
    if (pointers.size > 2) return;
    const p = cameraStz();
    drag = {x: e.clientX, y: e.clientY, moved: false, st: p.st, z: p.z};
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!pointers.has(e.pointerId)) return;
    pointers.set(e.pointerId, {x: e.clientX, y: e.clientY});
    if (pinch && pointers.size === 2) {
      const [a, b] = [...pointers.values()];
      const mid = canvasPixel({clientX: (a.x + b.x) / 2, clientY: (a.y + b.y) / 2});
      zoomAbout(pinch.mid, Math.hypot(a.x - b.x, a.y - b.y) / pinch.dist, mid, pinch.camera);
      setStatus(`Zoom ${fmt(focalOf(state.camera) / focalOf(baseCameraOf()), 2)}x.`);
      markMoving();
      requestDraw();
      return;
    }
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    if (Math.abs(dx) + Math.abs(dy) > 4) drag.moved = true;
    if (!drag.moved) return;
    // The canvas width is 1.5 times the camera surface's extent.
    const r = canvas.getBoundingClientRect();
    const k = 1.5 * stExtent.span / r.width;
    moveCameraTo([drag.st[0] + dx * k, drag.st[1] + dy * k], drag.z);
    markMoving();
    requestDraw();
  });
  const endPointer = (e, cancelled) => {
    if (!pointers.has(e.pointerId)) return;
    pointers.delete(e.pointerId);
    if (pinch) {
      if (pointers.size === 0) pinch = null;
      return;
    }
    if (drag && !drag.moved && !cancelled) clickToFocus(...canvasPixel(e));
    drag = null;
  };
  canvas.addEventListener('pointerup', (e) => endPointer(e, false));
  canvas.addEventListener('pointercancel', (e) => endPointer(e, true));

  // ---- Keyboard, on the focusable canvas: arrows move the camera (a quarter of a camera
  // spacing; with Shift, one), + and - (or Page Up and Down) move the focus by a hundredth of
  // its range (a tenth with Shift), [ and ] narrow and widen the aperture, Enter or F focuses on
  // the middle of the picture, 0 resets.
  canvas.addEventListener('keydown', (e) => {
    const step = e.shiftKey ? 1 : 0.25;
    const p = cameraStz();
    const move = {ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, -step], ArrowDown: [0, step]}[e.key];
    if (move) moveCameraTo([p.st[0] + move[0], p.st[1] + move[1]], p.z);
    else if (e.key === '+' || e.key === '=' || e.key === 'PageUp' || e.key === '-' || e.key === 'PageDown') {
      const sign = e.key === '-' || e.key === 'PageDown' ? -1 : 1;
      setFocusDisparity(Math.min(dRange.hi, Math.max(dRange.lo, focusDisparity() + sign * dStep * (e.shiftKey ? 10 : 1))));
    } else if (e.key === '[' || e.key === ']') setSize(state.aperture.size * (e.key === ']' ? 1.25 : 0.8));
    else if (e.key === 'Enter' || e.key === 'f' || e.key === 'F') {
      clickToFocus((state.camera.width - 1) / 2, (state.camera.height - 1) / 2);
      e.preventDefault();
      return;
    } else if (e.key === '0') { $('reset').click(); e.preventDefault(); return; }
    else return;
    e.preventDefault();
    syncControls();
    changed();
  });

  // ---- Click-to-focus. export-web's depth map is the reference view's disparity (depth from
  // focus, Ch. 10, stored as q = 1/z codes). The page marches the clicked pixel's ray through
  // planes parallel to C over the map's whole signed disparity range and a little beyond it,
  // nearest first, and stops where the ray passes behind the surface the map puts there: each
  // plane's point on the ray is projected into the reference view homogeneously (the plane-induced
  // map the renderer uses, so planes at and beyond infinity count like any other). The focus then
  // glides there (as Lytro's viewer does).
  const depthCodes = D.depth_map ? (() => {
    const bin = atob(D.depth_map.codes_u16le_base64);
    const a = new Uint16Array(bin.length / 2);
    for (let i = 0; i < a.length; ++i) a[i] = bin.charCodeAt(2 * i) | (bin.charCodeAt(2 * i + 1) << 8);
    return a;
  })() : null;
  // The map's disparity at the reference pixel where homogeneous point X projects, NaN off it.
  function mapD(X) {
    const M = D.depth_map, P = D.cameras[M.camera].P;
    const h = matVec(P, X);
    if (h[2] === 0) return NaN;
    const x = Math.round(h[0] / h[2]), y = Math.round(h[1] / h[2]);
    if (!(x >= 0 && y >= 0 && x < M.width && y < M.height)) return NaN;
    const c = depthCodes[y * M.width + x];
    return c === 0 ? NaN : dFromQ(M.q_min + (c - 1) / 65534 * (M.q_max - M.q_min));
  }
  // The disparity of the surface under view pixel (x, y), or null.
  function surfaceDisparity(x, y) {
    const M = D.depth_map;
    const d0 = dFromQ(M.q_min), d1 = dFromQ(M.q_max);
    const lo = Math.min(d0, d1), hi = Math.max(d0, d1), pad = 0.05 * (hi - lo || 1);
    const steps = 600;
    let prev = null, best = null;
    for (let k = 0; k <= steps; ++k) {
      const d = hi + pad - (hi - lo + 2 * pad) * k / steps;  // near (large disparity) to far
      const X = matVec(worldFromPixel(state.camera, parallelPlane(qFromD(d))), [x, y, 1]);
      const md = mapD(X);
      if (!isFinite(md)) { prev = null; continue; }
      const diff = d - md;  // > 0: the ray's point is nearer than the surface there
      if (!best || Math.abs(diff) < Math.abs(best.diff)) best = {d, diff};
      if (diff <= 0) {
        if (prev && prev.diff > 0) return prev.d + (d - prev.d) * prev.diff / (prev.diff - diff);
        if (k === 0) return d;
      }
      prev = {d, diff};
    }
    // No crossing (a ray that stays in front of the map, or behind it): the nearest match.
    return best && Math.abs(best.diff) < 4 * (hi - lo + 2 * pad) / steps ? best.d : null;
  }
  let focusAnim = null;
  function stopFocusAnimation() { if (focusAnim) { cancelAnimationFrame(focusAnim.raf); focusAnim = null; } }
  function animateFocus(target, done) {
    stopFocusAnimation();
    const from = focusDisparity(), t0 = performance.now(), ms = 400;
    const tick = (now) => {
      const u = Math.min(1, (now - t0) / ms), e = u < 0.5 ? 2 * u * u : 1 - 2 * (1 - u) * (1 - u);
      setFocusDisparity(from + (target - from) * e);
      syncControls();
      if (u < 1) { markMoving(); focusAnim.raf = requestAnimationFrame(tick); } else {
        focusAnim = null;
        setFocusDisparity(target);
        done();
      }
      requestDraw();
    };
    focusAnim = {raf: requestAnimationFrame(tick)};
  }
  function clickToFocus(x, y) {
    if (!depthCodes) { setStatus('This export has no depth map for click-to-focus.'); return; }
    const d = surfaceDisparity(x, y);
    if (d === null) { setStatus('Nothing to focus on there: the depth map does not reach that point.'); return; }
    const words = focusWords(qFromD(d));
    const f = focusControls();
    if (f.a !== 0 || f.b !== 0) {
      // A tilted plane keeps its tilt and goes through the surface point.
      const X = matVec(worldFromPixel(state.camera, parallelPlane(qFromD(d))), [x, y, 1]);
      if (X[3] !== 0 && qFromD(d) > 0) {
        const hit = [X[0] / X[3], X[1] / X[3], X[2] / X[3]];
        state.plane = fromPointNormal(hit, unit3([state.plane[0], state.plane[1], state.plane[2]]));
        state.focusSpec = null;
        setStatus(`Focused at ${words.short}.`);
        syncControls();
        requestDraw();
        return;
      }
    }
    body.dataset.focusTarget = String(d);
    animateFocus(d, () => {
      setStatus(`Focused at ${words.short}.`);
      body.dataset.focused = String(d);
    });
  }

  // ---- Layout: the canvas as wide as its place (the page's width on a phone, beside the
  // panel on a wide screen) and no taller than most of the window, at devicePixelRatio.
  function fitCanvas() {
    if (!state.camera) return;
    const cam = state.camera, dpr = window.devicePixelRatio || 1;
    if (nativePixels) {
      displayScale = 1;
      canvas.style.width = `${cam.width / dpr}px`;
      canvas.style.height = `${cam.height / dpr}px`;
      return;
    }
    const stage = $('stage');
    const availW = Math.max(120, stage.clientWidth);
    const availH = Math.max(120, window.innerHeight * (window.innerWidth > 900 ? 0.92 : 0.62));
    const cssW = Math.min(availW, availH * cam.width / cam.height);
    canvas.style.width = `${Math.floor(cssW)}px`;
    canvas.style.height = `${Math.floor(cssW * cam.height / cam.width)}px`;
    // Canvas pixels: the device's, up to the views' resolution (the data holds no finer detail;
    // a zoomed camera's too) and 2048 a side.
    const want = cssW * dpr;
    const zoom = focalOf(cam) / focalOf(baseCameraOf());
    const cap = Math.min(2048, Math.max(cam.width, zoom * D.view_size[0] * cam.width / D.default_camera.width));
    displayScale = Math.min(want, cap) / cam.width;
  }
  window.addEventListener('resize', () => { fitCanvas(); requestDraw(); });

  // ---- The address follows the view: #view=<the view file>, replaced (not pushed) a moment
  // after the picture settles, so the address is a link to what is shown.
  let hashTimer = 0;
  function scheduleHash() {
    clearTimeout(hashTimer);
    hashTimer = setTimeout(() => {
      const p = new URLSearchParams(location.hash.slice(1));
      p.delete('bench');
      p.delete('preview');
      p.set('view', JSON.stringify(viewJson()));
      history.replaceState(null, '', '#' + p.toString());
    }, 300);
  }

  // ---- The hint: what the page is for, on the first view, until the first touch.
  function showHint(text) {
    const h = $('hint');
    h.textContent = text;
    h.hidden = false;
  }
  function hideHint() { $('hint').hidden = true; }

  // ---- Loading: one atlas after another, the centre views' first (export-web orders them so),
  // each drawn as soon as it is in; a progress bar over the bytes. Served over http the bytes
  // come as they arrive (XMLHttpRequest); opened from disk, atlas by atlas (a script each).
  // Each atlas's data: URL and image are let go once it is on the GPU.
  const atlasBytes = D.atlas.bytes || new Array(D.atlas.count).fill(1);
  const totalBytes = atlasBytes.reduce((s, v) => s + v, 0);
  function progress(bytes) {
    const pct = Math.min(100, Math.round(100 * bytes / totalBytes));
    $('progress').hidden = pct >= 100;
    $('progress-bar').style.width = pct + '%';
    $('progress').setAttribute('aria-valuenow', String(pct));
    $('progress-text').textContent = `Loading the views: ${pct}%`;
    body.dataset.progress = String(pct);
  }
  let loadGeneration = 0;
  async function loadAtlases() {
    const gen = ++loadGeneration;
    atlasesReady = false;
    let done = 0;
    progress(0);
    for (let a = 0; a < D.atlas.count; ++a) {
      let url = await atlasUrl(a, (b) => progress(done + Math.min(b, atlasBytes[a])));
      const img = await decode(url, a);
      url = null;
      if (gen !== loadGeneration || gl.isContextLost()) return;
      gl.bindTexture(gl.TEXTURE_2D_ARRAY, GL.atlasTex);
      gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
      gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
      gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
      gl.texSubImage3D(gl.TEXTURE_2D_ARRAY, 0, 0, 0, a, D.atlas.width, D.atlas.height, 1, gl.RGB,
        gl.UNSIGNED_BYTE, img);
      img.src = '';
      const err = gl.getError();
      if (err !== gl.NO_ERROR) throw new Error(`uploading the atlases failed (WebGL error ${err})`);
      loaded[a] = 1;
      done += atlasBytes[a];
      progress(done);
      if (a + 1 < D.atlas.count) {
        const n = D.cameras.filter((c) => loaded[c.atlas]).length;
        setStatus(`Preview from ${n} of ${D.cameras.length} views; the rest are loading.`);
        requestDraw();
      }
    }
    atlasesReady = true;
    if (body.dataset.state !== 'error') setStatus(readyStatus());
    requestDraw();
  }
  const readyStatus = () => `${D.cameras.length} views of ${D.view_size[0]}x${D.view_size[1]}` +
    (D.dropped_views.length ? ` (${D.dropped_views.length} left out to fit the budget)` : '') + '.';

  // ---- A lost WebGL context (a GPU reset, too many pages): say so, and when the browser gives
  // the context back, rebuild everything from the files.
  canvas.addEventListener('webglcontextlost', (e) => {
    e.preventDefault();
    loadGeneration += 1;
    atlasesReady = false;
    loaded.fill(0);
    showMessage('lost', 'The graphics card took this page\'s drawing surface away (a reset, or ' +
      'too many pages using it). It comes back by itself when the browser allows; reloading the ' +
      'page also helps.');
  });
  canvas.addEventListener('webglcontextrestored', () => {
    try {
      initGl();
    } catch (e) {
      showMessage('error', String(e.message || e));
      return;
    }
    $('message').hidden = true;
    body.dataset.state = 'preview';
    setStatus('The drawing surface is back; reloading the views.');
    loadAtlases().catch((e) => showMessage('error', String(e.message || e)));
  });

  // The selects' options: the canonical names of the library's tables (data.names), with
  // words for the vignetting modes.
  const optionWords = {renormalize: 'fill in (renormalize)', raw: 'darken (raw)'};
  for (const [id, path] of [['aperture-shape', 'aperture.shape'], ['vignetting', 'aperture.vignetting']])
    for (const n of new Set(Object.values(D.names[path].names))) $(id).add(new Option(optionWords[n] || n, n));

  // ---- The opening view: the address's, else the export's. Where the export's aperture is the
  // schema's default, the page opens it wider, so that refocusing shows: a point at the far end
  // of the data's disparity range, with the focus in the middle, blurs over about 6 pixels of the
  // page's views (blur = aperture x disparity difference).
  function suggestedAperture(v) {
    const ap = v.aperture;
    if (ap.shape !== D.defaults['aperture.shape'] || ap.size !== D.defaults['aperture.size']) return null;
    const k = D.view_size[0] / D.source.width;
    const halfRange = 0.5 * (dRange.dataHi - dRange.dataLo) * k;
    if (!(halfRange > 0)) return null;
    const size = Math.min(Math.max(stExtent.span, 1), sizeMax, 6 / halfRange);
    return size > ap.size * 1.1 ? size : null;
  }
  let openingView, openingParsed;
  try {
    openingView = params.get('view') ? JSON.parse(params.get('view')) : D.view;
    openingParsed = parseView(openingView);
  } catch (e) {
    showMessage('error', 'The view in the address could not be used: ' + e.message);
    openingView = D.view;
    openingParsed = parseView(D.view);
  }
  let hint = 'Click anything to focus on it; drag to look around; wheel or slider to focus.';
  if (!params.get('view')) {
    const size = suggestedAperture(openingParsed);
    if (size) {
      openingView = JSON.parse(JSON.stringify(D.view));
      openingView.aperture = Object.assign({}, openingView.aperture, {size});
      openingParsed = parseView(openingView);
      hint = `Aperture opened to ${fmt(size, 1)} camera spacings so that focusing shows. ` + hint;
    }
  }
  Object.assign(state, openingParsed);
  syncControls();
  fitCanvas();
  showHint(hint);
  if (params.get('bench')) {
    bench.count = Math.max(2, Number(params.get('bench')) | 0);
    bench.warm = bench.preview ? 6 : 1;
    bench.remaining = bench.count + bench.warm;
  }
  setStatus(`Loading ${D.atlas.count} atlas${D.atlas.count > 1 ? 'es' : ''} of views...`);
  loadAtlases().catch((e) => showMessage('error', String(e.message || e)));

  window.drlf = {
    state, setView, view: viewJson, render: requestDraw,
    get frames() { return frames; }, frameLog,
    get lastDraw() { return lastDraw; },
    get benchDraw() { return bench.last; },
    surfaceDisparity, gpuBytes: 4 * D.atlas.width * D.atlas.height * D.atlas.count,
  };
})();
