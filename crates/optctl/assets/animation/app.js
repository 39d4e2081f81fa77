// optctl animation page: places the links at the poses computed by optctl (forward
// kinematics at every frame), draws the reference pose as a translucent ghost, the path of
// the last body, and time-series charts with a cursor that follows the 3D view.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { STLLoader } from 'three/addons/loaders/STLLoader.js';
import { OBJLoader } from 'three/addons/loaders/OBJLoader.js';
import { ColladaLoader } from 'three/addons/loaders/ColladaLoader.js';

const D = JSON.parse(document.getElementById('optctl-data').textContent);
const bytes = (b64) => Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
const F = new Float32Array(bytes(D.bin).buffer);
const NL = D.links.length;
const N = D.joints.length;
const L = D.layout;
const PALETTE = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b',
  '#e377c2', '#7f7f7f', '#bcbd22', '#17becf', '#393b79', '#e7ba52'];
const DASHES = [[], [6, 3], [2, 2], [8, 3, 2, 3]];

let frame = 0;
const timeOf = (k) => D.t0 + k / D.fps;
const at = (off, width, k, i) => F[off + k * width + i];

// ---------------------------------------------------------------- 3D scene
const view = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true, logarithmicDepthBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
view.prepend(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xeef1f5);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
camera.up.set(0, 0, 1);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
scene.add(sun);
const fill = new THREE.DirectionalLight(0xffffff, 0.8);
scene.add(fill);

function meshTemplate(m) {
  if (m.format === 'stl') {
    const g = new STLLoader().parse(bytes(m.data).buffer);
    g.computeVertexNormals();
    return new THREE.Mesh(g, null);
  }
  const text = new TextDecoder().decode(bytes(m.data));
  if (m.format === 'obj') return new OBJLoader().parse(text);
  const dae = new ColladaLoader().parse(text, '');
  // The world is z-up like the URDF: undo the loader's z-up to y-up turn.
  dae.scene.rotation.set(0, 0, 0);
  return dae.scene;
}
const templates = D.meshes.map(meshTemplate);
const DEFAULT = [0.72, 0.74, 0.78, 1];

function material(color) {
  const c = color || DEFAULT;
  return new THREE.MeshStandardMaterial({
    color: new THREE.Color(c[0], c[1], c[2]), roughness: 0.55, metalness: 0.1,
    transparent: c[3] < 1, opacity: c[3],
  });
}

function geometryObject(g) {
  let obj;
  if (g.kind === 'box') {
    obj = new THREE.Mesh(new THREE.BoxGeometry(...g.size), material(g.color));
  } else if (g.kind === 'sphere') {
    obj = new THREE.Mesh(new THREE.SphereGeometry(g.radius, 24, 16), material(g.color));
  } else if (g.kind === 'cylinder') {
    obj = new THREE.Mesh(new THREE.CylinderGeometry(g.radius, g.radius, g.length, 24), material(g.color));
    obj.rotation.x = Math.PI / 2; // three.js cylinders run along y, URDF's along z
    const o = new THREE.Group();
    o.add(obj);
    obj = o;
  } else if (g.kind === 'stick') {
    // A link without drawable geometry: a rod from its frame to its parent's, and a ball.
    obj = new THREE.Group();
    const to = new THREE.Vector3(...g.to);
    const len = to.length();
    obj.add(new THREE.Mesh(new THREE.SphereGeometry(g.radius * 1.4, 20, 14), material(g.color)));
    if (len > 1e-9) {
      const rod = new THREE.Mesh(new THREE.CylinderGeometry(g.radius, g.radius, len, 16), material(g.color));
      rod.position.copy(to).multiplyScalar(0.5);
      rod.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), to.clone().normalize());
      obj.add(rod);
    }
  } else {
    obj = templates[g.mesh].clone(true);
    obj.traverse((o) => {
      if (o.isMesh && (g.color || !o.material)) o.material = material(g.color);
    });
    const s = new THREE.Group();
    s.add(obj);
    s.scale.set(...g.scale);
    obj = s;
  }
  const holder = new THREE.Group();
  holder.position.set(...g.pos);
  holder.quaternion.set(...g.quat);
  holder.add(obj);
  return holder;
}

