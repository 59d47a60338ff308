// The replay viewer: the avatar of each mode as its BVH has it, the trackers as the driver saw them,
// the eye and wrist targets, the ground truth when there is one, and a timeline of the per-frame
// measures. The data are right-handed like the BVH (Unity's z negated), positions in int16 steps.
import * as THREE from 'three';

const data = JSON.parse(document.getElementById('geopose-data').textContent);
// the page's text is tens of MiB for a long replay: once decoded it is not needed again
for (const id of ['geopose-data', 'three-core', 'three-module', 'viewer-src']) document.getElementById(id).remove();
const step = data.positionStep, missing = data.missing, unit = data.rotationStep;

function bytes(b64) {
  const s = atob(b64), a = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) a[i] = s.charCodeAt(i);
  return a.buffer;
}

const modes = {};
for (const [name, m] of Object.entries(data.modes)) {
  const s = m.series;
  modes[name] = {
    name, rate: m.rate, frames: m.frames, nodes: m.nodes,
    bones: new Int16Array(bytes(m.bones)),
    trackers: new Int16Array(bytes(m.trackers)),
    truth: m.truth ? new Int16Array(bytes(m.truth)) : null,
    series: {
      t: new Float64Array(bytes(s.t)),
      leftSole: new Float64Array(bytes(s.leftSole)), rightSole: new Float64Array(bytes(s.rightSole)),
      eyeError: new Float64Array(bytes(s.eyeError)),
      leftHandError: new Float64Array(bytes(s.leftHandError)), rightHandError: new Float64Array(bytes(s.rightHandError)),
      standing: new Uint8Array(bytes(s.standing)),
    },
  };
}
const modeNames = Object.keys(modes);
const TRACKER_VALUES = data.trackerValues;

// ---- per-frame measures, summed the way summary.json sums them ----
function measures(m) {
  const s = m.series, n = s.t.length, cd = data.contactDistance;
  let finite = 0, contact = 0, lowest = 0, eyeN = 0, eyeSum = 0, eyeMax = 0, handN = 0, handSum = 0, handMax = 0;
  let standing = 0, standingContact = 0, lifts = 0;
  for (let i = 0; i < n; i++) {
    const l = s.leftSole[i], r = s.rightSole[i];
    if (!Number.isNaN(l)) {
      finite++;
      const low = Math.min(l, r);
      lowest += low;
      if (Math.abs(low) <= cd) contact++;
      if (s.standing[i]) {
        standing++;
        if (Math.abs(low) <= cd) standingContact++;
        if (i > 0 && liftAt(s, i, cd)) lifts++;
      }
    }
    const e = s.eyeError[i];
    if (!Number.isNaN(e)) { eyeN++; eyeSum += e; eyeMax = Math.max(eyeMax, e); }
    for (const h of [s.leftHandError[i], s.rightHandError[i]])
      if (!Number.isNaN(h)) { handN++; handSum += h; handMax = Math.max(handMax, h); }
  }
  const mean = (a, k) => (k > 0 ? a / k : null);
  const standingSeconds = standing / Math.max(1e-9, n / Math.max(1e-9, s.t[n - 1] - s.t[0]));
  return {
    frames: n,
    foot_contact_fraction: mean(contact, finite),
    lowest_foot_point_mean_m: mean(lowest, finite),
    head_to_hmd_error_mean_m: mean(eyeSum, eyeN),
    head_to_hmd_error_max_m: eyeN > 0 ? eyeMax : null,
    hand_to_controller_error_mean_m: mean(handSum, handN),
    hand_to_controller_error_max_m: handN > 0 ? handMax : null,
    standing_frames: standing,
    foot_contact_fraction_standing: mean(standingContact, standing),
    foot_lifts_standing: lifts,
    foot_lifts_standing_per_minute: standing > 0 ? lifts / (standingSeconds / 60) : null,
  };
}

// a foot that was on the floor leaves it while the player stands
function liftAt(s, i, cd) {
  if (!s.standing[i]) return false;
  const on = (a, k) => Math.abs(a[k]) <= cd;
  return (on(s.leftSole, i - 1) && !on(s.leftSole, i)) || (on(s.rightSole, i - 1) && !on(s.rightSole, i));
}

