//! The planner's step, over its two halves of state: [`State`] (inline,
//! grows with the horizon `H` only) and [`Work`] (the per-target tables,
//! borrowed; see [`super::memory`]). The steps are those of the module
//! overview of [`super`]; every function here is one of them.
// `!(a <= b)` is deliberate: it also rejects NaN. Index loops walk
// parallel fixed arrays.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

use super::cells::{CellCache, CellRead};
use super::cover::{Cover, part_range};
use super::memory::{EMPTY, Work, pack_cell, unpack_cell};
use super::search::{
    Belief, MtrSet, SEARCH_AFTER, SEARCH_MTRS, SEARCH_STALL, SearchInfo, SearchScratch,
};
use super::standoff::{GROUP0, Group, LIN0, Lin, Standoff};
use super::subinterval::{best_subinterval, round_count};
use super::{BINS, MAX_NEIGHBOURS, PlannerConfig, SLOTS, Status, StepOutput, TargetObs};
use crate::camera::{CameraPose, sees, wrap_angle};
use crate::chain::{Direction, solve_chain};
use crate::fmath::{self, max_sel, min_sel};
use crate::ghost::{ghost_radius, place_ghosts};
use crate::lp::{Lp, LpStatus};
use crate::map::MtrMap;
use crate::predict::{advance, advance_known, clip_speed};
use crate::route::Router;
use core::f32::consts::TAU;
use mtr_format::{Entry as RawEntry, dequantize};

// The probe steps keep a target's neighbours with an entry in a `u32`.
const _: () = assert!(MAX_NEIGHBOURS <= 32, "neighbour sets are 32-bit words");

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Mode {
    /// Heading for `(mtr, param)`; `None` = goal not chosen yet.
    Approach(Option<(u32, f32)>),
    /// On MTR `mtr`'s path at parameter `x`.
    OnPath { mtr: u32, x: f32 },
}

#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Neighbour {
    mtr: u32,
    /// Meeting parameter on the current path.
    a: f32,
    /// Meeting parameter on the neighbour's path.
    b: f32,
    /// Distance between the two meeting points. [Unit: world units]
    gap: f32,
}

/// Working memory that one stage at a time uses: the lookup pass's cell
/// reads and the switch slots' cover (on path, from the lookup pass to the
/// switch slots' scoring), the LP
/// (on path, where the chain pass falls short), the route search (off
/// path, [`Router`]) or the searching camera's. None keeps anything from
/// one call to the next, so they share one place (memory: the largest,
/// not their sum).
#[derive(Clone, Debug)]
// The LP and the route search are ~8 KiB at H = 20, the cover and the
// cell reads 8.0 KiB together (the point is to hold one of them).
#[allow(clippy::large_enum_variant)]
enum Scratch<const H: usize> {
    Lp(Lp<H, H>),
    Route(Router),
    Search(SearchScratch),
    Lookup(Lookup<H>),
}

/// The on-path lookup's scratch: the cell reads and the switch slots'
/// cover, kept only with a stand-off (`weighs`; see
/// [`Core::lookup_intervals`]).
#[derive(Clone, Debug)]
struct Lookup<const H: usize> {
    cells: CellCache,
    cover: Cover<H>,
    weighs: bool,
}

impl<const H: usize> Scratch<H> {
    // Switching writes an all-zero value (`Lp::zeroed`, `Router::zeroed`),
    // which compiles to a `memset` straight into place. Measured on the
    // Cortex-M4F: building `Lp::new()` / `Router::new()` as a temporary put
    // ~8 KiB each on the stack (`step` peaked at 21 KiB instead of 1.7
    // KiB), and a constant with a non-zero byte is copied from 8 KiB of
    // flash.
    const LP: Self = Scratch::Lp(Lp::zeroed());

    /// The LP, made empty if the route search had the place.
    fn lp(&mut self) -> Option<&mut Lp<H, H>> {
        if !matches!(self, Scratch::Lp(_)) {
            *self = Self::LP;
        }
        match self {
            Scratch::Lp(lp) => Some(lp),
            _ => None,
        }
    }

    /// The lookup's scratch, nothing read and all counts 0 (made so in
    /// place when it had the place already); the cover is kept when
    /// `weighs`.
    fn lookup_cleared(&mut self, weighs: bool) -> Option<&mut Lookup<H>> {
        match self {
            Scratch::Lookup(l) => {
                l.cells.clear();
                if weighs {
                    l.cover.clear();
                }
            }
            _ => {
                *self = Scratch::Lookup(Lookup {
                    cells: CellCache::ZERO,
                    cover: Cover::ZERO,
                    weighs: false,
                })
            }
        }
        match self {
            Scratch::Lookup(l) => {
                l.weighs = weighs;
                Some(l)
            }
            _ => None,
        }
    }

    /// The lookup's scratch, where it has the place.
    #[inline]
    fn lookup_mut(&mut self) -> Option<&mut Lookup<H>> {
        match self {
            Scratch::Lookup(l) => Some(l),
            _ => None,
        }
    }

    /// The switch slots' cover, where it has the place and is kept.
    #[inline]
    fn cover_mut(&mut self) -> Option<&mut Cover<H>> {
        match self {
            Scratch::Lookup(l) if l.weighs => Some(&mut l.cover),
            _ => None,
        }
    }

    /// The switch slots' cover, where it has the place and is kept.
    #[inline]
    fn cover(&self) -> Option<&Cover<H>> {
        match self {
            Scratch::Lookup(l) if l.weighs => Some(&l.cover),
            _ => None,
        }
    }

    /// The route search, made empty if another stage had the place.
    fn router(&mut self) -> Option<&mut Router> {
        if !matches!(self, Scratch::Route(_)) {
            *self = Scratch::Route(Router::zeroed());
        }
        match self {
            Scratch::Route(r) => Some(r),
            _ => None,
        }
    }

    /// The searching camera's breadth-first search.
    fn search(&mut self) -> Option<&mut SearchScratch> {
        if !matches!(self, Scratch::Search(_)) {
            *self = Scratch::Search(SearchScratch::zeroed());
        }
        match self {
            Scratch::Search(b) => Some(b),
            _ => None,
        }
    }
}

/// The planner's state that does not grow with the number of targets.
#[derive(Clone, Debug)]
pub(crate) struct State<'m, const H: usize> {
    pub(crate) map: MtrMap<'m>,
    pub(crate) cfg: PlannerConfig,
    /// Horizon in use, `1..=H`. [Unit: steps]
    pub(crate) h: usize,
    pub(crate) pose: CameraPose,
    pub(crate) mode: Mode,
    /// Targets in the tables: `[0, n_vis)` visible, `[n_vis, n)` ghosts.
    pub(crate) n: usize,
    pub(crate) n_vis: usize,
    slot_mtr: [u32; SLOTS],
    n_slots: usize,
    /// Slot 0's chosen sub-intervals per step. [Unit: path parameter]
    sub: [(f32, f32); H],
    /// Targets with an interval, per slot and step (bound for pruning).
    cnt: [[u16; H]; SLOTS],
    /// The slot and step whose intervals `Work::ivs` holds this frame
    /// ([`Core::fill_slot_step`]) as [`ivs_key`], 0 when it holds something
    /// else. (One `u16`, which the state's padding holds for every H.)
    ivs_at: u16,
    bins: [i32; BINS + 1],
    /// The LP (on path) or the route search (off path).
    scratch: Scratch<H>,
    /// The current plan (parameters on `plan_mtr`), steps 1..plan_len.
    plan_x: [f32; H],
    pub(crate) plan_pts: [[f32; 2]; H],
    pub(crate) plan_len: usize,
    plan_mtr: u32,
    plan_dir: Direction,
    chain_out: [f64; H],
    chain_iv: [(f64, f64); H],
    neigh: [Neighbour; MAX_NEIGHBOURS],
    n_neigh: usize,
    neigh_of: u32,
    // group memory for ghosts when nothing is visible
    last_anchor: Option<[f32; 2]>,
    last_vel: [f32; 2],
    last_spread: f32,
    /// Foot parameter and unit tangent of the group's centroid on the current path.
    group_foot: f32,
    group_tau: [f32; 2],
    /// Per slot: the path linearised at the group's foot (for range clipping
    /// and the stand-off).
    lin: [Lin; SLOTS],
    /// Per step: the predicted group's centroid and covariance (stand-off).
    grp: [Group; H],
    /// `tan(α/2)` for the stand-off, 0 when it is off, when α ≥ π, or when
    /// α/2 rounds to 0 (from `cfg`).
    tan_half: f32,
    /// Where the group may be while nothing is in view (module `search`).
    belief: Belief,
    /// Mean supporting-path length of the map (the belief's spread
    /// distance). [Unit: world units]
    mean_len: f32,
}

impl<'m, const H: usize> State<'m, H> {
    /// A planner state for `map` with the camera at `start`. Non-finite
    /// numbers in the configuration are replaced by the defaults.
    pub(crate) fn new(map: MtrMap<'m>, cfg: PlannerConfig, start: CameraPose) -> Self {
        let d = PlannerConfig::default();
        let mut cfg = cfg;
        let pos_or = |v: f32, dv: f32| if v.is_finite() && v > 0.0 { v } else { dv };
        cfg.dt = pos_or(cfg.dt, d.dt);
        cfg.camera_speed = pos_or(cfg.camera_speed, d.camera_speed);
        cfg.target_speed = if cfg.target_speed.is_finite() && cfg.target_speed >= 0.0 {
            cfg.target_speed
        } else {
            d.target_speed
        };
        if !(cfg.view.angle > 0.0) {
            cfg.view.angle = d.view.angle;
        }
        if !(cfg.view.r_near >= 0.0) {
            cfg.view.r_near = 0.0;
        }
        if !(cfg.view.r_far >= cfg.view.r_near) {
            cfg.view.r_far = cfg.view.r_near.max(d.view.r_far);
        }
        let h = (cfg.horizon as usize).clamp(1, H.max(1)).min(H);
        let half = 0.5 * cfg.view.angle;
        let tan_half = if !cfg.standoff || half >= core::f32::consts::FRAC_PI_2 {
            0.0
        } else {
            fmath::tan_acute(half)
        };
        let mut pose = start;
        if !(pose.pos[0].is_finite() && pose.pos[1].is_finite()) {
            pose.pos = map.origin();
        }
        if !pose.heading.is_finite() {
            pose.heading = 0.0;
        }
        State {
            map,
            cfg,
            h,
            pose,
            mode: Mode::Approach(None),
            n: 0,
            n_vis: 0,
            slot_mtr: [u32::MAX; SLOTS],
            n_slots: 0,
            sub: [(1.0, 0.0); H],
            cnt: [[0; H]; SLOTS],
            ivs_at: 0,
            bins: [0; BINS + 1],
            scratch: Scratch::LP,
            plan_x: [0.0; H],
            plan_pts: [[0.0; 2]; H],
            plan_len: 0,
            plan_mtr: u32::MAX,
            plan_dir: Direction::Forward,
            chain_out: [0.0; H],
            chain_iv: [(0.0, 0.0); H],
            neigh: [Neighbour::default(); MAX_NEIGHBOURS],
            n_neigh: 0,
            neigh_of: u32::MAX,
            last_anchor: None,
            last_vel: [0.0; 2],
            last_spread: 0.0,
            group_foot: 0.0,
            group_tau: [1.0, 0.0],
            lin: [LIN0; SLOTS],
            grp: [GROUP0; H],
            tan_half,
            belief: Belief::NEW,
            mean_len: mean_path_length(&map),
        }
    }

