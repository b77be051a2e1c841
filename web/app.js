// app.js: the viewer. Loads the WebAssembly build of the C ABI (pkg/),
// opens a .mtr (bundled list in maps/index.json, a file input, or drag and
// drop), draws the obstacles and supporting paths, shows on hover the MTRs
// of a cell and the interval of each path it sees, and runs the live
// simulation: a flock steered by clicking a goal, the chosen camera (MTR
// planner, MTR planner without ghosts, reactive) stepped once per frame,
// its visible region clipped by the obstacles, the ghosts, the plan and
// the share of the group in view. Frame times are shown in the page.
//
// URL parameters (for links and the browser test): map=NAME, seed=N,
// targets=N, camera=mtr|mtr-noghost|reactive, speed=R, frames=N (run N
// frames at once, then pause), golden=FRAMES (also run the golden scenario
// on bars.mtr and show its poses in #golden).

import { Mtr, Planner, NONE, STATUS, TARGET_CAP } from './mtr.js';
import { goldenLines } from './scenario.js';
import { FlowField, Flock, ReactiveCamera, freeGrid, rng, visibleRegion } from './sim.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const canvas = $('view');
const ctx = canvas.getContext('2d');

const state = {
  mtr: null,
  map: null,
  mapName: '',
  free: null,
  regions: null, // per MTR: Uint32Array of its cells
  paths: null, // per MTR: Float32Array of vertices
  background: null,
  // simulation
  flock: null,
  field: null,
  goal: null,
  camera: null, // Planner or ReactiveCamera
  cameraKind: 'mtr',
  cfg: null,
  pose: null,
  last: null, // last step output
  seenMask: null,
  seenCount: 0,
  visSum: 0,
  frame: 0,
  running: true,
  region: null,
  // inspection
  hoverCell: NONE,
  pinned: false,
  entryIndex: 0,
  // timing (ms), last 120 frames
  stepMs: [],
  drawMs: [],
  frameStamps: [],
};
window.mtrApp = state;

function showError(msg) {
  const e = $('error');
  e.hidden = false;
  e.textContent = msg;
}

// ---- view transform: world (y up) <-> canvas pixels -------------------------
let view = { scale: 1, ox: 0, oy: 0 };
function fit() {
  const m = state.map;
  const ww = m.width * m.cellSize, wh = m.height * m.cellSize;
  // The canvas takes the map's aspect ratio, within 900 x 700 pixels.
  const k = Math.min(900 / ww, 700 / wh);
  canvas.width = Math.max(200, Math.round(ww * k));
  canvas.height = Math.max(200, Math.round(wh * k));
  const scale = Math.min(canvas.width / ww, canvas.height / wh);
  view = { scale, ox: (canvas.width - ww * scale) / 2, oy: (canvas.height - wh * scale) / 2 };
}
const sx = (x) => view.ox + (x - state.map.originX) * view.scale;
const sy = (y) => canvas.height - view.oy - (y - state.map.originY) * view.scale;
const wx = (px) => (px - view.ox) / view.scale + state.map.originX;
const wy = (py) => (canvas.height - view.oy - py) / view.scale + state.map.originY;

// ---- map loading -----------------------------------------------------------
async function openMap(bytes, name) {
  const mtr = state.mtr;
  // Validate above everything in use, so a refused file leaves the running
  // map and camera as they were; then load it again at the bottom.
  const mark = mtr.arena.mark();
  try {
    mtr.loadMap(bytes);
  } catch (e) {
    mtr.arena.release(mark);
    showError(`${name}: ${e.message}`);
    return false;
  }
  mtr.releaseAll();
  const map = mtr.loadMap(bytes);
  $('error').hidden = true;
  state.map = map;
  state.mapName = name;
  state.mapMark = mtr.arena.mark();
  state.free = freeGrid(map);
  const lists = Array.from({ length: map.mtrCount }, () => []);
  const n = map.width * map.height;
  for (let c = 0; c < n; c++) if (state.free[c]) for (const e of map.entries(c)) lists[e.mtr].push(c);
  state.regions = lists.map((l) => Uint32Array.from(l));
  state.paths = Array.from({ length: map.mtrCount }, (_, i) => map.pathVertices(i));
  fit();
  drawBackground();
  state.hoverCell = NONE;
  state.pinned = false;
  reset();
  return true;
}

