//! The MTR camera planner (the paper's sections 6–8), one call per frame.
//!
//! **In (per frame):** the positions and velocities of the targets the
//! camera sees now, and the group's size. **Out:** the camera's next pose,
//! a [`Status`], and (by accessors) the plan, the ghosts and the current
//! MTR. All memory is inline in [`Planner`]: `N` target slots (visible +
//! ghosts), horizon up to `H` steps. Never allocates, never panics.
//!
//! One frame = one planning step of Δt (`PlannerConfig::dt`):
//!
//! 1. **Targets.** Observations with non-finite or off-map positions are
//!    dropped (status `INVALID_INPUT`); velocities are clipped to v_T^max;
//!    more than `N` → the first `N` are used (`CAPACITY_EXCEEDED`). Ghosts
//!    fill up to `group_size − visible` free slots (module [`crate::ghost`]).
//! 2. **Prediction** (module [`crate::predict`]): each target's cell at
//!    steps 1..h.
//! 3. **Lookups** (the n·h floor): one pass over the predicted cells'
//!    entries records, for at most [`SLOTS`] MTRs (the current one and the
//!    up-to-3 overlapping MTRs most entered by the predicted targets), each
//!    target's visibility interval at each step.
//! 4. **Sub-intervals, greedy** (section 6): per step, the arrangement of
//!    the targets' intervals is sampled at `BINS` bin centres of the path
//!    (a difference array, O(n + BINS)); among centres the camera can reach
//!    from the previous step's chosen range (the reach is the *camera's*
//!    v_C·Δt/|π| — the paper's "v_T^max Δt" there can only mean the camera's
//!    reach), the one with the highest *weighted* count wins (ties:
//!    nearest the previous choice), and its exact sub-interval (the
//!    intersection of the intervals containing it) is chosen. **Stand-off**
//!    (`PlannerConfig::standoff`, on by default; not in the paper): the
//!    count at a path point is weighted by the share of the predicted
//!    group's width the view cone can hold from there (the group as the
//!    ellipse of its covariance at that step, `Standoff::weight`), and the chosen
//!    sub-interval is cut where that weight falls below 0.9× the chosen
//!    point's — line of sight alone rewards a camera in the middle of the
//!    group, where a 90° cone holds a quarter of it. This forward greedy
//!    keeps the chain feasible by construction; when no target interval is
//!    reachable at step k the horizon is reduced to k − 1
//!    (`HORIZON_REDUCED`).
//! 5. **Canonical following problem** (sound Eq. 4): `s_i ≤ x_i ≤ t_i` on the
//!    chosen sub-intervals, `|x_1 − x_0| ≤ d`, `|x_{i+1} − x_i| ≤ d`,
//!    `d = v_C·Δt/|π|`, objective `max Σ x_i` when the group moves toward
//!    growing s (its last chosen sub-interval lies ahead of x_0), else
//!    `min Σ x_i`; solved by the bounded-variable simplex ([`crate::lp`]);
//!    the O(h) pass ([`crate::chain`]) is the fallback should the LP fail
//!    numerically. Weighting every step (not only x_h as the paper) makes
//!    the optimum unique and keeps the camera from zig-zagging. **Lazy
//!    update:** the previous plan, shifted by one step and extended by one,
//!    is kept while it satisfies every constraint of the new problem; only
//!    otherwise the LP is solved again (`REPLANNED`).
//! 6. **Across MTRs** (section 7): for each other slot M' a plan "travel
//!    along π_M to the meeting point with π_{M'} (the closest pair of path
//!    vertices, cached per MTR), cross, then follow in M' with the same
//!    greedy" is scored like the stay plan (targets seen summed over the
//!    horizon); with the stay plan these are the at most four canonical
//!    problems of the paper's search tree. A switch plan must beat staying
//!    by more than one target-step (hysteresis). At the meeting point the
//!    camera changes path (`SWITCHED_MTR`).
//! 7. **Off path** (start, or when no target can be seen from the current
//!    MTR or its neighbours but another MTR sees them): the camera heads for
//!    a point of a supporting path (the MTR seeing the most targets, or the
//!    nearest path when there are none) in a straight line when in line of
//!    sight, else by the bounded A* of [`crate::route`] (`OFF_PATH`).
//! 8. **Heading** : the direction whose view cone (angle α, range
//!    r_near..r_far) holds the most targets (visible and ghost, predicted
//!    one step ahead) from the new position: angles sorted, widest-count
//!    window of width α, its middle; ties go to the window nearest the
//!    previous heading. Line of sight is not part of this count (it is in
//!    the interval data already).
//!
//! `unlimited_speed` is the paper's "upper bound" camera: the reach is the
//! whole path and switches and approaches happen at once.
//!
//! # Embedding in a game loop
//!
//! ```
//! use mtr_runtime::{sees, CameraPose, MtrMap, Planner, PlannerConfig, TargetObs};
//!
//! /// One game session: `mtr` is the compiled map (`mtrc compile`), `group`
//! /// the positions and velocities of the group, updated by the game.
//! fn play(mtr: &[u8], group: &mut [TargetObs], frames: u32) -> Result<CameraPose, mtr_runtime::LoadError> {
//!     let map = MtrMap::from_bytes(mtr)?; // validate once, borrow the bytes
//!     let cfg = PlannerConfig { dt: 1.0 / 60.0, ..PlannerConfig::default() };
//!     // Up to 128 targets (visible + ghosts), horizon up to 20 steps; no heap.
//!     let mut camera: Planner<128, 20> = Planner::new(map, cfg, CameraPose { pos: [2.0, 2.0], heading: 0.0 });
//!     let mut pose = camera.pose();
//!     let mut seen = [TargetObs::default(); 128];
//!     for _ in 0..frames {
//!         // 1. What the camera sees now (the same rule as the planner's).
//!         let mut n = 0;
//!         for t in group.iter().filter(|t| sees(&map, &pose, &cfg.view, t.pos)).take(seen.len()) {
//!             seen[n] = *t;
//!             n += 1;
//!         }
//!         // 2. Plan: the camera's pose for this frame.
//!         let out = camera.step(&seen[..n], group.len() as u32);
//!         pose = out.pose;
//!         // 3. Render from `pose`; `camera.plan()` and `camera.ghosts()` are there for debug drawing.
//!         // 4. The game moves the group (here: straight on).
//!         for t in group.iter_mut() {
//!             t.pos[0] += t.vel[0] * cfg.dt;
//!             t.pos[1] += t.vel[1] * cfg.dt;
//!         }
//!     }
//!     Ok(pose)
//! }
//! # assert!(play(&[0u8; 4], &mut [], 1).is_err());
//! ```
// `!(a <= b)` is deliberate: it also rejects NaN. Index loops walk
// parallel fixed arrays.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