    /// The MTR whose path the camera is on; `None` while off path.
    pub(crate) fn current_mtr(&self) -> Option<u32> {
        match self.mode {
            Mode::OnPath { mtr, .. } => Some(mtr),
            Mode::Approach(_) => None,
        }
    }

    /// While searching: the goal MTR and how many MTRs the belief holds.
    pub(crate) fn search_info(&self) -> Option<SearchInfo> {
        let b = &self.belief;
        b.active.then(|| SearchInfo {
            goal: (b.goal != u32::MAX).then_some(b.goal),
            possible: b.possible.count(),
        })
    }

    /// The MTR is in the search's belief (the group may be there).
    pub(crate) fn maybe_in(&self, mtr: u32) -> bool {
        self.belief.active && self.belief.possible.contains(mtr)
    }

    /// The current plan: camera positions for this step onward.
    pub(crate) fn plan(&self) -> &[[f32; 2]] {
        self.plan_pts.get(..self.plan_len).unwrap_or(&[])
    }
}

/// One step's view of the planner: the state and the tables together.
pub(crate) struct Core<'s, 'm, 'b, const H: usize> {
    pub(crate) map: MtrMap<'m>,
    pub(crate) st: &'s mut State<'m, H>,
    pub(crate) w: Work<'b>,
}

impl<'s, 'm, 'b, const H: usize> Core<'s, 'm, 'b, H> {
    /// The state and the tables of one planner.
    pub(crate) fn new(st: &'s mut State<'m, H>, w: Work<'b>) -> Self {
        Core { map: st.map, st, w }
    }

    fn current_mtr(&self) -> Option<u32> {
        self.st.current_mtr()
    }

    fn reach(&self, mtr: u32) -> f32 {
        if self.st.cfg.unlimited_speed {
            return 2.0;
        }
        let len = self.map.path_length(mtr);
        if len > 0.0 {
            self.st.cfg.camera_speed * self.st.cfg.dt / len
        } else {
            2.0
        }
    }

    /// One frame: what the camera sees now → where it goes and looks.
    pub(crate) fn step(&mut self, seen: &[TargetObs], group_size: u32) -> StepOutput {
        let mut status = Status::OK;
        if H == 0 {
            // No room for even one planned step: hold still, say so.
            status.insert(Status::CAPACITY_EXCEEDED);
            return StepOutput {
                pose: self.st.pose,
                status,
                targets: 0,
                ghosts: 0,
                score: 0,
                plan_len: 0,
            };
        }
        self.gather_targets(seen, group_size, &mut status);
        self.predict();
        let b = &mut self.st.belief;
        if self.st.n_vis > 0 {
            *b = Belief::NEW;
        } else {
            b.blind = b.blind.saturating_add(1);
        }
        if self.st.cfg.search
            && self.st.n_vis == 0
            && self.map.mtr_count() > 0
            && (b.blind >= SEARCH_AFTER || self.st.n == 0)
        {
            // Nothing in view for a while: the belief takes over from the
            // ghosts (whose dead-reckoned anchor it starts from).
            self.st.n = 0;
            status.0 &= !Status::GHOSTS_USED.0;
            status.insert(Status::NO_TARGETS);
            self.search(&mut status);
            status.insert(Status::SEARCHING);
            if self.current_mtr().is_none() {
                status.insert(Status::OFF_PATH);
            }
            return StepOutput {
                pose: self.st.pose,
                status,
                targets: 0,
                ghosts: 0,
                score: 0,
                plan_len: self.st.plan_len as u32,
            };
        }
        if self.st.n == 0 {
            status.insert(Status::NO_TARGETS);
        }
        let mut score = 0;
        match self.st.mode {
            Mode::Approach(goal) => self.approach(goal, &mut status),
            Mode::OnPath { mtr, x } => score = self.follow(mtr, x, &mut status),
        }
        if self.current_mtr().is_none() {
            status.insert(Status::OFF_PATH);
        }
        self.st.pose.heading = self.choose_heading();
        StepOutput {
            pose: self.st.pose,
            status,
            targets: self.st.n as u32,
            ghosts: (self.st.n - self.st.n_vis) as u32,
            score,
            plan_len: self.st.plan_len as u32,
        }
    }

    // ---------------------------------------------------------------- targets

