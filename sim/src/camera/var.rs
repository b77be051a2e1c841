//! The VAR camera (section 9.1, after Oskam et al. 2009): a roadmap of discs
//! in free space with Monte-Carlo visibility between discs; a reactive
//! waypoint rule when more than half the targets are visible, and
//! visibility-aware A* on the roadmap otherwise.
//!
//! Roadmap ([`Roadmap::new`], built once per map and shared by every run):
//! one disc per square of a lattice of `spacing` cells, centred on the free
//! cell of the square with the most clearance, as large as that clearance
//! (capped at `0.75·spacing`, dropped below half a cell — the known
//! weakness of this roadmap in narrow passages); an edge between two discs
//! that overlap, or sit in neighbouring lattice squares, and see each
//! other's centres; for every
//! pair of discs within `r_far` of each other, visibility = the fraction of
//! `rays` random point pairs (one in each disc) in line of sight.
//!
//! Runtime, with `D_c` the disc nearest the camera:
//! * more than half the group visible: `D_r` is the disc closest to the visible
//!   centroid among those ahead of it (along the mean visible velocity) and
//!   less than fully visible from `D_c`; the waypoint is on the ray from
//!   `D_r` through `D_c`, at the preferred viewing distance from `D_r`.
//! * some visible, ≤ half: A* over the roadmap from `D_c` toward the disc
//!   `D_t` at the targets' predicted position (centroid + mean velocity ×
//!   `lookahead`), edge cost `length · (1 + w·(1 − vis(node, D_t)))`, goal:
//!   any disc within the preferred distance of `D_t` seeing it ≥ 75%.
//!   The camera moves toward the next disc of that path.
//! * none visible: stay.
//!
//! The heading is always the one that puts the most visible targets in view.
use super::{Camera, CameraParams, Observation, best_heading, move_toward};
use crate::env::{Env, Pose};
use crate::geom::{self, V2};
use crate::rng::Rng;
use rayon::prelude::*;
use std::collections::{BinaryHeap, VecDeque};

/// Edges (neighbour, distance) and visibility (other disc, rays in sight) of one disc.
type DiscLinks = (Vec<(u32, f32)>, Vec<(u32, u16)>);

/// Roadmap parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoadmapParams {
    /// Lattice spacing of disc centres. [Unit: cells]
    pub spacing: f32,
    /// Monte-Carlo rays per disc pair.
    pub rays: u32,
    /// Only pairs closer than this get a visibility value. [Unit: world units]
    pub max_range: f32,
}

/// One disc of the roadmap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disc {
    /// Centre. [Unit: world units]
    pub c: V2,
    /// Radius. [Unit: world units]
    pub r: f32,
}

/// The VAR roadmap: discs, edges and pairwise visibility.
#[derive(Clone, Debug)]
pub struct Roadmap {
    /// Discs.
    pub discs: Vec<Disc>,
    /// Adjacency: (neighbour, centre distance). [Unit: world units]
    pub edges: Vec<Vec<(u32, f32)>>,
    /// Visibility per disc: sorted (other disc, rays in sight).
    vis: Vec<Vec<(u32, u16)>>,
    /// Rays per pair.
    pub rays: u32,
    /// Nearest disc (geodesically) of every free cell, `u32::MAX` if none.
    cell_disc: Vec<u32>,
}

