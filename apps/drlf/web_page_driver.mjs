// Drives the exported web page in headless Chromium through the DevTools protocol, for
// web_page_test.cc: scripted clicks, drags, touches, keys, viewports, throttled loading and
// screenshots, with nothing to install (Node's own modules; the protocol goes over Chromium's
// --remote-debugging-pipe, file descriptors 3 and 4, so no WebSocket client is needed).
//
//   node web_page_driver.mjs SCRIPT.json  ->  one JSON line on stdout: {"results": [...], "log": [...]}
//
// SCRIPT: {chromium, url | serve (a folder, served over http on localhost; url then is the path
// in it, "index.html#..."), width, height, dpr, mobile, touch, throttle_bytes_per_s, out (folder
// for screenshots and downloads), timeout_s, steps}. Each step is one of
//   {"eval": "expression"}             its value (awaited) goes into results
//   {"wait": "expression", "ms": N}    polls until the expression is truthy (fails after N ms)
//   {"click": [x, y]}  {"drag": [x0, y0, x1, y1, steps]}   mouse, CSS pixels of the viewport
//   {"touch": [[type, [[x, y], ...]], ...]}  type start, move, end (touch points)
//   {"key": "ArrowRight", "count": N, "shift": bool}
//   {"shot": "name"}                    out/name.png, the viewport
//   {"sleep": ms}
// A failed step stops the script: results get {"error": ...} and the exit status is 1.
import {spawn} from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import os from 'node:os';
import path from 'node:path';

const script = JSON.parse(fs.readFileSync(process.argv[2], 'utf8'));
const results = [], log = [];
const out = script.out || '.';
fs.mkdirSync(out, {recursive: true});

function serve(root, bytesPerS) {
  const types = {'.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css',
    '.json': 'application/json', '.png': 'image/png'};
  const server = http.createServer((req, res) => {
    const p = path.join(root, decodeURIComponent(new URL(req.url, 'http://x').pathname));
    if (!p.startsWith(root) || !fs.existsSync(p) || fs.statSync(p).isDirectory()) {
      res.writeHead(404);
      res.end();
      return;
    }
    const data = fs.readFileSync(p);
    res.writeHead(200, {'Content-Type': types[path.extname(p)] || 'application/octet-stream',
      'Content-Length': data.length, 'Cache-Control': 'no-store'});
    if (!bytesPerS) { res.end(data); return; }
    // A slow link, paced by the server (the protocol's throttling does not reach every loader).
    const chunk = Math.max(1024, Math.round(bytesPerS / 20));
    let at = 0;
    const tick = () => {
      if (at >= data.length) { res.end(); return; }
      res.write(data.subarray(at, at + chunk));
      at += chunk;
      setTimeout(tick, 50);
    };
    tick();
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve(server)));
}

const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'drlf-web-'));
const args = ['--headless', '--no-sandbox', '--use-gl=angle', '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader', '--remote-debugging-pipe', '--no-first-run',
  '--disable-extensions', '--hide-scrollbars', '--mute-audio', `--user-data-dir=${profile}`,
  `--window-size=${script.width || 800},${script.height || 600}`, ...(script.flags || [])];