    // Untrusted input lands here: indexing is checked by construction.
    #[deny(clippy::indexing_slicing)]
    fn gather_targets(&mut self, seen: &[TargetObs], group_size: u32, status: &mut Status) {
        let vmax = self.st.cfg.target_speed;
        let mut n = 0;
        let (mut cx, mut cy, mut vx, mut vy) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
        for o in seen {
            let ok =
                o.pos[0].is_finite() && o.pos[1].is_finite() && self.map.cell_at(o.pos).is_some();
            if !ok {
                status.insert(Status::INVALID_INPUT);
                continue;
            }
            // `None` exactly when all N slots are taken.
            let (Some(pd), Some(vd)) = (self.w.pos.get_mut(n), self.w.vel.get_mut(n)) else {
                status.insert(Status::CAPACITY_EXCEEDED);
                break;
            };
            let v = clip_speed(o.vel, vmax);
            *pd = o.pos;
            *vd = v;
            cx += o.pos[0];
            cy += o.pos[1];
            vx += v[0];
            vy += v[1];
            n += 1;
        }
        self.st.n_vis = n;
        let dt = self.st.cfg.dt;
        let anchor = if n > 0 {
            let k = n as f32;
            let c = [cx / k, cy / k];
            let mut best = 0;
            let mut bd = f32::INFINITY;
            let mut spread = 0.0f32;
            for (i, p) in self.w.pos.iter().take(n).enumerate() {
                let d2 = (p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]);
                spread = spread.max(d2);
                if d2 < bd {
                    bd = d2;
                    best = i;
                }
            }
            self.st.last_vel = [vx / k, vy / k];
            self.st.last_spread = fmath::sqrt(spread);
            let a = self.w.pos.get(best).copied().unwrap_or(c);
            self.st.last_anchor = Some(a);
            Some(a)
        } else if let Some(a) = self.st.last_anchor {
            // Dead reckoning of the lost group.
            let (p, v) = advance(&self.map, a, self.st.last_vel, dt);
            self.st.last_anchor = Some(p);
            self.st.last_vel = v;
            Some(p)
        } else {
            None
        };
        self.st.n = n;
        let missing = (group_size as usize).saturating_sub(n);
        if self.st.cfg.ghosts
            && missing > 0
            && let Some(a) = anchor
        {
            {
                let room = self.w.cap.saturating_sub(n);
                if missing > room {
                    status.insert(Status::CAPACITY_EXCEEDED);
                }
                let want = missing.min(room);
                let r = ghost_radius(&self.map, self.st.last_spread);
                let (vis, rest) = self
                    .w
                    .pos
                    .split_at_mut_checked(n.min(self.w.cap))
                    .unwrap_or((&mut [], &mut []));
                let slots = rest.get_mut(..want).unwrap_or(&mut []);
                let placed = place_ghosts(
                    &self.map,
                    &self.st.pose,
                    &self.st.cfg.view,
                    a,
                    vis,
                    r,
                    slots,
                );
                for v in self.w.vel.iter_mut().skip(n).take(placed) {
                    *v = self.st.last_vel;
                }
                self.st.n = n + placed;
                if placed > 0 {
                    status.insert(Status::GHOSTS_USED);
                }
            }
        }
    }

    #[deny(clippy::indexing_slicing)]
    fn predict(&mut self) {
        let dt = self.st.cfg.dt;
        let targets = self.w.pos.iter().zip(self.w.vel.iter());
        let out = self
            .w
            .cells
            .chunks_exact_mut(self.w.hs.max(1))
            .zip(self.w.next_pos.iter_mut());
        for ((&p0, &v0), (cells, next)) in targets.zip(out).take(self.st.n) {
            let (mut p, mut v) = (p0, v0);
            let (mut cp, mut free) = (self.map.cell_xy(p), false);
            for (i, cell) in cells.iter_mut().take(self.st.h).enumerate() {
                (p, v, cp, free) = advance_known(&self.map, p, cp, free, v, dt);
                *cell = cp.map_or(u32::MAX, |(c, r)| pack_cell(c, r));
                if i == 0 {
                    *next = p;
                }
            }
        }
    }

    // ------------------------------------------------------------ off path

    fn best_mtr_for_targets(&self) -> Option<(u32, f32)> {
        // Votes over the targets' current cells, in a small fixed table.
        let mut votes = [(u32::MAX, 0u32, 0.0f32); 32];
        let mut nv = 0;
        for &p in self.w.pos.iter().take(self.st.n) {
            let Some(c) = self.map.cell_at(p) else {
                continue;
            };
            for e in self.map.entries(c) {
                if let Some(v) = votes.iter_mut().take(nv).find(|v| v.0 == e.mtr) {
                    v.1 += 1;
                    v.2 += 0.5 * (e.s + e.t);
                } else if let Some(v) = votes.get_mut(nv) {
                    *v = (e.mtr, 1, 0.5 * (e.s + e.t));
                    nv += 1;
                }
            }
        }
        let mut best: Option<(u32, u32, f32)> = None;
        for v in votes.iter().take(nv) {
            if best.is_none_or(|b| v.1 > b.1 || (v.1 == b.1 && v.0 < b.0)) {
                best = Some(*v);
            }
        }
        best.map(|(m, c, sum)| (m, sum / c as f32))
    }

    fn nearest_path(&self) -> Option<(u32, f32)> {
        let mut best: Option<(u32, f32, f32)> = None;
        for m in 0..self.map.mtr_count() {
            let s = self.map.path_param(m, self.st.pose.pos);
            let p = self.map.path_point(m, s);
            let d2 = sq(p[0] - self.st.pose.pos[0]) + sq(p[1] - self.st.pose.pos[1]);
            if d2.is_finite() && best.is_none_or(|b| d2 < b.2) {
                best = Some((m, s, d2));
            }
        }
        best.map(|(m, s, _)| (m, s))
    }

    fn approach(&mut self, goal: Option<(u32, f32)>, status: &mut Status) {
        let goal = match goal {
            Some(g) => Some(g),
            None => {
                let g = self
                    .best_mtr_for_targets()
                    .map(|(m, _)| (m, self.map.path_param(m, self.st.pose.pos)))
                    .or_else(|| self.nearest_path());
                self.st.mode = Mode::Approach(g);
                g
            }
        };
        self.st.plan_len = 0;
        let Some((m, s)) = goal else {
            return;
        };
        let gp = self.map.path_point(m, s);
        if !(gp[0].is_finite() && gp[1].is_finite()) {
            self.st.mode = Mode::Approach(None);
            return;
        }
        let step = self.st.cfg.camera_speed * self.st.cfg.dt;
        let p = self.st.pose.pos;
        let dist = fmath::sqrt(sq(gp[0] - p[0]) + sq(gp[1] - p[1]));
        if self.st.cfg.unlimited_speed || (dist <= step && self.map.line_of_sight(p, gp)) {
            self.st.pose.pos = gp;
            self.st.mode = Mode::OnPath { mtr: m, x: s };
            status.insert(Status::SWITCHED_MTR);
            return;
        }
        let Some(router) = self.st.scratch.router() else {
            return;
        };
        let Some(wp) = router.next_waypoint(&self.map, p, gp) else {
            return;
        };
        self.st.pose.pos = move_toward(p, wp, step);
        self.st.plan_pts[0] = self.st.pose.pos;
        self.st.plan_len = 1;
    }

    // ------------------------------------------------------------ on path

    fn refresh_neighbours(&mut self, mtr: u32) {
        if self.st.neigh_of == mtr {
            return;
        }
        self.st.neigh_of = mtr;
        self.st.n_neigh = 0;
        let len_a = self.map.path_length(mtr);
        for m2 in self.map.overlapping(mtr) {
            if self.st.n_neigh == MAX_NEIGHBOURS {
                break;
            }
            let len_b = self.map.path_length(m2);
            let mut best = (f32::INFINITY, 0.0f32, 0.0f32);
            for (va, ca) in self
                .map
                .path_vertices(mtr)
                .zip(self.map.path_cum_lengths(mtr))
            {
                for (vb, cb) in self
                    .map
                    .path_vertices(m2)
                    .zip(self.map.path_cum_lengths(m2))
                {
                    let d2 = sq(va[0] - vb[0]) + sq(va[1] - vb[1]);
                    if d2 < best.0 {
                        best = (d2, ca, cb);
                    }
                }
            }
            if best.0.is_finite()
                && len_a > 0.0
                && len_b > 0.0
                && let Some(slot) = self.st.neigh.get_mut(self.st.n_neigh)
            {
                *slot = Neighbour {
                    mtr: m2,
                    a: (best.1 / len_a).clamp(0.0, 1.0),
                    b: (best.2 / len_b).clamp(0.0, 1.0),
                    gap: fmath::sqrt(best.0),
                };
                self.st.n_neigh += 1;
            }
        }
    }

    /// Pick the switch slots from `score` (entries per neighbour at the
    /// probe steps): slot 0 is the current MTR, set by the caller; then the
    /// neighbours most entered by the predicted targets at steps h/2 and h
    /// (ties: the first neighbour). Returns, per slot, the neighbour it is
    /// (`MAX_NEIGHBOURS` for slot 0).
    fn choose_slots(&mut self, mut score: [u32; MAX_NEIGHBOURS]) -> [usize; SLOTS] {
        self.st.n_slots = 1;
        let mut of = [MAX_NEIGHBOURS; SLOTS];
        for slot in 1..SLOTS {
            let mut best: Option<(usize, u32)> = None;
            for (j, &sj) in score.iter().enumerate().take(self.st.n_neigh) {
                if sj > 0 && best.is_none_or(|(_, sb)| sj > sb) {
                    best = Some((j, sj));
                }
            }
            let Some((b, _)) = best else { break };
            let (Some(sb), Some(nb)) = (score.get_mut(b), self.st.neigh.get(b)) else {
                break;
            };
            *sb = 0;
            if let (Some(m), Some(o)) = (self.st.slot_mtr.get_mut(slot), of.get_mut(slot)) {
                (*m, *o) = (nb.mtr, b);
            }
            self.st.n_slots = slot + 1;
        }
        of
    }

    /// Slot `c`'s path linearised at the foot of `c0` (see
    /// [`Core::lookup_intervals`]), and its counts cleared.
    fn linearise(&mut self, c: usize, c0: [f32; 2]) {
        let Some(&m) = self.st.slot_mtr.get(c) else {
            return;
        };
        let len = self.map.path_length(m);
        let f = self.map.path_param(m, c0);
        let p = self.map.path_point(m, f);
        let eps = if len > 0.0 {
            (self.map.cell_size() / len).min(0.5)
        } else {
            0.5
        };
        let a = self.map.path_point(m, f - eps);
        let b = self.map.path_point(m, f + eps);
        let (tx, ty) = (b[0] - a[0], b[1] - a[1]);
        let tl = fmath::sqrt(tx * tx + ty * ty);
        let tau = if tl > 0.0 {
            [tx / tl, ty / tl]
        } else {
            [1.0, 0.0]
        };
        if let Some(l) = self.st.lin.get_mut(c) {
            *l = Lin {
                f,
                p,
                tau,
                len: if len > 0.0 { len } else { 1.0 },
            };
        }
        let h = self.st.h;
        if let Some(row) = self.st.cnt.get_mut(c) {
            row.iter_mut().take(h).for_each(|v| *v = 0);
        }
    }

    /// Slot 0's interval of target `k` at step `i` from entry `e` of the
    /// cell at `xy`, range-clipped; counts the target once per step. `q`
    /// caches the cell's centre. (On the pass's split borrows: `lin0` is slot 0's
    /// linearisation, `cnt0` its count at step `i`.)
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn put_slot0(
        map: &MtrMap,
        lin0: &Lin,
        r_far: f32,
        w: &mut Work,
        cnt0: &mut u16,
        (k, i, xy): (usize, usize, Option<(u32, u32)>),
        q: &mut [f32; 2],
        e: RawEntry,
    ) {
        if q[0].is_nan() {
            *q = centre(map, xy);
        }
        let v = lin0.clip(*q, dequantize(e.s), dequantize(e.t), r_far);
        Self::set_iv0(w, cnt0, k, i, v);
    }

    /// Writes `v` as slot 0's interval of target `k` at step `i`, counting
    /// the target in `cnt0` (slot 0's count at step `i`) the first time.
    #[inline]
    fn set_iv0(w: &mut Work, cnt0: &mut u16, k: usize, i: usize, v: [f32; 2]) {
        let Some(slot) = w.iv0.get_mut(i * w.cap + k) else {
            return;
        };
        if slot[0] > slot[1] {
            *cnt0 += 1;
        }
        *slot = v;
    }

    /// The slots and the n·h lookups: intervals of every target at every
    /// step per slot, each cell's entries read once.
    ///
    /// The slots are chosen from the probe steps h/2 and h (see
    /// [`Core::choose_slots`]), so those two steps are looked up first —
    /// filling slot 0's table and counting, per neighbour, the entries (for
    /// the choice) and the targets with one (the switch slots' counts) —
    /// then the slots are chosen and the other steps looked up against
    /// them. A cell's entries come in increasing MTR id (the format's delta
    /// coding makes it so), so each read stops past the largest id wanted.
    /// The pass also records, per target and step, which switch slots have
    /// an entry (`Work::sw`; during the probe steps it holds the neighbours
    /// with one, turned into slot bits once the slots are chosen), so
    /// [`Core::fill_slot_step`] reads only the cells that have one. The
    /// other steps are looked up step by step, all targets at each, and a
    /// cell's read is kept for the frame ([`super::cells`]): the group's
    /// targets share cells at one step, and a slow or stopped target (one
    /// held at a wall) stays in its cell from one step to the next, so on
    /// the bundled maps most reads at 50 and 100 targets are found there.
    ///
    /// Range clipping: an MTR interval only says "in line of sight"; in an
    /// open room it is the whole path, although most of it is beyond
    /// `r_far`. So each interval is clipped to the path parameters within
    /// range of the target, estimated by linearising the path at the foot
    /// of the group's centroid (one `path_param` per slot and frame): with
    /// `P` the foot point, `τ` the unit tangent there, a target at `q` has
    /// foot `f ≈ f_P + (q − P)·τ / |π|` and perpendicular distance
    /// `e = |(q − P) × τ|`, and the clip is `f ± 0.9·√(r_far² − e²) / |π|`.
    /// If the clip empties the interval (a bad linearisation on a bent
    /// path) the unclipped interval is kept. O(1) per entry.
    // Not inlined: its locals then stay off `follow`'s frame, which is live
    // under the greedies' sub-interval scans, the deepest point of `step`
    // (Cortex-M4F: 1,944 → 1,816 B; one call a frame).
    #[inline(never)]
    fn lookup_intervals(&mut self, mtr: u32) {
        let (n, h) = (self.st.n, self.st.h.min(H));
        self.st.ivs_at = 0;
        if self.st.cfg.standoff {
            self.group_stats();
        }
        let mut c0 = [0.0f32; 2];
        for p in self.w.pos.iter().take(n) {
            c0[0] += p[0] / n as f32;
            c0[1] += p[1] / n as f32;
        }
        self.st.slot_mtr[0] = mtr;
        self.linearise(0, c0);
        for i in 0..h {
            self.w.iv0_row_mut(i, n).fill(EMPTY);
        }
        self.st.group_foot = self.st.lin[0].f;
        self.st.group_tau = self.st.lin[0].tau;
        let probe = [h / 2, h - 1];
        let nn = self.st.n_neigh;
        let last = self
            .st
            .neigh
            .iter()
            .take(nn)
            .map(|nb| nb.mtr)
            .fold(mtr, u32::max);
        let mut score = [0u32; MAX_NEIGHBOURS];
        let mut targets = [[0u16; MAX_NEIGHBOURS]; 2];
        // Split borrows: the cover and the counts are disjoint fields.
        let (map, st, w) = (self.map, &mut *self.st, &mut self.w);
        let r_far = st.cfg.view.r_far;
        // Without a stand-off every weight is 1 and the per-part counts
        // alone bound little better than the count (in trials, counted
        // without the weight, they stopped almost no switch slot), so the
        // cover is not kept then.
        st.scratch.lookup_cleared(st.tan_half > 0.0);
        let mut cover = st.scratch.cover_mut();
        for k in 0..n {
            // Until the slots are chosen, each probe's word holds the
            // neighbours this target's cell has an entry for.
            let mut nbs = [0u32; 2];
            for (p, &i) in probe.iter().enumerate() {
                // h ≤ 2: both probes are one step, looked up once and
                // scored twice (as two probes).
                let again = p == 1 && probe[0] == i;
                let xy = w.cell_xy(k, i);
                let cell = index(&map, xy);
                let mut q = [f32::NAN; 2];
                let mut seen = 0u32;
                // Ids up to the last neighbour; the ends only of the
                // entries counted.
                let mut entries = map.raw_entries(cell);
                while let Some((id, ends)) = entries.next_lazy() {
                    if id > last {
                        break;
                    }
                    if id == mtr
                        && !again
                        && let Some(c0) = st.cnt[0].get_mut(i)
                    {
                        let at = (k, i, xy);
                        let (s, t) = ends.get();
                        let e = RawEntry { mtr: id, s, t };
                        Self::put_slot0(&map, &st.lin[0], r_far, w, c0, at, &mut q, e);
                    }
                    let nb = st.neigh.iter().take(nn).position(|nb| nb.mtr == id);
                    if let Some(j) = nb
                        && let (Some(sc), Some(tg)) = (score.get_mut(j), targets[p].get_mut(j))
                    {
                        *sc += 1;
                        if seen & (1 << j) == 0 {
                            seen |= 1 << j;
                            *tg += 1;
                            if let Some(cv) = cover.as_deref_mut() {
                                let (s, t) = ends.get();
                                cv.add_probe(p, j, s, t);
                            }
                        }
                    }
                }
                nbs[p] = seen;
            }
            if let Some(m) = w.sw.get_mut(k) {
                *m = nbs;
            }
        }
        let of = self.choose_slots(score);
        let ns = self.st.n_slots.min(SLOTS);
        for (c, &nb) in of.iter().enumerate().take(ns).skip(1) {
            self.linearise(c, c0);
            for (p, &i) in probe.iter().enumerate() {
                let got = targets[p].get(nb).copied().unwrap_or(0);
                if let Some(v) = self.st.cnt.get_mut(c).and_then(|row| row.get_mut(i)) {
                    *v = got;
                }
                if let Some(cv) = self.st.scratch.cover_mut() {
                    cv.take_probe(p, nb, c, i);
                }
            }
        }
        // The probes' neighbour words become the switch-slot mask.
        for k in 0..n {
            let nbs = self.w.sw.get(k).copied().unwrap_or([0; 2]);
            if let Some(m) = self.w.sw.get_mut(k) {
                *m = [0; 2];
            }
            for (c, &nb) in of.iter().enumerate().take(ns).skip(1) {
                for (p, &i) in probe.iter().enumerate() {
                    if nbs[p] & (1u32.checked_shl(nb as u32).unwrap_or(0)) != 0 {
                        self.w.set_has(k, c, i);
                    }
                }
            }
        }
        let last = self.st.slot_mtr.iter().take(ns).copied().max().unwrap_or(0);
        let (map, st, w) = (self.map, &mut *self.st, &mut self.w);
        let (mut cells, mut cover) = match st.scratch.lookup_mut() {
            Some(l) => (Some(&mut l.cells), l.weighs.then_some(&mut l.cover)),
            None => (None, None),
        };
        // Step by step, every target at each: the group's targets share
        // cells at one step, so the frame's cell reads are found again.
        // The switch slots' ends of the read in hand (index 0 unused; a
        // read found in the table gives them only for the cover, and only
        // for the slots it has).
        let mut read_ends = [(0u16, 0u16); SLOTS];
        for i in 0..h {
            if i == probe[0] || i == probe[1] {
                continue;
            }
            for k in 0..n {
                let xy = w.cell_xy(k, i);
                let cell = index(&map, xy);
                let (read_has, read_v0);
                if let Some(r) = cells.as_deref().and_then(|cc| cc.get(cell)) {
                    read_has = r.has();
                    read_v0 = r.v0;
                    if cover.is_some() {
                        for (c, end) in read_ends.iter_mut().enumerate().skip(1) {
                            if read_has >> c & 1 != 0 {
                                *end = r.ends(c);
                            }
                        }
                    }
                } else {
                    let mut v0 = EMPTY;
                    let mut has = 0u32;
                    let mut q = [f32::NAN; 2];
                    // Ids up to the last slot; the ends only of the slots'.
                    let mut entries = map.raw_entries(cell);
                    while let Some((id, ends)) = entries.next_lazy() {
                        if id > last {
                            break;
                        }
                        for c in 0..ns {
                            if st.slot_mtr[c] == id {
                                if c == 0 {
                                    if q[0].is_nan() {
                                        q = centre(&map, xy);
                                    }
                                    let (s, t) = ends.get();
                                    let (s, t) = (dequantize(s), dequantize(t));
                                    v0 = st.lin[0].clip(q, s, t, r_far);
                                    has |= 1;
                                } else if has & (1 << c) == 0 {
                                    // One count per target, as for slot 0.
                                    has |= 1 << c;
                                    read_ends[c] = ends.get();
                                }
                            }
                        }
                    }
                    if let Some(cc) = cells.as_deref_mut() {
                        cc.put(cell, CellRead::new(v0, has, &read_ends));
                    }
                    (read_has, read_v0) = (has, v0);
                }
                if read_has & 1 != 0
                    && let Some(c0) = st.cnt[0].get_mut(i)
                {
                    Self::set_iv0(w, c0, k, i, read_v0);
                }
                let mut bits = read_has & !1;
                while bits != 0 {
                    let c = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    if let Some(v) = st.cnt.get_mut(c).and_then(|row| row.get_mut(i)) {
                        *v += 1;
                    }
                    w.set_has(k, c, i);
                    if let Some(cv) = cover.as_deref_mut()
                        && let Some(&(s, t)) = read_ends.get(c)
                    {
                        cv.add(c, i, s, t);
                    }
                }
            }
        }
    }

    /// Centroid and covariance of the predicted targets (visible and
    /// ghosts) at every step, from their predicted cells' centres.
    fn group_stats(&mut self) {
        for i in 0..self.st.h {
            let (mut sx, mut sy, mut m) = (0.0f32, 0.0f32, 0u32);
            for k in 0..self.st.n {
                if let Some((c, r)) = self.w.cell_xy(k, i) {
                    let q = self.map.cell_center_xy(c, r);
                    // Kept for the second pass (`ivs` is free until the
                    // switch slots' lookups).
                    if let Some(v) = self.w.ivs.get_mut(k) {
                        *v = q;
                    }
                    sx += q[0];
                    sy += q[1];
                    m += 1;
                }
            }
            let mut g = GROUP0;
            if m > 0 {
                let c = [sx / m as f32, sy / m as f32];
                let (mut xx, mut xy, mut yy) = (0.0f32, 0.0f32, 0.0f32);
                for k in 0..self.st.n {
                    let cell = self.w.cell(k, i);
                    if cell != u32::MAX {
                        let q = self.w.ivs.get(k).copied().unwrap_or(c);
                        let (dx, dy) = (q[0] - c[0], q[1] - c[1]);
                        xx += dx * dx;
                        xy += dx * dy;
                        yy += dy * dy;
                    }
                }
                let k = m as f32;
                // The cell centres quantise positions; add a cell's variance.
                let cs2 = self.map.cell_size() * self.map.cell_size() / 12.0;
                g = Group {
                    c,
                    cov: [xx / k + cs2, xy / k, yy / k + cs2],
                    n: m,
                };
            }
            if let Some(v) = self.st.grp.get_mut(i) {
                *v = g;
            }
        }
    }

    /// The stand-off weight for slot `c` at step `i`.
    fn standoff(&self, c: usize, i: usize) -> Standoff {
        let lin = self.st.lin.get(c).copied().unwrap_or(LIN0);
        let grp = self.st.grp.get(i).copied().unwrap_or(GROUP0);
        Standoff::new(lin, grp, self.st.tan_half)
    }

    /// Greedy sub-interval choice for slot `c` over steps `from..h`,
    /// starting from the reachable range `r0`. For slot 0 writes
    /// `sub[from..k]`; returns `(k, score)` (k = end of the feasible prefix).
    ///
    /// `need`: the score only matters if it exceeds this (a switch plan
    /// must beat staying and the best switch so far). A step adds at most
    /// [`Core::step_most`], so once the score plus the remaining steps'
    /// most cannot exceed `need` the scan stops and returns the partial
    /// score, which does not exceed it either: the same decision, fewer
    /// lookups.
    fn greedy(
        &mut self,
        c: usize,
        from: usize,
        r0: (f32, f32),
        d: f32,
        need: Option<u32>,
    ) -> (usize, u32) {
        let mut r = r0;
        let mut score = 0;
        let n = self.st.n;
        let h = self.st.h;
        // What each step can add at most (only needed against `need`, and
        // not when the counts alone already fall short of it).
        let mut most = [0u16; H];
        let counts: u32 = self.st.cnt.get(c).map_or(0, |row| {
            row.iter().take(h).skip(from).map(|&v| u32::from(v)).sum()
        });
        if from < h && need.is_some_and(|t| counts <= t) {
            return (from, 0);
        }
        if need.is_some() {
            for (i, m) in most.iter_mut().enumerate().take(h).skip(from) {
                *m = self.step_most(c, i, r0, d, i + 1 - from);
            }
        }
        let mut rest: u32 = most.iter().map(|&v| u32::from(v)).sum();
        #[cfg(test)]
        if need.is_some() {
            self.audit_step_most(c, from, r0, d, &most);
        }
        // Only slot 0's sub-intervals are kept (the plan); a switch slot's
        // greedy is only scored.
        for i in from..h {
            if need.is_some_and(|t| score + rest <= t) {
                return (i, score);
            }
            rest -= u32::from(most.get(i).copied().unwrap_or(0));
            let win = (max_sel(r.0 - d, 0.0), min_sel(r.1 + d, 1.0));
            let prev = 0.5 * (r.0 + r.1);
            let so = self.standoff(c, i);
            let iv: &[[f32; 2]] = if c == 0 {
                self.w.iv0_row(i, n)
            } else {
                self.fill_slot_step(c, i);
                self.w.ivs.get(..n).unwrap_or(&[])
            };
            match best_subinterval(iv, win, prev, so, &mut self.st.bins) {
                Some((lo, hi, cnt, sub)) => {
                    if c == 0
                        && let Some(v) = self.st.sub.get_mut(i)
                    {
                        *v = sub;
                    }
                    r = (lo, hi);
                    score += cnt;
                }
                None => return (i, score),
            }
        }
        (self.st.h, score)
    }

    /// The most step `i` of slot `c`'s greedy can add, `k` steps after it
    /// starts from `r0` with reach `d`. Each step's window is the last
    /// sub-interval widened by `d`, so the camera is within `k·d` of `r0`
    /// (widened here by far more than the windows' rounding): the chosen
    /// bin lies in that stretch, and the step scores the targets whose
    /// interval holds it times the stand-off weight there, rounded as the
    /// scan rounds a step's score, and at least 1 (a step that meets any
    /// interval counts once). Two bounds on that, the smaller taken:
    ///
    /// * every target with an interval there (`cnt[c][i]`) times the most
    ///   the weight can be on the whole stretch ([`Standoff::weight_max_in`]);
    /// * for a switch slot, per part of the path the stretch meets
    ///   ([`super::cover`]), the targets whose entry touches the part times
    ///   the most the weight can be where the part and the stretch meet;
    ///   the largest of these (a bin lies in one part, and an interval
    ///   holding it touches that part). No part met, no interval meets the
    ///   stretch: 0, and the greedy stops there anyway.
    ///
    /// Without a stand-off the weight is 1 and the bounds are the counts.
    // Not inlined (nor `fill_slot_step`): its locals then stay off the
    // greedy's frame, which is live under the sub-interval scan, the
    // deepest point of `step` (Cortex-M4F: 2,040 → 1,888 B together; the
    // instructions are the same).
    #[inline(never)]
    fn step_most(&self, c: usize, i: usize, r0: (f32, f32), d: f32, k: usize) -> u16 {
        let cnt = self
            .st
            .cnt
            .get(c)
            .and_then(|r| r.get(i))
            .copied()
            .unwrap_or(0);
        if cnt == 0 {
            return 0;
        }
        let (ua, ub) = reach(r0, d, k);
        let so = self.standoff(c, i);
        let stretch = so.stretch(ua, ub);
        let w = stretch.as_ref().map_or(1.0, |st| so.weight_max_whole(st));
        // The weight is at most 1, so this is at most the count.
        let most = |m: u16, w: f32| round_count(f32::from(m) * w).clamp(1, u32::from(m)) as u16;
        let whole = most(cnt, w);
        let Some(row) = self.st.scratch.cover().and_then(|cv| cv.row(c, i)) else {
            return whole;
        };
        let mut best = 0u16;
        for (q, &m) in row.iter().enumerate() {
            let m = m.min(cnt);
            let (lo, hi) = part_range(q);
            let (a, z) = (max_sel(ua, lo), min_sel(ub, hi));
            // A part's bound is at most its count: only a larger count can
            // raise the best.
            if m <= best || !(a <= z) {
                continue;
            }
            let wq = stretch
                .as_ref()
                .map_or(1.0, |st| so.weight_max_in(st, a, z));
            best = best.max(most(m, wq));
            if best >= whole {
                return whole;
            }
        }
        best
    }

    /// Test builds: every step's bound against the best weighted bin
    /// anywhere the camera can be by then (the sub-interval scan over the
    /// whole stretch, on the intervals looked up), which is at least what
    /// the step can score.
    #[cfg(test)]
    fn audit_step_most(&mut self, c: usize, from: usize, r0: (f32, f32), d: f32, most: &[u16; H]) {
        for i in from..self.st.h {
            self.fill_slot_step(c, i);
            let win = reach(r0, d, i + 1 - from);
            let so = self.standoff(c, i);
            let iv = self.w.ivs.get(..self.st.n).unwrap_or(&[]);
            let best = best_subinterval(iv, win, 0.5 * (win.0 + win.1), so, &mut self.st.bins)
                .map_or(0, |(_, _, cnt, _)| cnt);
            tests::audit_bound(best, u32::from(most[i]), u32::from(self.st.cnt[c][i]));
        }
    }

    /// Targets at step `i` of slot 0 whose interval contains `x`.
    fn count_at(&self, i: usize, x: f32) -> u32 {
        self.w
            .iv0
            .get(i * self.w.cap..i * self.w.cap + self.st.n)
            .unwrap_or(&[])
            .iter()
            .filter(|iv| iv[0] <= x && x <= iv[1])
            .count() as u32
    }

    /// The intervals of every target at step `i` in slot `c` (≥ 1), into
    /// `ivs`: the same lookups and range clipping as the pass in
    /// [`Core::lookup_intervals`], redone on demand so only slot 0's table
    /// is kept (a switch slot is looked at only when its bound can beat
    /// staying). A cell's interval, once read for the frame, is found again
    /// in the lookup scratch's cell table ([`CellCache::get_slot`]).
    // Not inlined: see `step_most`.
    #[inline(never)]
    fn fill_slot_step(&mut self, c: usize, i: usize) {
        let (map, st, w) = (self.map, &mut *self.st, &mut self.w);
        let (Some(&m), Some(&lin)) = (st.slot_mtr.get(c), st.lin.get(c)) else {
            return;
        };
        let rf = st.cfg.view.r_far;
        // Holding this slot's previous step: a target predicted in the
        // same cell keeps its interval (the same entries, clipped alike).
        let after = i
            .checked_sub(1)
            .filter(|&p| ivs_key(c, p).is_some_and(|key| key == st.ivs_at));
        let mut cells = st.scratch.lookup_mut().map(|l| &mut l.cells);
        for k in 0..st.n {
            let packed = w.cell(k, i);
            if after.is_some_and(|p| w.cell(k, p) == packed) {
                continue;
            }
            let xy = unpack_cell(packed);
            let cell = index(&map, xy);
            let mut v = EMPTY;
            // The lookup pass saw no entry for this slot: nothing to read
            // (a step the mask does not hold is always looked up).
            let may = w.may_have(k, c, i);
            #[cfg(test)]
            tests::audit(may, i, map.entries(cell).any(|e| e.mtr == m));
            if may {
                if let Some(held) = cells.as_deref().and_then(|cc| cc.get_slot(cell, c)) {
                    v = held;
                } else {
                    // Increasing MTR ids: the first id ≥ m ends the search
                    // (only its ends are read).
                    let mut entries = map.raw_entries(cell);
                    while let Some((id, ends)) = entries.next_lazy() {
                        if id >= m {
                            if id == m {
                                let (s, t) = ends.get();
                                let (s, t) = (dequantize(s), dequantize(t));
                                v = lin.clip(centre(&map, xy), s, t, rf);
                            }
                            break;
                        }
                    }
                    if let Some(cc) = cells.as_deref_mut() {
                        cc.put_slot(cell, c, v);
                    }
                }
            }
            if let Some(iv) = w.ivs.get_mut(k) {
                *iv = v;
            }
        }
        st.ivs_at = ivs_key(c, i).unwrap_or(0);
    }

    fn follow(&mut self, mtr: u32, x0: f32, status: &mut Status) -> u32 {
        self.refresh_neighbours(mtr);
        self.lookup_intervals(mtr);
        let d = self.reach(mtr);
        // Stay plan (slot 0).
        let (k0, score0) = self.greedy(0, 0, (x0, x0), d, None);
        // Switch plans.
        let mut best_switch: Option<(usize, u32, Neighbour)> = None;
        for c in 1..self.st.n_slots {
            let m = self.st.slot_mtr.get(c).copied();
            let neigh = self.st.neigh.iter().take(self.st.n_neigh);
            let Some(nb) = neigh.copied().find(|nb| Some(nb.mtr) == m) else {
                continue;
            };
            let travel = (nb.a - x0).abs();
            let steps_f = if self.st.cfg.unlimited_speed {
                0.0
            } else {
                travel / d.max(1e-9) + nb.gap / (self.st.cfg.camera_speed * self.st.cfg.dt)
            };
            let arrive = if steps_f.is_finite() {
                libm::ceilf(steps_f).min(self.st.h as f32) as usize
            } else {
                self.st.h
            };
            // Bound: a switch plan sees at most every target with an
            // interval, per step; skip it when that cannot beat staying.
            let stay = self.st.cnt[0].iter().take(arrive);
            let cnt_c = self.st.cnt.get(c).map_or(&[][..], |row| &row[..]);
            let after = cnt_c.iter().take(self.st.h).skip(arrive);
            let ub: u32 = stay.chain(after).map(|&v| u32::from(v)).sum();
            // The plan must beat staying and the best switch so far.
            let need = best_switch.map_or(score0 + 1, |b| b.1.max(score0 + 1));
            if ub <= need {
                continue;
            }
            let mut score = 0;
            let dir = if nb.a >= x0 { 1.0 } else { -1.0 };
            for i in 0..arrive.min(self.st.h) {
                let xi = x0 + dir * (d * (i + 1) as f32).min(travel);
                // Weighted like the greedy's counts (regression: unweighted
                // travel counts made every switch beat a stand-off stay plan,
                // and the camera shuttled between two meeting points).
                let w = self.standoff(0, i).weight(xi);
                score += round_count(self.count_at(i, xi) as f32 * w);
            }
            if arrive < self.st.h {
                let (_, s) = self.greedy(
                    c,
                    arrive,
                    (nb.b, nb.b),
                    self.reach(nb.mtr),
                    need.checked_sub(score),
                );
                score += s;
            }
            if score > score0 + 1 && best_switch.is_none_or(|b| score > b.1) {
                best_switch = Some((c, score, nb));
            }
        }
        if let Some((_, score, nb)) = best_switch {
            self.st.plan_len = 0;
            let travel = (nb.a - x0).abs();
            if travel <= d {
                let step =
                    self.st.cfg.camera_speed * self.st.cfg.dt - travel * self.map.path_length(mtr);
                if self.st.cfg.unlimited_speed || nb.gap <= step {
                    self.st.mode = Mode::OnPath {
                        mtr: nb.mtr,
                        x: nb.b,
                    };
                    self.st.pose.pos = self.map.path_point(nb.mtr, nb.b);
                } else {
                    // Cross the gap off path.
                    self.st.pose.pos = self.map.path_point(mtr, nb.a);
                    self.st.mode = Mode::Approach(Some((nb.mtr, nb.b)));
                }
                status.insert(Status::SWITCHED_MTR);
            } else {
                let x = x0 + if nb.a >= x0 { d } else { -d };
                self.st.mode = Mode::OnPath { mtr, x };
                self.st.pose.pos = self.map.path_point(mtr, x);
            }
            self.st.plan_pts[0] = self.st.pose.pos;
            self.st.plan_len = 1;
            return score;
        }
        if k0 == 0 {
            // Nothing reachable can be seen next step.
            self.st.plan_len = 0;
            if self.st.n > 0 && score0 == 0 {
                if let Some((g, s)) = self.best_mtr_for_targets() {
                    let known = self
                        .st
                        .slot_mtr
                        .iter()
                        .take(self.st.n_slots)
                        .any(|&m| m == g);
                    if !known {
                        // Lost: the group is seen from an MTR we are not near.
                        self.st.mode = Mode::Approach(Some((g, s)));
                        self.approach(Some((g, s)), status);
                        return 0;
                    }
                }
                // Move toward the best sub-interval of step 1 anywhere on the path.
                if let Some((lo, hi, _, _)) = best_subinterval(
                    self.w.iv0_row(0, self.st.n),
                    (0.0, 1.0),
                    x0,
                    self.standoff(0, 0),
                    &mut self.st.bins,
                ) {
                    let goal = 0.5 * (lo + hi);
                    // max/min, not clamp: no panic path (clamp asserts its bounds).
                    let x = x0 + (goal - x0).max(-d).min(d);
                    self.st.mode = Mode::OnPath { mtr, x };
                    self.st.pose.pos = self.map.path_point(mtr, x);
                }
            }
            status.insert(Status::HORIZON_REDUCED);
            return 0;
        }
        if k0 < self.st.h {
            status.insert(Status::HORIZON_REDUCED);
        }
        // Direction: the group's mean velocity along the path's tangent at
        // its foot; when that is small (standing group), toward the last
        // chosen sub-interval; a flip needs a clear signal (hysteresis).
        let mut gv = [0.0f32; 2];
        for v in self.w.vel.iter().take(self.st.n) {
            gv[0] += v[0] / self.st.n as f32;
            gv[1] += v[1] / self.st.n as f32;
        }
        let along = gv[0] * self.st.group_tau[0] + gv[1] * self.st.group_tau[1];
        let last = self
            .st
            .sub
            .get(k0.wrapping_sub(1))
            .copied()
            .unwrap_or((x0, x0));
        let toward = 0.5 * (last.0 + last.1) - x0;
        let thresh = 0.1 * self.st.cfg.target_speed;
        let dir = if along > thresh {
            Direction::Forward
        } else if along < -thresh {
            Direction::Backward
        } else if self.st.plan_mtr == mtr && toward.abs() < 2.0 * d {
            self.st.plan_dir
        } else if toward >= 0.0 {
            Direction::Forward
        } else {
            Direction::Backward
        };
        self.keep_margin(x0, k0, d, dir);
        if !self.lazy_ok(mtr, x0, k0, d, dir) {
            self.solve(mtr, x0, k0, d, dir, status);
            status.insert(Status::REPLANNED);
        }
        // Take step 1.
        let x1 = self.st.plan_x[0];
        self.st.mode = Mode::OnPath { mtr, x: x1 };
        self.st.pose.pos = self.st.plan_pts[0];
        score0
    }

    /// Margin: the objective pushes the camera to the leading end of each
    /// sub-interval, right where visibility ends; a target that deviates a
    /// little from its prediction is then lost. So each sub-interval's
    /// leading quarter is cut off (Forward: `[s, s + 0.75(t − s)]`), when the
    /// chain stays feasible with the cut (checked exactly by the O(h) pass);
    /// otherwise the full sub-intervals are kept.
    fn keep_margin(&mut self, x0: f32, k: usize, d: f32, dir: Direction) {
        let k = k.min(H);
        for i in 0..k {
            let (s, t) = self.st.sub[i];
            let cut = 0.25 * (t - s);
            let (a, b) = if dir == Direction::Forward {
                (s, t - cut)
            } else {
                (s + cut, t)
            };
            self.st.chain_iv[i] = (a as f64, b as f64);
        }
        let ok = solve_chain(
            x0 as f64,
            &self.st.chain_iv[..k],
            d as f64,
            dir,
            &mut self.st.chain_out[..k],
        ) == k;
        if ok {
            for i in 0..k {
                let (a, b) = self.st.chain_iv[i];
                self.st.sub[i] = (a as f32, b as f32);
            }
        }
    }

    /// Keep the previous plan if, shifted by one step and extended by one,
    /// it satisfies every constraint of the new problem. On success the
    /// shifted plan is in place.
    fn lazy_ok(&mut self, mtr: u32, x0: f32, k: usize, d: f32, dir: Direction) -> bool {
        if self.st.plan_mtr != mtr
            || self.st.plan_dir != dir
            || self.st.plan_len < 2
            || self.st.plan_len < k
        {
            return false;
        }
        let k = k.min(H);
        let old = self.st.plan_len.min(H) - 1; // steps left after shifting
        let tol = 1e-6;
        let mut prev = x0;
        for i in 0..k {
            let x = if i < old {
                self.st.plan_x[i + 1]
            } else {
                let (s, t) = self.st.sub[i];
                let lo = s.max(prev - d);
                let hi = t.min(prev + d);
                if lo > hi + tol {
                    return false;
                }
                if dir == Direction::Forward { hi } else { lo }
            };
            let (s, t) = self.st.sub[i];
            if x < s - tol || x > t + tol || (x - prev).abs() > d + tol {
                return false;
            }
            prev = x;
        }
        // Commit the shift.
        let mut prev = x0;
        for i in 0..k {
            let x = if i < old {
                self.st.plan_x[i + 1]
            } else {
                let (s, t) = self.st.sub[i];
                if dir == Direction::Forward {
                    t.min(prev + d)
                } else {
                    s.max(prev - d)
                }
            };
            self.st.plan_x[i] = x;
            prev = x;
        }
        self.st.plan_len = k;
        for i in 0..k {
            self.st.plan_pts[i] = self.map.path_point(mtr, self.st.plan_x[i]);
        }
        true
    }

    /// The canonical following problem on the feasible prefix `k`, into
    /// the plan. Its constraints are bounds and differences `x_a − x_b ≤ c`,
    /// so its feasible set is closed under the componentwise maximum and
    /// minimum and the optimum of `max Σ x_i` (`min` backward) is the
    /// set's greatest (least) element: the O(h) chain pass computes it, the
    /// point the bounded-variable simplex reaches up to round-off in O(h²)
    /// per pivot (`mtr-runtime/tests/lp_oracle.rs` checks the two, and an
    /// independent solver, to 10⁻⁷ on 10,000 random chains). Only where the
    /// pass cannot take the whole prefix — the greedy chose the
    /// sub-intervals in `f32`, and round-off can leave two that touch
    /// farther apart than the pass's 10⁻⁹ — the simplex, with its
    /// feasibility tolerance, solves it ([`Core::solve_lp`]).
    fn solve(&mut self, mtr: u32, x0: f32, k: usize, d: f32, dir: Direction, status: &mut Status) {
        let k = k.min(H);
        let st = &mut *self.st;
        for i in 0..k {
            let (s, t) = st.sub[i];
            st.chain_iv[i] = (s as f64, t as f64);
        }
        let kc = solve_chain(
            x0 as f64,
            &st.chain_iv[..k],
            d as f64,
            dir,
            &mut st.chain_out[..k],
        );
        if k > 0 && kc == k {
            for i in 0..k {
                st.plan_x[i] = st.chain_out[i] as f32;
            }
            self.set_plan(mtr, k, dir);
        } else {
            self.solve_lp(mtr, x0, k, kc, d, dir, status);
        }
    }

    /// The plan's first `len` parameters are set: record it and its points.
    fn set_plan(&mut self, mtr: u32, len: usize, dir: Direction) {
        let len = len.min(H);
        self.st.plan_len = len;
        self.st.plan_mtr = mtr;
        self.st.plan_dir = dir;
        for i in 0..len {
            self.st.plan_pts[i] = self.map.path_point(mtr, self.st.plan_x[i]);
        }
    }

    /// [`Core::solve`] where the chain pass fell short: the simplex on the
    /// prefix, shortened a step at a time while it fails; should it fail
    /// on every prefix, the chain pass's longest feasible prefix `kc`,
    /// which [`Core::solve`] left in `chain_out` (`LP_FALLBACK`).
    #[allow(clippy::too_many_arguments)]
    fn solve_lp(
        &mut self,
        mtr: u32,
        x0: f32,
        k: usize,
        kc: usize,
        d: f32,
        dir: Direction,
        status: &mut Status,
    ) {
        let (x0, d) = (x0 as f64, d as f64);
        let sign = if dir == Direction::Forward { -1.0 } else { 1.0 };
        let (k, kc) = (k.min(H), kc.min(H));
        let mut kk = k;
        let mut solved = false;
        let st = &mut *self.st;
        while kk > 0 {
            let Some(lp) = st.scratch.lp() else { break };
            lp.reset(kk - 1, kk);
            for i in 0..kk {
                let (s, t) = st.sub[i];
                let (mut lo, mut hi) = (s as f64, t as f64);
                if i == 0 {
                    lo = lo.max(x0 - d);
                    hi = hi.min(x0 + d);
                }
                lp.set_var(i, sign, lo, hi.max(lo));
            }
            for r in 0..kk - 1 {
                lp.set_row(r, -d, d);
                lp.set_coef(r, r, -1.0);
                lp.set_coef(r, r + 1, 1.0);
            }
            if lp.solve() == LpStatus::Optimal {
                solved = true;
                break;
            }
            kk -= 1;
        }
        if solved && let Some(lp) = st.scratch.lp() {
            for (x, &v) in st.plan_x.iter_mut().zip(lp.x()).take(kk) {
                *x = v as f32;
            }
        } else {
            status.insert(Status::LP_FALLBACK);
            // At least one step; past the pass's prefix the camera stays.
            kk = kc.max(1).min(H);
            for i in 0..kk {
                self.st.plan_x[i] = if i < kc {
                    self.st.chain_out[i] as f32
                } else {
                    x0 as f32
                };
            }
        }
        if kk < k {
            status.insert(Status::HORIZON_REDUCED);
        }
        self.set_plan(mtr, kk, dir);
    }

    // ------------------------------------------------------------ search

    /// One blind step of the searching camera (module `super::search`).
    fn search(&mut self, status: &mut Status) {
        let map = self.map;
        let nm = map.mtr_count();
        let n = nm.min(SEARCH_MTRS as u32);
        if nm > n {
            status.insert(Status::SEARCH_LIMITED);
        }
        let walk = self.st.cfg.target_speed * self.st.cfg.dt;
        let anchor = self.st.last_anchor.unwrap_or(self.st.pose.pos);
        let b = &mut self.st.belief;
        if !b.active {
            // 1. Start from the MTRs at the last seen position.
            b.active = true;
            b.goal = u32::MAX;
            b.possible = MtrSet::EMPTY;
            b.recent = MtrSet::EMPTY;
            if let Some(c) = map.cell_at(anchor) {
                for e in map.entries(c) {
                    if e.mtr < n {
                        b.possible.insert(e.mtr);
                    }
                }
            }
            if b.possible.is_empty() {
                b.possible.fill(n);
            }
            b.walked = walk * b.blind as f32;
        } else {
            b.walked += walk;
        }
        // 3. What the camera sees now holds no one.
        self.clear_seen(n);
        // 2. The group spreads one ring per mean path length walked.
        let spread_len = self.st.mean_len.max(map.cell_size());
        let neighbours = |m: u32, f: &mut dyn FnMut(u32)| {
            for m2 in map.overlapping(m) {
                f(m2);
            }
        };
        let mut rounds = 0;
        while self.st.belief.walked >= spread_len && rounds < 64 {
            self.st.belief.walked -= spread_len;
            rounds += 1;
            let b = &mut self.st.belief;
            if let Some(sc) = self.st.scratch.search() {
                sc.spread(n, &mut b.possible, &b.recent, neighbours);
            }
            b.recent = MtrSet::EMPTY;
        }
        // 4. Never empty.
        if self.st.belief.possible.is_empty() {
            self.st.belief.possible.fill(n);
            self.clear_seen(n);
            if self.st.belief.possible.is_empty() {
                self.st.belief.possible.fill(n);
            }
        }
        // 5. Goal: by the way there over the MTR graph.
        let cam = self.st.pose.pos;
        let reach = walk * self.st.belief.blind as f32;
        let starts = || {
            map.cell_at(cam)
                .into_iter()
                .flat_map(|c| map.entries(c))
                .map(|e| e.mtr)
        };
        let on_graph = starts().next().is_some();
        let Some(sc) = self.st.scratch.search() else {
            return;
        };
        if on_graph {
            sc.depths(n, starts(), neighbours);
        }
        let sc: &SearchScratch = sc;
        let cost = |m: u32| {
            let mid = map.path_point(m, 0.5);
            let way = if on_graph {
                match sc.depth(m) {
                    Some(h) => dist(mid, cam).max(h as f32 * spread_len),
                    None => f32::INFINITY,
                }
            } else {
                dist(mid, cam)
            };
            (dist(mid, anchor) - reach).max(0.0) + 0.5 * way
        };
        let cheapest = |possible: &MtrSet| {
            let mut best: Option<(u32, f32)> = None;
            for m in 0..n {
                if possible.contains(m) {
                    let c = cost(m);
                    if c.is_finite() && best.is_none_or(|b| c < b.1) {
                        best = Some((m, c));
                    }
                }
            }
            best
        };
        let mut best = cheapest(&self.st.belief.possible);
        if best.is_none() {
            // Nothing possible can be reached from here: the reachable part
            // has been swept, so all of it may hold the group again.
            self.st.belief.possible.fill(n);
            best = cheapest(&self.st.belief.possible);
        }
        let Some((bm, bc)) = best else {
            return;
        };
        let g = self.st.belief.goal;
        let goal = if g < n && self.st.belief.possible.contains(g) && !(bc < 0.8 * cost(g)) {
            g
        } else {
            bm
        };
        if goal != self.st.belief.goal {
            self.st.belief.goal_best = f32::INFINITY;
            self.st.belief.stall = 0;
        }
        self.st.belief.goal = goal;
        // 6. Move: next hop over the MTR graph, then the route search.
        let goal_mid = map.path_point(goal, 0.5);
        let hop = self
            .st
            .scratch
            .search()
            .and_then(|sc| sc.next_hop(n, starts(), goal, neighbours))
            .unwrap_or(goal);
        let target = if hop == goal {
            goal_mid
        } else {
            map.path_point(hop, map.path_param(hop, goal_mid))
        };
        let step = self.st.cfg.camera_speed * self.st.cfg.dt;
        let moved = if self.st.cfg.unlimited_speed {
            map.cell_at(target)
                .is_some_and(|c| map.is_free(c))
                .then_some(target)
        } else {
            self.st
                .scratch
                .router()
                .and_then(|r| r.next_waypoint(&map, cam, target))
                .map(|wp| move_toward(cam, wp, step))
        };
        let new = moved.unwrap_or(cam);
        let to_goal = dist(new, goal_mid);
        let b = &mut self.st.belief;
        if to_goal < b.goal_best - 0.5 * map.cell_size() {
            b.goal_best = to_goal;
            b.stall = 0;
        } else {
            b.stall = b.stall.saturating_add(1);
        }
        if dist(new, cam) < 1e-3 * map.cell_size()
            || to_goal < map.cell_size()
            || b.stall >= SEARCH_STALL
        {
            // Arrived, no way on from here, or no nearer for too long:
            // this goal is done.
            b.possible.remove(goal);
            b.recent.insert(goal);
            b.goal = u32::MAX;
        }
        self.st.pose.pos = new;
        self.st.mode = Mode::Approach(None);
        self.st.plan_pts[0] = new;
        self.st.plan_len = 1;
        // Look at the goal; sweep once standing on it.
        let (dx, dy) = (goal_mid[0] - new[0], goal_mid[1] - new[1]);
        let reach = self.st.cfg.view.r_near.max(map.cell_size());
        self.st.pose.heading = if dx * dx + dy * dy > reach * reach {
            libm::atan2f(dy, dx)
        } else {
            wrap_angle(self.st.pose.heading + 0.5 * self.st.cfg.view.angle.min(TAU))
        };
    }

    /// Clear from the belief every MTR whose path the camera sees (two of
    /// three points) from its current pose, or whose midpoint it stands on.
    fn clear_seen(&mut self, n: u32) {
        let map = self.map;
        let pose = self.st.pose;
        let view = self.st.cfg.view;
        let cs = map.cell_size();
        for m in 0..n {
            if !self.st.belief.possible.contains(m) {
                continue;
            }
            let mid = map.path_point(m, 0.5);
            let d = dist(mid, pose.pos);
            if d < cs {
                self.st.belief.possible.remove(m);
                self.st.belief.recent.insert(m);
                continue;
            }
            if !(d <= view.r_far + 0.5 * map.path_length(m)) {
                continue;
            }
            let k = [0.1f32, 0.5, 0.9]
                .iter()
                .filter(|&&s| sees(&map, &pose, &view, map.path_point(m, s)))
                .count();
            if k >= 2 {
                self.st.belief.possible.remove(m);
                self.st.belief.recent.insert(m);
            }
        }
    }

    // ------------------------------------------------------------ heading

    #[deny(clippy::indexing_slicing)]
    fn choose_heading(&mut self) -> f32 {
        let prev = self.st.pose.heading;
        let view = self.st.cfg.view;
        let p = self.st.pose.pos;
        let mut m = 0;
        let (mut sx, mut sy) = (0.0f32, 0.0f32);
        for q in self.w.next_pos.iter().take(self.st.n) {
            let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
            sx += dx;
            sy += dy;
            let r2 = dx * dx + dy * dy;
            if r2 >= view.r_near * view.r_near
                && r2 <= view.r_far * view.r_far
                && r2 > 0.0
                && let Some(slot) = self.w.angles.get_mut(m)
            {
                *slot = libm::atan2f(dy, dx);
                m += 1;
            }
        }
        if m == 0 {
            if self.st.n > 0 && (sx != 0.0 || sy != 0.0) {
                return libm::atan2f(sy, sx);
            }
            return prev;
        }
        if view.angle >= TAU {
            return libm::atan2f(sy, sx);
        }
        let a = self.w.angles.get_mut(..m).unwrap_or(&mut []);
        fmath::sort_total(a);
        let a: &[f32] = a;
        let m = a.len();
        let ai = |j: usize| a.get(j).copied().unwrap_or(0.0);
        // Window [a_i, a_i + α] over the circle (indices wrap, +2π).
        let at = |j: usize| if j < m { ai(j) } else { ai(j - m) + TAU };
        let mut best = (0usize, 0usize, f32::INFINITY);
        let mut j = 0;
        for i in 0..m {
            if j < i {
                j = i;
            }
            while j + 1 < i + m && at(j + 1) - ai(i) <= view.angle {
                j += 1;
            }
            let count = j - i + 1;
            let centre = 0.5 * (ai(i) + at(j));
            let off = wrap_angle(centre - prev).abs();
            if count > best.1 || (count == best.1 && off < best.2) {
                best = (i, count, off);
            }
        }
        let (i, count, _) = best;
        let jj = (i + count).saturating_sub(1);
        wrap_angle(0.5 * (ai(i) + at(jj)))
    }
}

