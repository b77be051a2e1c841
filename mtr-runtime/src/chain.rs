//! The exact O(h) solution of the canonical following problem in chain form.
//!
//! **In:** the camera's current path parameter `x0`, per-step intervals
//! `[s_i, t_i]` (i = 1..h, as fractions of |π|), the per-step reach `d ≥ 0`
//! (= v_C·Δt/|π|) and a direction.
//! **Out:** the longest feasible prefix `k ≤ h` and, for it, the optimal
//! `x_1..x_k` of the *sound* Eq. 4:
//!
//! ```text
//! Forward:  max Σ_i x_i     s.t. s_i ≤ x_i ≤ t_i, |x_1 − x0| ≤ d, |x_{i+1} − x_i| ≤ d
//! Backward: min Σ_i x_i     (same constraints)
//! ```
//!
//! Why this is exact: the constraints are all of the form `x_a − x_b ≤ c` or
//! bounds, so the feasible set is closed under componentwise max and min (a
//! lattice). Its greatest element maximises every positive-weight sum, the
//! paper's `min t_h − x_h` included (that one only has more optima). The
//! forward pass propagates the reachable intervals
//! `R_i = [s_i, t_i] ∩ [lo_{i−1} − d, hi_{i−1} + d]`, `R_0 = {x0}`; the first
//! empty `R_i` ends the feasible prefix (the paper's horizon reduction, done
//! exactly in one pass). The backward pass `u_k = hi_k`,
//! `u_i = min(hi_i, u_{i+1} + d)` is that greatest element (and the mirror
//! image for Backward). Never panics; NaN input gives `k = 0`.
// `!(a <= b)` is deliberate: it also rejects NaN. Index loops walk
// parallel fixed arrays.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]
#![deny(clippy::indexing_slicing)]

/// Gap below which two touching intervals count as meeting (round-off).
pub const EPS: f64 = 1e-9;

/// Which end of the path the camera should lean toward over the horizon.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// Toward growing path parameter (maximise Σ x_i).
    Forward,
    /// Toward shrinking path parameter (minimise Σ x_i).
    Backward,
}

/// Solve the chain form. `iv[i] = (s_{i+1}, t_{i+1})`; writes `out[..k]` and
/// returns `k`, the longest feasible prefix (0 if even step 1 is unreachable
/// or the input is not finite). Uses `min(iv.len(), out.len())` steps.
pub fn solve_chain(x0: f64, iv: &[(f64, f64)], d: f64, dir: Direction, out: &mut [f64]) -> usize {
    if !x0.is_finite() || !d.is_finite() || d < 0.0 {
        return 0;
    }
    // Forward pass: store the leading bound of each R_i.
    let (mut lo, mut hi) = (x0, x0);
    let mut k = 0;
    for (i, (&(s, t), o)) in iv.iter().zip(out.iter_mut()).enumerate() {
        if !s.is_finite() || !t.is_finite() {
            break;
        }
        let mut nlo = if s > lo - d { s } else { lo - d };
        let nhi = if t < hi + d { t } else { hi + d };
        if nlo > nhi {
            // Round-off in `lo − d` against an exactly touching interval.
            if nlo - nhi <= EPS {
                nlo = nhi;
            } else {
                break;
            }
        }
        lo = nlo;
        hi = nhi;
        *o = match dir {
            Direction::Forward => hi,
            Direction::Backward => lo,
        };
        k = i + 1;
    }
    // Backward pass.
    if let Some(done) = out.get_mut(..k) {
        let mut next: Option<f64> = None;
        for x in done.iter_mut().rev() {
            if let Some(n) = next {
                *x = match dir {
                    Direction::Forward => x.min(n + d),
                    Direction::Backward => x.max(n - d),
                };
            }
            next = Some(*x);
        }
    }
    k
}