function drawBackground() {
  const m = state.map;
  const bg = document.createElement('canvas');
  bg.width = canvas.width;
  bg.height = canvas.height;
  const g = bg.getContext('2d');
  g.fillStyle = '#fafaf7';
  g.fillRect(0, 0, bg.width, bg.height);
  g.fillStyle = '#3b3f45';
  const cs = m.cellSize;
  for (let r = 0; r < m.height; r++) {
    for (let c = 0; c < m.width; c++) {
      if (state.free[r * m.width + c]) continue;
      const x0 = sx(m.originX + c * cs), y1 = sy(m.originY + r * cs);
      const x1 = sx(m.originX + (c + 1) * cs), y0 = sy(m.originY + (r + 1) * cs);
      g.fillRect(Math.floor(x0), Math.floor(y0), Math.ceil(x1 - x0) + 1, Math.ceil(y1 - y0) + 1);
    }
  }
  g.strokeStyle = '#7aa0b8';
  g.lineWidth = 1.2;
  for (const p of state.paths) polyline(g, p);
  state.background = bg;
}

function polyline(g, pts) {
  if (pts.length < 4) return;
  g.beginPath();
  g.moveTo(sx(pts[0]), sy(pts[1]));
  for (let i = 2; i < pts.length; i += 2) g.lineTo(sx(pts[i]), sy(pts[i + 1]));
  g.stroke();
}

// ---- simulation ------------------------------------------------------------
function config() {
  const m = state.map, cs = m.cellSize;
  const ratio = Number($('speed').value);
  return {
    horizon: 20,
    dt: 0.1,
    camera_speed: 20 * cs,
    target_speed: ratio * 20 * cs,
    view: { angle: Math.PI / 2, r_near: 0, r_far: 25 * cs },
    ghosts: state.cameraKind !== 'mtr-noghost',
    unlimited_speed: false,
    standoff: true,
    search: true,
  };
}

function makeCamera(start) {
  const mtr = state.mtr;
  mtr.arena.release(state.mapMark);
  state.cfg = config();
  const n = state.flock.n;
  if (state.cameraKind === 'reactive') {
    state.camera = new ReactiveCamera(state.map, state.cfg, start);
  } else {
    state.camera = new Planner(state.map, state.cfg, start, Math.max(1, n));
  }
  state.pose = { ...start };
}

function startPoint() {
  const m = state.map;
  if (m.mtrCount > 0) return m.pathPoint(0, 0.5);
  const cs = m.cellSize;
  for (let c = 0; c < m.width * m.height; c++) {
    if (state.free[c]) return [m.originX + ((c % m.width) + 0.5) * cs, m.originY + (Math.floor(c / m.width) + 0.5) * cs];
  }
  return [m.originX, m.originY];
}

function reset() {
  const m = state.map;
  const seed = Number($('seed').value) | 0;
  const n = Math.max(1, Math.min(TARGET_CAP, Number($('targets').value) | 0));
  const random = rng(seed);
  const c = startPoint();
  state.flock = new Flock(m, state.free, n, c, 3 * m.cellSize, random);
  // First goal: a point of the last MTR's path (far from the start), else stay.
  const goal = m.mtrCount > 1 ? m.pathPoint(m.mtrCount - 1, 0.5) : c;
  setGoal(goal);
  state.seenMask = new Uint8Array(n);
  state.frame = 0;
  state.visSum = 0;
  state.last = null;
  makeCamera({ x: c[0], y: c[1], heading: 0 });
  state.region = null;
}

function setGoal(p) {
  state.goal = p;
  state.field = new FlowField(state.map, state.free, p);
}

/** One frame: who is seen, the camera's step, then the flock moves. */
function tick() {
  const t0 = performance.now();
  const { map, flock, cfg, mtr } = state;
  const n = flock.n;
  map.setEye(state.pose, cfg.view);
  let k = 0;
  const isPlanner = state.camera instanceof Planner;
  const f = mtr.f32;
  const at = isPlanner ? state.camera.targetsAt >> 2 : 0;
  const seenXY = isPlanner ? null : new Float32Array(2 * n);
  for (let i = 0; i < n; i++) {
    const x = flock.pos[2 * i], y = flock.pos[2 * i + 1];
    const s = map.sees(x, y);
    state.seenMask[i] = s ? 1 : 0;
    if (!s) continue;
    if (isPlanner) {
      f[at + 4 * k] = x;
      f[at + 4 * k + 1] = y;
      f[at + 4 * k + 2] = flock.vel[2 * i];
      f[at + 4 * k + 3] = flock.vel[2 * i + 1];
    } else {
      seenXY[2 * k] = x;
      seenXY[2 * k + 1] = y;
    }
    k++;
  }
  state.seenCount = k;
  state.visSum += k / n;
  const out = isPlanner ? state.camera.step(k, n) : state.camera.step(seenXY, k);
  state.last = out;
  state.pose = out.pose;
  state.poses?.push(out.pose);
  flock.step(state.field, cfg.target_speed, cfg.dt);
  state.frame++;
  state.region = null;
  const dt = performance.now() - t0;
  push(state.stepMs, dt);
}