/// `State::ivs_at`'s key for slot `c` at step `i`: at least 1 (0 is "none"),
/// `None` past what a `u16` holds (that step is then never reused).
fn ivs_key(c: usize, i: usize) -> Option<u16> {
    u16::try_from(i.checked_mul(SLOTS)?.checked_add(c)?.checked_add(1)?).ok()
}

/// Where the camera can be `k` steps after starting anywhere in `r0` with
/// reach `d` (a path parameter range, clamped to the path): within `k·d`,
/// widened by far more than the windows' rounding.
fn reach(r0: (f32, f32), d: f32, k: usize) -> (f32, f32) {
    let k = k as f32;
    let r = k * d * (1.0 + 1e-5) + 1e-6 * k;
    (max_sel(r0.0 - r, 0.0), min_sel(r0.1 + r, 1.0))
}

/// Mean supporting-path length over the map's MTRs (1 cell when none).
fn mean_path_length(map: &MtrMap) -> f32 {
    let n = map.mtr_count();
    let mut sum = 0.0f32;
    let mut k = 0u32;
    for m in 0..n {
        let l = map.path_length(m);
        if l.is_finite() && l > 0.0 {
            sum += l;
            k += 1;
        }
    }
    if k > 0 {
        sum / k as f32
    } else {
        map.cell_size()
    }
}

