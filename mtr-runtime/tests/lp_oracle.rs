//! The bounded-variable simplex (`mtr_runtime::lp`) against an independent
//! solver (good_lp with the pure-Rust microlp backend) and the exact O(h)
//! chain pass (`mtr_runtime::chain`), on random problems of the planner's
//! chain form and of general bounded form, infeasible, unbounded and
//! degenerate ones included.
#![allow(clippy::needless_range_loop)] // index-parallel arrays read more clearly

use good_lp::{
    Expression, ResolutionError, Solution, SolverModel, Variable, constraint, microlp, variable,
    variables,
};
use mtr_runtime::chain::{Direction, solve_chain};
use mtr_runtime::lp::{Lp, LpStatus};

/// xorshift64*: deterministic, no dependency.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    /// Coarse value (multiples of `q`) so that ties and degeneracy are common.
    fn coarse(&mut self, a: f64, b: f64, q: f64) -> f64 {
        (self.range(a, b) / q).round() * q
    }
}

#[derive(Clone, Debug)]
struct Problem {
    n: usize,
    c: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    a: Vec<Vec<f64>>,
    rlo: Vec<f64>,
    rhi: Vec<f64>,
}

#[derive(Debug, PartialEq, Clone, Copy)]
enum Verdict {
    Optimal(f64),
    Infeasible,
    Unbounded,
}

/// The oracle sees every variable as an affine image of nonnegative ones
/// (`x = lo + y`, `x = hi − y`, or `x = y⁺ − y⁻` when free): an equivalent LP,
/// and microlp 0.6 loops on some problems with free variables otherwise.
fn oracle(p: &Problem) -> Verdict {
    let mut vars = variables!();
    let xs: Vec<Expression> = (0..p.n)
        .map(|j| {
            let (lo, hi) = (p.lo[j], p.hi[j]);
            if lo.is_finite() {
                let y: Variable = vars.add(if hi.is_finite() {
                    variable().min(0.0).max(hi - lo)
                } else {
                    variable().min(0.0)
                });
                lo + y
            } else if hi.is_finite() {
                let y: Variable = vars.add(variable().min(0.0));
                hi - y
            } else {
                let a: Variable = vars.add(variable().min(0.0));
                let b: Variable = vars.add(variable().min(0.0));
                a - b
            }
        })
        .collect();
    let obj: Expression = (0..p.n).map(|j| p.c[j] * xs[j].clone()).sum();
    let mut model = vars.minimise(obj.clone()).using(microlp);
    for (r, row) in p.a.iter().enumerate() {
        let e: Expression = (0..p.n)
            .filter(|&j| row[j] != 0.0)
            .map(|j| row[j] * xs[j].clone())
            .sum();
        if p.rlo[r] == p.rhi[r] {
            model = model.with(constraint!(e == p.rlo[r]));
            continue;
        }
        if p.rlo[r].is_finite() {
            model = model.with(constraint!(e.clone() >= p.rlo[r]));
        }
        if p.rhi[r].is_finite() {
            model = model.with(constraint!(e <= p.rhi[r]));
        }
    }
    match model.solve() {
        Ok(sol) => Verdict::Optimal(sol.eval(&obj)),
        Err(ResolutionError::Infeasible) => Verdict::Infeasible,
        Err(ResolutionError::Unbounded) => Verdict::Unbounded,
        Err(e) => panic!("oracle failed: {e} on {p:?}"),
    }
}

type Solver = Lp<24, 24>;

fn ours(lp: &mut Solver, p: &Problem) -> (Verdict, Vec<f64>) {
    lp.reset(p.a.len(), p.n);
    for j in 0..p.n {
        lp.set_var(j, p.c[j], p.lo[j], p.hi[j]);
    }
    for (r, row) in p.a.iter().enumerate() {
        lp.set_row(r, p.rlo[r], p.rhi[r]);
        for j in 0..p.n {
            lp.set_coef(r, j, row[j]);
        }
    }
    let v = match lp.solve() {
        LpStatus::Optimal => Verdict::Optimal(lp.objective()),
        LpStatus::Infeasible => Verdict::Infeasible,
        LpStatus::Unbounded => Verdict::Unbounded,
        other => panic!(
            "unexpected {other:?} after {} iterations on {p:?}",
            lp.iterations()
        ),
    };
    (v, lp.x().to_vec())
}

