// drlf export-web: the page's pieces that hold no state (drlf-web.js reads them from
// window.DRLF_UTIL): small linear algebra, the desired camera, the aperture's uniforms and
// loading an atlas.
'use strict';
window.DRLF_UTIL = (function () {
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

  // The aperture's uniforms for a lattice of `stride` source spacings (isGrid) or a camera list:
  // Aperture::Integral for camera lists (midpoint rule on 512^2, as aperture.cc), and the ellipse
  // (Aperture::Elliptical: frame_u, frame_v and reach, as gl_renderer.cc passes them).
  function apertureParams(aperture, stride, isGrid) {
    const {shape, size, aspect, angle_deg} = aperture;
    // Aperture::MinSize, in spacings of the exported lattice: an aperture too small to hold one
    // of its cameras for every ray becomes bilinear between the nearest (the classic light
    // field); on a full grid exactly the CPU's rule, on a subsampled one its analogue.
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
    if (!isGrid) {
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

  // ---- An atlas: its data: URL, and the image it decodes to.
  function atlasUrl(a, onBytes) {
    const viaHttp = /^https?:$/.test(location.protocol);
    return new Promise((resolve, reject) => {
      if (viaHttp) {
        const x = new XMLHttpRequest();
        x.open('GET', `atlas-${a}.js`);
        x.onprogress = (e) => onBytes(e.loaded);
        x.onload = () => {
          const m = x.status === 200 ? /"(data:[^"]+)"/.exec(x.responseText) : null;
          if (m) resolve(m[1]); else reject(new Error(`atlas-${a}.js is missing or damaged beside index.html`));
        };
        x.onerror = () => reject(new Error(`atlas-${a}.js could not be loaded`));
        x.send();
        return;
      }
      const s = document.createElement('script');
      s.src = `atlas-${a}.js`;
      s.onload = () => {
        const url = (window.DRLF_ATLASES || [])[a];
        window.DRLF_ATLASES[a] = null;
        s.remove();
        if (url) resolve(url); else reject(new Error(`atlas-${a}.js does not hold an atlas`));
      };
      s.onerror = () => reject(new Error(`atlas-${a}.js is missing beside index.html`));
      document.head.appendChild(s);
    });
  }
  function decode(url, a) {
    return new Promise((resolve, reject) => {
      const img = new Image();
      img.onload = () => resolve(img);
      img.onerror = () => reject(new Error(`atlas-${a}.js does not hold a decodable image`));
      img.src = url;
    });
  }
  // ---- Numbers: a value to show (d decimals; exponents for the very large and small), and the
  // mean and median of sorted times.
  const fmt = (v, d = 3) => (Math.abs(v) < 1e-9 ? (0).toFixed(d)
    : Math.abs(v) >= 1000 || Math.abs(v) < 0.01 ? v.toExponential(2) : v.toFixed(d));
  const fmt3 = (v) => (Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) >= 10 ? v.toFixed(1) : v.toFixed(2));
  const meanMedian = (t) => ({mean: t.reduce((s, v) => s + v, 0) / Math.max(1, t.length),
    median: t.length % 2 ? t[(t.length - 1) / 2] : 0.5 * (t[t.length / 2 - 1] + t[t.length / 2])});

  // The mini-map: the cameras (grey until their atlas is in), where the view is and the
  // aperture's reach, on canvas m.
  function miniMap(m, cameras, loaded, stExtent, st, aperture) {
    const g = m.getContext('2d');
    const W = m.width, H = m.height, pad = 8;
    const span = stExtent.span + 1;
    const k = (Math.min(W, H) - 2 * pad) / span;
    const cx = 0.5 * (stExtent.lo[0] + stExtent.hi[0]), cy = 0.5 * (stExtent.lo[1] + stExtent.hi[1]);
    const at = (st) => [W / 2 + (st[0] - cx) * k, H / 2 + (st[1] - cy) * k];
    g.clearRect(0, 0, W, H);
    g.fillStyle = 'rgba(0,0,0,0.55)';
    g.fillRect(0, 0, W, H);
    const r = Math.max(0.8, Math.min(2, k * 0.25));
    for (const c of cameras) {
      g.fillStyle = loaded[c.atlas] ? '#9ab' : '#445';
      const [x, y] = at(c.st);
      g.fillRect(x - r / 2, y - r / 2, r, r);
    }
    const [x, y] = at(st);
    g.strokeStyle = '#fc4';
    g.beginPath();
    g.ellipse(x, y, Math.max(1.5, aperture.size * k / 2), Math.max(1.5, aperture.size * aperture.aspect * k / 2),
      aperture.angle_deg * Math.PI / 180, 0, 2 * Math.PI);
    g.stroke();
    g.fillStyle = '#fc4';
    g.beginPath();
    g.arc(x, y, 2.5, 0, 2 * Math.PI);
    g.fill();
  }

  return {miniMap, meanMedian, fmt, fmt3, dot3, add3, sub3, scale3, norm3, unit3, cross3, matMul, matVec, inv3, maxAbs,
    cameraFromP, cameraAt, worldFromPixel, forwardOf, apertureParams, atlasUrl, decode};
})();