function push(a, v) {
  a.push(v);
  if (a.length > 120) a.shift();
}

function median(a) {
  if (!a.length) return NaN;
  const s = [...a].sort((x, y) => x - y);
  return s[s.length >> 1];
}

// ---- drawing ---------------------------------------------------------------
function draw() {
  const t0 = performance.now();
  const { map, flock, pose, cfg } = state;
  ctx.drawImage(state.background, 0, 0);
  const cs = map.cellSize;
  const px = Math.max(2, 0.35 * cs * view.scale);

  // The MTR under the pointer: its region, its path, the interval the cell sees.
  const entries = state.hoverCell !== NONE ? map.entries(state.hoverCell) : [];
  const sel = entries.length ? entries[state.entryIndex % entries.length] : null;
  if (sel) {
    ctx.fillStyle = 'rgba(60, 170, 90, 0.30)';
    const cells = state.regions[sel.mtr];
    const s = cs * view.scale;
    for (let i = 0; i < cells.length; i++) {
      const c = cells[i], cx = c % map.width, cy = (c - cx) / map.width;
      ctx.fillRect(sx(map.originX + cx * cs), sy(map.originY + (cy + 1) * cs), s + 0.5, s + 0.5);
    }
    ctx.strokeStyle = '#2f7d46';
    ctx.lineWidth = 2.5;
    polyline(ctx, state.paths[sel.mtr]);
    const seg = [];
    for (let i = 0; i <= 48; i++) {
      const p = map.pathPoint(sel.mtr, sel.s + ((sel.t - sel.s) * i) / 48);
      seg.push(p[0], p[1]);
    }
    ctx.strokeStyle = '#f08a00';
    ctx.lineWidth = 6;
    ctx.lineCap = 'round';
    polyline(ctx, seg);
    ctx.lineCap = 'butt';
    const c = state.hoverCell, cx = c % map.width, cy = (c - cx) / map.width;
    ctx.strokeStyle = '#000';
    ctx.lineWidth = 1.5;
    ctx.strokeRect(sx(map.originX + cx * cs), sy(map.originY + (cy + 1) * cs), cs * view.scale, cs * view.scale);
  }

  // Visible region, clipped by the obstacles.
  if (!state.region) state.region = visibleRegion(map, pose, cfg.view, 180);
  const r = state.region;
  ctx.fillStyle = 'rgba(255, 205, 40, 0.42)';
  ctx.beginPath();
  ctx.moveTo(sx(r[0]), sy(r[1]));
  for (let i = 2; i < r.length; i += 2) ctx.lineTo(sx(r[i]), sy(r[i + 1]));
  ctx.closePath();
  ctx.fill();

  // Plan and ghosts (MTR cameras); while searching, the paths of the MTRs
  // the group may be in, and the one the camera heads for.
  if (state.camera instanceof Planner) {
    const search = state.camera.search();
    if (search) {
      ctx.strokeStyle = 'rgba(200, 40, 120, 0.55)';
      ctx.lineWidth = 3;
      for (let m = 0; m < map.mtrCount; m++) if (state.camera.maybeIn(m)) polyline(ctx, state.paths[m]);
      if (search.goal !== NONE) {
        ctx.strokeStyle = 'rgba(200, 40, 120, 0.95)';
        ctx.lineWidth = 6;
        polyline(ctx, state.paths[search.goal]);
      }
    }
    const plan = state.camera.plan();
    if (plan.length >= 2) {
      ctx.strokeStyle = '#e0301e';
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.moveTo(sx(pose.x), sy(pose.y));
      for (let i = 0; i < plan.length; i += 2) ctx.lineTo(sx(plan[i]), sy(plan[i + 1]));
      ctx.stroke();
      ctx.fillStyle = '#e0301e';
      for (let i = 0; i < plan.length; i += 2) ctx.fillRect(sx(plan[i]) - 1.5, sy(plan[i + 1]) - 1.5, 3, 3);
    }
    const gh = state.camera.ghosts();
    ctx.fillStyle = 'rgba(176, 74, 216, 0.55)';
    for (let i = 0; i < gh.length; i += 2) {
      ctx.beginPath();
      ctx.arc(sx(gh[i]), sy(gh[i + 1]), px, 0, 2 * Math.PI);
      ctx.fill();
    }
  }

  // The group.
  ctx.lineWidth = 1.5;
  for (let i = 0; i < flock.n; i++) {
    const x = sx(flock.pos[2 * i]), y = sy(flock.pos[2 * i + 1]);
    ctx.beginPath();
    ctx.arc(x, y, px, 0, 2 * Math.PI);
    if (state.seenMask[i]) {
      ctx.fillStyle = '#1f6fd1';
      ctx.fill();
    } else {
      ctx.strokeStyle = '#1f6fd1';
      ctx.stroke();
    }
  }

  // Goal and camera.
  if (state.goal) {
    const gx = sx(state.goal[0]), gy = sy(state.goal[1]);
    ctx.strokeStyle = '#0a7d2c';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(gx - 7, gy - 7);
    ctx.lineTo(gx + 7, gy + 7);
    ctx.moveTo(gx + 7, gy - 7);
    ctx.lineTo(gx - 7, gy + 7);
    ctx.stroke();
  }
  // The camera: a disc and its heading.
  const cx = sx(pose.x), cy = sy(pose.y), h = -pose.heading, L = Math.max(14, 2 * cs * view.scale);
  ctx.strokeStyle = '#111';
  ctx.lineWidth = 2.5;
  ctx.beginPath();
  ctx.moveTo(cx, cy);
  ctx.lineTo(cx + L * Math.cos(h), cy + L * Math.sin(h));
  ctx.stroke();
  ctx.fillStyle = '#111';
  ctx.beginPath();
  ctx.arc(cx, cy, Math.max(4, 0.6 * cs * view.scale), 0, 2 * Math.PI);
  ctx.fill();

  push(state.drawMs, performance.now() - t0);
  showStats(entries, sel);
}