// ---- the scene ----
const view = document.getElementById('view');
const message = document.getElementById('message');
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
} catch (e) {
  message.style.display = 'flex';
  message.textContent = 'this browser has no WebGL: ' + e.message;
  throw e;
}
renderer.setPixelRatio(1);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xdfe3e8);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8899aa, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(2, 5, 3);
scene.add(sun);
const floor = data.floor;
// the floor grid in 0.5 m segments: long lines that cross the near plane go missing in some
// software renderers when the camera looks down (first person)
function floorGrid(half, spacing) {
  const p = [], c = [], minor = new THREE.Color(0xb0b6bd), major = new THREE.Color(0x777777);
  for (let k = -half; k <= half + 1e-9; k += spacing) {
    const col = Math.abs(k) < 1e-9 ? major : minor;
    for (let a = -half; a < half - 1e-9; a += spacing) {
      p.push(k, floor, a, k, floor, a + spacing, a, floor, k, a + spacing, floor, k);
      for (let n = 0; n < 4; n++) c.push(col.r, col.g, col.b);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(p, 3));
  g.setAttribute('color', new THREE.Float32BufferAttribute(c, 3));
  return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true }));
}
scene.add(floorGrid(20, 0.5));
const camera = new THREE.PerspectiveCamera(45, 1, 0.03, 200);

const sphere = new THREE.SphereGeometry(1, 14, 10);
const cylinder = new THREE.CylinderGeometry(1, 1, 1, 10);
cylinder.translate(0, 0.5, 0);
const box = new THREE.BoxGeometry(1, 1, 1);
const up = new THREE.Vector3(0, 1, 0);

// a stick figure: joints as spheres, bones as cylinders from each parent
class Figure {
  constructor(parents, color, radius) {
    this.parents = parents;
    this.group = new THREE.Group();
    const mat = new THREE.MeshLambertMaterial({ color });
    this.joints = parents.map(() => { const j = new THREE.Mesh(sphere, mat); j.scale.setScalar(radius * 1.5); this.group.add(j); return j; });
    this.links = parents.map(p => {
      if (p < 0) return null;
      const b = new THREE.Mesh(cylinder, mat); this.group.add(b); b.userData.radius = radius; return b;
    });
    scene.add(this.group);
  }
  // positions: int16 array, first: index of the frame's first value, offset: added (metres)
  set(values, first, offset) {
    const n = this.parents.length;
    if (values[first] === missing) { this.group.visible = false; return; }
    this.group.visible = true;
    for (let j = 0; j < n; j++) {
      const k = first + 3 * j;
      this.joints[j].position.set(values[k] * step + offset.x, values[k + 1] * step + offset.y, values[k + 2] * step + offset.z);
    }
    const d = new THREE.Vector3();
    for (let j = 0; j < n; j++) {
      const b = this.links[j];
      if (!b) continue;
      const a = this.joints[this.parents[j]].position, c = this.joints[j].position;
      d.subVectors(c, a);
      const len = d.length();
      b.position.copy(a);
      b.quaternion.setFromUnitVectors(up, len > 1e-6 ? d.divideScalar(len) : up);
      b.scale.set(b.userData.radius, Math.max(len, 1e-6), b.userData.radius);
    }
  }
}

function device(size, color) {
  const m = new THREE.Mesh(box, new THREE.MeshLambertMaterial({ color }));
  m.scale.set(...size);
  scene.add(m);
  return m;
}
const hmd = device([0.17, 0.10, 0.11], 0x333a44);
const left = device([0.045, 0.045, 0.13], 0x2e8b57);
const right = device([0.045, 0.045, 0.13], 0x7b3fa0);
const devices = [hmd, left, right];
function marker(color) {
  const m = new THREE.Mesh(sphere, new THREE.MeshBasicMaterial({ color, wireframe: true }));
  m.scale.setScalar(0.03);
  scene.add(m);
  return m;
}
const targets = [marker(0xd62728), marker(0x2e8b57), marker(0x7b3fa0)];