const chrome = spawn(script.chromium || '/usr/bin/chromium', args,
  {stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe']});
chrome.stderr.on('data', () => {});
const toChrome = chrome.stdio[3], fromChrome = chrome.stdio[4];
let nextId = 1, sessionId = null, buffered = '';
const waiting = new Map(), listeners = [];
fromChrome.on('data', (d) => {
  buffered += d.toString('utf8');
  let z;
  while ((z = buffered.indexOf('\0')) >= 0) {
    const msg = JSON.parse(buffered.slice(0, z));
    buffered = buffered.slice(z + 1);
    if (msg.id && waiting.has(msg.id)) {
      const {resolve, reject} = waiting.get(msg.id);
      waiting.delete(msg.id);
      if (msg.error) reject(new Error(msg.error.message)); else resolve(msg.result);
    } else if (msg.method) for (const l of listeners) l(msg);
  }
});
function send(method, params = {}, toPage = true) {
  const id = nextId++;
  const msg = {id, method, params};
  if (toPage && sessionId) msg.sessionId = sessionId;
  toChrome.write(JSON.stringify(msg) + '\0');
  return new Promise((resolve, reject) => waiting.set(id, {resolve, reject}));
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function evaluate(expression) {
  const r = await send('Runtime.evaluate', {expression, awaitPromise: true, returnByValue: true});
  if (r.exceptionDetails)
    throw new Error(`${expression}: ${r.exceptionDetails.exception?.description || r.exceptionDetails.text}`);
  return r.result.value;
}
async function mouse(type, x, y, buttons) {
  await send('Input.dispatchMouseEvent', {type, x, y, button: 'left', buttons, clickCount: 1});
}

async function run() {
  let server = null, url = script.url;
  if (script.serve) {
    server = await serve(path.resolve(script.serve), script.throttle_bytes_per_s || 0);
    url = `http://127.0.0.1:${server.address().port}/${script.url}`;
  }
  const {targetId} = await send('Target.createTarget', {url: 'about:blank'}, false);
  ({sessionId} = await send('Target.attachToTarget', {targetId, flatten: true}, false));
  listeners.push((m) => {
    if (m.method === 'Runtime.consoleAPICalled')
      log.push(m.params.args.map((a) => a.value ?? a.description).join(' '));
    if (m.method === 'Runtime.exceptionThrown') log.push('exception: ' + JSON.stringify(m.params.exceptionDetails.exception?.description || m.params.exceptionDetails.text));
  });
  await send('Runtime.enable');
  await send('Page.enable');
  await send('Emulation.setDeviceMetricsOverride', {width: script.width || 800,
    height: script.height || 600, deviceScaleFactor: script.dpr || 1, mobile: !!script.mobile});
  if (script.touch) await send('Emulation.setTouchEmulationEnabled', {enabled: true, maxTouchPoints: 5});
  await send('Browser.setDownloadBehavior', {behavior: 'allow', downloadPath: path.resolve(out)}, false);
  await send('Page.navigate', {url});
  for (const step of script.steps) {
    if ('eval' in step) results.push(await evaluate(step.eval));
    else if ('wait' in step) {
      const end = Date.now() + (step.ms || 60000);
      for (;;) {
        let v = null;
        try { v = await evaluate(step.wait); } catch (e) { v = null; }
        if (v) break;
        if (Date.now() > end) throw new Error(`timed out waiting for ${step.wait}`);
        await sleep(50);
      }
    } else if ('click' in step) {
      const [x, y] = step.click;
      await mouse('mouseMoved', x, y, 0);
      await mouse('mousePressed', x, y, 1);
      await mouse('mouseReleased', x, y, 0);
    } else if ('drag' in step) {
      const [x0, y0, x1, y1, n = 10] = step.drag;
      await mouse('mouseMoved', x0, y0, 0);
      await mouse('mousePressed', x0, y0, 1);
      for (let k = 1; k <= n; ++k)
        await mouse('mouseMoved', x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n, 1);
      await mouse('mouseReleased', x1, y1, 0);
    } else if ('touch' in step) {
      for (const [type, points] of step.touch) {
        const t = {start: 'touchStart', move: 'touchMove', end: 'touchEnd'}[type];
        await send('Input.dispatchTouchEvent', {type: t,
          touchPoints: points.map(([x, y], id) => ({x, y, id}))});
      }
    } else if ('key' in step) {
      const key = step.key;
      const codes = {ArrowLeft: 37, ArrowUp: 38, ArrowRight: 39, ArrowDown: 40, Enter: 13,
        PageUp: 33, PageDown: 34, Home: 36, End: 35, Tab: 9, Escape: 27};
      const vk = codes[key] || key.toUpperCase().charCodeAt(0);
      const text = key.length === 1 ? key : key === 'Enter' ? '\r' : undefined;
      for (let i = 0; i < (step.count || 1); ++i) {
        await send('Input.dispatchKeyEvent', {type: text ? 'keyDown' : 'rawKeyDown', key,
          code: key.length === 1 ? `Key${key.toUpperCase()}` : key, windowsVirtualKeyCode: vk,
          text, modifiers: step.shift ? 8 : 0});
        await send('Input.dispatchKeyEvent', {type: 'keyUp', key, windowsVirtualKeyCode: vk,
          modifiers: step.shift ? 8 : 0});
      }
    } else if ('shot' in step) {
      const r = await send('Page.captureScreenshot', {format: 'png'});
      fs.writeFileSync(path.join(out, step.shot + '.png'), Buffer.from(r.data, 'base64'));
    } else if ('sleep' in step) await sleep(step.sleep);
    else throw new Error('unknown step ' + JSON.stringify(step));
  }
  if (server) server.close();
}

const timer = setTimeout(() => {
  results.push({error: `timed out after ${script.timeout_s || 120} s`});
  finish(1);
}, 1000 * (script.timeout_s || 120));
function finish(status) {
  clearTimeout(timer);
  process.stdout.write(JSON.stringify({results, log}) + '\n');
  try { chrome.kill('SIGKILL'); } catch (e) { /* gone */ }
  try { fs.rmSync(profile, {recursive: true, force: true}); } catch (e) { /* busy */ }
  process.exit(status);
}
run().then(() => finish(0), (e) => { results.push({error: String(e.message || e)}); finish(1); });