impl Roadmap {
    /// Builds the roadmap for `env` (deterministic from `seed`).
    pub fn new(env: &dyn Env, p: RoadmapParams, seed: u64) -> Roadmap {
        let cs = env.cell_size();
        let step = (p.spacing * cs).max(cs);
        let o = env.origin();
        let (wx, wy) = (env.width() as f32 * cs, env.height() as f32 * cs);
        let mut discs = Vec::new();
        let mut lattice_of = Vec::new();
        let nx = (wx / step).floor().max(0.0) as i64;
        let ny = (wy / step).floor().max(0.0) as i64;
        let mut lattice = vec![u32::MAX; (nx * ny).max(0) as usize];
        for iy in 0..ny {
            for ix in 0..nx {
                // The free cell of this lattice square with the most clearance
                // (the lattice centre when tied), so that narrow passages still
                // get discs where they can.
                let mut best: Option<(f32, V2)> = None;
                let c0 = [
                    o[0] + (ix as f32 + 0.5) * step,
                    o[1] + (iy as f32 + 0.5) * step,
                ];
                let k = (step / cs).round().max(1.0) as i64;
                let (col0, row0) = (
                    ((ix as f32 * step) / cs).floor() as i64,
                    ((iy as f32 * step) / cs).floor() as i64,
                );
                let mut cands = vec![c0];
                for r in row0..row0 + k {
                    for col in col0..col0 + k {
                        cands.push([o[0] + (col as f32 + 0.5) * cs, o[1] + (r as f32 + 0.5) * cs]);
                    }
                }
                for c in cands {
                    if !env.free_at(c) {
                        continue;
                    }
                    let r = clearance(env, c, 0.75 * step);
                    if best.is_none_or(|b| r > b.0 + 1e-4) {
                        best = Some((r, c));
                    }
                }
                if let Some((r, c)) = best
                    && r >= 0.5 * cs
                {
                    lattice[(iy * nx + ix) as usize] = discs.len() as u32;
                    lattice_of.push((ix, iy));
                    discs.push(Disc { c, r });
                }
            }
        }
        let n = discs.len();
        let reach = ((p.max_range + 1.5 * step) / step).ceil() as i64;
        // Per disc (in parallel): edges and visibility to every later disc in
        // range. Each pair has its own random stream, so the values do not
        // depend on the thread count.
        let per_disc: Vec<DiscLinks> = (0..n)
            .into_par_iter()
            .map(|i| {
                let mut e = Vec::new();
                let mut v = Vec::new();
                let (ix, iy) = lattice_of[i];
                for jy in (iy - reach).max(0)..=(iy + reach).min(ny - 1) {
                    for jx in (ix - reach).max(0)..=(ix + reach).min(nx - 1) {
                        let j = lattice[(jy * nx + jx) as usize];
                        if j == u32::MAX || (j as usize) <= i {
                            continue;
                        }
                        let (a, b) = (discs[i], discs[j as usize]);
                        let d = geom::dist(a.c, b.c);
                        let lattice_nb = (jx - ix).abs() <= 1 && (jy - iy).abs() <= 1;
                        if (d < a.r + b.r + 1e-4 || lattice_nb) && env.line_of_sight(a.c, b.c) {
                            e.push((j, d));
                        }
                        if d <= p.max_range + a.r + b.r {
                            let mut rng = Rng::derive(seed, ((i as u64) << 32) | j as u64);
                            let mut hit = 0u16;
                            for _ in 0..p.rays {
                                let pa = rng.in_disc(a.c, a.r);
                                let pb = rng.in_disc(b.c, b.r);
                                if env.line_of_sight(pa, pb) {
                                    hit += 1;
                                }
                            }
                            v.push((j, hit));
                        }
                    }
                }
                (e, v)
            })
            .collect();
        let mut edges = vec![Vec::new(); n];
        let mut vis = vec![Vec::new(); n];
        for (i, (e, v)) in per_disc.into_iter().enumerate() {
            for (j, d) in e {
                edges[i].push((j, d));
                edges[j as usize].push((i as u32, d));
            }
            for (j, h) in v {
                vis[i].push((j, h));
                vis[j as usize].push((i as u32, h));
            }
        }
        for e in &mut edges {
            e.sort_by_key(|a| a.0);
        }
        for v in &mut vis {
            v.sort_unstable();
        }
        // Multi-source BFS: nearest disc of every free cell.
        let mut cell_disc = vec![u32::MAX; env.len() as usize];
        let mut q = VecDeque::new();
        for (i, d) in discs.iter().enumerate() {
            if let Some(c) = env.cell_at(d.c)
                && cell_disc[c as usize] == u32::MAX
            {
                cell_disc[c as usize] = i as u32;
                q.push_back(c);
            }
        }
        while let Some(c) = q.pop_front() {
            let di = cell_disc[c as usize];
            crate::nav::neighbours(env, c, |j, _| {
                if cell_disc[j as usize] == u32::MAX {
                    cell_disc[j as usize] = di;
                    q.push_back(j);
                }
            });
        }
        Roadmap {
            discs,
            edges,
            vis,
            rays: p.rays.max(1),
            cell_disc,
        }
    }

