// The replay viewer in a real browser (Debian's Chromium, headless, driven by puppeteer-core):
//   node test/viewer-test.mjs --demo DIR --reference PNG [--real DIR] [--update-reference]
// DIR is a replay's output folder (viewer.html, summary.json, geopose-<mode>.bvh) and DIR.log its
// standard output (`make test-viewer` writes both). Checks: the replay printed the page's path last; no
// console error and no request off the page; the joints drawn at three times per mode where this
// file's own BVH forward kinematics puts them; the measures under the timeline equal summary.json's;
// on the demo a screenshot at a fixed frame matches the reference PNG, and the frame 10 later does
// not. The real recording's folder is required under CI=true.
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import puppeteer from 'puppeteer-core';
import { PNG } from 'pngjs';

const args = process.argv.slice(2);
const opt = name => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : null; };
const demoDir = opt('--demo'), realDir = opt('--real'), reference = opt('--reference');
const update = args.includes('--update-reference');
const chromium = process.env.CHROMIUM || '/usr/bin/chromium';

// the screenshot: the demo, streaming, follow camera, at this frame, in a window of this size
const SHOT = { mode: 'streaming', camera: 'follow', frame: 300, shift: 10, width: 960, height: 720 };
// a pixel differs when a channel is off by more than PIXEL_LEVELS; the shot matches when at most
// MAX_DIFFERENT of its pixels differ (the avatar alone covers about 2 % of them)
const PIXEL_LEVELS = 48, MAX_DIFFERENT = 0.002;
// positions are int16 steps of 0.5 mm on the page: a joint is within sqrt(3) * 0.25 mm of the file's
const JOINT_TOLERANCE_M = 0.0005;

let failures = 0, checks = 0;
const started = Date.now();
function check(ok, what) {
  checks++;
  const s = ((Date.now() - started) / 1000).toFixed(1).padStart(5) + ' s ';
  if (!ok) { failures++; console.log(s + 'FAIL ' + what); } else console.log(s + 'ok   ' + what);
}

// ---- an independent BVH reader and forward kinematics ----
function readBvh(file) {
  const text = fs.readFileSync(file, 'utf8'), at = text.indexOf('MOTION');
  const tokens = text.slice(0, at).split(/\s+/).filter(Boolean);
  const nodes = [], stack = [];
  let i = 0, channels = 0;
  while (i < tokens.length) {
    const t = tokens[i++];
    if (t === 'ROOT' || t === 'JOINT') { nodes.push({ name: tokens[i++], parent: stack.length ? stack[stack.length - 1] : -1, channels: [] }); }
    else if (t === 'End') { i++; nodes.push({ name: nodes[stack[stack.length - 1]].name + '/End', parent: stack[stack.length - 1], channels: [] }); }
    else if (t === '{') stack.push(nodes.length - 1);
    else if (t === '}') stack.pop();
    else if (t === 'OFFSET') { nodes[nodes.length - 1].offset = [+tokens[i], +tokens[i + 1], +tokens[i + 2]]; i += 3; }
    else if (t === 'CHANNELS') {
      const n = +tokens[i++], node = nodes[nodes.length - 1];
      node.first = channels;
      for (let k = 0; k < n; k++) node.channels.push(tokens[i++]);
      channels += n;
    }
  }
  // MOTION, Frames: n, Frame Time: s, then one line per frame (parsed when asked for)
  const lines = text.slice(at).split('\n');
  const frames = Number(lines[1].split(':')[1]), frameTime = Number(lines[2].split(':')[1]);
  const rows = lines.slice(3, 3 + frames);
  if (rows.length !== frames) throw new Error(file + ': ' + rows.length + ' motion lines for ' + frames + ' frames');
  return { nodes, frames, frameTime, line: f => rows[f], row: f => rows[f].trim().split(/\s+/).map(Number) };
}

