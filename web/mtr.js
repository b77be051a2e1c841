// mtr.js: the C ABI of mtr-capi (mtr.h), compiled to WebAssembly, wrapped
// for JavaScript. Works in the browser and in node (no DOM use).
//
// In: the .wasm bytes, .mtr bytes. Out: MapView (lookups, motion model,
// line of sight) and Planner (the MTR camera) objects. Every call goes
// through the same exported functions a C program calls; an error code
// other than MTR_ERROR_OK throws an Error with the library's message.
//
// Memory: the Rust side has no allocator and never grows its memory, so
// everything above the memory's initial size is the caller's. An Arena
// hands out that space (growing the memory as needed) with mark/release,
// for the .mtr bytes, the map handles, the planner buffers and one scratch
// block for the out-parameters of every call. Struct layouts below are
// those of mtr.h on wasm32 (pointers and size_t are 4 bytes).

const MAP_BYTES = 512; // MtrMap: uint64_t opaque[64]
const SCRATCH_BYTES = 1 << 16;
// Offsets inside the scratch block.
const S = {
  u32: 0, // uint32_t / float / uint8_t out
  n: 8, // size_t out
  vec: 16, // MtrVec2 out
  pose: 32, // MtrPose in
  view: 48, // MtrView in
  cfg: 64, // MtrPlannerConfig (32 bytes)
  step: 96, // MtrStepOutput (32 bytes)
  tin: 128, // MtrTarget in (16)
  tout: 144, // MtrTarget out (16)
  layout: 160, // MtrPlannerLayout (8)
  handle: 168, // MtrPlanner* out (4)
  why: 176, // MtrLoadFailure (8)
  list: 256, // list out buffer: LIST_CAP * 12 bytes
  targets: 256 + 2048 * 12, // MtrTarget array for steps: TARGET_CAP * 16
};
const LIST_CAP = 2048;
export const TARGET_CAP = Math.floor((SCRATCH_BYTES - S.targets) / 16);

export const STATUS = {
  CAPACITY_EXCEEDED: 1,
  NO_TARGETS: 2,
  OFF_PATH: 4,
  HORIZON_REDUCED: 8,
  REPLANNED: 16,
  SWITCHED_MTR: 32,
  GHOSTS_USED: 64,
  INVALID_INPUT: 128,
  LP_FALLBACK: 256,
  SEARCHING: 512,
  SEARCH_LIMITED: 1024,
};
export const NONE = 0xffffffff;

class Arena {
  constructor(memory) {
    this.memory = memory;
    this.top = memory.buffer.byteLength;
  }
  alloc(bytes, align = 8) {
    const at = Math.ceil(this.top / align) * align;
    const end = at + bytes;
    const have = this.memory.buffer.byteLength;
    if (end > have) this.memory.grow(Math.ceil((end - have) / 65536));
    this.top = end;
    return at;
  }
  mark() {
    return this.top;
  }
  release(mark) {
    this.top = mark;
  }
}