fn dist(a: [f32; 2], b: [f32; 2]) -> f32 {
    fmath::sqrt(sq(a[0] - b[0]) + sq(a[1] - b[1]))
}

fn move_toward(p: [f32; 2], q: [f32; 2], step: f32) -> [f32; 2] {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let d = fmath::sqrt(dx * dx + dy * dy);
    if !(d > step) {
        return q;
    }
    let k = step / d;
    [p[0] + dx * k, p[1] + dy * k]
}

fn sq(v: f32) -> f32 {
    v * v
}

/// The index of the predicted cell at `xy` (column, row; `u32::MAX` off
/// the map), for its entries and the frame's cell reads: what
/// [`MtrMap::cell_index`] gives, without its saturation, which a cell of
/// the map never needs (`r·W + c < W·H`, which fits a `u32`). On the
/// Cortex-M4F the saturating form costs 0.7 % of `step`'s instructions.
#[inline]
fn index(map: &MtrMap, xy: Option<(u32, u32)>) -> u32 {
    xy.map_or(u32::MAX, |(c, r)| {
        r.wrapping_mul(map.width()).wrapping_add(c)
    })
}

/// The centre of the predicted cell at `xy` (NaN off the map), as
/// [`MtrMap::cell_center`] gives it for the cell's index.
#[inline]
fn centre(map: &MtrMap, xy: Option<(u32, u32)>) -> [f32; 2] {
    xy.map_or([f32::NAN; 2], |(c, r)| map.cell_center_xy(c, r))
}