const mul = (a, b) => [0, 1, 2].map(r => [0, 1, 2].map(c => a[r][0] * b[0][c] + a[r][1] * b[1][c] + a[r][2] * b[2][c]));
function axis(ch, deg) {
  const a = (deg * Math.PI) / 180, c = Math.cos(a), s = Math.sin(a);
  if (ch[0] === 'X') return [[1, 0, 0], [0, c, -s], [0, s, c]];
  if (ch[0] === 'Y') return [[c, 0, s], [0, 1, 0], [-s, 0, c]];
  return [[c, -s, 0], [s, c, 0], [0, 0, 1]];
}
function fk(bvh, frame) {
  const row = bvh.row(frame), pos = [], rot = [];
  bvh.nodes.forEach((n, k) => {
    let t = n.offset.slice(), r = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
    n.channels.forEach((ch, c) => {
      const v = row[n.first + c];
      if (ch.endsWith('position')) t['XYZ'.indexOf(ch[0])] = v; else r = mul(r, axis(ch, v));
    });
    if (n.parent < 0) { pos[k] = t; rot[k] = r; return; }
    const p = pos[n.parent], R = rot[n.parent];
    pos[k] = [0, 1, 2].map(a => p[a] + R[a][0] * t[0] + R[a][1] * t[1] + R[a][2] * t[2]);
    rot[k] = mul(R, r);
  });
  return pos;
}

function pngDifference(a, b) {
  if (a.width !== b.width || a.height !== b.height) return 1;
  let different = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const d = Math.max(Math.abs(a.data[i] - b.data[i]), Math.abs(a.data[i + 1] - b.data[i + 1]), Math.abs(a.data[i + 2] - b.data[i + 2]));
    if (d > PIXEL_LEVELS) different++;
  }
  return different / (a.width * a.height);
}

// summary.json rounds each measure to a number of decimals
const SUMMARY_KEYS = {
  foot_contact_fraction: 4, lowest_foot_point_mean_m: 5, head_to_hmd_error_mean_m: 5, head_to_hmd_error_max_m: 5,
  hand_to_controller_error_mean_m: 5, hand_to_controller_error_max_m: 5, standing_frames: 0, foot_contact_fraction_standing: 4,
};