/// Independent check that x satisfies all bounds and rows.
fn assert_feasible(p: &Problem, x: &[f64], what: &str) {
    let tol = 1e-6;
    for j in 0..p.n {
        assert!(
            x[j] >= p.lo[j] - tol && x[j] <= p.hi[j] + tol,
            "{what}: x[{j}]={} outside [{}, {}]",
            x[j],
            p.lo[j],
            p.hi[j]
        );
    }
    for (r, row) in p.a.iter().enumerate() {
        let ax: f64 = (0..p.n).map(|j| row[j] * x[j]).sum();
        assert!(
            ax >= p.rlo[r] - tol && ax <= p.rhi[r] + tol,
            "{what}: row {r} = {ax} outside [{}, {}]",
            p.rlo[r],
            p.rhi[r]
        );
    }
    let z: f64 = (0..p.n).map(|j| p.c[j] * x[j]).sum();
    assert!(z.is_finite());
}

fn compare(lp: &mut Solver, p: &Problem, what: &str) -> Verdict {
    let want = oracle(p);
    let (got, x) = ours(lp, p);
    match (want, got) {
        (Verdict::Optimal(a), Verdict::Optimal(b)) => {
            assert_feasible(p, &x, what);
            assert!(
                (a - b).abs() <= 1e-6 * (1.0 + a.abs()),
                "{what}: objective {b} vs oracle {a} on {p:?}"
            );
        }
        (a, b) => assert_eq!(a, b, "{what}: verdict differs on {p:?}"),
    }
    got
}

/// A chain problem: variables x_0 (fixed, if `x0_var`) or just x_1..x_h.
struct Chain {
    x0: f64,
    iv: Vec<(f64, f64)>,
    d: f64,
}

fn random_chain(rng: &mut Rng) -> Chain {
    let h = 1 + rng.below(20) as usize;
    let degenerate = rng.below(3) == 0;
    let q = if degenerate { 0.05 } else { 1e-9 };
    let d = rng.coarse(0.0, 0.2, q);
    let x0 = rng.coarse(0.0, 1.0, q);
    let mut centre = x0;
    let wide = rng.range(0.02, 0.5);
    let iv = (0..h)
        .map(|_| {
            // drift roughly like targets; sometimes faster than the camera
            centre = (centre + rng.range(-1.5, 1.5) * d).clamp(0.0, 1.0);
            let w = rng.range(0.0, wide);
            let s = rng.coarse((centre - w).max(0.0), centre, q);
            let t = rng.coarse(centre, (centre + w).min(1.0), q).max(s);
            (s, t)
        })
        .collect();
    Chain { x0, iv, d }
}

/// Chain as an LP. `weights`: objective coefficients of x_1..x_h (minimised).
fn chain_problem(ch: &Chain, weights: &[f64], x0_var: bool) -> Problem {
    let h = ch.iv.len();
    let off = usize::from(x0_var);
    let n = h + off;
    let mut p = Problem {
        n,
        c: vec![0.0; n],
        lo: vec![0.0; n],
        hi: vec![0.0; n],
        a: vec![],
        rlo: vec![],
        rhi: vec![],
    };
    if x0_var {
        p.lo[0] = ch.x0;
        p.hi[0] = ch.x0;
    }
    for i in 0..h {
        p.c[off + i] = weights[i];
        p.lo[off + i] = ch.iv[i].0;
        p.hi[off + i] = ch.iv[i].1;
    }
    if !x0_var {
        p.lo[0] = p.lo[0].max(ch.x0 - ch.d);
        p.hi[0] = p.hi[0].min(ch.x0 + ch.d);
        if p.lo[0] > p.hi[0] {
            // keep the box well-formed; the row below makes it infeasible
            p.lo[0] = ch.iv[0].0;
            p.hi[0] = ch.iv[0].1;
            p.a.push({
                let mut row = vec![0.0; n];
                row[0] = 1.0;
                row
            });
            p.rlo.push(ch.x0 - ch.d);
            p.rhi.push(ch.x0 + ch.d);
        }
    }
    for i in 0..n - 1 {
        let mut row = vec![0.0; n];
        row[i + 1] = 1.0;
        row[i] = -1.0;
        p.a.push(row);
        p.rlo.push(-ch.d);
        p.rhi.push(ch.d);
    }
    p
}