let mode = modes[modeNames[0]];
let avatar = null;
const truthParents = data.truthParents;
const truthFigure = modeNames.some(n => modes[n].truth) ? new Figure(truthParents, 0x3a6fd8, 0.012) : null;
const avatars = {};
for (const n of modeNames) {
  avatars[n] = new Figure(modes[n].nodes.map(x => x.parent), 0xe07b24, 0.018);
  avatars[n].group.visible = false;
}

// ---- framing: the motion's middle and the player's first heading ----
function framing(m) {
  const b = m.bones, per = m.nodes.length * 3;
  let x = 0, z = 0, k = 0, r = 0;
  for (let f = 0; f < m.frames; f += Math.max(1, Math.floor(m.frames / 500))) { x += b[f * per]; z += b[f * per + 2]; k++; }
  x = (x / Math.max(1, k)) * step; z = (z / Math.max(1, k)) * step;
  for (let f = 0; f < m.frames; f += Math.max(1, Math.floor(m.frames / 500)))
    r = Math.max(r, Math.hypot(b[f * per] * step - x, b[f * per + 2] * step - z));
  const facing = new THREE.Vector3(0, 0, 1);
  for (let f = 0; f < m.frames; f++) {
    const t = m.trackers, i = f * TRACKER_VALUES;
    if (t[i] === missing) continue;
    const q = new THREE.Quaternion(t[i + 3] * unit, t[i + 4] * unit, t[i + 5] * unit, t[i + 6] * unit).normalize();
    const fwd = new THREE.Vector3(0, 0, -1).applyQuaternion(q);
    fwd.y = 0;
    if (fwd.lengthSq() > 1e-4) { facing.copy(fwd.normalize()); break; }
  }
  return { centre: new THREE.Vector3(x, floor + 0.95, z), radius: r, facing };
}

let frame = 0, playing = false, speed = 1, cameraName = 'front', truthPlace = 'beside', clockTime = 0, framed = null;
const ui = id => document.getElementById(id);

function truthOffset(f) {
  if (truthPlace !== 'beside') return new THREE.Vector3();
  const side = new THREE.Vector3().crossVectors(up, f.facing).normalize();
  return side.multiplyScalar(-1.0);
}

function show(k) {
  frame = Math.max(0, Math.min(mode.frames - 1, k | 0));
  const per = mode.nodes.length * 3;
  avatar.set(mode.bones, frame * per, new THREE.Vector3());
  const t = mode.trackers, i = frame * TRACKER_VALUES;
  devices.forEach((d, n) => {
    const a = i + 7 * n;
    d.visible = t[a] !== missing;
    if (!d.visible) return;
    d.position.set(t[a] * step, t[a + 1] * step, t[a + 2] * step);
    d.quaternion.set(t[a + 3] * unit, t[a + 4] * unit, t[a + 5] * unit, t[a + 6] * unit).normalize();
  });
  targets.forEach((m, n) => {
    const a = i + 21 + 3 * n;
    m.visible = t[a] !== missing;
    if (m.visible) m.position.set(t[a] * step, t[a + 1] * step, t[a + 2] * step);
  });
  if (truthFigure) {
    if (mode.truth && truthPlace !== 'hidden') truthFigure.set(mode.truth, frame * truthParents.length * 3, truthOffset(framed));
    else truthFigure.group.visible = false;
  }
  place();
  drawCursor();
  const at = seriesIndex(frame / mode.rate), s = mode.series;
  const cm = v => (Number.isNaN(v) ? '-' : (v * 100).toFixed(1));
  ui('clock').textContent = 'frame ' + frame + ' / ' + (mode.frames - 1) + ', ' + (frame / mode.rate).toFixed(2) + ' s';
  ui('now').textContent = 'soles ' + cm(s.leftSole[at]) + ' / ' + cm(s.rightSole[at]) + ' cm, eyes ' + cm(s.eyeError[at]) +
    ' cm, hands ' + cm(s.leftHandError[at]) + ' / ' + cm(s.rightHandError[at]) + ' cm' + (s.standing[at] ? ', standing' : '');
  renderer.render(scene, camera);
}

