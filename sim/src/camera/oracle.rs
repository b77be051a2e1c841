//! The oracle camera: a ceiling for every camera, not a planner.
//!
//! It is told every target's true position (`Observation::truth`, which no
//! other camera reads), ignores the speed limit, and each step takes the
//! pose that maximises the targets actually seen under [`Env::sees`] — the
//! rule every camera is judged by — among its candidates:
//!
//! * **positions**: the centres of the free cells on a lattice of
//!   [`ORACLE_STRIDE_CELLS`] cells (columns and rows that are multiples of
//!   it) over the square of half-side `r_far`
//!   round the targets' centroid (a camera farther than `r_far` from the
//!   centroid sees at most the targets on its near side, and the lattice
//!   square holds every point within `r_far` of it), plus the current
//!   position; then every free cell within `stride − 1` cells of the best
//!   lattice point (a dense refinement), so the chosen cell is a local
//!   optimum at one-cell resolution;
//! * **heading**: for a position, the targets in range and in line of sight
//!   are found first; then the angular sweep of `best_heading` (exact for a
//!   point set: the heading whose cone holds the most of them) picks the
//!   heading, and the score is how many of them that cone holds.
//!
//! Candidates are visited in decreasing order of their range count (targets
//! between `r_near` and `r_far`, an upper bound of the score), and the
//! search stops once that bound cannot beat the best score: the same choice
//! as scoring every candidate, at a fraction of the line-of-sight tests.
//! Ties keep the earlier candidate (the current position comes first), so
//! the oracle does not jump between equally good cells. Cost per step: at
//! most `(2·r_far/stride + 1)² + (2·stride − 1)²` candidates × the targets'
//! line-of-sight tests; measured in `docs/design/sim.md`.
use super::{Camera, CameraParams, Observation, best_heading};
use crate::env::{Env, Pose};
use crate::geom::{self, V2};

/// Spacing of the candidate lattice. [Unit: cells]
pub const ORACLE_STRIDE_CELLS: u32 = 2;

/// The oracle camera.
pub struct Oracle<'e> {
    env: &'e dyn Env,
    params: CameraParams,
}

impl core::fmt::Debug for Oracle<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Oracle")
            .field("params", &self.params)
            .finish()
    }
}

impl<'e> Oracle<'e> {
    pub fn new(env: &'e dyn Env, params: CameraParams) -> Self {
        Oracle { env, params }
    }

    /// The best pose at `pos` for `targets`, `(score, heading)`, where the
    /// score is exactly the number of `targets` a camera there sees; `None`
    /// when the range count cannot beat `beat`.
    fn score(&self, pos: V2, targets: &[V2], beat: u32, fallback: f32) -> Option<(u32, f32)> {
        let v = &self.params.view;
        let in_range: Vec<V2> = targets
            .iter()
            .copied()
            .filter(|p| {
                let d = geom::dist(*p, pos);
                d >= v.r_near && d <= v.r_far
            })
            .collect();
        let mut left = in_range.len() as u32;
        if left <= beat {
            return None;
        }
        let mut seen: Vec<V2> = Vec::with_capacity(in_range.len());
        for p in in_range {
            left -= 1;
            if self.env.line_of_sight(pos, p) {
                seen.push(p);
            }
            if seen.len() as u32 + left <= beat {
                return None;
            }
        }
        let heading = best_heading(pos, v, &seen, fallback);
        let pose = Pose { pos, heading };
        let n = seen
            .iter()
            .filter(|p| self.env.in_view(&pose, v, **p))
            .count() as u32;
        Some((n, heading))
    }

    /// Free cell centres at `stride` over the square of half-side `half`
    /// round `c`. [Unit: world units]
    fn lattice(&self, c: V2, half: f32, stride: u32) -> Vec<V2> {
        let e = self.env;
        let cs = e.cell_size();
        let o = e.origin();
        let cell = |x: f32, o: f32| ((x - o) / cs).floor() as i64;
        let (c0, c1) = (cell(c[0] - half, o[0]), cell(c[0] + half, o[0]));
        let (r0, r1) = (cell(c[1] - half, o[1]), cell(c[1] + half, o[1]));
        let clamp = |v: i64, n: u32| v.clamp(0, i64::from(n) - 1);
        let (c0, c1) = (clamp(c0, e.width()), clamp(c1, e.width()));
        let (r0, r1) = (clamp(r0, e.height()), clamp(r1, e.height()));
        // Anchored at multiples of the stride (the same lattice whatever the
        // centroid), so neighbouring steps compare the same cells.
        let st = i64::from(stride);
        let up = |v: i64| (v + st - 1).div_euclid(st) * st;
        let mut out = Vec::new();
        let mut r = up(r0);
        while r <= r1 {
            let mut col = up(c0);
            while col <= c1 {
                let idx = r as u32 * e.width() + col as u32;
                if e.is_free(idx) {
                    out.push(e.cell_center(idx));
                }
                col += i64::from(stride);
            }
            r += i64::from(stride);
        }
        out
    }