#[cfg(test)]
mod tests {
    //! The switch-slot mask against looking every target up: a test build
    //! of `fill_slot_step` also reads the entries of every target the mask
    //! skips and counts those that had one for the slot (there must be
    //! none), over the firmware's scenario (`Planner<16, _>`) and a spread
    //! group (`Planner<32, _>`) with horizons 1, 2, 7 and 20 (`H` = 20) and
    //! 24 (`H` = 24, whose steps from [`MASK_STEPS`] on the mask does not
    //! hold and are always looked up).
    extern crate std;
    use super::super::memory::MASK_STEPS;
    use super::super::test_rng::Rng;
    use super::{CameraPose, MtrMap, PlannerConfig, TAU, TargetObs, advance, sees};
    use crate::planner::Planner;
    use crate::scenario::{Camera, config, run_with, start_pose};
    use core::cell::Cell;
    use std::vec::Vec;

    std::thread_local! {
        /// Targets the mask skipped, skipped ones that had an entry,
        /// lookups at steps past the mask, and all lookups.
        static AUDIT: Cell<[u64; 4]> = const { Cell::new([0; 4]) };
    }

    /// One target's lookup in `fill_slot_step`: whether the mask let it
    /// through, at which step, and whether the cell has an entry for the
    /// slot's MTR.
    pub(super) fn audit(may: bool, step: usize, has: bool) {
        AUDIT.with(|a| {
            let mut v = a.get();
            v[0] += u64::from(!may);
            v[1] += u64::from(!may && has);
            v[2] += u64::from(step >= MASK_STEPS);
            v[3] += 1;
            a.set(v);
        });
    }