use crate::camera::{CameraPose, View, wrap_angle};
use crate::chain::{Direction, solve_chain};
use crate::ghost::{ghost_radius, place_ghosts};
use crate::lp::{Lp, LpStatus};
use crate::map::MtrMap;
use crate::predict::{advance, clip_speed};
use crate::route::Router;
use core::f32::consts::TAU;

/// MTRs considered per frame: the current one and up to three neighbours.
pub const SLOTS: usize = 4;
/// Sample points per path in the sub-interval step.
pub const BINS: usize = 128;
/// Most neighbours of one MTR whose meeting points are cached.
pub const MAX_NEIGHBOURS: usize = 16;

/// Configuration of a [`Planner`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerConfig {
    /// Planning horizon h, clamped to `1..=H`. [Unit: steps]
    pub horizon: u32,
    /// Length of one frame / planning step. [Unit: s]
    pub dt: f32,
    /// v_C^max. [Unit: world units / s]
    pub camera_speed: f32,
    /// v_T^max. [Unit: world units / s]
    pub target_speed: f32,
    /// The camera's view.
    pub view: View,
    /// Place ghost targets for unseen group members.
    pub ghosts: bool,
    /// The "upper bound" camera: no speed limit.
    pub unlimited_speed: bool,
    /// Keep a stand-off from the group: weight each path point by the share
    /// of the group's width its view cone can hold from there (see the
    /// module overview, step 4), so the camera does not sit in the group.
    pub standoff: bool,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            horizon: 20,
            dt: 0.1,
            camera_speed: 4.0,
            target_speed: 2.0,
            view: View::default(),
            ghosts: true,
            unlimited_speed: false,
            standoff: true,
        }
    }
}

/// What a target observation says: where it is and how fast it goes.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TargetObs {
    /// Position. [Unit: world units]
    pub pos: [f32; 2],
    /// Velocity. [Unit: world units / s]
    pub vel: [f32; 2],
}

/// Flags describing a step (a small bit set).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Hash)]
pub struct Status(pub u32);

impl Status {
    /// Nothing to report.
    pub const OK: Status = Status(0);
    /// More targets (or ghosts) than the `N` slots; the first ones were used.
    pub const CAPACITY_EXCEEDED: Status = Status(1);
    /// No visible targets and no ghosts: the camera holds its course.
    pub const NO_TARGETS: Status = Status(1 << 1);
    /// The camera is not on a supporting path (approaching one).
    pub const OFF_PATH: Status = Status(1 << 2);
    /// The plan covers fewer than h steps (some step was unreachable).
    pub const HORIZON_REDUCED: Status = Status(1 << 3);
    /// The canonical following problem was solved anew this step.
    pub const REPLANNED: Status = Status(1 << 4);
    /// The camera moved onto another MTR's path this step.
    pub const SWITCHED_MTR: Status = Status(1 << 5);
    /// Ghost targets were placed this step.
    pub const GHOSTS_USED: Status = Status(1 << 6);
    /// Some observations were dropped (non-finite or off the map).
    pub const INVALID_INPUT: Status = Status(1 << 7);
    /// The LP failed and the exact chain pass gave the plan.
    pub const LP_FALLBACK: Status = Status(1 << 8);

    /// All flags of `other` are set.
    pub const fn contains(self, other: Status) -> bool {
        self.0 & other.0 == other.0
    }
    /// Set the flags of `other`.
    pub fn insert(&mut self, other: Status) {
        self.0 |= other.0;
    }
    /// No flag set.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }
}

/// Result of one [`Planner::step`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOutput {
    /// The camera's pose for this frame.
    pub pose: CameraPose,
    /// What happened.
    pub status: Status,
    /// Targets (visible + ghosts) the planner worked with.
    pub targets: u32,
    /// Ghosts among them.
    pub ghosts: u32,
    /// Predicted target-steps seen by the chosen plan over the horizon.
    pub score: u32,
    /// Steps in the plan (≤ h).
    pub plan_len: u32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    /// Heading for `(mtr, param)`; `None` = goal not chosen yet.
    Approach(Option<(u32, f32)>),
    /// On MTR `mtr`'s path at parameter `x`.
    OnPath { mtr: u32, x: f32 },
}

#[derive(Clone, Copy, Debug, Default)]
struct Neighbour {
    mtr: u32,
    /// Meeting parameter on the current path.
    a: f32,
    /// Meeting parameter on the neighbour's path.
    b: f32,
    /// Distance between the two meeting points. [Unit: world units]
    gap: f32,
}

const EMPTY: (f32, f32) = (1.0, 0.0);

/// The MTR camera planner. `N`: most targets incl. ghosts; `H`: most steps.
#[derive(Clone, Debug)]
pub struct Planner<'m, const N: usize, const H: usize> {
    map: MtrMap<'m>,
    cfg: PlannerConfig,
    h: usize,
    pose: CameraPose,
    mode: Mode,
    // targets: [0, n_vis) visible, [n_vis, n) ghosts
    pos: [[f32; 2]; N],
    vel: [[f32; 2]; N],
    n: usize,
    n_vis: usize,
    /// Predicted cell of target k at step i+1. [Size: N×H]
    cells: [[u32; H]; N],
    /// Predicted position one step ahead (for the heading).
    next_pos: [[f32; 2]; N],
    /// Intervals of target k at step i in slot c; `EMPTY` when none.
    iv: [[[(f32, f32); N]; H]; SLOTS],
    slot_mtr: [u32; SLOTS],
    n_slots: usize,
    /// Chosen sub-intervals per slot and step, and the plan's prefix length.
    sub: [[(f32, f32); H]; SLOTS],
    /// Targets with an interval, per slot and step (bound for pruning).
    cnt: [[u16; H]; SLOTS],
    bins: [i32; BINS + 1],
    lp: Lp<H, H>,
    /// The current plan (parameters on `plan_mtr`), steps 1..plan_len.
    plan_x: [f32; H],
    plan_pts: [[f32; 2]; H],
    plan_len: usize,
    plan_mtr: u32,
    plan_dir: Direction,
    chain_out: [f64; H],
    chain_iv: [(f64, f64); H],
    neigh: [Neighbour; MAX_NEIGHBOURS],
    n_neigh: usize,
    neigh_of: u32,
    router: Router,
    angles: [f32; N],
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
    /// `tan(α/2)` for the stand-off, 0 when it is off or α ≥ π (from `cfg`).
    tan_half: f32,
}