const robot = new THREE.Group();
const links = D.links.map((l) => {
  const grp = new THREE.Group();
  l.geoms.forEach((g) => grp.add(geometryObject(g)));
  robot.add(grp);
  return grp;
});
scene.add(robot);
const ghostMat = new THREE.MeshStandardMaterial({
  color: 0x3d7be0, transparent: true, opacity: 0.22, depthWrite: false, roughness: 0.8,
});
const ghost = new THREE.Group();
const ghostLinks = links.map((grp) => {
  const c = grp.clone(true);
  c.traverse((o) => { if (o.isMesh) { o.material = ghostMat; o.renderOrder = 1; } });
  ghost.add(c);
  return c;
});
scene.add(ghost);

function place(objs, off, k) {
  for (let i = 0; i < NL; i++) {
    const b = off + (k * NL + i) * 7;
    objs[i].position.set(F[b], F[b + 1], F[b + 2]);
    objs[i].quaternion.set(F[b + 3], F[b + 4], F[b + 5], F[b + 6]);
  }
}

// Path of the last body over the whole run.
const path = new Float32Array(D.frames * 3);
for (let k = 0; k < D.frames; k++) {
  const b = L.pose + (k * NL + D.path_link) * 7;
  path.set([F[b], F[b + 1], F[b + 2]], 3 * k);
}
const pathGeom = new THREE.BufferGeometry();
pathGeom.setAttribute('position', new THREE.BufferAttribute(path, 3));
scene.add(new THREE.Line(pathGeom, new THREE.LineBasicMaterial({ color: 0xff7f0e })));

// Framing: the robot at frame 0 together with every link position of the run.
place(links, L.pose, 0);
place(ghostLinks, L.ghost, 0);
robot.updateMatrixWorld(true);
const box = new THREE.Box3().setFromObject(robot);
for (let k = 0; k < D.frames; k += 5) {
  for (let i = 0; i < NL; i++) {
    const b = L.pose + (k * NL + i) * 7;
    box.expandByPoint(new THREE.Vector3(F[b], F[b + 1], F[b + 2]));
  }
}
box.expandByPoint(new THREE.Vector3(0, 0, 0));
const center = box.getCenter(new THREE.Vector3());
const radius = Math.max(0.05, box.getSize(new THREE.Vector3()).length() / 2);
const grid = new THREE.GridHelper(Math.ceil(radius * 4 * 10) / 10, 20, 0x99a0aa, 0xc8ccd2);
grid.rotation.x = Math.PI / 2;
grid.position.z = Math.min(0, box.min.z);
scene.add(grid);
const dist = radius / Math.sin((camera.fov * Math.PI) / 360) * 0.95;
const dir = new THREE.Vector3(1.0, -1.25, 0.55).normalize();
camera.position.copy(center).addScaledVector(dir, dist);
camera.near = dist / 100;
camera.far = dist * 20;
sun.position.copy(center).addScaledVector(new THREE.Vector3(0.6, -0.8, 1.2).normalize(), dist);
fill.position.copy(center).addScaledVector(new THREE.Vector3(-1, 0.7, 0.3).normalize(), dist);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(center);
controls.update();
controls.addEventListener('change', () => render());

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
}

// ---------------------------------------------------------------- charts
const unitOf = (name) => {
  const p = name.split('.').pop();
  if (p === 'm') return 'kg';
  if (p.startsWith('mc')) return 'kg m';
  if (p.startsWith('I')) return 'kg m^2';
  return '';
};
const anyPrismatic = D.prismatic.some((p) => p);
const qUnit = anyPrismatic ? 'rad | m' : 'rad';
const tauUnit = anyPrismatic ? 'N m | N' : 'N m';
const col = (off, width, i) => (k) => at(off, width, k, i);