function place() {
  const f = framed, per = mode.nodes.length * 3, b = mode.bones, k = frame * per;
  const hips = new THREE.Vector3(b[k] * step, b[k + 1] * step, b[k + 2] * step);
  const dist = Math.max(3.5, f.radius * 1.6 + 2.5);
  const side = new THREE.Vector3().crossVectors(up, f.facing).normalize();
  if (cameraName === 'first' && mode.trackers[frame * TRACKER_VALUES] !== missing) {
    camera.position.copy(hmd.position);
    camera.quaternion.copy(hmd.quaternion);
    hmd.visible = false;
    return;
  }
  let at = f.centre, from;
  if (cameraName === 'side') from = at.clone().addScaledVector(side, dist);
  else if (cameraName === 'follow') {
    at = new THREE.Vector3(hips.x, floor + 0.9, hips.z);
    from = at.clone().addScaledVector(f.facing, 2.6).addScaledVector(side, 1.4);
  } else from = at.clone().addScaledVector(f.facing, dist);
  from.y = floor + 1.5;
  camera.position.copy(from);
  camera.lookAt(at);
}

// ---- the timeline: min-max of each pixel column, so any length costs the same to draw ----
const timeline = ui('timeline');
// software canvases: the min-max paths of a long replay rasterize slowly through a software GPU
// (seconds per cursor move in headless Chromium), and fast enough on the CPU everywhere
const soft = { willReadFrequently: true };
let background = null;
const lanes = [
  { label: 'sole height (cm)', series: [['leftSole', '#2e8b57'], ['rightSole', '#7b3fa0']], lo: -0.05, hi: 0.25 },
  { label: 'error (cm)', series: [['eyeError', '#d62728'], ['leftHandError', '#2e8b57'], ['rightHandError', '#7b3fa0']], lo: 0, hi: null },
];

function seriesIndex(time) {
  const t = mode.series.t;
  let lo = 0, hi = t.length - 1;
  while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (t[mid] <= time + 1e-9) lo = mid; else hi = mid - 1; }
  return lo;
}

function drawBackground() {
  const w = timeline.clientWidth, h = timeline.clientHeight;
  timeline.width = w; timeline.height = h;
  background = document.createElement('canvas');
  background.width = w; background.height = h;
  const g = background.getContext('2d', soft), s = mode.series, n = s.t.length;
  const duration = Math.max(1e-9, (mode.frames - 1) / mode.rate), x = t => (t / duration) * (w - 1);
  const col = i => Math.max(0, Math.min(w - 1, Math.floor(x(s.t[i]))));
  g.fillStyle = '#fff'; g.fillRect(0, 0, w, h);
  // standing shading
  g.fillStyle = '#e9efe6';
  for (let i = 0; i < n; i++) if (s.standing[i]) g.fillRect(col(i), 0, 1, h);
  const laneH = h / lanes.length;
  lanes.forEach((lane, li) => {
    const top = li * laneH + 4, height = laneH - 10;
    let hi = lane.hi;
    if (hi === null) {
      const v = [];
      for (const [key] of lane.series) for (const y of s[key]) if (!Number.isNaN(y)) v.push(y);
      v.sort((a, b) => a - b);
      hi = Math.max(0.02, (v.length ? v[Math.floor(0.995 * (v.length - 1))] : 0) * 1.2);
    }
    const y = v => top + height * (1 - (Math.max(lane.lo, Math.min(hi, v)) - lane.lo) / (hi - lane.lo));
    g.strokeStyle = '#ccc'; g.beginPath(); g.moveTo(0, y(0) + 0.5); g.lineTo(w, y(0) + 0.5); g.stroke();
    for (const [key, color] of lane.series) {
      // per column: the lowest and highest value, and whether it had frames at all (NaN ones break the line)
      const lo = new Float64Array(w).fill(Infinity), up = new Float64Array(w).fill(-Infinity), had = new Uint8Array(w), a = s[key];
      for (let i = 0; i < n; i++) {
        const v = a[i], c = col(i);
        had[c] = 1;
        if (Number.isNaN(v)) continue;
        if (v < lo[c]) lo[c] = v;
        if (v > up[c]) up[c] = v;
      }
      g.strokeStyle = color; g.lineWidth = 1; g.beginPath();
      let open = false;
      for (let c = 0; c < w; c++) {
        if (!had[c]) continue;
        if (lo[c] === Infinity) { open = false; continue; }
        if (!open) g.moveTo(c + 0.5, y(up[c])); else g.lineTo(c + 0.5, y(up[c]));
        g.lineTo(c + 0.5, y(lo[c]));
        open = true;
      }
      g.stroke();
    }
    g.fillStyle = '#555'; g.font = '11px sans-serif';
    g.fillText(lane.label + ', top ' + (hi * 100).toFixed(1), 4, top + 10);
  });
  // a marker where a foot lifts while the player stands
  g.fillStyle = '#d62728';
  for (let i = 1; i < n; i++) if (liftAt(s, i, data.contactDistance)) { const c = col(i); g.fillRect(c - 1, 0, 3, 6); }
}