async function testFolder(browser, dir, label, screenshot) {
  const page = await browser.newPage();
  await page.setViewport({ width: SHOT.width, height: SHOT.height, deviceScaleFactor: 1 });
  const url = pathToFileURL(path.resolve(dir, 'viewer.html')).href;
  const errors = [], offPage = [];
  page.on('console', m => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', e => errors.push(String(e)));
  page.on('requestfailed', r => errors.push('request failed: ' + r.url()));
  page.on('request', r => { const u = r.url(); if (u !== url && !u.startsWith('blob:')) offPage.push(u); });
  const t0 = Date.now();
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction('window.geopose && window.geopose.ready', { timeout: 30000 });
  const size = fs.statSync(path.join(dir, 'viewer.html')).size;
  console.log(label + ': viewer.html ' + (size / 1048576).toFixed(1) + ' MiB, ready in ' + ((Date.now() - t0) / 1000).toFixed(1) + ' s');
  const log = path.resolve(dir) + '.log';
  const lines = fs.existsSync(log) ? fs.readFileSync(log, 'utf8').trim().split('\n') : [];
  check(lines.length > 0 && lines[lines.length - 1].startsWith('viewer: ' + path.resolve(dir, 'viewer.html')),
    label + ': the replay printed the viewer\'s path last (' + path.basename(log) + ')');
  const summary = JSON.parse(fs.readFileSync(path.join(dir, 'summary.json'), 'utf8'));
  const modes = await page.evaluate(() => window.geopose.modes);
  check(modes.length > 0 && modes.every(m => summary[m]), label + ': the page has the summary\'s modes (' + modes.join(', ') + ')');

  for (const mode of modes) {
    await page.evaluate(m => window.geopose.setMode(m), mode);
    const bvh = readBvh(summary[mode].bvh);
    const state = await page.evaluate(() => window.geopose.state());
    check(state.frames === bvh.frames && Math.abs(state.rate - 1 / bvh.frameTime) < 1e-6 * state.rate,
      label + ' ' + mode + ': ' + state.frames + ' frames at ' + state.rate + ' Hz, as the BVH');
    const names = await page.evaluate(() => window.geopose.nodes());
    check(names.join() === bvh.nodes.map(n => n.name).join(), label + ' ' + mode + ': the page draws the BVH\'s ' + names.length + ' joints and end sites');
    let worst = 0;
    for (const u of [0.17, 0.5, 0.83]) {
      // a frame unlike both neighbours (a replay clock can repeat a BVH frame), so a page one
      // frame off cannot pass
      let f = Math.max(1, Math.round(u * (bvh.frames - 1)));
      while (f < bvh.frames - 2 && (bvh.line(f) === bvh.line(f - 1) || bvh.line(f) === bvh.line(f + 1))) f++;
      await page.evaluate(k => window.geopose.seek(k), f);
      const drawn = await page.evaluate(() => window.geopose.joints());
      const want = fk(bvh, f);
      for (let j = 0; j < want.length; j++) worst = Math.max(worst, Math.hypot(drawn[j][0] - want[j][0], drawn[j][1] - want[j][1], drawn[j][2] - want[j][2]));
    }
    check(worst <= JOINT_TOLERANCE_M, label + ' ' + mode + ': joints drawn at three frames near 17/50/83 % within ' + (worst * 1000).toFixed(3) + ' mm of the BVH (tolerance ' + JOINT_TOLERANCE_M * 1000 + ' mm)');
    const m = await page.evaluate(() => window.geopose.measures());
    check(m.frames === summary.frames, label + ' ' + mode + ': the timeline has every one of the ' + summary.frames + ' input frames');
    for (const [key, digits] of Object.entries(SUMMARY_KEYS)) {
      const want = summary[mode][key], got = m[key];
      const ok = want === null ? got === null : got !== null && Math.abs(got - want) <= 0.5 * 10 ** -digits + 1e-12;
      check(ok, label + ' ' + mode + ': ' + key + ' ' + got + ' = summary.json ' + want);
    }
  }

  // play, pause and speed work
  await page.evaluate(() => window.geopose.seek(0));
  await page.keyboard.press('Space');
  const playing = await page.waitForFunction('window.geopose.state().frame > 0', { timeout: 20000 }).then(() => true, () => false);
  await page.keyboard.press('Space');
  const played = await page.evaluate(() => window.geopose.state());
  check(playing && !played.playing, label + ': space plays and pauses (stopped at frame ' + played.frame + ')');

  if (screenshot) {
    await page.evaluate(s => { window.geopose.setMode(s.mode); window.geopose.setCamera(s.camera); window.geopose.seek(s.frame); }, SHOT);
    const shot = PNG.sync.read(Buffer.from(await page.screenshot({ type: 'png' })));
    await page.evaluate(s => window.geopose.seek(s.frame + s.shift), SHOT);
    const shifted = PNG.sync.read(Buffer.from(await page.screenshot({ type: 'png' })));
    if (update) {
      fs.writeFileSync(reference, PNG.sync.write(shot, { colorType: 2 }));
      console.log('wrote ' + reference + ' (' + fs.statSync(reference).size + ' bytes)');
    }
    const ref = fs.existsSync(reference) ? PNG.sync.read(fs.readFileSync(reference)) : null;
    check(ref !== null, label + ': the reference ' + reference + ' exists (make test-viewer VIEWER_TEST_ARGS=--update-reference writes it)');
    const same = ref ? pngDifference(shot, ref) : 1, moved = ref ? pngDifference(shifted, ref) : 0;
    check(same <= MAX_DIFFERENT, label + ': frame ' + SHOT.frame + ' matches ' + path.basename(reference) + ' (' + (same * 100).toFixed(3) + ' % of pixels differ, tolerance ' + MAX_DIFFERENT * 100 + ' %)');
    check(moved > MAX_DIFFERENT, label + ': frame ' + (SHOT.frame + SHOT.shift) + ' does not (' + (moved * 100).toFixed(3) + ' % differ)');
  }
  check(errors.length === 0, label + ': no console error' + (errors.length ? ': ' + errors.join(' | ') : ''));
  check(offPage.length === 0, label + ': no request off the page' + (offPage.length ? ': ' + offPage.join(' ') : ''));
  await page.close();
}

if (!demoDir || !reference) { console.error('usage: viewer-test.mjs --demo DIR --reference PNG [--real DIR] [--update-reference]'); process.exit(2); }
if (!fs.existsSync(chromium)) { console.error('Chromium not found at ' + chromium + ' (apt-get install chromium, or set CHROMIUM)'); process.exit(2); }
const browser = await puppeteer.launch({
  executablePath: chromium, headless: true,
  // software WebGL, the same pixels on any machine without a GPU
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu-sandbox', '--font-render-hinting=none'],
});
try {
  await testFolder(browser, demoDir, 'demo', true);
  if (realDir && fs.existsSync(path.join(realDir, 'viewer.html'))) await testFolder(browser, realDir, 'real', false);
  else if (process.env.CI === 'true') check(false, 'the real recording\'s viewer (' + realDir + ') is required under CI=true');
  else console.log('skipped: no page of the real recording in ' + realDir + ' (make test-viewer replays ../shared/recordings/beatsaber-quest2.csv.gz when it is there)');
} finally {
  await browser.close();
}
console.log(checks - failures + ' of ' + checks + ' checks passed');
process.exit(failures ? 1 : 0);
