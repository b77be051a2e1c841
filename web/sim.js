// sim.js: what the viewer simulates around the camera, all on the map of
// the WebAssembly runtime (mtr.js):
//
// * rng(seed): a small seeded generator (mulberry32), so a seed replays a run.
// * FlowField: breadth-first distances to the goal cell over free cells
//   (8-neighbours, no corner cutting); the flock descends it, so it walks
//   around obstacles to wherever the user clicked.
// * Flock: n targets steering down the flow field with separation and a
//   little noise, at most `speed`, moved by the runtime's motion model
//   (mtr_advance: they never enter an obstacle).
// * ReactiveCamera: the paper's reactive baseline (as sim/src/camera/reactive.rs):
//   head for the point at the preferred distance (half the view range) from
//   the visible targets' centroid, on the line from the camera, and look at
//   the centroid; seeing nothing, stay.
// * visibleRegion: the camera's view clipped by the obstacles, by the
//   runtime's own line-of-sight rule: per ray, the farthest visible point
//   (a segment that contains a blocked one is blocked, so bisection finds it).

export function rng(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** Per-cell free flags of a map, read once through the ABI. */
export function freeGrid(map) {
  const n = map.width * map.height;
  const free = new Uint8Array(n);
  for (let c = 0; c < n; c++) free[c] = map.isFree(c) ? 1 : 0;
  return free;
}

export class FlowField {
  constructor(map, free, goal) {
    const w = map.width, h = map.height;
    this.map = map;
    this.w = w;
    this.h = h;
    this.dist = new Int32Array(w * h).fill(-1);
    const g = map.cellAt(goal[0], goal[1]);
    this.goal = goal;
    if (g === 0xffffffff || !free[g]) return;
    const q = new Int32Array(w * h);
    let head = 0, tail = 0;
    q[tail++] = g;
    this.dist[g] = 0;
    while (head < tail) {
      const c = q[head++], cx = c % w, cy = (c - cx) / w, d = this.dist[c];
      for (let dy = -1; dy <= 1; dy++) {
        for (let dx = -1; dx <= 1; dx++) {
          if (!dx && !dy) continue;
          const nx = cx + dx, ny = cy + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const nc = ny * w + nx;
          if (!free[nc] || this.dist[nc] >= 0) continue;
          if (dx && dy && !(free[cy * w + nx] && free[ny * w + cx])) continue;
          this.dist[nc] = d + 1;
          q[tail++] = nc;
        }
      }
    }
  }
  /** Unit direction toward the goal from world point p ([0, 0] at the goal or unreachable). */
  direction(px, py) {
    const m = this.map, w = this.w;
    const c = m.cellAt(px, py);
    if (c === 0xffffffff || this.dist[c] < 0) return [0, 0];
    if (this.dist[c] <= 1) {
      const dx = this.goal[0] - px, dy = this.goal[1] - py, l = Math.hypot(dx, dy);
      return l > 1e-6 ? [dx / l, dy / l] : [0, 0];
    }
    const cx = c % w, cy = (c - cx) / w;
    let best = c, bd = this.dist[c];
    for (let dy = -1; dy <= 1; dy++) {
      for (let dx = -1; dx <= 1; dx++) {
        const nx = cx + dx, ny = cy + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= this.h) continue;
        const nc = ny * w + nx, d = this.dist[nc];
        if (d >= 0 && d < bd) {
          bd = d;
          best = nc;
        }
      }
    }
    const bx = best % w, by = (best - bx) / w;
    const tx = m.originX + (bx + 0.5) * m.cellSize, ty = m.originY + (by + 0.5) * m.cellSize;
    const dx = tx - px, dy = ty - py, l = Math.hypot(dx, dy);
    return l > 1e-6 ? [dx / l, dy / l] : [0, 0];
  }
}