function drawCursor() {
  if (!background) return;
  const g = timeline.getContext('2d', soft), w = timeline.width;
  g.drawImage(background, 0, 0);
  const c = Math.round((frame / Math.max(1, mode.frames - 1)) * (w - 1)) + 0.5;
  g.strokeStyle = '#000'; g.lineWidth = 1; g.beginPath(); g.moveTo(c, 0); g.lineTo(c, timeline.height); g.stroke();
}

function seekFromPointer(e) {
  const r = timeline.getBoundingClientRect();
  const u = Math.max(0, Math.min(1, (e.clientX - r.left) / Math.max(1, r.width - 1)));
  playing = false; ui('play').textContent = 'play';
  show(Math.round(u * (mode.frames - 1)));
  clockTime = frame / mode.rate;
}
timeline.addEventListener('pointerdown', e => { timeline.setPointerCapture(e.pointerId); seekFromPointer(e); });
timeline.addEventListener('pointermove', e => { if (e.buttons & 1) seekFromPointer(e); });

// ---- the measures under the timeline ----
const fmtCm = v => (v === null ? '-' : (v * 100).toFixed(2) + ' cm');
const fmtPct = v => (v === null ? '-' : (v * 100).toFixed(2) + ' %');
function table() {
  const m = measures(mode);
  const rows = [
    ['foot contact (lower sole within ' + data.contactDistance * 100 + ' cm)', fmtPct(m.foot_contact_fraction)],
    ['lower sole above the floor, mean', fmtCm(m.lowest_foot_point_mean_m)],
    ['eyes to the HMD, mean / max', fmtCm(m.head_to_hmd_error_mean_m) + ' / ' + fmtCm(m.head_to_hmd_error_max_m)],
    ['hands to their wrist targets, mean / max', fmtCm(m.hand_to_controller_error_mean_m) + ' / ' + fmtCm(m.hand_to_controller_error_max_m)],
    ['standing frames (shaded)', String(m.standing_frames)],
    ['foot contact while standing', fmtPct(m.foot_contact_fraction_standing)],
    ['foot lifts while standing (red marks)', m.foot_lifts_standing + (m.foot_lifts_standing_per_minute === null ? '' : ' (' + m.foot_lifts_standing_per_minute.toFixed(1) + ' a minute standing)')],
  ];
  ui('measures').innerHTML = '';
  for (const [k, v] of rows) {
    const tr = document.createElement('tr');
    const a = document.createElement('td'); a.textContent = k;
    const b = document.createElement('td'); b.className = 'n'; b.textContent = v;
    tr.append(a, b); ui('measures').append(tr);
  }
  const now = document.createElement('tr');
  const c = document.createElement('td'); c.textContent = 'at the cursor';
  const d = document.createElement('td'); d.id = 'now';
  now.append(c, d); ui('measures').append(now);
  const key = (color, text) => '<span class="key" style="background:' + color + '"></span>' + text + ' &nbsp; ';
  ui('legend').innerHTML = key('#2e8b57', 'left') + key('#7b3fa0', 'right') + key('#d62728', 'eyes to HMD / a foot lifts while standing') +
    key('#e9efe6', 'standing');
}

