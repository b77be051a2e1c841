//! A hand-written bounded-variable primal simplex for small dense linear
//! programmes, with no heap and no panics.
//!
//! **In:** a problem `min cᵀx` subject to row ranges `r_lo ≤ a_r·x ≤ r_hi`
//! (a row with `r_lo == r_hi` is an equality; either side may be infinite) and
//! variable bounds `lo_j ≤ x_j ≤ hi_j` (either side may be infinite).
//! **Out:** [`LpStatus`] `Optimal` with the solution and objective, or
//! `Infeasible`, `Unbounded`, `IterationLimit`, `InvalidInput`, `TooLarge`.
//!
//! Method (the textbook bounded-variable simplex, e.g. Chvátal ch. 8):
//! * Every row gets a *logical* variable `w_r = a_r·x` whose bounds are the
//!   row's range, so all constraints become equalities `a_r·x − w_r = 0` and
//!   every bound — of a structural or of a logical variable — is handled in the
//!   ratio test, never as an extra row. A nonbasic variable sits at one of its
//!   bounds (a free one at any value, initially 0); moving it may stop at its
//!   own opposite bound (a *bound flip*, no pivot) or where a basic variable
//!   hits one of its bounds.
//! * Phase 1 adds one implicit artificial per row (`+σ_r·art_r`, `σ_r = ±1`
//!   chosen so the start is `art ≥ 0`) and minimises `Σ art`. Artificials are
//!   never stored as columns: the start basis is the artificials, and once an
//!   artificial leaves it never re-enters (standard and sound: a feasible
//!   point with all artificials at 0 satisfies every restriction). A Phase-1
//!   optimum above tolerance means `Infeasible`. Phase 2 keeps artificials
//!   still basic as fixed `[0, 0]` variables (they leave on the first
//!   degenerate pivot in their row).
//! * Pricing: Dantzig (largest |reduced cost|), switching for the rest of the
//!   solve to **Bland's rule** (smallest eligible index enters, ties in the
//!   ratio test go to the smallest index) after a run of degenerate pivots, so
//!   degenerate problems cannot cycle. An iteration cap bounds the work anyway.
//!
//! Arithmetic is `f64`: the problems are tiny (the canonical following problem
//! has `h ≤ H` variables and `h − 1` rows), and f64 keeps the tolerances
//! simple; on a Cortex-M4F (single-precision FPU) f64 is done in software,
//! which costs time, not correctness. Tolerances are absolute and suit data of
//! magnitude ~1e-3..1e3 (the planner's data are path fractions in 0..=1).
//!
//! Memory: `Lp<M, N>` holds `M·(N + M)` f64 for the tableau plus `O(N + M)`
//! bookkeeping, all inline; `M` is the most rows, `N` the most structural
//! variables. Same input → same bits out (no randomness, fixed loop order).
// `!(a <= b)` is deliberate: it also rejects NaN. Index loops walk
// parallel fixed arrays.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]
// No indexing: every read and write goes through `get` (see the variable
// helpers), so no input reaches a panic.
#![deny(clippy::indexing_slicing)]

/// Outcome of [`Lp::solve`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LpStatus {
    /// An optimal solution was found; read it with [`Lp::x`] and [`Lp::objective`].
    Optimal,
    /// No point satisfies all rows and bounds.
    Infeasible,
    /// The objective decreases without bound over the feasible set.
    Unbounded,
    /// The iteration cap was hit (should not happen; reported, never looped).
    IterationLimit,
    /// A NaN anywhere, an infinite objective coefficient or matrix entry, or
    /// a lower bound of `+∞` / upper bound of `−∞`.
    InvalidInput,
    /// More rows or variables than the capacity `M`, `N`.
    TooLarge,
}

const PIVOT_TOL: f64 = 1e-9;
const OPT_TOL: f64 = 1e-9;
const FEAS_TOL: f64 = 1e-7;
const DEGENERATE_SWITCH: u32 = 8;