    /// Visibility between two discs in `[0, 1]` (1 for the same disc, 0 when out of range).
    pub fn visibility(&self, a: u32, b: u32) -> f32 {
        if a == b {
            return 1.0;
        }
        let v = &self.vis[a as usize];
        match v.binary_search_by_key(&b, |e| e.0) {
            Ok(k) => v[k].1 as f32 / self.rays as f32,
            Err(_) => 0.0,
        }
    }

    /// The disc nearest (by free-space distance) to `p`.
    pub fn nearest(&self, env: &dyn Env, p: V2) -> Option<u32> {
        let c = env.cell_at(p)?;
        let d = self.cell_disc[c as usize];
        (d != u32::MAX).then_some(d)
    }

    /// Visibility-aware A* from `start` to a disc that sees `target` well.
    pub fn plan(&self, start: u32, target: u32, near: f32, w: f32) -> Option<Vec<u32>> {
        #[derive(PartialEq)]
        struct It(f32, u32);
        impl Eq for It {}
        impl PartialOrd for It {
            fn partial_cmp(&self, o: &Self) -> Option<core::cmp::Ordering> {
                Some(self.cmp(o))
            }
        }
        impl Ord for It {
            fn cmp(&self, o: &Self) -> core::cmp::Ordering {
                o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
            }
        }
        let n = self.discs.len();
        let tc = self.discs[target as usize].c;
        let h = |i: u32| geom::dist(self.discs[i as usize].c, tc);
        let goal = |i: u32| i == target || (h(i) <= near && self.visibility(i, target) >= 0.75);
        let mut g = vec![f32::INFINITY; n];
        let mut prev = vec![u32::MAX; n];
        let mut heap = BinaryHeap::new();
        g[start as usize] = 0.0;
        heap.push(It(h(start), start));
        while let Some(It(_, i)) = heap.pop() {
            if goal(i) {
                let mut path = vec![i];
                let mut k = i;
                while prev[k as usize] != u32::MAX {
                    k = prev[k as usize];
                    path.push(k);
                }
                path.reverse();
                return Some(path);
            }
            for &(j, d) in &self.edges[i as usize] {
                let cost = d * (1.0 + w * (1.0 - self.visibility(j, target)));
                let ng = g[i as usize] + cost;
                if ng < g[j as usize] {
                    g[j as usize] = ng;
                    prev[j as usize] = i;
                    heap.push(It(ng + h(j), j));
                }
            }
        }
        None
    }
}

/// Distance from `c` to the nearest blocked cell (or grid edge), capped at `cap`.
fn clearance(env: &dyn Env, c: V2, cap: f32) -> f32 {
    let cs = env.cell_size();
    let o = env.origin();
    let k = (cap / cs).ceil() as i64 + 1;
    let (gx, gy) = ((c[0] - o[0]) / cs, (c[1] - o[1]) / cs);
    let (ci, ri) = (gx.floor() as i64, gy.floor() as i64);
    let mut best = cap;
    for r in (ri - k)..=(ri + k) {
        for col in (ci - k)..=(ci + k) {
            let inside = col >= 0 && r >= 0 && col < env.width() as i64 && r < env.height() as i64;
            if inside && env.is_free((r * env.width() as i64 + col) as u32) {
                continue;
            }
            let q = [
                o[0] + gx.clamp(col as f32, col as f32 + 1.0) * cs,
                o[1] + gy.clamp(r as f32, r as f32 + 1.0) * cs,
            ];
            best = best.min(geom::dist(c, q));
        }
    }
    best
}

/// The VAR camera.
pub struct Var<'e> {
    env: &'e dyn Env,
    params: CameraParams,
    map: &'e Roadmap,
    /// A* weight on poor visibility.
    pub visibility_weight: f32,
    /// Prediction look-ahead for the A* target. [Unit: steps]
    pub lookahead: f32,
    path: Vec<u32>,
}

impl core::fmt::Debug for Var<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Var")
            .field("discs", &self.map.discs.len())
            .finish()
    }
}

