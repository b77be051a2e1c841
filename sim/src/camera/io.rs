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
//! cost is `k · |visible| · candidates` seen tests per step — why the paper
//! calls IO slow.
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
            let score = pred
                .iter()
                .filter(|p| env.sees(&pose, &self.params.view, **p))
                .count() as u32;
            if i == 0 || score > best.0 {
                best = (score, pose);
            }
        }
        best.1
    }
}
