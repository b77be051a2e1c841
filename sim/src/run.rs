//! One simulation run: a flock, a camera, `steps` steps, and its metrics.
//!
//! In: an [`Env`], a [`RunConfig`] and a camera factory (given the start
//! pose). Out: a [`RunResult`]. Order within a step: (1) the targets move;
//! (2) the camera is told what it sees from its current pose; (3) it plans
//! and moves (planning time measured around this call only); (4) the
//! simulator checks the move (at most `speed`, unless the camera is the
//! unlimited upper bound, and into free space — a violating move is counted
//! and replaced by the nearest legal one); (5) visibility is counted from the
//! new pose. Invariants: the flock does not depend on the camera, so every
//! camera with the same seed faces exactly the same targets; everything but
//! the timing numbers is a function of the seed.
use crate::camera::{Camera, CameraParams, Observation, Seen, best_heading, move_toward};
use crate::env::{Env, Pose};
use crate::flock::{Flock, FlockError, FlockParams};
use crate::geom::{self, V2};
use crate::loss::RunLoss;
use crate::rng::Rng;
use std::time::Instant;

/// What one run simulates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunConfig {
    /// Targets.
    pub flock: FlockParams,
    /// Camera view and speeds.
    pub camera: CameraParams,
    /// Steps to simulate.
    pub steps: u32,
    /// The run's seed (flock, start pose, camera randomness).
    pub seed: u64,
}

/// The metrics of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult {
    /// Visible target-steps / (targets · steps), in `[0, 1]`.
    pub visibility: f64,
    /// Camera distance travelled per step. [Unit: world units / step]
    pub distance_per_step: f64,
    /// Planning time per step. [Unit: ns] [Size: steps]
    pub plan_ns: Vec<u32>,
    /// Targets the camera was told it sees, per step. [Size: steps]
    pub seen_counts: Vec<u32>,
    /// Camera moves the simulator had to correct (too fast or into an obstacle).
    pub violations: u32,
    /// Goals the flock reached.
    pub goals_reached: u32,
    /// Loss and smoothness figures (`crate::loss`).
    pub loss: RunLoss,
}

/// One frame, for replays.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Step number (1-based).
    pub step: u32,
    /// Target positions. [Unit: world units]
    pub targets: Vec<V2>,
    /// Which targets the camera sees after its move.
    pub visible: Vec<bool>,
    /// Camera pose after its move.
    pub pose: Pose,
    /// The camera's ghost targets.
    pub ghosts: Vec<V2>,
    /// The path the camera follows.
    pub path: Vec<V2>,
    /// The flock's goal (unknown to the camera).
    pub goal: V2,
}

/// Errors a run can meet.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Flock(#[from] FlockError),
}

/// A start pose that sees as many targets as a few dozen samples allow
/// (the paper assumes at least one target is visible at the start).
pub fn start_pose(env: &dyn Env, cam: &CameraParams, targets: &[V2], seed: u64) -> Pose {
    let mut rng = Rng::derive(seed, 0x57A7);
    let c = geom::centroid(targets.iter().copied()).unwrap_or([0.0, 0.0]);
    let d = cam.preferred_distance();
    let mut best: Option<(u32, Pose)> = None;
    for i in 0..256 {
        let th = rng.range(0.0, core::f32::consts::TAU);
        let r = if i < 128 {
            rng.range(0.5 * d, d)
        } else {
            rng.range(cam.view.r_near, d)
        };
        let p = [c[0] + r * th.cos(), c[1] + r * th.sin()];
        if !env.free_at(p) {
            continue;
        }
        let pose = Pose {
            pos: p,
            heading: best_heading(p, &cam.view, targets, th + core::f32::consts::PI),
        };
        let n = crate::camera::count_seen(env, &pose, &cam.view, targets);
        if best.as_ref().is_none_or(|b| n > b.0) {
            best = Some((n, pose));
        }
    }
    if let Some((_, pose)) = best {
        return pose;
    }
    // Fall back to standing on a target (free by the flock's invariant).
    Pose {
        pos: targets.first().copied().unwrap_or(c),
        heading: 0.0,
    }
}