/// A bounded-variable LP of at most `M` rows and `N` structural variables.
///
/// Fill it with [`Lp::reset`], [`Lp::set_var`], [`Lp::set_row`] /
/// [`Lp::set_coef`], then [`Lp::solve`]. Reusable: `reset` clears it.
/// `solve` works on the matrix in place, so a second `solve` needs the
/// problem filled again.
#[derive(Clone, Debug)]
pub struct Lp<const M: usize, const N: usize> {
    m: usize,
    n: usize,
    /// Objective coefficients of the structural variables. [Size: N]
    c: [f64; N],
    /// Structural bounds. [Size: N]
    lo: [f64; N],
    hi: [f64; N],
    /// Row ranges = bounds of the logical variables. [Size: M]
    rlo: [f64; M],
    rhi: [f64; M],
    /// Tableau `B⁻¹·[A | −I]`, structural part; before `solve` the
    /// constraint matrix `A` as given (entered straight into the tableau,
    /// so `solve` consumes it: fill the problem again to solve again).
    /// [Size: M×N]
    ts: [[f64; N]; M],
    /// Tableau, logical part. [Size: M×M]
    tl: [[f64; M]; M],
    /// Reduced costs of structural / logical columns.
    ds: [f64; N],
    dl: [f64; M],
    /// Current values of structural / logical variables (basic or not).
    xs: [f64; N],
    xl: [f64; M],
    /// Value of the artificial basic in row r (only meaningful while it is basic).
    art: [f64; M],
    /// Basic variable of each row: `Var` index (`< n` structural, `< n+m`
    /// logical) or `usize::MAX` for the row's artificial.
    basis: [usize; M],
    /// Row of each basic structural / logical variable, `usize::MAX` if nonbasic.
    pos_s: [usize; N],
    pos_l: [usize; M],
    status: LpStatus,
    iterations: u32,
    objective: f64,
}

impl<const M: usize, const N: usize> Default for Lp<M, N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const M: usize, const N: usize> Lp<M, N> {
    /// An LP whose every byte is zero, for a place that is reused: the
    /// planner switches its scratch memory between the LP and the route
    /// search by assigning a constant, and an all-zero constant compiles to
    /// a `memset` (no copy of kilobytes from flash). Only for filling with
    /// [`Lp::reset`] before use: it reads as solved with no variables.
    pub(crate) const fn zeroed() -> Self {
        Lp {
            m: 0,
            n: 0,
            c: [0.0; N],
            lo: [0.0; N],
            hi: [0.0; N],
            rlo: [0.0; M],
            rhi: [0.0; M],
            ts: [[0.0; N]; M],
            tl: [[0.0; M]; M],
            ds: [0.0; N],
            dl: [0.0; M],
            xs: [0.0; N],
            xl: [0.0; M],
            art: [0.0; M],
            basis: [0; M],
            pos_s: [0; N],
            pos_l: [0; M],
            status: LpStatus::Optimal,
            iterations: 0,
            objective: 0.0,
        }
    }

    /// An empty problem (0 rows, 0 variables).
    pub const fn new() -> Self {
        let mut lp = Self::zeroed();
        lp.pos_s = [usize::MAX; N];
        lp.pos_l = [usize::MAX; M];
        lp.status = LpStatus::InvalidInput;
        lp
    }

    /// Start a new problem with `rows` rows and `vars` structural variables,
    /// all coefficients 0, variables in `[0, +∞)`, rows `= 0`. Sizes above the
    /// capacity are remembered and make `solve` return [`LpStatus::TooLarge`].
    pub fn reset(&mut self, rows: usize, vars: usize) {
        self.m = rows;
        self.n = vars;
        let (rm, vn) = (rows.min(M), vars.min(N));
        for v in self.c.iter_mut().take(vn) {
            *v = 0.0;
        }
        for v in self.lo.iter_mut().take(vn) {
            *v = 0.0;
        }
        for v in self.hi.iter_mut().take(vn) {
            *v = f64::INFINITY;
        }
        for v in self.rlo.iter_mut().take(rm) {
            *v = 0.0;
        }
        for v in self.rhi.iter_mut().take(rm) {
            *v = 0.0;
        }
        for row in self.ts.iter_mut().take(rm) {
            for v in row.iter_mut().take(vn) {
                *v = 0.0;
            }
        }
        self.status = LpStatus::InvalidInput;
        self.iterations = 0;
        self.objective = 0.0;
    }

    /// Objective coefficient and bounds of variable `j` (ignored if out of range).
    pub fn set_var(&mut self, j: usize, cost: f64, lo: f64, hi: f64) {
        if j < self.n.min(N) {
            wr(&mut self.c, j, cost);
            wr(&mut self.lo, j, lo);
            wr(&mut self.hi, j, hi);
        }
    }

