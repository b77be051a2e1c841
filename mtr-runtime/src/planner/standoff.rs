//! The stand-off weight (DESIGN.md #12) and the path linearisation it and
//! the range clipping share.
//!
//! **In:** the path linearised at the group's foot point ([`Lin`]) and the
//! predicted group's centroid and covariance at one step ([`Group`]).
//! **Out:** per path parameter, the share (0..1] of the group's width the
//! view cone holds from there ([`Standoff::weight`]), and per target the
//! MTR interval clipped to the view range ([`Lin::clip`]).
// `!(a <= b)` is deliberate: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

/// A path linearised at one parameter: `point(u) ≈ p + (u − f)·len·tau`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lin {
    /// Parameter of the linearisation point. [Unit: fraction of the path]
    pub(crate) f: f32,
    /// The point. [Unit: world units]
    pub(crate) p: [f32; 2],
    /// Unit tangent there.
    pub(crate) tau: [f32; 2],
    /// Path length (1 for an empty path). [Unit: world units]
    pub(crate) len: f32,
}

pub(crate) const LIN0: Lin = Lin {
    f: 0.0,
    p: [0.0; 2],
    tau: [1.0, 0.0],
    len: 1.0,
};

impl Lin {
    /// The MTR interval `[s, t]` of a target at `q`, clipped to the path
    /// parameters within `r_far` of it (see `Core::lookup_intervals`): with
    /// foot `f + (q − p)·τ / len` and perpendicular distance `e`, the clip
    /// is `foot ± 0.9·√(r_far² − e²) / len`; an interval the clip would
    /// empty is kept whole.
    pub(crate) fn clip(&self, q: [f32; 2], s: f32, t: f32, r_far: f32) -> [f32; 2] {
        let Lin { f, p, tau, len } = *self;
        let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
        let foot = f + (dx * tau[0] + dy * tau[1]) / len;
        let perp = dx * tau[1] - dy * tau[0];
        let r2 = r_far * r_far - perp * perp;
        let rho = if r2 > 0.0 {
            0.9 * libm::sqrtf(r2) / len
        } else {
            0.0
        };
        let (a, b) = (s.max(foot - rho), t.min(foot + rho));
        if a <= b { [a, b] } else { [s, t] }
    }
}

/// The predicted group at one step, for the stand-off weight.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Group {
    /// Centroid. [Unit: world units]
    pub(crate) c: [f32; 2],
    /// Covariance (xx, xy, yy). [Unit: world units²]
    pub(crate) cov: [f32; 3],
    /// Members counted (0: no stand-off at this step).
    pub(crate) n: u32,
}

pub(crate) const GROUP0: Group = Group {
    c: [0.0; 2],
    cov: [0.0; 3],
    n: 0,
};

/// The stand-off weight of the path points at one step (a `Copy` value
/// so the bin scan can use it while the planner's bins are borrowed).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Standoff {
    pub(crate) lin: Lin,
    pub(crate) grp: Group,
    /// `tan(α/2)`, or 0 when the cone is wide enough for any group (α ≥ π).
    pub(crate) tan_half: f32,
    /// The division-free tests may decide (see [`Standoff::new`]).
    fast: bool,
}

/// The stand-off weight's terms at one path point `x`, with `g = c − x`
/// the offset to the group's centroid.
#[derive(Clone, Copy, Debug)]
struct Terms {
    /// `|g|²`. [Unit: world units²]
    d2: f32,
    /// `|g|²·σ⊥²`, the group's variance across the line of sight times
    /// `|g|²`. [Unit: world units⁴]
    q_perp: f32,
    /// `|g|²·σ∥²`, along the line of sight. [Unit: world units⁴]
    q_along: f32,
}