const panels = [];
panels.push({
  title: 'joint positions q (solid) and reference q_r (dashed)', unit: qUnit,
  series: D.joints.flatMap((j, i) => [
    { name: j, color: PALETTE[i % 12], dash: DASHES[Math.floor(i / 12) % 4], f: col(L.q, N, i) },
    { name: null, color: PALETTE[i % 12], dash: [5, 4], f: col(L.qr, N, i) },
  ]),
});
panels.push({
  title: 'tracking error q - q_r', unit: qUnit,
  series: D.joints.map((j, i) => ({
    name: j, color: PALETTE[i % 12], dash: DASHES[Math.floor(i / 12) % 4],
    f: (k) => at(L.q, N, k, i) - at(L.qr, N, k, i),
  })),
});
panels.push({
  title: 'torques tau (dotted: effort limits)', unit: tauUnit,
  series: D.joints.map((j, i) => ({
    name: j, color: PALETTE[i % 12], dash: DASHES[Math.floor(i / 12) % 4], f: col(L.tau, N, i),
  })),
  lines: D.effort.flatMap((e, i) => (e === null ? [] : [
    { y: e, color: PALETTE[i % 12] }, { y: -e, color: PALETTE[i % 12] }])),
});
const vSeries = [{ name: 'V (28)', color: PALETTE[0], dash: [], f: col(L.V, 1, 0) }];
if (L.VX !== null) vSeries.push({ name: 'V_X (50)', color: PALETTE[3], dash: [6, 3], f: col(L.VX, 1, 0) });
panels.push({ title: 'Lyapunov functions (log scale)', unit: 'J', log: true, series: vSeries });
if (L.theta !== null) {
  const P = D.theta_names.length;
  const units = [...new Set(D.theta_names.map(unitOf))];
  for (const u of units) {
    const idx = D.theta_names.map((n, k) => [n, k]).filter(([n]) => unitOf(n) === u);
    panels.push({
      title: 'parameter estimates thetahat' + (D.theta_true ? ' (dashed: true values)' : ''),
      unit: u || '-',
      series: idx.map(([n, k], c) => ({ name: n, color: PALETTE[c % 12], dash: [], f: col(L.theta, P, k) })),
      lines: D.theta_true ? idx.map(([, k], c) => ({ y: D.theta_true[k], color: PALETTE[c % 12], dash: [6, 4] })) : [],
    });
  }
}

function niceTicks(lo, hi, count) {
  const span = hi - lo;
  const step0 = span / count;
  const mag = Math.pow(10, Math.floor(Math.log10(step0)));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= step0) || 10 * mag;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}
function fmt(v) {
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e5 || a < 1e-3) return v.toExponential(1).replace('e+', 'e');
  return String(Number(v.toPrecision(4)));
}

const chartsDiv = document.getElementById('charts');
const PH = 200;
for (const p of panels) {
  p.canvas = document.createElement('canvas');
  chartsDiv.appendChild(p.canvas);
  p.cache = document.createElement('canvas');
  const seek = (ev) => {
    const r = p.canvas.getBoundingClientRect();
    const x = (ev.clientX - r.left) / r.width * p.cssW;
    const t = p.t0 + (x - p.x0) / (p.x1 - p.x0) * (p.t1 - p.t0);
    setFrame(Math.round((t - D.t0) * D.fps));
  };
  p.canvas.addEventListener('pointerdown', (ev) => { seek(ev); p.drag = true; });
  p.canvas.addEventListener('pointermove', (ev) => { if (p.drag) seek(ev); });
  window.addEventListener('pointerup', () => { p.drag = false; });
}