    /// Range `lo ≤ a_r·x ≤ hi` of row `r` (ignored if out of range).
    pub fn set_row(&mut self, r: usize, lo: f64, hi: f64) {
        if r < self.m.min(M) {
            wr(&mut self.rlo, r, lo);
            wr(&mut self.rhi, r, hi);
        }
    }

    /// Matrix entry `a[r][j]` (ignored if out of range).
    pub fn set_coef(&mut self, r: usize, j: usize, v: f64) {
        if r < self.m.min(M) && j < self.n.min(N) {
            wr2(&mut self.ts, r, j, v);
        }
    }

    /// Status of the last solve.
    pub fn status(&self) -> LpStatus {
        self.status
    }

    /// Simplex iterations (pivots and bound flips) of the last solve.
    pub fn iterations(&self) -> u32 {
        self.iterations
    }

    /// Objective value `cᵀx` of the last optimal solve.
    pub fn objective(&self) -> f64 {
        self.objective
    }

    /// The solution of the last optimal solve (length = number of variables).
    pub fn x(&self) -> &[f64] {
        self.xs.get(..self.n.min(N)).unwrap_or(&[])
    }

    /// Rows and structural variables, within the capacity (`solve` refuses
    /// a problem above it before anything reads these).
    fn dims(&self) -> (usize, usize) {
        (self.m.min(M), self.n.min(N))
    }

    fn check_input(&self) -> Result<(), LpStatus> {
        if self.m > M || self.n > N {
            return Err(LpStatus::TooLarge);
        }
        let (m, n) = self.dims();
        let bad_bounds = |lo: f64, hi: f64| {
            lo.is_nan() || hi.is_nan() || lo == f64::INFINITY || hi == f64::NEG_INFINITY
        };
        for j in 0..n {
            if !rd(&self.c, j).is_finite() || bad_bounds(rd(&self.lo, j), rd(&self.hi, j)) {
                return Err(LpStatus::InvalidInput);
            }
        }
        for r in 0..m {
            if bad_bounds(rd(&self.rlo, r), rd(&self.rhi, r)) {
                return Err(LpStatus::InvalidInput);
            }
            if (0..n).any(|j| !rd2(&self.ts, r, j).is_finite()) {
                return Err(LpStatus::InvalidInput);
            }
        }
        for j in 0..n {
            if rd(&self.lo, j) > rd(&self.hi, j) {
                return Err(LpStatus::Infeasible);
            }
        }
        for r in 0..m {
            if rd(&self.rlo, r) > rd(&self.rhi, r) {
                return Err(LpStatus::Infeasible);
            }
        }
        Ok(())
    }

    /// Solve the problem; the outcome is also kept in [`Lp::status`].
    pub fn solve(&mut self) -> LpStatus {
        self.iterations = 0;
        self.status = match self.check_input() {
            Err(e) => e,
            Ok(()) => self.run(),
        };
        if self.status == LpStatus::Optimal {
            let mut z = 0.0;
            for j in 0..self.dims().1 {
                z += rd(&self.c, j) * rd(&self.xs, j);
            }
            self.objective = z;
        }
        self.status
    }

    // ---- variable helpers: index j < n structural, n <= j < n+m logical ----
    // Every index comes from a loop over the dimensions or from the basis,
    // which holds only such indices; a read past them (none happens) gives
    // a neutral value (0, or `usize::MAX` for a position or a basis entry)
    // and a write is dropped, so no path can panic.

    fn bounds(&self, j: usize) -> (f64, f64) {
        if j < self.n {
            (rd(&self.lo, j), rd(&self.hi, j))
        } else {
            (rd(&self.rlo, j - self.n), rd(&self.rhi, j - self.n))
        }
    }

    fn value(&self, j: usize) -> f64 {
        if j < self.n {
            rd(&self.xs, j)
        } else {
            rd(&self.xl, j - self.n)
        }
    }

    fn value_mut(&mut self, j: usize) -> Option<&mut f64> {
        if j < self.n {
            self.xs.get_mut(j)
        } else {
            self.xl.get_mut(j - self.n)
        }
    }

    fn set_value(&mut self, j: usize, v: f64) {
        if let Some(x) = self.value_mut(j) {
            *x = v;
        }
    }

    fn add_value(&mut self, j: usize, dv: f64) {
        if let Some(x) = self.value_mut(j) {
            *x += dv;
        }
    }

    fn pos(&self, j: usize) -> usize {
        let p = if j < self.n {
            self.pos_s.get(j)
        } else {
            self.pos_l.get(j - self.n)
        };
        p.copied().unwrap_or(usize::MAX)
    }