impl Standoff {
    /// The weight for the path linearised as `lin`, the group `grp` and
    /// `tan(α/2)` (0: no stand-off).
    pub(crate) fn new(lin: Lin, grp: Group, tan_half: f32) -> Standoff {
        let [sxx, sxy, syy] = grp.cov;
        let t2 = tan_half * tan_half;
        let fast = (1e-30..=1e30).contains(&t2)
            && (0.0..=1e14).contains(&sxx)
            && (0.0..=1e14).contains(&syy)
            && sxy.abs() <= 1e14;
        Standoff {
            lin,
            grp,
            tan_half,
            fast,
        }
    }

    /// The weight's terms at path parameter `u` (see [`Terms`]), one
    /// expression for every test of the weight so they all round alike.
    fn terms(&self, u: f32) -> Terms {
        let l = self.lin;
        let x = [
            l.p[0] + (u - l.f) * l.len * l.tau[0],
            l.p[1] + (u - l.f) * l.len * l.tau[1],
        ];
        let (gx, gy) = (self.grp.c[0] - x[0], self.grp.c[1] - x[1]);
        let [sxx, sxy, syy] = self.grp.cov;
        // σ⊥² = n⊥ᵀ Σ n⊥ with n⊥ = (−gy, gx)/|g|; σ∥² with (gx, gy)/|g|:
        // these are the numerators, |g|²·σ².
        Terms {
            d2: gx * gx + gy * gy,
            q_perp: sxx * gy * gy - 2.0 * sxy * gx * gy + syy * gx * gx,
            q_along: sxx * gx * gx + 2.0 * sxy * gx * gy + syy * gy * gy,
        }
    }

    /// The terms at `u` where the division-free tests may decide with them,
    /// `None` elsewhere: `|g|²` in 10⁻¹⁵..10¹⁵ and `Q⊥` at least 10⁻³⁰, for
    /// a group whose variances are at most 10¹⁴ and a cone with
    /// `tan²(α/2)` in 10⁻³⁰..10³⁰ (checked once, by [`Standoff::new`]).
    /// Then both `Q` are at most 4·10²⁹, no product in the tests
    /// overflows, none that decides loses its precision to underflow, and
    /// the margins cover the rounding. Elsewhere (a map drawn at 10⁻¹⁰ or
    /// 10⁹ world units per cell, a point at the centroid) the weight is
    /// computed.
    #[inline]
    fn safe_terms(&self, u: f32) -> Option<Terms> {
        let t = self.terms(u);
        (self.fast && (1e-15..=1e15).contains(&t.d2) && t.q_perp >= 1e-30).then_some(t)
    }

    /// `true` only if `run · weight(u)`, as [`Self::weight`] computes it,
    /// is below `best` for sure: a bin the scan can skip without computing
    /// its weight (`false` means "compute it").
    ///
    /// From the same terms as the weight, without its divisions and square
    /// roots. With `Q⊥ = σ⊥²·|g|²` and `Q∥ = σ∥²·|g|²` (the numerators
    /// `weight` divides by `|g|²`): the cone term is
    /// `w² = (|g|⁴ − 4Q∥)·tan²(α/2) / (5.76·Q⊥)` (0 where `|g|⁴ ≤ 4Q∥`,
    /// inside the group), and the floor is `0.02 + 0.03·min(1, out)` with
    /// `out² = |g|⁴ / (4Q∥)`; the weight is at most the larger. The
    /// subtraction `|g|⁴ − 4Q∥` is given a slack of 10⁻⁵·|g|⁴, above what
    /// rounding can make of it in either computation, and both comparisons
    /// a 10⁻³ margin: the skipped bins are exactly those whose computed
    /// score would also lose.
    #[inline]
    pub(crate) fn below(&self, u: f32, run: f32, best: f32) -> bool {
        const MARGIN: f32 = 1.0 + 1e-3;
        if self.tan_half <= 0.0 || self.grp.n < 2 || !(run > 0.0 && best > 0.0) {
            return false;
        }
        let Some(t) = self.safe_terms(u) else {
            return false;
        };
        let (d2, q_perp, q_along) = (t.d2, t.q_perp, t.q_along);
        let d4 = d2 * d2;
        let r = run * MARGIN;
        // The floor: below `best / run` when capped at 0.05 or, uncapped,
        // when `0.03·out < best/run − 0.02`.
        let rest = best - 0.02 * r;
        let floor_below = 0.05 * r < best
            || (rest > 0.0
                && q_along > 0.0
                && d4 * (0.03 * r) * (0.03 * r) < 4.0 * q_along * rest * rest);
        if !floor_below {
            return false;
        }
        let depth = d4 - 4.0 * q_along + 1e-5 * d4;
        if !(depth > 0.0) {
            return true;
        }
        let t2 = self.tan_half * self.tan_half;
        r * r * depth * t2 < best * best * 5.76 * q_perp
    }