    fn take() -> [u64; 4] {
        AUDIT.with(|a| a.replace([0; 4]))
    }

    std::thread_local! {
        /// Switch-slot steps checked, bounds below what the step can
        /// score, bounds met exactly, bounds below the step's count.
        static BOUNDS: Cell<[u64; 4]> = const { Cell::new([0; 4]) };
    }

    /// One step's bound `most` against `best`, the most the step can score
    /// (`cnt`: its targets with an interval).
    pub(super) fn audit_bound(best: u32, most: u32, cnt: u32) {
        BOUNDS.with(|a| {
            let mut v = a.get();
            v[0] += 1;
            v[1] += u64::from(best > most);
            v[2] += u64::from(best == most && best > 0);
            v[3] += u64::from(most < cnt);
            a.set(v);
        });
    }

    /// `frames` frames of `camera` (made with `cfg`) watching a spread
    /// group: [`SPREAD`] targets starting on the paths of different MTRs,
    /// each walking with a heading that drifts at random, kept in free
    /// space by the prediction's own motion rule.
    fn run_spread<C: Camera>(map: MtrMap, cfg: PlannerConfig, camera: &mut C, frames: u32) {
        let mut rng = Rng(0x3c6e_f372_fe94_f82b);
        let m = map.mtr_count().max(1);
        let mut pos: Vec<[f32; 2]> = (0..SPREAD as u32)
            .map(|k| map.path_point(k % m, 0.25 + 0.5 * rng.f()))
            .collect();
        let mut heading: Vec<f32> = (0..SPREAD).map(|_| TAU * rng.f()).collect();
        let mut vel = std::vec![[0.0f32; 2]; SPREAD];
        let mut pose = CameraPose {
            pos: pos[0],
            heading: 0.0,
        };
        let mut seen = Vec::new();
        for _ in 0..frames {
            seen.clear();
            for k in 0..SPREAD {
                if sees(&map, &pose, &cfg.view, pos[k]) {
                    seen.push(TargetObs {
                        pos: pos[k],
                        vel: vel[k],
                    });
                }
            }
            pose = camera.step(&seen, SPREAD as u32).pose;
            for k in 0..SPREAD {
                heading[k] += 0.6 * (rng.f() - 0.5);
                let sp = cfg.target_speed * (0.5 + 0.5 * rng.f());
                let v = [sp * libm::cosf(heading[k]), sp * libm::sinf(heading[k])];
                let (p, v) = advance(&map, pos[k], v, cfg.dt);
                pos[k] = p;
                vel[k] = v;
            }
        }
    }