/// Runs one simulation. `frame` is called after every step when given.
pub fn run<'e, F>(
    env: &'e dyn Env,
    cfg: &RunConfig,
    make_camera: F,
    mut frame: Option<&mut dyn FnMut(&Frame)>,
) -> Result<RunResult, RunError>
where
    F: FnOnce(Pose) -> Box<dyn Camera + 'e>,
{
    let mut flock = Flock::new(env, cfg.flock, cfg.seed)?;
    let positions: Vec<V2> = flock.targets.iter().map(|t| t.pos).collect();
    let mut pose = start_pose(env, &cfg.camera, &positions, cfg.seed);
    let mut cam = make_camera(pose);
    let n = flock.targets.len() as u32;
    let mut visible_total = 0u64;
    let mut distance = 0f64;
    // Room for the run's per-step records up front, as far as that is
    // modest; a longer run grows them as it goes (a huge `steps` must not
    // ask for gigabytes before the first step).
    let room = cfg.steps.min(1 << 16) as usize;
    let mut plan_ns = Vec::with_capacity(room);
    let mut seen_counts = Vec::with_capacity(room);
    let mut violations = 0u32;
    let mut seen: Vec<Seen> = Vec::with_capacity(n as usize);
    let mut truth: Vec<V2> = Vec::with_capacity(n as usize);
    // Targets in view after each step's move, and the camera's positions
    // (the start, then one per step), for the loss metrics.
    let mut in_view = Vec::with_capacity(room);
    let mut positions = Vec::with_capacity(room + 1);
    positions.push(pose.pos);
    let view = cfg.camera.view;
    for step in 1..=cfg.steps {
        flock.step(env);
        seen.clear();
        seen.extend(
            flock
                .targets
                .iter()
                .filter(|t| env.sees(&pose, &view, t.pos))
                .map(|t| Seen {
                    pos: t.pos,
                    vel: t.vel,
                }),
        );
        truth.clear();
        truth.extend(flock.targets.iter().map(|t| t.pos));
        let obs = Observation {
            pose,
            seen: &seen,
            group_size: n,
            truth: &truth,
        };
        let t0 = Instant::now();
        let mut next = cam.step(&obs);
        plan_ns.push(t0.elapsed().as_nanos().min(u32::MAX as u128) as u32);
        seen_counts.push(seen.len() as u32);
        let moved = geom::dist(next.pos, pose.pos);
        let too_fast = !cam.unlimited() && moved > cfg.camera.speed * 1.001 + 1e-4;
        let finite = next.pos[0].is_finite() && next.pos[1].is_finite() && next.heading.is_finite();
        if !finite || too_fast || !env.free_at(next.pos) {
            violations += 1;
            let to = if finite { next.pos } else { pose.pos };
            let lim = if cam.unlimited() {
                f32::INFINITY
            } else {
                cfg.camera.speed
            };
            let pos = if env.free_at(to) && cam.unlimited() {
                to
            } else {
                move_toward(env, pose.pos, to, lim)
            };
            next = Pose {
                pos,
                heading: if next.heading.is_finite() {
                    next.heading
                } else {
                    pose.heading
                },
            };
        }
        distance += geom::dist(next.pos, pose.pos) as f64;
        pose = next;
        let vis: Vec<bool> = flock
            .targets
            .iter()
            .map(|t| env.sees(&pose, &view, t.pos))
            .collect();
        let k = vis.iter().filter(|v| **v).count();
        visible_total += k as u64;
        in_view.push(k as u32);
        positions.push(pose.pos);
        if let Some(f) = frame.as_deref_mut() {
            f(&Frame {
                step,
                targets: flock.targets.iter().map(|t| t.pos).collect(),
                visible: vis,
                pose,
                ghosts: cam.ghosts(),
                path: cam.support_path(),
                goal: flock.goal,
            });
        }
    }
    let denom = (n as u64 * cfg.steps as u64).max(1) as f64;
    Ok(RunResult {
        visibility: visible_total as f64 / denom,
        distance_per_step: distance / cfg.steps.max(1) as f64,
        plan_ns,
        seen_counts,
        violations,
        goals_reached: flock.goals_reached,
        loss: RunLoss::of(&in_view, &positions),
    })
}