    /// `true` only if [`Self::weight`]`(u) ≥ level` for sure (`level` ≤
    /// 0.9): the other side of [`Self::below`], from the same terms with
    /// the slack and margin turned the other way, so the sub-interval's
    /// cut walk only computes the weights near where it stops.
    #[inline]
    pub(crate) fn at_least(&self, u: f32, level: f32) -> bool {
        const MARGIN: f32 = 1.0 + 1e-3;
        if self.tan_half <= 0.0 || self.grp.n < 2 {
            return level <= 1.0;
        }
        if !(level <= 0.9) {
            return false;
        }
        let Some(t) = self.safe_terms(u) else {
            return false;
        };
        let (d2, q_perp, q_along) = (t.d2, t.q_perp, t.q_along);
        let d4 = d2 * d2;
        let v = level * MARGIN;
        // The floor alone: at least 0.02, and 0.02 + 0.03·min(1, out).
        let rest = v - 0.02;
        if rest <= 0.0
            || (q_along > 0.0 && rest <= 0.03 && d4 * 0.03 * 0.03 >= 4.0 * q_along * rest * rest)
        {
            return true;
        }
        let depth = d4 - 4.0 * q_along - 1e-5 * d4;
        let t2 = self.tan_half * self.tan_half;
        depth > 0.0 && depth * t2 >= v * v * 5.76 * q_perp
    }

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
    pub(crate) fn weight(&self, u: f32) -> f32 {
        if self.tan_half <= 0.0 || self.grp.n < 2 {
            return 1.0;
        }
        let Terms {
            d2,
            q_perp,
            q_along,
        } = self.terms(u);
        let [sxx, _, syy] = self.grp.cov;
        let (var_perp, var_along) = if d2 > 0.0 {
            (q_perp / d2, q_along / d2)
        } else {
            (0.5 * (sxx + syy), 0.5 * (sxx + syy))
        };
        let r_perp2 = 4.0 * var_perp.max(0.0);
        if !(r_perp2 > 0.0) {
            return 1.0;
        }
        let r_along2 = 4.0 * var_along.max(0.0);
        let depth2 = d2 - r_along2;
        // Saturated far from the group (most path points): w ≥ 1 for sure
        // when depth²·tan² ≥ 1.44·R⊥² by a margin far above rounding, so the
        // square roots below are skipped (same result: the exact w would be
        // ≥ 1 too).
        let t2 = self.tan_half * self.tan_half;
        if depth2 * t2 > 1.44 * r_perp2 * 1.001 {
            return 1.0;
        }
        let w = if depth2 > 0.0 {
            // 1.2: a margin for the ellipse model (2σ does not hold every
            // member) and for the camera's lag.
            libm::sqrtf(depth2 / r_perp2) * self.tan_half / 1.2
        } else {
            0.0
        };
        if w >= 1.0 {
            return 1.0;
        }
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
        w.max(floor)
    }
}