export class Mtr {
  /** @param {WebAssembly.Instance} instance */
  constructor(instance) {
    this.x = instance.exports;
    this.arena = new Arena(this.x.memory);
    this.scratch = this.arena.alloc(SCRATCH_BYTES, 16);
    this.base = this.arena.mark();
    this.apiVersion = this.x.mtr_api_version();
  }
  static async load(wasmBytes) {
    const { instance } = await WebAssembly.instantiate(wasmBytes, {});
    return new Mtr(instance);
  }
  // Fresh views: growing the memory detaches the old buffer.
  get dv() {
    if (!this._dv || this._dv.buffer !== this.x.memory.buffer) this._dv = new DataView(this.x.memory.buffer);
    return this._dv;
  }
  get f32() {
    if (!this._f32 || this._f32.buffer !== this.x.memory.buffer) this._f32 = new Float32Array(this.x.memory.buffer);
    return this._f32;
  }
  cstr(ptr) {
    const b = new Uint8Array(this.x.memory.buffer);
    let e = ptr;
    while (b[e] !== 0) e++;
    return new TextDecoder().decode(b.subarray(ptr, e));
  }
  check(code, what) {
    if (code !== 0) {
      const err = new Error(`${what}: ${this.cstr(this.x.mtr_error_message(code))}`);
      err.code = code;
      throw err;
    }
  }
  /** Frees every map and planner (all arena space after the scratch block). */
  releaseAll() {
    this.arena.release(this.base);
  }
  // The scratch block's address of a field.
  s(field) {
    return this.scratch + S[field];
  }
  writePose(at, pose) {
    const dv = this.dv;
    dv.setFloat32(at, pose.x, true);
    dv.setFloat32(at + 4, pose.y, true);
    dv.setFloat32(at + 8, pose.heading, true);
  }
  readPose(at) {
    const dv = this.dv;
    return { x: dv.getFloat32(at, true), y: dv.getFloat32(at + 4, true), heading: dv.getFloat32(at + 8, true) };
  }
  writeView(at, v) {
    const dv = this.dv;
    dv.setFloat32(at, v.angle, true);
    dv.setFloat32(at + 4, v.r_near, true);
    dv.setFloat32(at + 8, v.r_far, true);
  }
  writeConfig(at, c) {
    const dv = this.dv;
    dv.setUint32(at, c.horizon, true);
    dv.setFloat32(at + 4, c.dt, true);
    dv.setFloat32(at + 8, c.camera_speed, true);
    dv.setFloat32(at + 12, c.target_speed, true);
    this.writeView(at + 16, c.view);
    dv.setUint8(at + 28, c.ghosts ? 1 : 0);
    dv.setUint8(at + 29, c.unlimited_speed ? 1 : 0);
    dv.setUint8(at + 30, c.standoff ? 1 : 0);
    dv.setUint8(at + 31, c.search ? 1 : 0);
  }
  readConfig(at) {
    const dv = this.dv;
    return {
      horizon: dv.getUint32(at, true),
      dt: dv.getFloat32(at + 4, true),
      camera_speed: dv.getFloat32(at + 8, true),
      target_speed: dv.getFloat32(at + 12, true),
      view: { angle: dv.getFloat32(at + 16, true), r_near: dv.getFloat32(at + 20, true), r_far: dv.getFloat32(at + 24, true) },
      ghosts: dv.getUint8(at + 28) !== 0,
      unlimited_speed: dv.getUint8(at + 29) !== 0,
      standoff: dv.getUint8(at + 30) !== 0,
      search: dv.getUint8(at + 31) !== 0,
    };
  }
  defaultConfig() {
    this.check(this.x.mtr_planner_config_default(this.s('cfg')), 'mtr_planner_config_default');
    return this.readConfig(this.s('cfg'));
  }
  /** The velocity clipped to vmax (the planner's clip), as [vx, vy]. */
  clipSpeed(vx, vy, vmax) {
    this.check(this.x.mtr_clip_speed(vx, vy, vmax, this.s('vec')), 'mtr_clip_speed');
    const f = this.f32, i = this.s('vec') >> 2;
    return [f[i], f[i + 1]];
  }
  /** Loads .mtr bytes (copied into wasm memory, which the map borrows). */
  loadMap(bytes) {
    return new MapView(this, bytes);
  }
}

