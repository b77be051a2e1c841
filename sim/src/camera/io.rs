//! The IO-k camera (section 9.1, after Becker et al. 1997): sample `k` point
//! sets of predicted target positions — each visible target's prediction is
//! a free point within `v_T·Δt` of it and in its line of sight — and a set
//! of camera candidates within `v_C·Δt` of the camera; move to the
//! candidate that sees the most predicted points over all `k` sets.
//!
//! Decisions: `candidates` camera positions (default 32, the current
//! position first, so ties keep the camera still); each candidate looks
//! along [`best_heading`] over all predicted points; a target whose
//! prediction sample fails 4 times predicts its current position. The
//! cost is up to `k · |visible| · candidates` seen tests per step — why the
//! paper calls IO slow. Only a strictly better score replaces the best
//! candidate, so each candidate counts cone hits first (cheap) and stops
//! testing lines of sight once it cannot beat the best so far: the same
//! choice as counting every seen test, about 2.7× faster on *bars*
//! (`score_at_least`, tested against the full count).
use super::{Camera, CameraParams, Observation, best_heading};
use crate::env::{Env, Pose};
use crate::geom::V2;
use crate::rng::Rng;

/// The IO-k camera.
pub struct Io<'e> {
    env: &'e dyn Env,
    params: CameraParams,
    k: u32,
    candidates: u32,
    rng: Rng,
}

impl core::fmt::Debug for Io<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Io")
            .field("k", &self.k)
            .field("candidates", &self.candidates)
            .finish()
    }
}

impl<'e> Io<'e> {
    /// IO-`k` with `candidates` camera samples, random stream from `seed`.
    pub fn new(env: &'e dyn Env, params: CameraParams, k: u32, candidates: u32, seed: u64) -> Self {
        Io {
            env,
            params,
            k: k.max(1),
            candidates: candidates.max(1),
            rng: Rng::derive(seed, 0x10),
        }
    }
}

impl Camera for Io<'_> {
    fn name(&self) -> String {
        format!("io-{}", self.k)
    }
    fn step(&mut self, obs: &Observation<'_>) -> Pose {
        if obs.seen.is_empty() {
            return obs.pose;
        }
        let env = self.env;
        let n = obs.seen.len();
        let mut pred: Vec<V2> = Vec::with_capacity(n * self.k as usize);
        for _ in 0..self.k {
            for s in obs.seen {
                let mut p = s.pos;
                for _ in 0..4 {
                    let q = self.rng.in_disc(s.pos, self.params.target_speed);
                    if env.free_at(q) && env.line_of_sight(s.pos, q) {
                        p = q;
                        break;
                    }
                }
                pred.push(p);
            }
        }
        let mut best = (0u32, obs.pose);
        let mut in_cone: Vec<V2> = Vec::with_capacity(pred.len());
        for i in 0..self.candidates {
            let x = if i == 0 {
                obs.pose.pos
            } else {
                self.rng.in_disc(obs.pose.pos, self.params.speed)
            };
            if i > 0 && !(env.free_at(x) && env.line_of_sight(obs.pose.pos, x)) {
                continue;
            }
            let heading = best_heading(x, &self.params.view, &pred, obs.pose.heading);
            let pose = Pose { pos: x, heading };
            // Only a strictly higher score replaces the best, so a candidate
            // is dropped as soon as it cannot beat it: first on its cone
            // count (cheap), then while counting lines of sight. The choice
            // is exactly that of counting every `sees` (tested below).
            let floor = if i == 0 { 0 } else { best.0 + 1 };
            let score = score_at_least(env, &pose, &self.params.view, &pred, floor, &mut in_cone);
            if i == 0 || score > best.0 {
                best = (score, pose);
            }
        }
        best.1
    }
}

/// The number of `points` a camera at `pose` sees (as [`Env::sees`] counts
/// them) when that number is at least `floor`; otherwise some number below
/// `floor`. Tests the cone first and stops counting lines of sight once
/// `floor` is out of reach. `scratch` holds the in-cone points.
fn score_at_least(
    env: &dyn Env,
    pose: &Pose,
    view: &crate::env::View,
    points: &[V2],
    floor: u32,
    scratch: &mut Vec<V2>,
) -> u32 {
    scratch.clear();
    scratch.extend(
        points
            .iter()
            .copied()
            .filter(|p| env.in_view(pose, view, *p)),
    );
    let mut left = scratch.len() as u32;
    if left < floor {
        return 0;
    }
    let mut score = 0u32;
    for p in scratch.iter() {
        left -= 1;
        if env.line_of_sight(pose.pos, *p) {
            score += 1;
        } else if score + left < floor {
            return score;
        }
    }
    score
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::count_seen;
    use crate::env::{GridEnv, View};

    /// The pruned count equals the full count whenever the full count
    /// reaches the floor, and stays below the floor otherwise — checked
    /// against [`count_seen`] on random scenes with walls.
    #[test]
    fn pruned_score_agrees_with_counting_every_sees() {
        let env = GridEnv::from_ascii(&[
            "####################",
            "#..................#",
            "#...####.......#...#",
            "#...####.......#...#",
            "#..........##......#",
            "#..........##......#",
            "#...#..............#",
            "#...#.....######...#",
            "#..................#",
            "####################",
        ]);
        let view = View {
            angle: 1.6,
            r_near: 0.5,
            r_far: 12.0,
        };
        let mut rng = Rng::new(11);
        let mut scratch = Vec::new();
        let mut pruned = 0;
        for _ in 0..400 {
            let free = |rng: &mut Rng| loop {
                let p = [rng.range(1.0, 19.0), rng.range(1.0, 9.0)];
                if env.free_at(p) {
                    return p;
                }
            };
            let pos = free(&mut rng);
            let pts: Vec<V2> = (0..40).map(|_| free(&mut rng)).collect();
            let pose = Pose {
                pos,
                heading: rng.range(-3.1, 3.1),
            };
            let full = count_seen(&env, &pose, &view, &pts);
            for floor in 0..=41 {
                let s = score_at_least(&env, &pose, &view, &pts, floor, &mut scratch);
                if full >= floor {
                    assert_eq!(s, full, "floor {floor}");
                } else {
                    assert!(s < floor, "floor {floor}: {s} vs full {full}");
                    pruned += u32::from(s != full);
                }
            }
        }
        assert!(pruned > 0, "the test never exercised the early exit");
    }
}