function drawPanel(p) {
  const dpr = window.devicePixelRatio || 1;
  const w = chartsDiv.clientWidth;
  // Legend below the axes, entries flowing in rows (measured before sizing the canvas).
  const m = p.cache.getContext('2d');
  m.font = '12px system-ui, sans-serif';
  let lx = 60, ly = PH + 6;
  const rows = [];
  for (const s of p.series.filter((s) => s.name)) {
    const tw = m.measureText(s.name).width + 34;
    if (lx + tw > w - 8 && lx > 60) { lx = 60; ly += 16; }
    rows.push([s, lx, ly]);
    lx += tw;
  }
  p.cssW = w;
  p.cssH = (rows.length ? ly : PH - 10) + 8;
  for (const c of [p.canvas, p.cache]) {
    c.width = Math.round(w * dpr); c.height = Math.round(p.cssH * dpr);
  }
  p.canvas.style.height = p.cssH + 'px';
  const ctx = p.cache.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, w, p.cssH);
  ctx.font = '12px system-ui, sans-serif';
  // Ranges.
  let lo = Infinity, hi = -Infinity;
  const vals = p.series.map((s) => {
    const v = new Float64Array(D.frames);
    for (let k = 0; k < D.frames; k++) v[k] = s.f(k);
    return v;
  });
  let peak = 0;
  vals.forEach((v) => v.forEach((x) => { if (Number.isFinite(x)) peak = Math.max(peak, Math.abs(x)); }));
  const floor = peak * 1e-12;
  const tr = (x) => (p.log ? Math.log10(Math.max(x, floor || 1e-300)) : (Math.abs(x) < floor ? 0 : x));
  vals.forEach((v) => v.forEach((x) => { if (Number.isFinite(x)) { lo = Math.min(lo, tr(x)); hi = Math.max(hi, tr(x)); } }));
  (p.lines || []).forEach((l) => { lo = Math.min(lo, tr(l.y)); hi = Math.max(hi, tr(l.y)); });
  if (!(hi > lo)) { const c = Number.isFinite(lo) ? lo : 0; lo = c - 1; hi = c + 1; }
  const pad = (hi - lo) * 0.05; lo -= pad; hi += pad;
  p.x0 = 60; p.x1 = w - 12; p.t0 = D.t0; p.t1 = timeOf(D.frames - 1);
  const y0 = 22, y1 = PH - 34;
  const X = (t) => p.x0 + (t - p.t0) / Math.max(1e-12, p.t1 - p.t0) * (p.x1 - p.x0);
  const Y = (v) => y1 - (v - lo) / (hi - lo) * (y1 - y0);
  // Frame, ticks, grid.
  ctx.fillStyle = '#222';
  ctx.fillText(`${p.title} [${p.unit}]`, 8, 14);
  ctx.strokeStyle = '#e3e5e8'; ctx.lineWidth = 1;
  ctx.textAlign = 'right';
  const yt = p.log ? niceTicks(Math.ceil(lo), Math.floor(hi), Math.max(1, Math.min(5, Math.floor(hi) - Math.ceil(lo)))) : niceTicks(lo, hi, 4);
  for (const v of yt) {
    const y = Y(v);
    ctx.beginPath(); ctx.moveTo(p.x0, y); ctx.lineTo(p.x1, y); ctx.stroke();
    ctx.fillText(p.log ? `1e${Math.round(v)}` : fmt(v), p.x0 - 4, y + 4);
  }
  ctx.textAlign = 'center';
  for (const t of niceTicks(p.t0, p.t1, 6)) {
    ctx.beginPath(); ctx.moveTo(X(t), y0); ctx.lineTo(X(t), y1); ctx.stroke();
    ctx.fillText(fmt(t), X(t), y1 + 14);
  }
  ctx.fillText('t [s]', (p.x0 + p.x1) / 2, y1 + 28);
  ctx.textAlign = 'left';
  ctx.strokeStyle = '#888'; ctx.strokeRect(p.x0, y0, p.x1 - p.x0, y1 - y0);
  ctx.save();
  ctx.beginPath(); ctx.rect(p.x0, y0, p.x1 - p.x0, y1 - y0); ctx.clip();
  for (const l of p.lines || []) {
    ctx.strokeStyle = l.color; ctx.setLineDash(l.dash || [2, 3]); ctx.lineWidth = 1.2;
    ctx.beginPath(); ctx.moveTo(p.x0, Y(tr(l.y))); ctx.lineTo(p.x1, Y(tr(l.y))); ctx.stroke();
  }
  p.series.forEach((s, j) => {
    ctx.strokeStyle = s.color; ctx.setLineDash(s.dash); ctx.lineWidth = 1.4;
    ctx.beginPath();
    for (let k = 0; k < D.frames; k++) {
      const x = X(timeOf(k)), y = Y(tr(vals[j][k]));
      if (k === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
    }
    ctx.stroke();
  });
  ctx.restore();
  ctx.setLineDash([]);
  for (const [s, x, y] of rows) {
    ctx.strokeStyle = s.color; ctx.setLineDash(s.dash); ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(x, y - 4); ctx.lineTo(x + 24, y - 4); ctx.stroke();
    ctx.setLineDash([]); ctx.fillStyle = '#222'; ctx.fillText(s.name, x + 28, y);
  }
}
function drawCursor(p) {
  const ctx = p.canvas.getContext('2d');
  const dpr = window.devicePixelRatio || 1;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.clearRect(0, 0, p.canvas.width, p.canvas.height);
  ctx.drawImage(p.cache, 0, 0);
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  const x = p.x0 + (timeOf(frame) - p.t0) / Math.max(1e-12, p.t1 - p.t0) * (p.x1 - p.x0);
  ctx.strokeStyle = '#000'; ctx.lineWidth = 1; ctx.setLineDash([]);
  ctx.beginPath(); ctx.moveTo(x, 22); ctx.lineTo(x, PH - 34); ctx.stroke();
}