export class MapView {
  constructor(mtr, bytes) {
    this.mtr = mtr;
    const x = mtr.x;
    this.bytesAt = mtr.arena.alloc(bytes.length, 8);
    new Uint8Array(x.memory.buffer, this.bytesAt, bytes.length).set(bytes);
    this.at = mtr.arena.alloc(MAP_BYTES, 8);
    const code = x.mtr_map_load(this.bytesAt, bytes.length, this.at, mtr.s('why'));
    if (code === 6) {
      const dv = mtr.dv;
      const off = dv.getUint32(mtr.s('why'), true);
      const msg = mtr.cstr(dv.getUint32(mtr.s('why') + 4, true));
      const err = new Error(`not a valid .mtr file: byte ${off}: ${msg}`);
      err.code = code;
      throw err;
    }
    mtr.check(code, 'mtr_map_load');
    mtr.check(x.mtr_map_info(this.at, mtr.s('list')), 'mtr_map_info');
    const dv = mtr.dv, i = mtr.s('list');
    this.width = dv.getUint32(i, true);
    this.height = dv.getUint32(i + 4, true);
    this.cellSize = dv.getFloat32(i + 8, true);
    this.originX = dv.getFloat32(i + 12, true);
    this.originY = dv.getFloat32(i + 16, true);
    this.mtrCount = dv.getUint32(i + 20, true);
  }
  cellAt(px, py) {
    const m = this.mtr;
    m.check(m.x.mtr_map_cell_at(this.at, px, py, m.s('u32')), 'mtr_map_cell_at');
    return m.dv.getUint32(m.s('u32'), true);
  }
  isFree(cell) {
    const m = this.mtr;
    m.check(m.x.mtr_map_cell_is_free(this.at, cell, m.s('u32')), 'mtr_map_cell_is_free');
    return m.dv.getUint8(m.s('u32')) !== 0;
  }
  /** The cell's interval entries: [{mtr, s, t}]. */
  entries(cell) {
    const m = this.mtr;
    m.check(m.x.mtr_map_cell_entries(this.at, cell, m.s('list'), LIST_CAP, m.s('n')), 'mtr_map_cell_entries');
    const n = Math.min(m.dv.getUint32(m.s('n'), true), LIST_CAP);
    const dv = m.dv, out = [];
    for (let k = 0; k < n; k++) {
      const a = m.s('list') + 12 * k;
      out.push({ mtr: dv.getUint32(a, true), s: dv.getFloat32(a + 4, true), t: dv.getFloat32(a + 8, true) });
    }
    return out;
  }
  pathLength(mtr) {
    const m = this.mtr;
    m.check(m.x.mtr_path_length(this.at, mtr, m.s('u32')), 'mtr_path_length');
    return m.dv.getFloat32(m.s('u32'), true);
  }
  /** The path point at parameter s, as [x, y]. */
  pathPoint(mtr, s) {
    const m = this.mtr;
    m.check(m.x.mtr_path_point(this.at, mtr, s, m.s('vec')), 'mtr_path_point');
    const f = m.f32, i = m.s('vec') >> 2;
    return [f[i], f[i + 1]];
  }
  /** The path's vertices as a Float32Array [x0, y0, x1, y1, ...]. */
  pathVertices(mtr) {
    const m = this.mtr;
    m.check(m.x.mtr_path_vertices(this.at, mtr, m.s('list'), LIST_CAP * 1.5, m.s('n')), 'mtr_path_vertices');
    const n = Math.min(m.dv.getUint32(m.s('n'), true), LIST_CAP * 1.5);
    return m.f32.slice(m.s('list') >> 2, (m.s('list') >> 2) + 2 * n);
  }
  lineOfSight(ax, ay, bx, by) {
    const m = this.mtr;
    m.check(m.x.mtr_map_line_of_sight(this.at, ax, ay, bx, by, m.s('u32')), 'mtr_map_line_of_sight');
    return m.dv.getUint8(m.s('u32')) !== 0;
  }
  /** Sets the pose and view that sees() uses (one write per frame). */
  setEye(pose, view) {
    this.mtr.writePose(this.mtr.s('pose'), pose);
    this.mtr.writeView(this.mtr.s('view'), view);
  }
  /** mtr_sees with the pose and view of the last setEye. */
  sees(px, py) {
    const m = this.mtr;
    m.check(m.x.mtr_sees(this.at, m.s('pose'), m.s('view'), px, py, m.s('u32')), 'mtr_sees');
    return m.dv.getUint8(m.s('u32')) !== 0;
  }
  /** One step of the runtime's motion model: returns [x, y, vx, vy]. */
  advance(px, py, vx, vy, dt) {
    const m = this.mtr, f = m.f32, i = m.s('tin') >> 2;
    f[i] = px;
    f[i + 1] = py;
    f[i + 2] = vx;
    f[i + 3] = vy;
    m.check(m.x.mtr_advance(this.at, m.s('tin'), dt, m.s('tout')), 'mtr_advance');
    const o = m.s('tout') >> 2, g = m.f32;
    return [g[o], g[o + 1], g[o + 2], g[o + 3]];
  }
}

