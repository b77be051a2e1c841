//! The cameras, all behind one trait, all told only what they see.
//!
//! In: each step an [`Observation`] — the camera's current pose, the
//! positions and velocities of the targets it sees now (judged by
//! [`Env::sees`]) and the group size. Out: the next pose. Invariant (kept by
//! [`move_toward`] for the baselines, checked by the simulator for every
//! camera): the camera moves at most `speed` per step (unless it is the
//! unlimited-speed upper bound) and stays in free space. A camera that sees
//! no target and has nothing else to go on stays where it is.
pub mod io;
pub mod oracle;
pub mod reactive;
pub mod var;

use crate::env::{Env, Pose, View};
use crate::geom::{self, V2};

/// What a camera is told about one visible target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seen {
    /// Position. [Unit: world units]
    pub pos: V2,
    /// Velocity. [Unit: world units / step]
    pub vel: V2,
}

/// Everything a camera learns in one step.
#[derive(Clone, Copy, Debug)]
pub struct Observation<'a> {
    /// The camera's current pose.
    pub pose: Pose,
    /// The targets visible from `pose` now.
    pub seen: &'a [Seen],
    /// Total number of targets (known to every camera, as in the paper).
    pub group_size: u32,
    /// Every target's true position, seen or not. Only the oracle camera
    /// ([`oracle`]) reads it; every other camera plans from `seen` alone.
    pub truth: &'a [V2],
}

/// Parameters every camera shares.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraParams {
    /// The view cone.
    pub view: View,
    /// Camera maximum speed. [Unit: world units / step]
    pub speed: f32,
    /// Target maximum speed (known to the cameras). [Unit: world units / step]
    pub target_speed: f32,
    /// MTR cameras only: keep a stand-off from the group
    /// (`mtr_runtime::PlannerConfig::standoff`).
    pub mtr_standoff: bool,
}

impl CameraParams {
    /// Preferred camera–target distance for the baselines: the middle of the view range.
    pub fn preferred_distance(&self) -> f32 {
        0.5 * (self.view.r_near + self.view.r_far)
    }
}

/// A camera strategy.
pub trait Camera: Send {
    /// Short name, as in the tables (`reactive`, `io-25`, `var`, `mtr`, ...).
    fn name(&self) -> String;
    /// One planning step: from what is seen now to the next pose.
    fn step(&mut self, obs: &Observation<'_>) -> Pose;
    /// Ghost targets the camera currently assumes (for replays).
    fn ghosts(&self) -> Vec<V2> {
        Vec::new()
    }
    /// The path the camera is following (a supporting path, a roadmap path; for replays).
    fn support_path(&self) -> Vec<V2> {
        Vec::new()
    }
    /// Does this camera ignore the speed limit (the upper bound)?
    fn unlimited(&self) -> bool {
        false
    }
}

/// The heading from `pos` that puts the most `points` inside the view cone
/// (range and angle only): a sweep over the sorted bearings. With no point
/// in range, the heading toward the points' centroid; with no point at all,
/// `fallback`.
pub fn best_heading(pos: V2, view: &View, points: &[V2], fallback: f32) -> f32 {
    let mut angs: Vec<f32> = points
        .iter()
        .filter(|p| {
            let d = geom::dist(**p, pos);
            d >= view.r_near && d <= view.r_far && d > 0.0
        })
        .map(|p| geom::heading_to(pos, *p))
        .collect();
    if angs.is_empty() {
        return match geom::centroid(points.iter().copied()) {
            Some(c) if geom::dist(c, pos) > 1e-6 => geom::heading_to(pos, c),
            _ => fallback,
        };
    }
    // Equal keys are equal bits under `total_cmp`, so an unstable sort gives
    // the same slice as a stable one, faster.
    angs.sort_unstable_by(f32::total_cmp);
    let n = angs.len();
    let tau = core::f32::consts::TAU;
    let width = view.angle.min(tau);
    let (mut best, mut best_i, mut best_j) = (0usize, 0usize, 0usize);
    let mut j = 0usize;
    for i in 0..n {
        if j < i {
            j = i;
        }
        while j + 1 < i + n && {
            let a = angs[(j + 1) % n] + if j + 1 >= n { tau } else { 0.0 };
            a - angs[i] <= width
        } {
            j += 1;
        }
        if j + 1 - i > best {
            best = j + 1 - i;
            best_i = i;
            best_j = j;
        }
    }
    let a0 = angs[best_i];
    let a1 = angs[best_j % n] + if best_j >= n { tau } else { 0.0 };
    geom::wrap_angle(0.5 * (a0 + a1))
}

/// Moves from `from` toward `to` by at most `max_step`, staying in free
/// space: the straight move if its end is free and in line of sight,
/// otherwise the longest free fraction of it (halving), otherwise a slide
/// along one axis, otherwise no move.
pub fn move_toward(env: &dyn Env, from: V2, to: V2, max_step: f32) -> V2 {
    let step = geom::clamp_len(geom::sub(to, from), max_step);
    let ok = |q: V2| env.free_at(q) && env.line_of_sight(from, q);
    let mut s = step;
    for _ in 0..6 {
        let q = geom::add(from, s);
        if ok(q) {
            return q;
        }
        s = geom::scale(s, 0.5);
    }
    for q in [[from[0] + step[0], from[1]], [from[0], from[1] + step[1]]] {
        if ok(q) {
            return q;
        }
    }
    from
}

/// How many of `points` a camera at `pose` sees.
pub fn count_seen(env: &dyn Env, pose: &Pose, view: &View, points: &[V2]) -> u32 {
    points.iter().filter(|p| env.sees(pose, view, **p)).count() as u32
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::in_cone;

    #[test]
    fn best_heading_maximises_cone_count_brute_force() {
        let view = View {
            angle: 1.2,
            r_near: 0.0,
            r_far: 100.0,
        };
        let mut rng = crate::rng::Rng::new(5);
        for _ in 0..200 {
            let pts: Vec<V2> = (0..15).map(|_| rng.in_disc([0.0, 0.0], 10.0)).collect();
            let pos = [rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)];
            let h = best_heading(pos, &view, &pts, 0.0);
            let count = |h: f32| {
                pts.iter()
                    .filter(|p| in_cone(&Pose { pos, heading: h }, &view, **p))
                    .count()
            };
            let brute = (0..3600)
                .map(|i| count(i as f32 * core::f32::consts::TAU / 3600.0))
                .max()
                .unwrap();
            assert!(count(h) >= brute, "{} vs {}", count(h), brute);
        }
    }

    #[test]
    fn move_toward_respects_walls_and_speed() {
        let env = crate::env::GridEnv::from_ascii(&["#####", "#.#.#", "#.#.#", "#####"]);
        let p = move_toward(&env, [1.5, 1.5], [3.5, 1.5], 5.0);
        assert!(env.free_at(p) && env.line_of_sight([1.5, 1.5], p));
        assert!(p[0] < 2.0);
        let p = move_toward(&env, [1.5, 1.2], [1.5, 2.8], 0.5);
        assert!((geom::dist(p, [1.5, 1.2]) - 0.5).abs() < 1e-5);
    }
}

/// A camera that never moves (stands in where a requested camera is missing).
#[derive(Debug, Clone, Copy)]
pub struct Still;

impl Camera for Still {
    fn name(&self) -> String {
        "still".into()
    }
    fn step(&mut self, obs: &Observation<'_>) -> Pose {
        obs.pose
    }
}