export class Flock {
  /** n targets scattered over free cells within `radius` of `centre`. */
  constructor(map, free, n, centre, radius, random) {
    this.map = map;
    this.n = n;
    this.random = random;
    this.pos = new Float32Array(2 * n);
    this.vel = new Float32Array(2 * n);
    const cs = map.cellSize;
    for (let k = 0; k < n; k++) {
      let x = centre[0], y = centre[1];
      for (let tries = 0; tries < 64; tries++) {
        const a = random() * 2 * Math.PI, r = Math.sqrt(random()) * radius;
        const px = centre[0] + r * Math.cos(a), py = centre[1] + r * Math.sin(a);
        const c = map.cellAt(px, py);
        if (c !== 0xffffffff && free[c] && map.lineOfSight(centre[0], centre[1], px, py)) {
          x = px;
          y = py;
          break;
        }
      }
      this.pos[2 * k] = x;
      this.pos[2 * k + 1] = y;
    }
    this.sep = 0.8 * cs;
  }
  step(field, speed, dt) {
    const n = this.n, p = this.pos, v = this.vel, map = this.map, sep = this.sep, sep2 = sep * sep;
    for (let k = 0; k < n; k++) {
      const x = p[2 * k], y = p[2 * k + 1];
      const d = field.direction(x, y);
      let ax = d[0], ay = d[1];
      for (let j = 0; j < n; j++) {
        if (j === k) continue;
        const dx = x - p[2 * j], dy = y - p[2 * j + 1], d2 = dx * dx + dy * dy;
        if (d2 < sep2 && d2 > 1e-9) {
          const l = Math.sqrt(d2);
          ax += (dx / l) * (1 - l / sep) * 1.5;
          ay += (dy / l) * (1 - l / sep) * 1.5;
        }
      }
      ax += (this.random() - 0.5) * 0.6;
      ay += (this.random() - 0.5) * 0.6;
      let vx = 0.75 * v[2 * k] + 0.25 * ax * speed, vy = 0.75 * v[2 * k + 1] + 0.25 * ay * speed;
      const s = Math.hypot(vx, vy);
      if (s > speed) {
        vx *= speed / s;
        vy *= speed / s;
      }
      const r = map.advance(x, y, vx, vy, dt);
      p[2 * k] = r[0];
      p[2 * k + 1] = r[1];
      v[2 * k] = r[2];
      v[2 * k + 1] = r[3];
    }
  }
}

export class ReactiveCamera {
  constructor(map, cfg, start) {
    this.map = map;
    this.cfg = cfg;
    this.pose = { ...start };
  }
  /** seen: Float32Array [x, y, ...] of the visible targets. */
  step(seen, nSeen) {
    if (nSeen === 0) return { pose: { ...this.pose }, status: 2 };
    let cx = 0, cy = 0;
    for (let k = 0; k < nSeen; k++) {
      cx += seen[2 * k];
      cy += seen[2 * k + 1];
    }
    cx /= nSeen;
    cy /= nSeen;
    const { x, y } = this.pose;
    const pref = 0.5 * (this.cfg.view.r_near + this.cfg.view.r_far);
    const dx = cx - x, dy = cy - y, l = Math.hypot(dx, dy);
    let gx = x, gy = y;
    if (l > 1e-6) {
      gx = cx - (dx / l) * pref;
      gy = cy - (dy / l) * pref;
    }
    const mx = gx - x, my = gy - y, ml = Math.hypot(mx, my);
    const step = this.cfg.camera_speed * this.cfg.dt;
    let vx = 0, vy = 0;
    if (ml > 1e-6) {
      const k = Math.min(step, ml) / ml / this.cfg.dt;
      vx = mx * k;
      vy = my * k;
    }
    const r = this.map.advance(x, y, vx, vy, this.cfg.dt);
    const heading = Math.atan2(cy - r[1], cx - r[0]);
    this.pose = { x: r[0], y: r[1], heading };
    return { pose: { ...this.pose }, status: 0 };
  }
}

/** The view polygon [x0, y0, ...] (camera first) clipped by line of sight. */
export function visibleRegion(map, pose, view, rays) {
  const full = view.angle >= 2 * Math.PI;
  const a0 = full ? 0 : pose.heading - view.angle / 2;
  const span = full ? 2 * Math.PI : view.angle;
  const out = [pose.x, pose.y];
  for (let i = 0; i <= rays; i++) {
    const a = a0 + (span * i) / rays, ux = Math.cos(a), uy = Math.sin(a);
    let lo = 0, hi = view.r_far;
    if (!map.lineOfSight(pose.x, pose.y, pose.x + ux * hi, pose.y + uy * hi)) {
      for (let it = 0; it < 11; it++) {
        const mid = 0.5 * (lo + hi);
        if (map.lineOfSight(pose.x, pose.y, pose.x + ux * mid, pose.y + uy * mid)) lo = mid;
        else hi = mid;
      }
    } else {
      lo = hi;
    }
    out.push(pose.x + ux * lo, pose.y + uy * lo);
  }
  return out;
}