export class Planner {
  /**
   * A planner in a buffer of the arena (mtr_planner_layout bytes).
   * @param {MapView} map
   */
  constructor(map, cfg, start, capacity) {
    const m = map.mtr, x = m.x;
    this.mtr = m;
    this.map = map;
    m.check(x.mtr_planner_layout(capacity, cfg.horizon, m.s('layout')), 'mtr_planner_layout');
    const bytes = m.dv.getUint32(m.s('layout'), true);
    const align = m.dv.getUint32(m.s('layout') + 4, true);
    this.bytes = bytes;
    this.mem = m.arena.alloc(bytes, align);
    m.writeConfig(m.s('cfg'), cfg);
    m.writePose(m.s('pose'), start);
    m.check(x.mtr_planner_create(map.at, m.s('cfg'), m.s('pose'), capacity, this.mem, bytes, m.s('handle')), 'mtr_planner_create');
    this.at = m.dv.getUint32(m.s('handle'), true);
    m.check(x.mtr_planner_config(this.at, m.s('cfg')), 'mtr_planner_config');
    this.config = m.readConfig(m.s('cfg'));
  }
  /** Address of the scratch target array (MtrTarget x, y, vx, vy), TARGET_CAP long. */
  get targetsAt() {
    return this.mtr.s('targets');
  }
  /** One frame with the first n targets written at targetsAt. */
  step(n, groupSize) {
    const m = this.mtr;
    m.check(m.x.mtr_planner_step(this.at, this.targetsAt, n, groupSize, m.s('step')), 'mtr_planner_step');
    const dv = m.dv, a = m.s('step');
    return {
      pose: m.readPose(a),
      status: dv.getUint32(a + 12, true),
      targets: dv.getUint32(a + 16, true),
      ghosts: dv.getUint32(a + 20, true),
      score: dv.getUint32(a + 24, true),
      plan_len: dv.getUint32(a + 28, true),
    };
  }
  list(fn, name) {
    const m = this.mtr;
    m.check(fn(this.at, m.s('list'), LIST_CAP, m.s('n')), name);
    const n = Math.min(m.dv.getUint32(m.s('n'), true), LIST_CAP);
    return m.f32.slice(m.s('list') >> 2, (m.s('list') >> 2) + 2 * n);
  }
  /** The plan as a Float32Array [x0, y0, ...]. */
  plan() {
    return this.list(this.mtr.x.mtr_planner_plan, 'mtr_planner_plan');
  }
  /** The ghosts of the last step as a Float32Array [x0, y0, ...]. */
  ghosts() {
    return this.list(this.mtr.x.mtr_planner_ghosts, 'mtr_planner_ghosts');
  }
  /** While searching: {goal, possible} (goal NONE when none); null otherwise. */
  search() {
    const m = this.mtr;
    m.check(m.x.mtr_planner_search(this.at, m.s('u32'), m.s('n')), 'mtr_planner_search');
    const goal = m.dv.getUint32(m.s('u32'), true), possible = m.dv.getUint32(m.s('n'), true);
    return possible === NONE ? null : { goal, possible };
  }
  /** The search believes the group may be in MTR `mtr`. */
  maybeIn(mtr) {
    const m = this.mtr;
    m.check(m.x.mtr_planner_maybe_in(this.at, mtr, m.s('u32')), 'mtr_planner_maybe_in');
    return m.dv.getUint8(m.s('u32')) !== 0;
  }
  currentMtr() {
    const m = this.mtr;
    m.check(m.x.mtr_planner_current_mtr(this.at, m.s('u32')), 'mtr_planner_current_mtr');
    return m.dv.getUint32(m.s('u32'), true);
  }
}