const FLAGS = Object.entries(STATUS);
function showStats(entries, sel) {
  const n = state.flock.n;
  $('s-frame').textContent = String(state.frame);
  $('s-vis').textContent = state.frame ? `${state.seenCount} / ${n} (${((100 * state.seenCount) / n).toFixed(0)} %)` : '–';
  $('s-mean').textContent = state.frame ? `${((100 * state.visSum) / state.frame).toFixed(1)} %` : '–';
  const ms = (a) => (a.length ? `${median(a).toFixed(2)} ms (median)` : '–');
  $('s-step').textContent = ms(state.stepMs);
  $('s-draw').textContent = ms(state.drawMs);
  const st = state.frameStamps;
  $('s-fps').textContent = st.length > 10 ? `${((1000 * (st.length - 1)) / (st[st.length - 1] - st[0])).toFixed(0)} fps` : '–';
  if (state.camera instanceof Planner) {
    const m = state.camera.currentMtr();
    $('s-mtr').textContent = m === NONE ? 'off path' : String(m);
    $('s-ghosts').textContent = state.last ? String(state.last.ghosts) : '–';
    const se = state.camera.search();
    $('s-search').textContent = se ? `heading for MTR ${se.goal === NONE ? '–' : se.goal}, group in ${se.possible} MTRs` : 'not searching';
  } else {
    $('s-mtr').textContent = 'reactive (no MTR)';
    $('s-ghosts').textContent = '–';
    $('s-search').textContent = '–';
  }
  const s = state.last ? state.last.status : 0;
  $('s-status').textContent = FLAGS.filter(([, b]) => s & b).map(([k]) => k.toLowerCase()).join(', ') || 'ok';
  const box = $('inspect');
  if (state.hoverCell === NONE) return;
  const m = state.map, c = state.hoverCell;
  const head = `cell ${c} (${c % m.width}, ${Math.floor(c / m.width)})${state.pinned ? ', pinned' : ''}: ${state.free[c] ? 'free' : 'blocked'}`;
  const rows = entries.map((e) => `<div class="${e === sel ? 'sel' : ''}">MTR ${e.mtr}: sees [${e.s.toFixed(3)}, ${e.t.toFixed(3)}] of its path (${(m.pathLength(e.mtr) * (e.t - e.s)).toFixed(1)} of ${m.pathLength(e.mtr).toFixed(1)} units)</div>`);
  const html = `<div>${head}</div>` + (rows.length ? rows.join('') : '<div>no MTR sees this cell</div>');
  if (box.innerHTML !== html) box.innerHTML = html;
}