#[cfg(test)]
mod tests {
    //! `Standoff::below` and `Standoff::at_least` against the weight itself:
    //! whenever `below` says a bin may be skipped, `run · weight` as the scan
    //! computes it is below the best score, and whenever `at_least` says the
    //! weight reaches a level, it does — on random paths and groups from
    //! round to needle-thin (where the weight's subtraction cancels) and
    //! onto a line, at the scale of a map in cells and at scales from
    //! 10⁻¹⁴ to 10¹⁴ (where the terms overflow or underflow; regression: the
    //! tests once skipped bins there that would have won), with the best
    //! score placed within a percent of the bin's own score to press on the
    //! margin.
    use super::super::test_rng::Rng;
    use super::*;

    #[test]
    fn below_and_at_least_agree_with_the_weight() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        let (mut skipped, mut near, mut inside, mut sure) = (0u32, 0u32, 0u32, 0u32);
        for case in 0..400_000 {
            // Half the cases at the scale of a map in cells, half at any
            // scale from 10⁻¹⁴ to 10¹⁴ world units per cell (where the
            // terms overflow or underflow and the weight must be computed).
            let k = if case % 2 == 0 {
                1.0
            } else {
                10f32.powf(28.0 * rng.f() - 14.0)
            };
            let a = core::f32::consts::TAU * rng.f();
            let lin = Lin {
                f: rng.f(),
                p: [100.0 * k * rng.f(), 100.0 * k * rng.f()],
                tau: [libm::cosf(a), libm::sinf(a)],
                len: k * (10.0 + 300.0 * rng.f()),
            };
            // Variances along two axes, from equal to 10⁻⁴ apart (and,
            // now and then, a group on a line).
            let thin = if case % 97 == 0 {
                0.0
            } else {
                10f32.powf(-4.0 * rng.f())
            };
            let (big, thin) = (k * k * (0.5 + 40.0 * rng.f()), thin);
            let b = core::f32::consts::TAU * rng.f();
            let (c, s) = (libm::cosf(b), libm::sinf(b));
            let (l1, l2) = (big, big * thin);
            let cov = [
                l1 * c * c + l2 * s * s,
                (l1 - l2) * c * s,
                l1 * s * s + l2 * c * c,
            ];
            let so = Standoff::new(
                lin,
                Group {
                    c: [
                        lin.p[0] + 30.0 * k * (rng.f() - 0.5),
                        lin.p[1] + 30.0 * k * (rng.f() - 0.5),
                    ],
                    cov,
                    n: 2 + (rng.next() % 50) as u32,
                },
                if case % 2 == 0 {
                    0.1 + 2.0 * rng.f()
                } else {
                    10f32.powf(8.0 * rng.f() - 4.0)
                },
            );
            let u = rng.f();
            let run = (1 + rng.next() % 100) as f32;
            let w = so.weight(u);
            let score = run * w;
            // Mostly just around the bin's own score, sometimes anywhere.
            let best = if case % 4 == 0 {
                run * rng.f()
            } else {
                score * (1.0 + 0.02 * (rng.f() - 0.5))
            };
            let level = if case % 3 == 0 {
                0.9 * w
            } else {
                w * (1.0 + 0.02 * (rng.f() - 0.5))
            }
            .min(0.9);
            if so.at_least(u, level) {
                assert!(
                    w >= level,
                    "case {case}: weight {w} below {level} ({so:?}, u {u})"
                );
                sure += u32::from(k == 1.0);
            }
            if so.below(u, run, best) {
                assert!(
                    score < best,
                    "case {case}: skipped a bin scoring {score} against {best} ({so:?}, u {u}, run {run})"
                );
                skipped += u32::from(k == 1.0);
                near += u32::from(k == 1.0 && best < score * 1.01);
                inside += u32::from(k == 1.0 && score < 0.05 * run);
            }
        }
        assert!(sure > 50_000, "{sure}");
        // The test must have skipped, close to the margin, and where the
        // weight is its floor (in or next to the group).
        assert!(
            skipped > 10_000 && near > 5_000 && inside > 1_000,
            "{skipped} {near} {inside}"
        );
    }
}