// ---------------------------------------------------------------- timeline
const scrub = document.getElementById('scrub');
const playBtn = document.getElementById('play');
const speedSel = document.getElementById('speed');
const timeLabel = document.getElementById('time');
scrub.max = String(D.frames - 1);
document.getElementById('title').textContent = D.name;
let playing = false, clock = 0, last = 0;

function render() {
  place(links, L.pose, frame);
  place(ghostLinks, L.ghost, frame);
  renderer.render(scene, camera);
}
function setFrame(k) {
  frame = Math.max(0, Math.min(D.frames - 1, k | 0));
  clock = frame / D.fps;
  scrub.value = String(frame);
  timeLabel.textContent = `t = ${timeOf(frame).toFixed(3)} s / ${timeOf(D.frames - 1).toFixed(2)} s`;
  render();
  panels.forEach(drawCursor);
}
scrub.addEventListener('input', () => setFrame(Number(scrub.value)));
playBtn.addEventListener('click', () => {
  playing = !playing;
  if (playing && frame >= D.frames - 1) setFrame(0);
  playBtn.textContent = playing ? 'Pause' : 'Play';
  last = performance.now();
  if (playing) requestAnimationFrame(tick);
});
function tick(now) {
  if (!playing) return;
  clock += (now - last) / 1000 * Number(speedSel.value);
  last = now;
  const k = Math.floor(clock * D.fps + 1e-6);
  if (k >= D.frames - 1) { setFrame(D.frames - 1); playing = false; playBtn.textContent = 'Play'; return; }
  const c = clock; setFrame(k); clock = c;
  requestAnimationFrame(tick);
}
function layout() {
  resize();
  panels.forEach(drawPanel);
  setFrame(frame);
}
window.addEventListener('resize', layout);
layout();

// A small API for tests and scripting.
window.optctl = {
  ready: true,
  fps: D.fps,
  frames: D.frames,
  joints: D.joints.slice(),
  seek(t) { setFrame(Math.round((t - D.t0) * D.fps)); return timeOf(frame); },
  time: () => timeOf(frame),
  jointAngles: () => Array.from({ length: N }, (_, i) => at(L.q, N, frame, i)),
  referenceAngles: () => Array.from({ length: N }, (_, i) => at(L.qr, N, frame, i)),
  linkPose(name) {
    const i = D.links.findIndex((l) => l.name === name);
    if (i < 0) return null;
    const b = L.pose + (frame * NL + i) * 7;
    return Array.from(F.subarray(b, b + 7));
  },
};