    fn set_pos(&mut self, j: usize, r: usize) {
        let p = if j < self.n {
            self.pos_s.get_mut(j)
        } else {
            self.pos_l.get_mut(j - self.n)
        };
        if let Some(p) = p {
            *p = r;
        }
    }

    fn col(&self, r: usize, j: usize) -> f64 {
        if j < self.n {
            rd2(&self.ts, r, j)
        } else {
            rd2(&self.tl, r, j - self.n)
        }
    }

    fn red_cost(&self, j: usize) -> f64 {
        if j < self.n {
            rd(&self.ds, j)
        } else {
            rd(&self.dl, j - self.n)
        }
    }

    fn basis_of(&self, r: usize) -> usize {
        self.basis.get(r).copied().unwrap_or(usize::MAX)
    }

    /// Value and bounds of the basic variable of row r.
    fn basic(&self, r: usize, phase1: bool) -> (f64, f64, f64) {
        let b = self.basis_of(r);
        if b == usize::MAX {
            (
                rd(&self.art, r),
                0.0,
                if phase1 { f64::INFINITY } else { 0.0 },
            )
        } else {
            let (lo, hi) = self.bounds(b);
            (self.value(b), lo, hi)
        }
    }

    fn run(&mut self) -> LpStatus {
        let (m, n) = self.dims();
        // Start: structurals nonbasic at a finite bound (or 0 if free).
        for j in 0..n {
            let (lo, hi) = (rd(&self.lo, j), rd(&self.hi, j));
            let x = if lo.is_finite() {
                lo
            } else if hi.is_finite() {
                hi
            } else {
                0.0
            };
            wr(&mut self.xs, j, x);
            if let Some(p) = self.pos_s.get_mut(j) {
                *p = usize::MAX;
            }
        }
        // Logicals nonbasic at the bound nearest a_r·x; artificials basic.
        for r in 0..m {
            let mut ax = 0.0;
            for j in 0..n {
                ax += rd2(&self.ts, r, j) * rd(&self.xs, j);
            }
            let w = ax.max(rd(&self.rlo, r)).min(rd(&self.rhi, r));
            wr(&mut self.xl, r, w);
            if let Some(p) = self.pos_l.get_mut(r) {
                *p = usize::MAX;
            }
            // a·x − w + σ·art = 0  ⇒  art = σ·(w − a·x)
            let resid = w - ax;
            let sigma = if resid < 0.0 { -1.0 } else { 1.0 };
            wr(&mut self.art, r, sigma * resid);
            if let Some(b) = self.basis.get_mut(r) {
                *b = usize::MAX;
            }
            // Tableau row = σ·(a_r, −e_r) (B = diag(σ), B⁻¹ = diag(σ)),
            // scaled in place: `ts` holds `a_r` until here.
            if let Some(row) = self.ts.get_mut(r) {
                for v in row.iter_mut().take(n) {
                    *v *= sigma;
                }
            }
            if let Some(row) = self.tl.get_mut(r) {
                for v in row.iter_mut().take(m) {
                    *v = 0.0;
                }
                wr(row, r, -sigma);
            }
        }
        // Phase 1 reduced costs: d_j = 0 − Σ_r T[r][j] (all basics artificial, cost 1).
        for j in 0..n {
            let mut s = 0.0;
            for r in 0..m {
                s += rd2(&self.ts, r, j);
            }
            wr(&mut self.ds, j, -s);
        }
        for k in 0..m {
            let mut s = 0.0;
            for r in 0..m {
                s += rd2(&self.tl, r, k);
            }
            wr(&mut self.dl, k, -s);
        }
        let cap = 50 * (m + n + 10) as u32;
        match self.iterate(true, cap) {
            LpStatus::Optimal => {}
            LpStatus::Unbounded => return LpStatus::Infeasible, // cannot happen: Σ art ≥ 0
            other => return other,
        }
        let mut infeas = 0.0;
        for r in 0..m {
            if self.basis_of(r) == usize::MAX {
                infeas += rd(&self.art, r);
            }
        }
        if infeas > FEAS_TOL * (1.0 + self.scale()) {
            return LpStatus::Infeasible;
        }
        // Phase 2: remaining artificials fixed at 0; reduced costs for c.
        for r in 0..m {
            if self.basis_of(r) == usize::MAX {
                wr(&mut self.art, r, 0.0);
            }
        }
        for j in 0..n + m {
            let cj = if j < n { rd(&self.c, j) } else { 0.0 };
            let mut s = 0.0;
            for r in 0..m {
                let b = self.basis_of(r);
                if b != usize::MAX && b < n {
                    s += rd(&self.c, b) * self.col(r, j);
                }
            }
            if j < n {
                wr(&mut self.ds, j, cj - s);
            } else {
                wr(&mut self.dl, j - n, cj - s);
            }
        }
        let left = cap.saturating_sub(self.iterations).max(cap / 2);
        let st = self.iterate(false, left);
        if st == LpStatus::Optimal {
            // Clean tiny bound violations from round-off.
            for j in 0..n {
                let v = rd(&self.xs, j).max(rd(&self.lo, j)).min(rd(&self.hi, j));
                wr(&mut self.xs, j, v);
            }
        }
        st
    }