/// A path linearised at one parameter: `point(u) ≈ p + (u − f)·len·tau`.
#[derive(Clone, Copy, Debug)]
struct Lin {
    /// Parameter of the linearisation point. [Unit: fraction of the path]
    f: f32,
    /// The point. [Unit: world units]
    p: [f32; 2],
    /// Unit tangent there.
    tau: [f32; 2],
    /// Path length (1 for an empty path). [Unit: world units]
    len: f32,
}

const LIN0: Lin = Lin {
    f: 0.0,
    p: [0.0; 2],
    tau: [1.0, 0.0],
    len: 1.0,
};

/// The predicted group at one step, for the stand-off weight.
#[derive(Clone, Copy, Debug)]
struct Group {
    /// Centroid. [Unit: world units]
    c: [f32; 2],
    /// Covariance (xx, xy, yy). [Unit: world units²]
    cov: [f32; 3],
    /// Members counted (0: no stand-off at this step).
    n: u32,
}

const GROUP0: Group = Group {
    c: [0.0; 2],
    cov: [0.0; 3],
    n: 0,
};

/// The stand-off weight of the path points at one step (a `Copy` value
/// so the bin scan can use it while the planner's bins are borrowed).
#[derive(Clone, Copy, Debug)]
struct Standoff {
    lin: Lin,
    grp: Group,
    /// `tan(α/2)`, or 0 when the cone is wide enough for any group (α ≥ π).
    tan_half: f32,
}

impl Standoff {
    /// Share (0..1] of the group's width that fits in the view cone from the
    /// path point `x` at parameter `u`. The group is taken as the ellipse of
    /// half-axes `R∥ = 2σ∥` along the line of sight and `R⊥ = 2σ⊥` across it
    /// (σ² from the covariance, projected on the direction `x → c` and its
    /// normal). The tangents from `x` to that ellipse make the half angle
    /// `atan(R⊥ / √(|c − x|² − R∥²))`, so the cone holds the group when
    /// `√(|c − x|² − R∥²)·tan(α/2) ≥ R⊥`; the weight is the left side over
    /// 1.2× the right (a margin), capped at 1 (and at least 0.02–0.05, growing away from
    /// the centroid, so a path that runs only through the group still counts
    /// its targets). 1 with no stand-off.
    fn weight(&self, u: f32) -> f32 {
        if self.tan_half <= 0.0 || self.grp.n < 2 {
            return 1.0;
        }
        let l = self.lin;
        let x = [
            l.p[0] + (u - l.f) * l.len * l.tau[0],
            l.p[1] + (u - l.f) * l.len * l.tau[1],
        ];
        let (gx, gy) = (self.grp.c[0] - x[0], self.grp.c[1] - x[1]);
        let d2 = gx * gx + gy * gy;
        let [sxx, sxy, syy] = self.grp.cov;
        // σ⊥² = n⊥ᵀ Σ n⊥ with n⊥ = (−gy, gx)/|g|; σ∥² with (gx, gy)/|g|.
        let (var_perp, var_along) = if d2 > 0.0 {
            (
                (sxx * gy * gy - 2.0 * sxy * gx * gy + syy * gx * gx) / d2,
                (sxx * gx * gx + 2.0 * sxy * gx * gy + syy * gy * gy) / d2,
            )
        } else {
            (0.5 * (sxx + syy), 0.5 * (sxx + syy))
        };
        let r_perp2 = 4.0 * var_perp.max(0.0);
        if !(r_perp2 > 0.0) {
            return 1.0;
        }
        let r_along2 = 4.0 * var_along.max(0.0);
        let depth2 = d2 - r_along2;
        let w = if depth2 > 0.0 {
            // 1.2: a margin for the ellipse model (2σ does not hold every
            // member) and for the camera's lag.
            libm::sqrtf(depth2 / r_perp2) * self.tan_half / 1.2
        } else {
            0.0
        };
        // Inside the group the floor still grows with the distance from
        // the centroid, so a camera in the middle of it has a way out
        // (regression: a flat floor tied every nearby point and the camera
        // stayed inside a standing group).
        let out = if r_along2 > 0.0 {
            libm::sqrtf(d2 / r_along2).min(1.0)
        } else {
            1.0
        };
        let floor = 0.02 + 0.03 * out;
        if w >= 1.0 { 1.0 } else { w.max(floor) }
    }
}