    /// `frames` frames of a planner made with `cfg`, watching the
    /// scenario's group (`Planner<16, _>`) or a spread one
    /// (`Planner<32, _>`, [`run_spread`]); room for 20 steps, or 24 for a
    /// longer horizon.
    fn run_case(map: MtrMap, cfg: PlannerConfig, spread: bool, frames: u32) {
        let start = start_pose(&map);
        match (cfg.horizon <= 20, spread) {
            (true, false) => run_with(
                map,
                &mut Planner::<16, 20>::new(map, cfg, start),
                frames,
                |_, _| {},
            ),
            (false, false) => run_with(
                map,
                &mut Planner::<16, 24>::new(map, cfg, start),
                frames,
                |_, _| {},
            ),
            (true, true) => run_spread(
                map,
                cfg,
                &mut Planner::<32, 20>::new(map, cfg, start),
                frames,
            ),
            (false, true) => run_spread(
                map,
                cfg,
                &mut Planner::<32, 24>::new(map, cfg, start),
                frames,
            ),
        }
    }

    /// Targets of [`run_spread`].
    const SPREAD: usize = 24;

    /// `f` on the firmware's map (an aligned copy: the format reads its
    /// tables in place).
    fn with_firmware_map(f: impl FnOnce(MtrMap)) {
        let bytes = include_bytes!("../../../firmware/data/map.mtr");
        let mut words = std::vec![0u32; bytes.len().div_ceil(4)];
        let buf: &mut [u8] = zerocopy::IntoBytes::as_mut_bytes(&mut words[..]);
        buf[..bytes.len()].copy_from_slice(bytes);
        f(MtrMap::from_bytes(&buf[..bytes.len()]).expect("the firmware map loads"));
    }

    #[test]
    fn the_mask_skips_only_targets_without_an_entry() {
        with_firmware_map(mask_skips_only_targets_without_an_entry);
    }

    fn mask_skips_only_targets_without_an_entry(map: MtrMap) {
        // Each horizon at the scenario's speeds and with unlimited speed
        // (switch plans then start at step 0), with the scenario's compact
        // group and with a spread one.
        let mut rows: Vec<(u32, bool, bool, [u64; 4])> = Vec::new();
        for horizon in [1u32, 2, 7, 20, 24] {
            for unlimited_speed in [false, true] {
                for spread in [false, true] {
                    let cfg = PlannerConfig {
                        horizon,
                        unlimited_speed,
                        ..config(&map)
                    };
                    take();
                    run_case(map, cfg, spread, 600);
                    rows.push((horizon, unlimited_speed, spread, take()));
                }
            }
        }
        for &(h, unlimited, spread, [_, missed, past, _]) in &rows {
            assert_eq!(
                missed, 0,
                "horizon {h} (unlimited speed {unlimited}, spread {spread}): the mask skipped {missed} targets with an entry"
            );
            if h as usize > MASK_STEPS {
                assert!(
                    past > 0,
                    "horizon {h}: nothing looked up past the mask ({rows:?})"
                );
            } else {
                assert_eq!(past, 0, "horizon {h}: {rows:?}");
            }
        }
        // The check must have had something to check at every horizon.
        for h in [1u32, 2, 7, 20, 24] {
            let skipped: u64 = rows.iter().filter(|r| r.0 == h).map(|r| r.3[0]).sum();
            assert!(skipped > 0, "horizon {h}: no target was skipped ({rows:?})");
        }
    }

    /// The switch slots' bound (`Core::step_most`, with the per-part cover)
    /// never falls below what a step can score: at every step of every
    /// scored switch slot, the best weighted bin anywhere the camera can be
    /// by then — the sub-interval scan over that whole stretch, on the
    /// intervals looked up — is at most the bound. On the firmware map,
    /// horizons 2, 7, 20 and 24 (steps past the switch-slot mask), at the
    /// scenario's speeds and with unlimited speed, with the scenario's
    /// group and a spread one, the stand-off on and off. The check must
    /// bite: the bound met exactly at some steps, and below the step's
    /// count (the parts' gain) at many.
    #[test]
    fn the_switch_slot_bound_holds_against_scanning_the_stretch() {
        with_firmware_map(switch_slot_bound_holds);
    }

    fn switch_slot_bound_holds(map: MtrMap) {
        let mut total = [0u64; 4];
        for horizon in [2u32, 7, 20, 24] {
            for unlimited_speed in [false, true] {
                for standoff in [true, false] {
                    for spread in [false, true] {
                        let cfg = PlannerConfig {
                            horizon,
                            unlimited_speed,
                            standoff,
                            ..config(&map)
                        };
                        BOUNDS.with(|a| a.set([0; 4]));
                        run_case(map, cfg, spread, 400);
                        let v = BOUNDS.with(|a| a.get());
                        assert_eq!(
                            v[1], 0,
                            "horizon {horizon} (unlimited {unlimited_speed}, stand-off {standoff}, spread {spread}): \
                             {} of {} bounds below what the step can score",
                            v[1], v[0]
                        );
                        for (t, x) in total.iter_mut().zip(v) {
                            *t += x;
                        }
                    }
                }
            }
        }
        assert!(
            total[0] > 10_000 && total[2] > 100 && total[3] > 1_000,
            "checked {} steps, {} bounds met exactly, {} below the count",
            total[0],
            total[2],
            total[3]
        );
    }
}