    fn scale(&self) -> f64 {
        let (m, n) = self.dims();
        let mut s: f64 = 0.0;
        let rows = self.rlo.iter().zip(&self.rhi).take(m);
        let vars = self.lo.iter().zip(&self.hi).take(n);
        for (&lo, &hi) in rows.chain(vars) {
            for v in [lo, hi] {
                if v.is_finite() {
                    s = s.max(v.abs());
                }
            }
        }
        s
    }

    /// Simplex iterations until optimal / unbounded / the cap.
    fn iterate(&mut self, phase1: bool, cap: u32) -> LpStatus {
        let (m, n) = self.dims();
        let mut bland = false;
        let mut degenerate_run = 0u32;
        let mut done = 0u32;
        loop {
            if done >= cap {
                return LpStatus::IterationLimit;
            }
            // Pricing: eligible nonbasic j with a direction that improves.
            let mut enter = usize::MAX;
            let mut dir = 0.0;
            let mut best = 0.0;
            for j in 0..n + m {
                if self.pos(j) != usize::MAX {
                    continue;
                }
                let d = self.red_cost(j);
                let (lo, hi) = self.bounds(j);
                let v = self.value(j);
                let (elig, dj) = if d < -OPT_TOL && v < hi {
                    (true, 1.0)
                } else if d > OPT_TOL && v > lo {
                    (true, -1.0)
                } else {
                    (false, 0.0)
                };
                if !elig {
                    continue;
                }
                if bland {
                    enter = j;
                    dir = dj;
                    break;
                }
                if d.abs() > best {
                    best = d.abs();
                    enter = j;
                    dir = dj;
                }
            }
            if enter == usize::MAX {
                return LpStatus::Optimal;
            }
            // Ratio test. Moving x_enter by dir·θ changes basic b_r by −dir·θ·T[r][enter].
            // A nonbasic variable may sit strictly inside its bounds (a logical
            // starts at a·x when that is in range), so the own-bound limit is
            // measured from its current value.
            let (elo, ehi) = self.bounds(enter);
            let ev = self.value(enter);
            let mut theta = if dir > 0.0 { ehi - ev } else { ev - elo }.max(0.0);
            let mut leave_row = usize::MAX; // MAX = bound flip
            let mut leave_key = usize::MAX;
            let mut leave_to_upper = false;
            for r in 0..m {
                let alpha = dir * self.col(r, enter);
                if alpha.abs() <= PIVOT_TOL {
                    continue;
                }
                let (v, lo, hi) = self.basic(r, phase1);
                let (lim, to_upper) = if alpha > 0.0 {
                    if lo == f64::NEG_INFINITY {
                        continue;
                    }
                    (((v - lo) / alpha).max(0.0), false)
                } else {
                    if hi == f64::INFINITY {
                        continue;
                    }
                    (((hi - v) / -alpha).max(0.0), true)
                };
                // Order for Bland: artificials first (by row), then variables by index.
                let b = self.basis_of(r);
                let key = if b == usize::MAX { r } else { m + b };
                let better = if lim < theta - 1e-12 {
                    true
                } else if lim <= theta + 1e-12 && leave_row != usize::MAX {
                    // tie between two basics: smallest key (Bland), else larger |alpha|
                    if bland {
                        key < leave_key
                    } else {
                        alpha.abs() > self.col(leave_row, enter).abs()
                    }
                } else {
                    false
                };
                if better {
                    theta = lim;
                    leave_row = r;
                    leave_key = key;
                    leave_to_upper = to_upper;
                }
            }
            if theta == f64::INFINITY {
                return LpStatus::Unbounded;
            }
            done += 1;
            self.iterations += 1;
            if theta <= 1e-12 {
                degenerate_run += 1;
                if degenerate_run >= DEGENERATE_SWITCH {
                    bland = true;
                }
            } else {
                degenerate_run = 0;
            }
            // Update values.
            let step = dir * theta;
            self.add_value(enter, step);
            for r in 0..m {
                let t = self.col(r, enter);
                if t == 0.0 {
                    continue;
                }
                let b = self.basis_of(r);
                if b == usize::MAX {
                    if let Some(a) = self.art.get_mut(r) {
                        *a -= step * t;
                    }
                } else {
                    self.add_value(b, -(step * t));
                }
            }
            if leave_row == usize::MAX {
                // Bound flip: snap to the bound exactly.
                self.set_value(enter, if dir > 0.0 { ehi } else { elo });
                continue;
            }
            // Snap the leaving variable onto the bound it hit, then pivot.
            let r = leave_row;
            let lb = self.basis_of(r);
            if lb == usize::MAX {
                wr(&mut self.art, r, 0.0);
            } else {
                let (lo, hi) = self.bounds(lb);
                self.set_value(lb, if leave_to_upper { hi } else { lo });
                self.set_pos(lb, usize::MAX);
            }
            self.pivot(r, enter);
        }
    }