impl<'e> Var<'e> {
    pub fn new(env: &'e dyn Env, params: CameraParams, map: &'e Roadmap) -> Self {
        Var {
            env,
            params,
            map,
            visibility_weight: 2.0,
            lookahead: 10.0,
            path: Vec::new(),
        }
    }
}

impl Camera for Var<'_> {
    fn name(&self) -> String {
        "var".into()
    }
    fn support_path(&self) -> Vec<V2> {
        self.path
            .iter()
            .map(|&i| self.map.discs[i as usize].c)
            .collect()
    }
    fn step(&mut self, obs: &Observation<'_>) -> Pose {
        let env = self.env;
        let pts: Vec<V2> = obs.seen.iter().map(|s| s.pos).collect();
        let Some(c) = geom::centroid(pts.iter().copied()) else {
            self.path.clear();
            return obs.pose;
        };
        let u = geom::centroid(obs.seen.iter().map(|s| s.vel)).unwrap_or([0.0, 0.0]);
        let dpref = self.params.preferred_distance();
        let Some(dc) = self.map.nearest(env, obs.pose.pos) else {
            // Off the roadmap (e.g. in a passage too narrow for discs): act reactively.
            let want = geom::sub(
                c,
                geom::scale(geom::unit(geom::sub(c, obs.pose.pos)), dpref),
            );
            let pos = move_toward(env, obs.pose.pos, want, self.params.speed);
            return Pose {
                pos,
                heading: best_heading(pos, &self.params.view, &pts, obs.pose.heading),
            };
        };
        let want = if 2 * obs.seen.len() as u32 > obs.group_size {
            self.path.clear();
            // Reactive waypoint rule with the occlusion-risk disc D_r.
            let ud = geom::unit(u);
            let mut best: Option<(f32, u32)> = None;
            for (i, d) in self.map.discs.iter().enumerate() {
                let rel = geom::sub(d.c, c);
                if geom::len(rel) > self.params.view.r_far || geom::dot(rel, ud) < 0.0 {
                    continue;
                }
                if self.map.visibility(dc, i as u32) >= 1.0 {
                    continue;
                }
                let dd = geom::len(rel);
                if best.is_none_or(|b| dd < b.0) {
                    best = Some((dd, i as u32));
                }
            }
            match best {
                Some((_, dr)) => {
                    let rc = self.map.discs[dr as usize].c;
                    let dir = geom::unit(geom::sub(self.map.discs[dc as usize].c, rc));
                    let dir = if geom::len(dir) == 0.0 {
                        geom::unit(geom::sub(obs.pose.pos, rc))
                    } else {
                        dir
                    };
                    geom::add(rc, geom::scale(dir, dpref))
                }
                None => geom::sub(
                    c,
                    geom::scale(geom::unit(geom::sub(c, obs.pose.pos)), dpref),
                ),
            }
        } else {
            let pred = geom::add(c, geom::scale(u, self.lookahead));
            let dt = self
                .map
                .nearest(env, pred)
                .or_else(|| self.map.nearest(env, c));
            match dt.and_then(|dt| self.map.plan(dc, dt, dpref, self.visibility_weight)) {
                Some(path) => {
                    self.path = path;
                    // Aim one disc past the path disc nearest the camera.
                    let near_i = (0..self.path.len())
                        .min_by(|&a, &b| {
                            let da =
                                geom::dist(self.map.discs[self.path[a] as usize].c, obs.pose.pos);
                            let db =
                                geom::dist(self.map.discs[self.path[b] as usize].c, obs.pose.pos);
                            da.total_cmp(&db)
                        })
                        .unwrap_or(0);
                    let next = self.path[(near_i + 1).min(self.path.len() - 1)];
                    self.map.discs[next as usize].c
                }
                None => {
                    self.path.clear();
                    geom::sub(
                        c,
                        geom::scale(geom::unit(geom::sub(c, obs.pose.pos)), dpref),
                    )
                }
            }
        };
        let pos = move_toward(env, obs.pose.pos, want, self.params.speed);
        Pose {
            pos,
            heading: best_heading(pos, &self.params.view, &pts, obs.pose.heading),
        }
    }
}
