// scenario.js: the runtime's golden scenario (mtr_runtime::scenario, the
// one the firmware check runs on a Cortex-M4F) driven through the
// WebAssembly build of the C ABI, as mtr-capi/examples/follow.c drives the
// native one. A group of 8 whose centre walks MTR 0's supporting path and
// back at 90 % of the targets' top speed; the planner (capacity 16,
// horizon 20) sees them by mtr_sees.
//
// Out: one line per frame, "frame x y heading" with the pose's float bits
// in hex, the format of `cargo run -p mtr-capi --example golden_poses`.
// Arithmetic is float32 throughout (Math.fround after every operation:
// for +, -, *, / a double result rounded to float32 equals the float32
// operation), so the poses can be compared bit for bit.

import { Planner } from './mtr.js';

const GROUP = 8;
const f = Math.fround;

function hex(v) {
  const b = new DataView(new ArrayBuffer(4));
  b.setFloat32(0, v, true);
  return b.getUint32(0, true).toString(16).padStart(8, '0');
}

/**
 * @param {import('./mtr.js').Mtr} mtr
 * @param {Uint8Array} bytes the .mtr file
 * @param {number} frames
 * @returns {string[]}
 */
export function goldenLines(mtr, bytes, frames) {
  const map = mtr.loadMap(bytes);
  const cs = map.cellSize;
  const cfg = {
    horizon: 20,
    dt: f(0.1),
    camera_speed: f(f(20) * cs),
    target_speed: f(f(10) * cs),
    view: { angle: f(1.6), r_near: 0, r_far: f(f(25) * cs) },
    ghosts: true,
    unlimited_speed: false,
    standoff: true,
    search: true,
  };
  const len = map.mtrCount > 0 ? map.pathLength(0) : 0;
  const hasPath = map.mtrCount > 0 && len > 0;
  const centreAt = (s) =>
    hasPath
      ? map.pathPoint(0, s)
      : [f(map.originX + f(f(f(0.5) * cs) * map.width)), f(map.originY + f(f(f(0.5) * cs) * map.height))];
  const ds = hasPath ? f(f(f(f(0.9) * cfg.target_speed) * cfg.dt) / len) : 0;
  const offs = [];
  for (let k = 0; k < GROUP; k++) {
    offs.push([f(f(f((k % 3) - 1) * f(0.8)) * cs), f(f(f(Math.floor(k / 3) - 1) * f(0.8)) * cs)]);
  }
  const c0 = centreAt(0);
  const pos = [], vel = [];
  for (let k = 0; k < GROUP; k++) {
    pos.push([c0[0], c0[1]]);
    vel.push([0, 0]);
  }
  let pose = { x: c0[0], y: c0[1], heading: 0 };
  const planner = new Planner(map, cfg, pose, 16);
  let s = 0, dir = 1;
  const lines = [];
  for (let fr = 0; fr < frames; fr++) {
    map.setEye(pose, cfg.view);
    let n = 0;
    for (let k = 0; k < GROUP; k++) {
      if (map.sees(pos[k][0], pos[k][1])) {
        const i = (planner.targetsAt >> 2) + 4 * n;
        const g = mtr.f32;
        g[i] = pos[k][0];
        g[i + 1] = pos[k][1];
        g[i + 2] = vel[k][0];
        g[i + 3] = vel[k][1];
        n++;
      }
    }
    const out = planner.step(n, GROUP);
    pose = out.pose;
    lines.push(`${fr} ${hex(pose.x)} ${hex(pose.y)} ${hex(pose.heading)}`);
    s = f(s + f(dir * ds));
    if (s >= 1) {
      s = 1;
      dir = -1;
    } else if (s <= 0) {
      s = 0;
      dir = 1;
    }
    const c = centreAt(s);
    for (let k = 0; k < GROUP; k++) {
      const gx = f(c[0] + offs[k][0]), gy = f(c[1] + offs[k][1]);
      const v = mtr.clipSpeed(f(f(gx - pos[k][0]) / cfg.dt), f(f(gy - pos[k][1]) / cfg.dt), cfg.target_speed);
      const r = map.advance(pos[k][0], pos[k][1], v[0], v[1], cfg.dt);
      pos[k] = [r[0], r[1]];
      vel[k] = [r[2], r[3]];
    }
  }
  return lines;
}