    /// The best of `cands` (ties: the earlier), pruned by range counts.
    fn best_of(&self, cands: &[V2], targets: &[V2], fallback: f32) -> Option<(u32, Pose)> {
        let v = &self.params.view;
        let mut order: Vec<(u32, usize)> = cands
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let n = targets
                    .iter()
                    .filter(|t| {
                        let d = geom::dist(**t, *p);
                        d >= v.r_near && d <= v.r_far
                    })
                    .count() as u32;
                (n, i)
            })
            .collect();
        // Decreasing bound, then candidate order (stable and deterministic).
        order.sort_unstable_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
        let mut best: Option<(u32, Pose)> = None;
        for (bound, i) in order {
            let beat = best.map_or(0, |b| b.0);
            if best.is_some() && bound <= beat {
                break;
            }
            // The first candidate is scored even when it sees nothing.
            let floor = if best.is_some() { beat } else { 0 };
            let r = if best.is_none() {
                self.score(cands[i], targets, 0, fallback)
                    .or(Some((0, fallback)))
            } else {
                self.score(cands[i], targets, floor, fallback)
            };
            if let Some((n, heading)) = r
                && (best.is_none() || n > beat)
            {
                best = Some((
                    n,
                    Pose {
                        pos: cands[i],
                        heading,
                    },
                ));
            }
        }
        best
    }
}

impl Camera for Oracle<'_> {
    fn name(&self) -> String {
        "oracle".into()
    }
    fn step(&mut self, obs: &Observation<'_>) -> Pose {
        let targets = obs.truth;
        let Some(c) = geom::centroid(targets.iter().copied()) else {
            return obs.pose;
        };
        let cs = self.env.cell_size();
        let stride = ORACLE_STRIDE_CELLS.max(1);
        let mut cands = Vec::new();
        if self.env.free_at(obs.pose.pos) {
            cands.push(obs.pose.pos);
        }
        cands.extend(self.lattice(c, self.params.view.r_far, stride));
        let Some((_, coarse)) = self.best_of(&cands, targets, obs.pose.heading) else {
            return obs.pose;
        };
        // Dense refinement round the best lattice point.
        let mut near = vec![coarse.pos];
        near.extend(
            self.lattice(coarse.pos, (stride - 1) as f32 * cs, 1)
                .into_iter()
                .filter(|p| *p != coarse.pos),
        );
        match self.best_of(&near, targets, coarse.heading) {
            Some((_, fine)) => fine,
            None => coarse,
        }
    }
    fn unlimited(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::{Seen, count_seen};
    use crate::env::{GridEnv, View};

    fn params(r_far: f32) -> CameraParams {
        CameraParams {
            view: View {
                angle: core::f32::consts::FRAC_PI_2,
                r_near: 1.0,
                r_far,
            },
            speed: 0.5,
            target_speed: 0.25,
            mtr_standoff: true,
        }
    }

    /// On a room smaller than the view range the lattice square covers
    /// the whole map, so the oracle must do at least as well as a brute
    /// force over every lattice cell and 720 headings, and its pose sees
    /// exactly what it is scored by.
    #[test]
    fn oracle_beats_a_brute_force_over_its_lattice() {
        let env = GridEnv::from_ascii(&[
            "##################",
            "#........#.......#",
            "#........#.......#",
            "#...##...#...##..#",
            "#...##...........#",
            "#................#",
            "#.......####.....#",
            "#................#",
            "##################",
        ]);
        let mut rng = crate::rng::Rng::new(3);
        let p = params(30.0);
        let mut strictly_better = 0;
        for _ in 0..40 {
            let targets: Vec<V2> = (0..12)
                .map(|_| {
                    loop {
                        let q = [rng.range(1.0, 17.0), rng.range(1.0, 8.0)];
                        if env.free_at(q) {
                            break q;
                        }
                    }
                })
                .collect();
            let mut o = Oracle::new(&env, p);
            let start = Pose {
                pos: [1.5, 1.5],
                heading: 0.0,
            };
            let seen: Vec<Seen> = Vec::new();
            let pose = o.step(&Observation {
                pose: start,
                seen: &seen,
                group_size: 12,
                truth: &targets,
            });
            assert!(env.free_at(pose.pos));
            let got = count_seen(&env, &pose, &p.view, &targets);
            let (n, _) = o.score(pose.pos, &targets, 0, pose.heading).unwrap();
            assert_eq!(got, n, "the oracle sees what it scored");
            let mut brute = 0;
            for cell in 0..env.len() {
                let (cx, cy) = (cell % env.width, cell / env.width);
                let st = ORACLE_STRIDE_CELLS;
                if !env.is_free(cell) || cx % st != 0 || cy % st != 0 {
                    continue;
                }
                let c = env.cell_center(cell);
                for k in 0..720 {
                    let pose = Pose {
                        pos: c,
                        heading: k as f32 * core::f32::consts::TAU / 720.0,
                    };
                    brute = brute.max(count_seen(&env, &pose, &p.view, &targets));
                }
            }
            assert!(got >= brute, "oracle {got} < lattice brute force {brute}");
            strictly_better += usize::from(got > brute);
        }
        // The refinement matters somewhere.
        assert!(strictly_better > 0);
    }
}