// ---- loop and controls -------------------------------------------------------
function loop(ts) {
  push(state.frameStamps, ts);
  if (state.running && state.map) tick();
  if (state.map) draw();
  requestAnimationFrame(loop);
}

function pointerCell(ev) {
  const b = canvas.getBoundingClientRect();
  const x = wx(((ev.clientX - b.left) * canvas.width) / b.width), y = wy(((ev.clientY - b.top) * canvas.height) / b.height);
  return { x, y, cell: state.map.cellAt(x, y) };
}

function wire() {
  canvas.addEventListener('mousemove', (ev) => {
    if (!state.map || state.pinned) return;
    const { cell } = pointerCell(ev);
    if (cell !== state.hoverCell) state.entryIndex = 0;
    state.hoverCell = cell;
  });
  canvas.addEventListener('mouseleave', () => {
    if (!state.pinned) state.hoverCell = NONE;
  });
  canvas.addEventListener('click', (ev) => {
    if (!state.map) return;
    const p = pointerCell(ev);
    if (ev.shiftKey) {
      state.pinned = !state.pinned;
      state.hoverCell = p.cell;
      return;
    }
    if (p.cell !== NONE && state.free[p.cell]) setGoal([p.x, p.y]);
  });
  window.addEventListener('keydown', (ev) => {
    if (ev.key === 'n') state.entryIndex++;
    if (ev.key === ' ' && ev.target === document.body) {
      ev.preventDefault();
      toggleRun();
    }
  });
  canvas.addEventListener('dragover', (ev) => ev.preventDefault());
  canvas.addEventListener('drop', async (ev) => {
    ev.preventDefault();
    const file = ev.dataTransfer.files[0];
    if (file) await openMap(new Uint8Array(await file.arrayBuffer()), file.name);
  });
  $('file').addEventListener('change', async (ev) => {
    const file = ev.target.files[0];
    if (file) await openMap(new Uint8Array(await file.arrayBuffer()), file.name);
  });
  $('map').addEventListener('change', () => openBundled($('map').value));
  $('camera').addEventListener('change', () => {
    state.cameraKind = $('camera').value;
    makeCamera(state.pose);
  });
  $('speed').addEventListener('input', () => {
    $('speedv').textContent = Number($('speed').value).toFixed(2);
    makeCamera(state.pose);
  });
  $('targets').addEventListener('change', reset);
  $('seed').addEventListener('change', reset);
  $('run').addEventListener('click', toggleRun);
  $('step').addEventListener('click', () => {
    state.running = false;
    $('run').textContent = 'run';
    tick();
  });
  $('reset').addEventListener('click', reset);
}

function toggleRun() {
  state.running = !state.running;
  $('run').textContent = state.running ? 'pause' : 'run';
}

async function fetchBytes(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
  return new Uint8Array(await r.arrayBuffer());
}

async function openBundled(name) {
  return openMap(await fetchBytes(`maps/${name}.mtr`), `${name}.mtr`);
}

async function main() {
  for (const [k, id] of [['seed', 'seed'], ['targets', 'targets'], ['speed', 'speed'], ['camera', 'camera']]) {
    if (params.has(k)) $(id).value = params.get(k);
  }
  $('speedv').textContent = Number($('speed').value).toFixed(2);
  state.cameraKind = $('camera').value;
  state.mtr = await Mtr.load(await fetchBytes('pkg/mtr_capi.wasm'));
  const names = await (await fetch('maps/index.json')).json();
  for (const n of names) $('map').add(new Option(n, n));
  const first = params.get('map') || (names.includes('bars') ? 'bars' : names[0]);
  $('map').value = first;
  wire();
  if (params.has('golden')) {
    // The golden scenario in this page's WebAssembly, on bars.mtr.
    const lines = goldenLines(state.mtr, await fetchBytes('maps/bars.mtr'), Number(params.get('golden')));
    $('golden').textContent = lines.join('\n') + '\n';
    state.golden = lines;
  }
  await openBundled(first);
  if (params.has('frames')) {
    state.poses = [];
    const frames = Number(params.get('frames'));
    for (let i = 0; i < frames; i++) tick();
    state.running = false;
    $('run').textContent = 'run';
    state.stepMs.length = 0; // the batch above is not a live frame
  }
  state.ready = true;
  requestAnimationFrame(loop);
}

main().catch((e) => {
  showError(String(e.stack || e));
  throw e;
});