    /// Pivot on tableau element (r, j): j becomes basic in row r.
    fn pivot(&mut self, r: usize, j: usize) {
        let (m, n) = self.dims();
        let p = self.col(r, j);
        let inv = 1.0 / p;
        if let Some(row) = self.ts.get_mut(r) {
            for v in row.iter_mut().take(n) {
                *v *= inv;
            }
        }
        if let Some(row) = self.tl.get_mut(r) {
            for v in row.iter_mut().take(m) {
                *v *= inv;
            }
        }
        for i in 0..m {
            if i == r {
                continue;
            }
            let f = self.col(i, j);
            if f == 0.0 {
                continue;
            }
            for k in 0..n {
                let v = rd2(&self.ts, r, k);
                if let Some(x) = self.ts.get_mut(i).and_then(|row| row.get_mut(k)) {
                    *x -= f * v;
                }
            }
            for k in 0..m {
                let v = rd2(&self.tl, r, k);
                if let Some(x) = self.tl.get_mut(i).and_then(|row| row.get_mut(k)) {
                    *x -= f * v;
                }
            }
            // exact zero in the pivot column
            if j < n {
                wr2(&mut self.ts, i, j, 0.0);
            } else {
                wr2(&mut self.tl, i, j - n, 0.0);
            }
        }
        // Reduced costs: d −= d_j · (new row r). Valid in Phase 1 too: the cost
        // vector does not change when an artificial leaves (it is only dropped).
        let fj = self.red_cost(j);
        if fj != 0.0 {
            for k in 0..n {
                let v = rd2(&self.ts, r, k);
                if let Some(d) = self.ds.get_mut(k) {
                    *d -= fj * v;
                }
            }
            for k in 0..m {
                let v = rd2(&self.tl, r, k);
                if let Some(d) = self.dl.get_mut(k) {
                    *d -= fj * v;
                }
            }
        }
        if j < n {
            wr(&mut self.ds, j, 0.0);
        } else {
            wr(&mut self.dl, j - n, 0.0);
        }
        if let Some(b) = self.basis.get_mut(r) {
            *b = j;
        }
        self.set_pos(j, r);
    }
}

/// `a[i]`, or 0 past the end (see the variable helpers).
#[inline]
fn rd(a: &[f64], i: usize) -> f64 {
    a.get(i).copied().unwrap_or(0.0)
}

/// `a[r][j]`, or 0 past the ends.
#[inline]
fn rd2<const K: usize>(a: &[[f64; K]], r: usize, j: usize) -> f64 {
    a.get(r).map_or(0.0, |row| rd(row, j))
}

/// `a[i] = v`, dropped past the end.
#[inline]
fn wr(a: &mut [f64], i: usize, v: f64) {
    if let Some(x) = a.get_mut(i) {
        *x = v;
    }
}

/// `a[r][j] = v`, dropped past the ends.
#[inline]
fn wr2<const K: usize>(a: &mut [[f64; K]], r: usize, j: usize, v: f64) {
    if let Some(x) = a.get_mut(r).and_then(|row| row.get_mut(j)) {
        *x = v;
    }
}