// ---- controls ----
function setMode(name) {
  if (!modes[name]) throw new Error('no mode ' + name);
  const keep = frame / (mode ? mode.rate : 1);
  mode = modes[name];
  for (const n of modeNames) avatars[n].group.visible = n === name;
  avatar = avatars[name];
  framed = framing(mode);
  ui('mode').value = name;
  ui('mode-name').textContent = name;
  table();
  drawBackground();
  show(Math.round(keep * mode.rate));
}

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, true);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
  drawBackground();
  show(frame);
}

ui('file').textContent = data.file;
ui('backend').textContent = data.backend;
for (const n of modeNames) { const o = document.createElement('option'); o.value = o.textContent = n; ui('mode').append(o); }
ui('truth-control').style.display = truthFigure ? '' : 'none';
ui('mode').addEventListener('change', e => setMode(e.target.value));
ui('camera').addEventListener('change', e => { cameraName = e.target.value; show(frame); });
ui('truth').addEventListener('change', e => { truthPlace = e.target.value; show(frame); });
ui('speed').addEventListener('input', e => { speed = Number(e.target.value); ui('speed-value').textContent = speed.toFixed(1) + 'x'; });
function toggle() {
  playing = !playing;
  if (playing && frame >= mode.frames - 1) show(0);
  clockTime = frame / mode.rate;
  ui('play').textContent = playing ? 'pause' : 'play';
}
function stepBy(d) { playing = false; ui('play').textContent = 'play'; show(frame + d); clockTime = frame / mode.rate; }
ui('play').addEventListener('click', toggle);
ui('back').addEventListener('click', () => stepBy(-1));
ui('forward').addEventListener('click', () => stepBy(1));
window.addEventListener('keydown', e => {
  if (e.target.tagName === 'SELECT' || e.target.tagName === 'INPUT') return;
  if (e.key === ' ') { e.preventDefault(); toggle(); }
  else if (e.key === 'ArrowLeft') stepBy(-1);
  else if (e.key === 'ArrowRight') stepBy(1);
});
window.addEventListener('resize', resize);

let last = null;
function tick(now) {
  if (playing && last !== null) {
    clockTime += ((now - last) / 1000) * speed;
    if (clockTime * mode.rate >= mode.frames - 1) { clockTime = (mode.frames - 1) / mode.rate; playing = false; ui('play').textContent = 'play'; }
    show(Math.floor(clockTime * mode.rate + 1e-6));
  }
  last = now;
  requestAnimationFrame(tick);
}

const first = modes[modeNames[0]];
ui('facts').textContent = first.frames + ' frames at ' + first.rate + ' Hz (' + ((first.frames - 1) / first.rate).toFixed(1) + ' s)' +
  (truthFigure ? ', ground truth in blue' : '');
setMode(modeNames[0]);
resize();
requestAnimationFrame(tick);

// The page's state for its browser test (and for anyone scripting it).
window.geopose = {
  modes: modeNames,
  setMode, setCamera: n => { cameraName = n; ui('camera').value = n; show(frame); },
  setTruth: v => { truthPlace = v; ui('truth').value = v; show(frame); },
  seek: k => { playing = false; ui('play').textContent = 'play'; show(k); clockTime = frame / mode.rate; },
  state: () => ({
    mode: mode.name, frame, frames: mode.frames, rate: mode.rate, playing, speed, camera: cameraName,
    eye: camera.position.toArray(), gaze: camera.getWorldDirection(new THREE.Vector3()).toArray(),
  }),
  nodes: () => mode.nodes.map(n => n.name),
  // where the avatar's joints are drawn now (the spheres' positions)
  joints: () => avatar.joints.map(j => [j.position.x, j.position.y, j.position.z]),
  measures: () => measures(mode),
  ready: true,
};