impl<'m, const N: usize, const H: usize> Planner<'m, N, H> {
    /// A planner for `map` with the camera at `start`. Non-finite numbers in
    /// the configuration are replaced by the defaults.
    pub fn new(map: MtrMap<'m>, cfg: PlannerConfig, start: CameraPose) -> Self {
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
            libm::tanf(half)
        };
        let mut pose = start;
        if !(pose.pos[0].is_finite() && pose.pos[1].is_finite()) {
            pose.pos = map.origin();
        }
        if !pose.heading.is_finite() {
            pose.heading = 0.0;
        }
        Planner {
            map,
            cfg,
            h,
            pose,
            mode: Mode::Approach(None),
            pos: [[0.0; 2]; N],
            vel: [[0.0; 2]; N],
            n: 0,
            n_vis: 0,
            cells: [[u32::MAX; H]; N],
            next_pos: [[0.0; 2]; N],
            iv: [[[EMPTY; N]; H]; SLOTS],
            slot_mtr: [u32::MAX; SLOTS],
            n_slots: 0,
            sub: [[EMPTY; H]; SLOTS],
            cnt: [[0; H]; SLOTS],
            bins: [0; BINS + 1],
            lp: Lp::new(),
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
            router: Router::new(),
            angles: [0.0; N],
            last_anchor: None,
            last_vel: [0.0; 2],
            last_spread: 0.0,
            group_foot: 0.0,
            group_tau: [1.0, 0.0],
            lin: [LIN0; SLOTS],
            grp: [GROUP0; H],
            tan_half,
        }
    }

    /// The configuration in use (after sanitising).
    pub fn config(&self) -> &PlannerConfig {
        &self.cfg
    }

    /// The camera's current pose.
    pub fn pose(&self) -> CameraPose {
        self.pose
    }

    /// Ghost targets placed in the last step. [Unit: world units]
    pub fn ghosts(&self) -> &[[f32; 2]] {
        self.pos.get(self.n_vis..self.n).unwrap_or(&[])
    }

    /// All targets (visible first, then ghosts) of the last step.
    pub fn targets(&self) -> &[[f32; 2]] {
        self.pos.get(..self.n).unwrap_or(&[])
    }

    /// The MTR whose path the camera is on; `None` while off path.
    pub fn current_mtr(&self) -> Option<u32> {
        match self.mode {
            Mode::OnPath { mtr, .. } => Some(mtr),
            Mode::Approach(_) => None,
        }
    }

    /// The current plan: camera positions for this step onward (world units).
    pub fn plan(&self) -> &[[f32; 2]] {
        self.plan_pts.get(..self.plan_len).unwrap_or(&[])
    }

    fn reach(&self, mtr: u32) -> f32 {
        if self.cfg.unlimited_speed {
            return 2.0;
        }
        let len = self.map.path_length(mtr);
        if len > 0.0 {
            self.cfg.camera_speed * self.cfg.dt / len
        } else {
            2.0
        }
    }

    /// One frame: what the camera sees now → where it goes and looks.
    pub fn step(&mut self, seen: &[TargetObs], group_size: u32) -> StepOutput {
        let mut status = Status::OK;
        if H == 0 {
            // No room for even one planned step: hold still, say so.
            status.insert(Status::CAPACITY_EXCEEDED);
            return StepOutput {
                pose: self.pose,
                status,
                targets: 0,
                ghosts: 0,
                score: 0,
                plan_len: 0,
            };
        }
        self.gather_targets(seen, group_size, &mut status);
        self.predict();
        if self.n == 0 {
            status.insert(Status::NO_TARGETS);
        }
        let mut score = 0;
        match self.mode {
            Mode::Approach(goal) => self.approach(goal, &mut status),
            Mode::OnPath { mtr, x } => score = self.follow(mtr, x, &mut status),
        }
        if self.current_mtr().is_none() {
            status.insert(Status::OFF_PATH);
        }
        self.pose.heading = self.choose_heading();
        StepOutput {
            pose: self.pose,
            status,
            targets: self.n as u32,
            ghosts: (self.n - self.n_vis) as u32,
            score,
            plan_len: self.plan_len as u32,
        }
    }

    // ---------------------------------------------------------------- targets

    // Untrusted input lands here: indexing is checked by construction.
    #[deny(clippy::indexing_slicing)]
    fn gather_targets(&mut self, seen: &[TargetObs], group_size: u32, status: &mut Status) {
        let vmax = self.cfg.target_speed;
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
            let (Some(pd), Some(vd)) = (self.pos.get_mut(n), self.vel.get_mut(n)) else {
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
        self.n_vis = n;
        let dt = self.cfg.dt;
        let anchor = if n > 0 {
            let k = n as f32;
            let c = [cx / k, cy / k];
            let mut best = 0;
            let mut bd = f32::INFINITY;
            let mut spread = 0.0f32;
            for (i, p) in self.pos.iter().take(n).enumerate() {
                let d2 = (p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]);
                spread = spread.max(d2);
                if d2 < bd {
                    bd = d2;
                    best = i;
                }
            }
            self.last_vel = [vx / k, vy / k];
            self.last_spread = libm::sqrtf(spread);
            let a = self.pos.get(best).copied().unwrap_or(c);
            self.last_anchor = Some(a);
            Some(a)
        } else if let Some(a) = self.last_anchor {
            // Dead reckoning of the lost group.
            let (p, v) = advance(&self.map, a, self.last_vel, dt);
            self.last_anchor = Some(p);
            self.last_vel = v;
            Some(p)
        } else {
            None
        };
        self.n = n;
        let missing = (group_size as usize).saturating_sub(n);
        if self.cfg.ghosts
            && missing > 0
            && let Some(a) = anchor
        {
            {
                let room = N.saturating_sub(n);
                if missing > room {
                    status.insert(Status::CAPACITY_EXCEEDED);
                }
                let want = missing.min(room);
                let r = ghost_radius(&self.map, self.last_spread);
                let (vis, rest) = self.pos.split_at_mut(n.min(N));
                let slots = rest.get_mut(..want).unwrap_or(&mut []);
                let placed = place_ghosts(&self.map, &self.pose, &self.cfg.view, a, vis, r, slots);
                for v in self.vel.iter_mut().skip(n).take(placed) {
                    *v = self.last_vel;
                }
                self.n = n + placed;
                if placed > 0 {
                    status.insert(Status::GHOSTS_USED);
                }
            }
        }
    }

    #[deny(clippy::indexing_slicing)]
    fn predict(&mut self) {
        let dt = self.cfg.dt;
        let targets = self.pos.iter().zip(self.vel.iter());
        let out = self.cells.iter_mut().zip(self.next_pos.iter_mut());
        for ((&p0, &v0), (cells, next)) in targets.zip(out).take(self.n) {
            let (mut p, mut v) = (p0, v0);
            for (i, cell) in cells.iter_mut().take(self.h).enumerate() {
                let (np, nv) = advance(&self.map, p, v, dt);
                p = np;
                v = nv;
                *cell = self.map.cell_at(p).unwrap_or(u32::MAX);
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
        for k in 0..self.n {
            let Some(c) = self.map.cell_at(self.pos[k]) else {
                continue;
            };
            for e in self.map.entries(c) {
                if let Some(v) = votes[..nv].iter_mut().find(|v| v.0 == e.mtr) {
                    v.1 += 1;
                    v.2 += 0.5 * (e.s + e.t);
                } else if nv < votes.len() {
                    votes[nv] = (e.mtr, 1, 0.5 * (e.s + e.t));
                    nv += 1;
                }
            }
        }
        let mut best: Option<(u32, u32, f32)> = None;
        for v in &votes[..nv] {
            if best.is_none_or(|b| v.1 > b.1 || (v.1 == b.1 && v.0 < b.0)) {
                best = Some(*v);
            }
        }
        best.map(|(m, c, sum)| (m, sum / c as f32))
    }

    fn nearest_path(&self) -> Option<(u32, f32)> {
        let mut best: Option<(u32, f32, f32)> = None;
        for m in 0..self.map.mtr_count() {
            let s = self.map.path_param(m, self.pose.pos);
            let p = self.map.path_point(m, s);
            let d2 = sq(p[0] - self.pose.pos[0]) + sq(p[1] - self.pose.pos[1]);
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
                    .map(|(m, _)| (m, self.map.path_param(m, self.pose.pos)))
                    .or_else(|| self.nearest_path());
                self.mode = Mode::Approach(g);
                g
            }
        };
        self.plan_len = 0;
        let Some((m, s)) = goal else {
            return;
        };
        let gp = self.map.path_point(m, s);
        if !(gp[0].is_finite() && gp[1].is_finite()) {
            self.mode = Mode::Approach(None);
            return;
        }
        let step = self.cfg.camera_speed * self.cfg.dt;
        let p = self.pose.pos;
        let dist = libm::sqrtf(sq(gp[0] - p[0]) + sq(gp[1] - p[1]));
        if self.cfg.unlimited_speed || (dist <= step && self.map.line_of_sight(p, gp)) {
            self.pose.pos = gp;
            self.mode = Mode::OnPath { mtr: m, x: s };
            status.insert(Status::SWITCHED_MTR);
            return;
        }
        let Some(wp) = self.router.next_waypoint(&self.map, p, gp) else {
            return;
        };
        self.pose.pos = move_toward(p, wp, step);
        self.plan_pts[0] = self.pose.pos;
        self.plan_len = 1;
    }

    // ------------------------------------------------------------ on path

    fn refresh_neighbours(&mut self, mtr: u32) {
        if self.neigh_of == mtr {
            return;
        }
        self.neigh_of = mtr;
        self.n_neigh = 0;
        let len_a = self.map.path_length(mtr);
        for m2 in self.map.overlapping(mtr) {
            if self.n_neigh == MAX_NEIGHBOURS {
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
            if best.0.is_finite() && len_a > 0.0 && len_b > 0.0 {
                self.neigh[self.n_neigh] = Neighbour {
                    mtr: m2,
                    a: (best.1 / len_a).clamp(0.0, 1.0),
                    b: (best.2 / len_b).clamp(0.0, 1.0),
                    gap: libm::sqrtf(best.0),
                };
                self.n_neigh += 1;
            }
        }
    }

    /// Pick the slots: the current MTR, then the neighbours most entered by
    /// the predicted targets at steps h/2 and h.
    fn choose_slots(&mut self, mtr: u32) {
        self.slot_mtr[0] = mtr;
        self.n_slots = 1;
        let mut score = [0u32; MAX_NEIGHBOURS];
        let probe = [self.h / 2, self.h - 1];
        for k in 0..self.n {
            for &i in &probe {
                for e in self.map.entries(self.cells[k][i]) {
                    if let Some(j) = self.neigh[..self.n_neigh]
                        .iter()
                        .position(|nb| nb.mtr == e.mtr)
                    {
                        score[j] += 1;
                    }
                }
            }
        }
        for _ in 1..SLOTS {
            let mut best: Option<usize> = None;
            for j in 0..self.n_neigh {
                if score[j] > 0 && best.is_none_or(|b| score[j] > score[b]) {
                    best = Some(j);
                }
            }
            let Some(b) = best else { break };
            score[b] = 0;
            self.slot_mtr[self.n_slots] = self.neigh[b].mtr;
            self.n_slots += 1;
        }
    }

    /// The n·h lookups: intervals of every target at every step per slot.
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
    fn lookup_intervals(&mut self) {
        let (n, h, ns) = (self.n, self.h, self.n_slots);
        if self.cfg.standoff {
            self.group_stats();
        }
        let mut c0 = [0.0f32; 2];
        for k in 0..n {
            c0[0] += self.pos[k][0] / n as f32;
            c0[1] += self.pos[k][1] / n as f32;
        }
        let rf = self.cfg.view.r_far;
        for c in 0..ns {
            let m = self.slot_mtr[c];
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
            let tl = libm::sqrtf(tx * tx + ty * ty);
            let tau = if tl > 0.0 {
                [tx / tl, ty / tl]
            } else {
                [1.0, 0.0]
            };
            self.lin[c] = Lin {
                f,
                p,
                tau,
                len: if len > 0.0 { len } else { 1.0 },
            };
            for i in 0..h {
                self.iv[c][i][..n].fill(EMPTY);
            }
            self.cnt[c][..h].fill(0);
        }
        self.group_foot = self.lin[0].f;
        self.group_tau = self.lin[0].tau;
        for k in 0..n {
            for i in 0..h {
                let cell = self.cells[k][i];
                let mut q = [f32::NAN; 2];
                for e in self.map.entries(cell) {
                    for c in 0..ns {
                        if self.slot_mtr[c] == e.mtr {
                            if q[0].is_nan() {
                                q = self.map.cell_center(cell);
                            }
                            let Lin { f, p, tau, len } = self.lin[c];
                            let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
                            let foot = f + (dx * tau[0] + dy * tau[1]) / len;
                            let perp = dx * tau[1] - dy * tau[0];
                            let r2 = rf * rf - perp * perp;
                            let rho = if r2 > 0.0 {
                                0.9 * libm::sqrtf(r2) / len
                            } else {
                                0.0
                            };
                            let (s, t) = (e.s.max(foot - rho), e.t.min(foot + rho));
                            if self.iv[c][i][k].0 > self.iv[c][i][k].1 {
                                self.cnt[c][i] += 1;
                            }
                            self.iv[c][i][k] = if s <= t { (s, t) } else { (e.s, e.t) };
                        }
                    }
                }
            }
        }
    }

    /// Centroid and covariance of the predicted targets (visible and
    /// ghosts) at every step, from their predicted cells' centres.
    fn group_stats(&mut self) {
        for i in 0..self.h {
            let (mut sx, mut sy, mut m) = (0.0f32, 0.0f32, 0u32);
            for k in 0..self.n {
                let cell = self.cells[k][i];
                if cell != u32::MAX {
                    let q = self.map.cell_center(cell);
                    sx += q[0];
                    sy += q[1];
                    m += 1;
                }
            }
            let mut g = GROUP0;
            if m > 0 {
                let c = [sx / m as f32, sy / m as f32];
                let (mut xx, mut xy, mut yy) = (0.0f32, 0.0f32, 0.0f32);
                for k in 0..self.n {
                    let cell = self.cells[k][i];
                    if cell != u32::MAX {
                        let q = self.map.cell_center(cell);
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
            self.grp[i] = g;
        }
    }

    /// The stand-off weight for slot `c` at step `i`.
    fn standoff(&self, c: usize, i: usize) -> Standoff {
        Standoff {
            lin: self.lin[c],
            grp: self.grp[i],
            tan_half: self.tan_half,
        }
    }

    /// Greedy sub-interval choice for slot `c` over steps `from..h`,
    /// starting from the reachable range `r0`. Writes `sub[c][from..k]` and
    /// returns `(k, score)` (k = end of the feasible prefix).
    fn greedy(&mut self, c: usize, from: usize, r0: (f32, f32), d: f32) -> (usize, u32) {
        let mut r = r0;
        let mut score = 0;
        let n = self.n;
        for i in from..self.h {
            let win = ((r.0 - d).max(0.0), (r.1 + d).min(1.0));
            let prev = 0.5 * (r.0 + r.1);
            let so = self.standoff(c, i);
            match best_subinterval(&self.iv[c][i][..n], win, prev, so, &mut self.bins) {
                Some((lo, hi, cnt, sub)) => {
                    self.sub[c][i] = sub;
                    r = (lo, hi);
                    score += cnt;
                }
                None => return (i, score),
            }
        }
        (self.h, score)
    }

    /// Targets at step `i` of slot `c` whose interval contains `x`.
    fn count_at(&self, c: usize, i: usize, x: f32) -> u32 {
        self.iv[c][i][..self.n]
            .iter()
            .filter(|iv| iv.0 <= x && x <= iv.1)
            .count() as u32
    }

    fn follow(&mut self, mtr: u32, x0: f32, status: &mut Status) -> u32 {
        self.refresh_neighbours(mtr);
        self.choose_slots(mtr);
        self.lookup_intervals();
        let d = self.reach(mtr);
        // Stay plan (slot 0).
        let (k0, score0) = self.greedy(0, 0, (x0, x0), d);
        // Switch plans.
        let mut best_switch: Option<(usize, u32, Neighbour)> = None;
        for c in 1..self.n_slots {
            let Some(nb) = self.neigh[..self.n_neigh]
                .iter()
                .copied()
                .find(|nb| nb.mtr == self.slot_mtr[c])
            else {
                continue;
            };
            let travel = (nb.a - x0).abs();
            let steps_f = if self.cfg.unlimited_speed {
                0.0
            } else {
                travel / d.max(1e-9) + nb.gap / (self.cfg.camera_speed * self.cfg.dt)
            };
            let arrive = if steps_f.is_finite() {
                libm::ceilf(steps_f).min(self.h as f32) as usize
            } else {
                self.h
            };
            // Bound: a switch plan sees at most every target with an
            // interval, per step; skip it when that cannot beat staying.
            let ub: u32 = self.cnt[0][..arrive]
                .iter()
                .chain(&self.cnt[c][arrive..self.h])
                .map(|&v| u32::from(v))
                .sum();
            if ub <= score0 + 1 {
                continue;
            }
            let mut score = 0;
            let dir = if nb.a >= x0 { 1.0 } else { -1.0 };
            for i in 0..arrive.min(self.h) {
                let xi = x0 + dir * (d * (i + 1) as f32).min(travel);
                // Weighted like the greedy's counts (regression: unweighted
                // travel counts made every switch beat a stand-off stay plan,
                // and the camera shuttled between two meeting points).
                let w = self.standoff(0, i).weight(xi);
                score += libm::roundf(self.count_at(0, i, xi) as f32 * w) as u32;
            }
            if arrive < self.h {
                let (_, s) = self.greedy(c, arrive, (nb.b, nb.b), self.reach(nb.mtr));
                score += s;
            }
            if score > score0 + 1 && best_switch.is_none_or(|b| score > b.1) {
                best_switch = Some((c, score, nb));
            }
        }
        if let Some((_, score, nb)) = best_switch {
            self.plan_len = 0;
            let travel = (nb.a - x0).abs();
            if travel <= d {
                let step = self.cfg.camera_speed * self.cfg.dt - travel * self.map.path_length(mtr);
                if self.cfg.unlimited_speed || nb.gap <= step {
                    self.mode = Mode::OnPath {
                        mtr: nb.mtr,
                        x: nb.b,
                    };
                    self.pose.pos = self.map.path_point(nb.mtr, nb.b);
                } else {
                    // Cross the gap off path.
                    self.pose.pos = self.map.path_point(mtr, nb.a);
                    self.mode = Mode::Approach(Some((nb.mtr, nb.b)));
                }
                status.insert(Status::SWITCHED_MTR);
            } else {
                let x = x0 + if nb.a >= x0 { d } else { -d };
                self.mode = Mode::OnPath { mtr, x };
                self.pose.pos = self.map.path_point(mtr, x);
            }
            self.plan_pts[0] = self.pose.pos;
            self.plan_len = 1;
            return score;
        }
        if k0 == 0 {
            // Nothing reachable can be seen next step.
            self.plan_len = 0;
            if self.n > 0 && score0 == 0 {
                if let Some((g, s)) = self.best_mtr_for_targets() {
                    let known = (0..self.n_slots).any(|c| self.slot_mtr[c] == g);
                    if !known {
                        // Lost: the group is seen from an MTR we are not near.
                        self.mode = Mode::Approach(Some((g, s)));
                        self.approach(Some((g, s)), status);
                        return 0;
                    }
                }
                // Move toward the best sub-interval of step 1 anywhere on the path.
                if let Some((lo, hi, _, _)) = best_subinterval(
                    &self.iv[0][0][..self.n],
                    (0.0, 1.0),
                    x0,
                    self.standoff(0, 0),
                    &mut self.bins,
                ) {
                    let goal = 0.5 * (lo + hi);
                    let x = x0 + (goal - x0).clamp(-d, d);
                    self.mode = Mode::OnPath { mtr, x };
                    self.pose.pos = self.map.path_point(mtr, x);
                }
            }
            status.insert(Status::HORIZON_REDUCED);
            return 0;
        }
        if k0 < self.h {
            status.insert(Status::HORIZON_REDUCED);
        }
        // Direction: the group's mean velocity along the path's tangent at
        // its foot; when that is small (standing group), toward the last
        // chosen sub-interval; a flip needs a clear signal (hysteresis).
        let mut gv = [0.0f32; 2];
        for k in 0..self.n {
            gv[0] += self.vel[k][0] / self.n as f32;
            gv[1] += self.vel[k][1] / self.n as f32;
        }
        let along = gv[0] * self.group_tau[0] + gv[1] * self.group_tau[1];
        let last = self.sub[0][k0 - 1];
        let toward = 0.5 * (last.0 + last.1) - x0;
        let thresh = 0.1 * self.cfg.target_speed;
        let dir = if along > thresh {
            Direction::Forward
        } else if along < -thresh {
            Direction::Backward
        } else if self.plan_mtr == mtr && toward.abs() < 2.0 * d {
            self.plan_dir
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
        let x1 = self.plan_x[0];
        self.mode = Mode::OnPath { mtr, x: x1 };
        self.pose.pos = self.plan_pts[0];
        score0
    }

    /// Margin: the objective pushes the camera to the leading end of each
    /// sub-interval, right where visibility ends; a target that deviates a
    /// little from its prediction is then lost. So each sub-interval's
    /// leading quarter is cut off (Forward: `[s, s + 0.75(t − s)]`), when the
    /// chain stays feasible with the cut (checked exactly by the O(h) pass);
    /// otherwise the full sub-intervals are kept.
    fn keep_margin(&mut self, x0: f32, k: usize, d: f32, dir: Direction) {
        for i in 0..k {
            let (s, t) = self.sub[0][i];
            let cut = 0.25 * (t - s);
            let (a, b) = if dir == Direction::Forward {
                (s, t - cut)
            } else {
                (s + cut, t)
            };
            self.chain_iv[i] = (a as f64, b as f64);
        }
        let ok = solve_chain(
            x0 as f64,
            &self.chain_iv[..k],
            d as f64,
            dir,
            &mut self.chain_out[..k],
        ) == k;
        if ok {
            for i in 0..k {
                let (a, b) = self.chain_iv[i];
                self.sub[0][i] = (a as f32, b as f32);
            }
        }
    }

    /// Keep the previous plan if, shifted by one step and extended by one,
    /// it satisfies every constraint of the new problem. On success the
    /// shifted plan is in place.
    fn lazy_ok(&mut self, mtr: u32, x0: f32, k: usize, d: f32, dir: Direction) -> bool {
        if self.plan_mtr != mtr || self.plan_dir != dir || self.plan_len < 2 || self.plan_len < k {
            return false;
        }
        let old = self.plan_len - 1; // steps left after shifting
        let tol = 1e-6;
        let mut prev = x0;
        for i in 0..k {
            let x = if i < old {
                self.plan_x[i + 1]
            } else {
                let (s, t) = self.sub[0][i];
                let lo = s.max(prev - d);
                let hi = t.min(prev + d);
                if lo > hi + tol {
                    return false;
                }
                if dir == Direction::Forward { hi } else { lo }
            };
            let (s, t) = self.sub[0][i];
            if x < s - tol || x > t + tol || (x - prev).abs() > d + tol {
                return false;
            }
            prev = x;
        }
        // Commit the shift.
        let mut prev = x0;
        for i in 0..k {
            let x = if i < old {
                self.plan_x[i + 1]
            } else {
                let (s, t) = self.sub[0][i];
                if dir == Direction::Forward {
                    t.min(prev + d)
                } else {
                    s.max(prev - d)
                }
            };
            self.plan_x[i] = x;
            prev = x;
        }
        self.plan_len = k;
        for i in 0..k {
            self.plan_pts[i] = self.map.path_point(mtr, self.plan_x[i]);
        }
        true
    }

    fn solve(&mut self, mtr: u32, x0: f32, k: usize, d: f32, dir: Direction, status: &mut Status) {
        let (x0, d) = (x0 as f64, d as f64);
        let sign = if dir == Direction::Forward { -1.0 } else { 1.0 };
        let mut kk = k;
        let mut solved = false;
        while kk > 0 {
            self.lp.reset(kk - 1, kk);
            for i in 0..kk {
                let (s, t) = self.sub[0][i];
                let (mut lo, mut hi) = (s as f64, t as f64);
                if i == 0 {
                    lo = lo.max(x0 - d);
                    hi = hi.min(x0 + d);
                }
                self.lp.set_var(i, sign, lo, hi.max(lo));
            }
            for r in 0..kk - 1 {
                self.lp.set_row(r, -d, d);
                self.lp.set_coef(r, r, -1.0);
                self.lp.set_coef(r, r + 1, 1.0);
            }
            if self.lp.solve() == LpStatus::Optimal {
                solved = true;
                break;
            }
            kk -= 1;
        }
        if solved {
            for i in 0..kk {
                self.plan_x[i] = self.lp.x()[i] as f32;
            }
        } else {
            status.insert(Status::LP_FALLBACK);
            for i in 0..k {
                let (s, t) = self.sub[0][i];
                self.chain_iv[i] = (s as f64, t as f64);
            }
            kk = solve_chain(x0, &self.chain_iv[..k], d, dir, &mut self.chain_out[..k]).max(1);
            for i in 0..kk {
                self.plan_x[i] = if i < k {
                    self.chain_out[i] as f32
                } else {
                    x0 as f32
                };
            }
            if k == 0 {
                self.plan_x[0] = x0 as f32;
            }
        }
        if kk < k {
            status.insert(Status::HORIZON_REDUCED);
        }
        self.plan_len = kk;
        self.plan_mtr = mtr;
        self.plan_dir = dir;
        for i in 0..kk {
            self.plan_pts[i] = self.map.path_point(mtr, self.plan_x[i]);
        }
    }

    // ------------------------------------------------------------ heading

    #[deny(clippy::indexing_slicing)]
    fn choose_heading(&mut self) -> f32 {
        let prev = self.pose.heading;
        let view = self.cfg.view;
        let p = self.pose.pos;
        let mut m = 0;
        let (mut sx, mut sy) = (0.0f32, 0.0f32);
        for q in self.next_pos.iter().take(self.n) {
            let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
            sx += dx;
            sy += dy;
            let r2 = dx * dx + dy * dy;
            if r2 >= view.r_near * view.r_near
                && r2 <= view.r_far * view.r_far
                && r2 > 0.0
                && let Some(slot) = self.angles.get_mut(m)
            {
                *slot = libm::atan2f(dy, dx);
                m += 1;
            }
        }
        if m == 0 {
            if self.n > 0 && (sx != 0.0 || sy != 0.0) {
                return libm::atan2f(sy, sx);
            }
            return prev;
        }
        if view.angle >= TAU {
            return libm::atan2f(sy, sx);
        }
        let a = self.angles.get_mut(..m).unwrap_or(&mut []);
        a.sort_unstable_by(f32::total_cmp);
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

/// The best sub-interval inside window `win` at one step: the bin centre
/// with the highest weighted count — targets whose interval holds it, times
/// the stand-off weight `so` there (ties: nearest `prev`) — and the exact
/// intersection of the intervals containing it, cut where the stand-off
/// weight falls below 0.9× the chosen centre's (so the LP, which pushes
/// the camera to one end, does not push it into the group). Returns the
/// part inside the window `(lo, hi)`, the weighted count (rounded) and the
/// whole sub-interval. When no bin centre is covered (intervals narrower
/// than a bin), the first interval meeting the window counts once.
fn best_subinterval(
    iv: &[(f32, f32)],
    win: (f32, f32),
    prev: f32,
    so: Standoff,
    bins: &mut [i32; BINS + 1],
) -> Option<(f32, f32, u32, (f32, f32))> {
    let (wlo, whi) = win;
    if !(wlo <= whi) {
        return None;
    }
    let b = BINS as f32;
    // Only the bins whose centres lie in the window can be chosen: clear
    // and scan just those (the window is a few cells wide at camera speed).
    let jlo = libm::floorf(wlo * b - 0.5).clamp(0.0, b - 1.0) as usize;
    let jhi = libm::ceilf(whi * b - 0.5).clamp(0.0, b - 1.0) as usize;
    bins[jlo..=jhi + 1].fill(0);
    let mut any = false;
    for &(s, t) in iv {
        let lo = s.max(wlo);
        let hi = t.min(whi);
        if !(lo <= hi) {
            continue;
        }
        any = true;
        let blo = libm::ceilf(lo * b - 0.5).max(0.0);
        let bhi = libm::floorf(hi * b - 0.5).min(b - 1.0);
        if blo <= bhi {
            bins[blo as usize] += 1;
            bins[bhi as usize + 1] -= 1;
        }
    }
    if !any {
        return None;
    }
    let mut run = 0;
    let mut best: Option<(usize, f32, f32, f32)> = None;
    for j in jlo..=jhi {
        run += bins[j];
        if run <= 0 {
            continue;
        }
        let c = (j as f32 + 0.5) / b;
        let w = so.weight(c);
        let score = run as f32 * w;
        let off = (c - prev).abs();
        if best.is_none_or(|bb| score > bb.1 || (score == bb.1 && off < bb.2)) {
            best = Some((j, score, off, w));
        }
    }
    let Some((j, score, _, w)) = best else {
        let &(s, t) = iv.iter().find(|(s, t)| s.max(wlo) <= t.min(whi))?;
        return Some((s.max(wlo), t.min(whi), 1, (s, t)));
    };
    let c = (j as f32 + 0.5) / b;
    let (mut s, mut t) = (0.0f32, 1.0f32);
    for &(a, z) in iv {
        if a <= c && c <= z {
            s = s.max(a);
            t = t.min(z);
        }
    }
    if w < 1.0 || so.weight(s) < 0.9 * w || so.weight(t) < 0.9 * w {
        // Walk out from the chosen centre, one bin at a time, while the
        // weight stays within 0.9 of it (≤ BINS evaluations per side).
        let floor = 0.9 * w;
        let mut lo = c;
        while lo - 1.0 / b >= s && so.weight(lo - 1.0 / b) >= floor {
            lo -= 1.0 / b;
        }
        let mut hi = c;
        while hi + 1.0 / b <= t && so.weight(hi + 1.0 / b) >= floor {
            hi += 1.0 / b;
        }
        s = if lo - 1.0 / b < s { s } else { lo };
        t = if hi + 1.0 / b > t { t } else { hi };
    }
    let cnt = libm::roundf(score).max(1.0) as u32;
    Some((s.max(wlo), t.min(whi), cnt, (s, t)))
}

fn move_toward(p: [f32; 2], q: [f32; 2], step: f32) -> [f32; 2] {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let d = libm::sqrtf(dx * dx + dy * dy);
    if !(d > step) {
        return q;
    }
    let k = step / d;
    [p[0] + dx * k, p[1] + dy * k]
}

fn sq(v: f32) -> f32 {
    v * v
}
