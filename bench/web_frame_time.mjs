#!/usr/bin/env node
// Frame time of a page written by `drlf export-web`, in headless Chromium with software GL
// (ANGLE on SwiftShader), in real time: the page's own #bench=N mode renders N frames back to
// back and times them with requestAnimationFrame; this script opens it and waits for the result
// over the DevTools protocol on a pipe (no npm package, no network). A measurement, not a test.
//
//   node bench/web_frame_time.mjs DIR [FRAMES] [WIDTHxHEIGHT] [VIEW.json]
//
// Prints one JSON line: {"page", "frames", "frame_ms_mean", "stats", "chromium"}.
import {spawn} from 'node:child_process';
import {mkdtempSync, readFileSync, rmSync} from 'node:fs';
import {tmpdir} from 'node:os';
import {join, resolve} from 'node:path';

const [dir, framesArg = '60', windowArg = '1200x900', viewFile] = process.argv.slice(2);
if (!dir) {
  console.error('usage: node bench/web_frame_time.mjs DIR [FRAMES] [WIDTHxHEIGHT] [VIEW.json]');
  process.exit(2);
}
const chromium = process.env.DRLF_CHROMIUM || '/usr/bin/chromium';
let hash = `#bench=${Number(framesArg) | 0}`;
if (viewFile) hash += '&view=' + encodeURIComponent(readFileSync(viewFile, 'utf8'));
const url = 'file://' + resolve(dir, 'index.html') + hash;
const profile = mkdtempSync(join(tmpdir(), 'drlf-web-bench-'));
const [w, h] = windowArg.split('x');
const browser = spawn(chromium, [
  '--headless', '--no-sandbox', '--use-gl=angle', '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader', '--hide-scrollbars', '--force-device-scale-factor=1',
  `--window-size=${w},${h}`, `--user-data-dir=${profile}`, '--remote-debugging-pipe',
  'about:blank'], {stdio: ['ignore', 'ignore', 'ignore', 'pipe', 'pipe']});

// The DevTools protocol over fds 3 (to the browser) and 4 (from it), NUL-delimited JSON.
const toBrowser = browser.stdio[3], fromBrowser = browser.stdio[4];
let nextId = 1, buffer = '';
const waiting = new Map();
fromBrowser.on('data', (chunk) => {
  buffer += chunk.toString();
  let end;
  while ((end = buffer.indexOf('\0')) >= 0) {
    const msg = JSON.parse(buffer.slice(0, end));
    buffer = buffer.slice(end + 1);
    if (msg.id && waiting.has(msg.id)) {
      waiting.get(msg.id)(msg);
      waiting.delete(msg.id);
    }
  }
});
function send(method, params = {}, sessionId) {
  const id = nextId++;
  toBrowser.write(JSON.stringify({id, method, params, ...(sessionId ? {sessionId} : {})}) + '\0');
  return new Promise((res, rej) => waiting.set(id, (m) => (m.error ? rej(new Error(m.error.message)) : res(m.result))));
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const timer = setTimeout(() => { console.error('web_frame_time: timed out'); browser.kill(); process.exit(1); }, 300000);
try {
  const {targetId} = await send('Target.createTarget', {url});
  const {sessionId} = await send('Target.attachToTarget', {targetId, flatten: true});
  const read = async (expr) =>
    (await send('Runtime.evaluate', {expression: expr, returnByValue: true}, sessionId)).result.value;
  let state = '';
  for (;;) {
    await sleep(500);
    state = await read('document.body && document.body.dataset.frameMs ? "done" : (document.body ? document.body.dataset.state : "")');
    if (state === 'done' || state === 'no-webgl2' || state === 'error') break;
  }
  const stats = await read('document.getElementById("stats").textContent');
  const ms = await read('Number(document.body.dataset.frameMs)');
  const version = (await send('Browser.getVersion')).product;
  console.log(JSON.stringify({page: url.split('#')[0], frames: Number(framesArg), state,
    frame_ms_mean: ms, stats, chromium: version}));
  await send('Browser.close').catch(() => {});
} finally {
  clearTimeout(timer);
  const exited = new Promise((r) => browser.once('exit', r));
  if (browser.exitCode === null) browser.kill();
  await Promise.race([exited, sleep(5000)]);
  rmSync(profile, {recursive: true, force: true, maxRetries: 5, retryDelay: 200});
}