#[test]
fn chain_form_matches_oracle_and_exact_pass() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut lp = Solver::new();
    let (mut infeasible, mut optimal) = (0, 0);
    let mut out = [0.0f64; 24];
    for case in 0..10_000 {
        let ch = random_chain(&mut rng);
        let h = ch.iv.len();
        let x0_var = case % 2 == 0;
        // 1. the sound Eq. 4, Forward or Backward: LP = oracle = O(h) pass.
        let dir = if case % 4 < 2 {
            Direction::Forward
        } else {
            Direction::Backward
        };
        let sign = if dir == Direction::Forward { -1.0 } else { 1.0 };
        let p = chain_problem(&ch, &vec![sign; h], x0_var);
        let got = compare(&mut lp, &p, "chain Σx");
        let k = solve_chain(ch.x0, &ch.iv, ch.d, dir, &mut out);
        match got {
            Verdict::Optimal(_) => {
                optimal += 1;
                assert_eq!(
                    k, h,
                    "case {case}: chain pass says prefix {k} < {h} but LP feasible"
                );
                let off = usize::from(x0_var);
                for i in 0..h {
                    assert!(
                        (lp.x()[off + i] - out[i]).abs() <= 1e-7,
                        "case {case}: x_{} LP {} vs pass {}",
                        i + 1,
                        lp.x()[off + i],
                        out[i]
                    );
                }
            }
            Verdict::Infeasible => {
                infeasible += 1;
                assert!(k < h, "case {case}: LP infeasible, chain pass feasible");
                // the prefix the pass reports is feasible, one more step is not
                let pre = Chain {
                    x0: ch.x0,
                    iv: ch.iv[..k].to_vec(),
                    d: ch.d,
                };
                if k > 0 {
                    let p = chain_problem(&pre, &vec![sign; k], x0_var);
                    assert!(
                        matches!(ours(&mut lp, &p).0, Verdict::Optimal(_)),
                        "case {case}: prefix {k} infeasible"
                    );
                }
                let pre1 = Chain {
                    x0: ch.x0,
                    iv: ch.iv[..k + 1].to_vec(),
                    d: ch.d,
                };
                let p = chain_problem(&pre1, &vec![sign; k + 1], x0_var);
                assert_eq!(
                    ours(&mut lp, &p).0,
                    Verdict::Infeasible,
                    "case {case}: prefix {} feasible",
                    k + 1
                );
            }
            Verdict::Unbounded => panic!("bounded chain reported unbounded"),
        }
        // 2. the paper's objective min t_h − x_h (only x_h weighted) and a
        //    random-sign objective: LP = oracle.
        let mut w = vec![0.0; h];
        w[h - 1] = -1.0;
        compare(&mut lp, &chain_problem(&ch, &w, x0_var), "chain paper");
        let w: Vec<f64> = (0..h).map(|_| rng.coarse(-2.0, 2.0, 1.0)).collect();
        compare(&mut lp, &chain_problem(&ch, &w, x0_var), "chain random c");
    }
    // the generator must exercise both verdicts
    assert!(
        infeasible > 500 && optimal > 500,
        "infeasible {infeasible}, optimal {optimal}"
    );
}

fn random_general(rng: &mut Rng) -> Problem {
    let n = 1 + rng.below(8) as usize;
    let m = rng.below(9) as usize;
    let degenerate = rng.below(2) == 0;
    let q = if degenerate { 1.0 } else { 1e-9 };
    let mut p = Problem {
        n,
        c: vec![],
        lo: vec![],
        hi: vec![],
        a: vec![],
        rlo: vec![],
        rhi: vec![],
    };
    for _ in 0..n {
        p.c.push(rng.coarse(-5.0, 5.0, q));
        let (lo, hi) = match rng.below(6) {
            0 => (f64::NEG_INFINITY, f64::INFINITY),
            1 => (rng.coarse(-5.0, 5.0, q), f64::INFINITY),
            2 => (f64::NEG_INFINITY, rng.coarse(-5.0, 5.0, q)),
            3 => {
                let v = rng.coarse(-5.0, 5.0, q);
                (v, v)
            }
            _ => {
                let a = rng.coarse(-5.0, 5.0, q);
                (a, a + rng.coarse(0.0, 6.0, q))
            }
        };
        p.lo.push(lo);
        p.hi.push(hi);
    }
    for r in 0..m {
        // sometimes a duplicate of an earlier row (degenerate vertex)
        let row: Vec<f64> = if r > 0 && rng.below(5) == 0 {
            p.a[rng.below(r as u64) as usize].clone()
        } else {
            (0..n)
                .map(|_| {
                    if rng.below(3) == 0 {
                        0.0
                    } else {
                        rng.coarse(-3.0, 3.0, q)
                    }
                })
                .collect()
        };
        let b = rng.coarse(-6.0, 6.0, q);
        let (lo, hi) = match rng.below(4) {
            0 => (f64::NEG_INFINITY, b),
            1 => (b, f64::INFINITY),
            2 => (b, b),
            _ => (b, b + rng.coarse(0.0, 4.0, q)),
        };
        p.a.push(row);
        p.rlo.push(lo);
        p.rhi.push(hi);
    }
    p
}

#[test]
fn general_bounded_form_matches_oracle() {
    let mut rng = Rng(0xD1B5_4A32_D192_ED03);
    let mut lp = Solver::new();
    let (mut opt, mut inf, mut unb) = (0, 0, 0);
    for case in 0..10_000 {
        let p = random_general(&mut rng);
        if std::env::var("LP_TRACE").is_ok() {
            eprintln!("case {case} {p:?}");
        }
        match compare(&mut lp, &p, "general") {
            Verdict::Optimal(_) => opt += 1,
            Verdict::Infeasible => inf += 1,
            Verdict::Unbounded => unb += 1,
        }
    }
    assert!(
        opt > 1000 && inf > 1000 && unb > 300,
        "optimal {opt}, infeasible {inf}, unbounded {unb}"
    );
}

/// Klee–Minty-free but highly degenerate: many constraints through one vertex.
#[test]
fn degenerate_vertex_terminates() {
    let mut lp = Solver::new();
    let n = 6;
    let m = 12;
    lp.reset(m, n);
    for j in 0..n {
        lp.set_var(j, -1.0 - j as f64 * 0.1, 0.0, f64::INFINITY);
    }
    for r in 0..m {
        lp.set_row(r, f64::NEG_INFINITY, 0.0);
        for j in 0..n {
            lp.set_coef(
                r,
                j,
                if (r + j) % 3 == 0 {
                    1.0
                } else {
                    -1.0 + (r % 2) as f64
                },
            );
        }
    }
    // rows ≤ 0 through the origin plus one bounding row
    lp.set_row(m - 1, f64::NEG_INFINITY, 1.0);
    for j in 0..n {
        lp.set_coef(m - 1, j, 1.0);
    }
    let st = lp.solve();
    assert!(
        matches!(st, LpStatus::Optimal | LpStatus::Unbounded),
        "{st:?}"
    );
}

#[test]
fn bad_input_is_reported_not_panicked() {
    let mut lp = Lp::<2, 2>::new();
    lp.reset(1, 1);
    lp.set_var(0, f64::NAN, 0.0, 1.0);
    assert_eq!(lp.solve(), LpStatus::InvalidInput);
    lp.reset(1, 1);
    lp.set_var(0, 1.0, f64::INFINITY, f64::INFINITY);
    assert_eq!(lp.solve(), LpStatus::InvalidInput);
    lp.reset(3, 1);
    assert_eq!(lp.solve(), LpStatus::TooLarge);
    lp.reset(1, 1);
    lp.set_var(0, 1.0, 2.0, 1.0);
    assert_eq!(lp.solve(), LpStatus::Infeasible);
    lp.reset(0, 0);
    assert_eq!(lp.solve(), LpStatus::Optimal);
    assert_eq!(
        solve_chain(f64::NAN, &[(0.0, 1.0)], 0.1, Direction::Forward, &mut [0.0]),
        0
    );
    assert_eq!(
        solve_chain(0.5, &[(f64::NAN, 1.0)], 0.1, Direction::Forward, &mut [0.0]),
        0
    );
}
