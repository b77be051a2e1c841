//! One monotonic tracking region (MTR) per medial-axis edge (paper §5, §8).
//!
//! In: the grid, a line-of-sight test ([`Visibility`]), and per edge its
//! supporting path π (a polyline in world units) plus its skeleton cells.
//! Out: per edge the MTR's cells, each with its visibility interval
//! `V_π(x) = (s, t)` (fractions of |π| by arc length), sorted by cell index.
//! Invariant: every returned cell's centre sees, at the sampling resolution,
//! exactly one connected run of π, and the MTR is 4-connected and contains
//! the edge's seeds that see π.
//!
//! **Sampling.** π is sampled every [`SAMPLE_SPACING_CELLS`] cells of arc
//! length (K+1 samples, both ends included, at least 2). A cell "sees one
//! interval" iff the samples it can see (among those examined, below) form
//! exactly one non-empty run of consecutive indices. The run's ends are then
//! refined by [`REFINE_STEPS`] bisection steps between the last visible and the
//! first invisible sample, always keeping the visible side, so the stored
//! interval is conservative: its end points were seen.
//!
//! **Retraction region and order.** [`retraction_labels`] runs one multi-source
//! BFS (4-connected, over free cells) from all skeleton cells, labelling each
//! free cell with the edge of the skeleton cell that reaches it first (ties:
//! the lower edge id). This is the grid stand-in for the retraction of the
//! paper's Lemma 5.1. Expansion for edge e is a layered BFS from e's seeds:
//! phase 1 visits only cells of e's retraction region R; phase 2 continues from
//! everything accepted into any free cell ("expand R cell by cell until no
//! point can be added", §5). A cell of R that fails the test is left out (the
//! paper's lemma is for the continuous medial axis; on the grid it can fail).
//!
//! **Observation 5.2.** A cell reached in layer k has accepted 4-neighbours in
//! layer k−1 only (they are nearer π along the BFS); its search range is the
//! hull of their runs. Inside it, the run's ends are found by scanning inward
//! from the range ends (cost: how much the interval shrank, amortized along a
//! BFS path), and when a run touches a range end it is extended outward while
//! visible (the discrete cells can see slightly more than their parent). Seeds
//! search outward from their nearest sample.
//!
//! **The one-interval test.** Observation 5.2 only says where to look: a cell
//! behind a pillar can see a second piece of π outside its parent's interval
//! (test `pillar_splits`). So a cell is accepted iff every sample inside its
//! run is visible ([`INNER_STRIDE`] = 1), every sample outside it is not
//! ([`OUTER_STRIDE`] = 1), and the run has at least two samples (a one-sample
//! run is a grazing contact). That is O(K) per cell; the compile keeps K small
//! by cutting supporting paths to at most `compile::MAX_PATH_CELLS`.
//!
//! **Determinism.** Each layer's candidates are evaluated against the
//! previous layers only and committed together, so the result does not depend
//! on visiting order; edges are independent, so running them on any number of
//! threads gives the same bytes.
use crate::map::{Grid, Point};
use crate::model::MtrCell;
use crate::visibility::Visibility;

/// Spacing of the samples of π. [Unit: cells of arc length]
pub const SAMPLE_SPACING_CELLS: f64 = 0.5;
/// Bisection steps refining each end of a run (the end is then known to
/// `spacing / 2^REFINE_STEPS`).
pub const REFINE_STEPS: u32 = 4;
/// Inside a run, every `INNER_STRIDE`-th sample is checked for visibility.
/// 1 = every sample (a full check of the searched range).
pub const INNER_STRIDE: u32 = 1;

/// Outside a cell's run, every `OUTER_STRIDE`-th sample is checked to be
/// invisible (1 = every sample: a cell that sees a second piece of π of at
/// least one sample is always rejected).
pub const OUTER_STRIDE: u32 = 1;

/// How far expansion may grow beyond the edge's retraction region: at most
/// this many BFS layers of cells times the cell size. [Unit: world units]
/// The paper expands "until no point can be added"; in open rooms that makes
/// every MTR of the room cover the whole room (measured: 30–70 interval
/// entries per free cell and minutes per 512² game map). The expansion exists
/// to make neighbouring MTRs overlap so the camera can hand a target over
/// (paper §7); a band a few target sizes wide does that.
pub const EXPAND_BEYOND: f64 = 6.0;

/// A polyline with its cumulative arc length.
#[derive(Clone, Debug)]
pub struct Path {
    /// Vertices. [Unit: world units]
    pub pts: Vec<Point>,
    /// Cumulative arc length at each vertex, from 0. [Size: pts.len()]
    pub cum: Vec<f64>,
    /// Total arc length. [Unit: world units]
    pub length: f64,
}

impl Path {
    /// The path through `pts` (consecutive duplicates kept; they add 0 length).
    pub fn new(pts: &[Point]) -> Path {
        let mut cum = Vec::with_capacity(pts.len());
        let mut acc = 0.0;
        for i in 0..pts.len() {
            if i > 0 {
                acc += ((pts[i][0] - pts[i - 1][0]).powi(2) + (pts[i][1] - pts[i - 1][1]).powi(2))
                    .sqrt();
            }
            cum.push(acc);
        }
        Path {
            pts: pts.to_vec(),
            cum,
            length: acc,
        }
    }

    /// The part of the path between fractions `lo` and `hi` (0 ≤ lo ≤ hi ≤ 1)
    /// of its arc length, as a polyline.
    pub fn sub(&self, lo: f64, hi: f64) -> Vec<Point> {
        let (dl, dh) = (lo * self.length, hi * self.length);
        let mut v = vec![self.at(lo)];
        for (k, &c) in self.cum.iter().enumerate() {
            if c > dl && c < dh {
                v.push(self.pts[k]);
            }
        }
        v.push(self.at(hi));
        v
    }

    /// The point at fraction `u` (0..=1) of the arc length.
    pub fn at(&self, u: f64) -> Point {
        let n = self.pts.len();
        if n == 0 {
            return [f64::NAN, f64::NAN];
        }
        if n == 1 || self.length <= 0.0 {
            return self.pts[0];
        }
        let d = u.clamp(0.0, 1.0) * self.length;
        // First vertex with cum >= d.
        let j = self.cum.partition_point(|&c| c < d).clamp(1, n - 1);
        let (c0, c1) = (self.cum[j - 1], self.cum[j]);
        let f = if c1 > c0 { (d - c0) / (c1 - c0) } else { 0.0 };
        let (a, b) = (self.pts[j - 1], self.pts[j]);
        [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
    }
}

/// The samples of π used for intervals.
#[derive(Clone, Debug)]
pub struct Samples {
    /// Parameter of each sample, 0..=1 increasing. [Size: K+1]
    pub u: Vec<f64>,
    /// World position of each sample. [Size: K+1]
    pub pts: Vec<Point>,
}

impl Samples {
    /// Samples every `spacing` world units (at least both ends).
    pub fn new(path: &Path, spacing: f64) -> Samples {
        let k = ((path.length / spacing).ceil() as usize).max(1);
        let u: Vec<f64> = (0..=k).map(|i| i as f64 / k as f64).collect();
        let pts = u.iter().map(|&x| path.at(x)).collect();
        Samples { u, pts }
    }
    /// Index of the last sample.
    pub fn last(&self) -> u32 {
        (self.u.len() - 1) as u32
    }
}

/// The retraction regions: for every free cell, the edge whose skeleton cell
/// reaches it first in a 4-connected BFS (ties: the lower edge id, then the
/// lower position), and that skeleton cell's position in the edge's cell list.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Retraction {
    /// Edge id per cell; `u32::MAX` where no skeleton cell is reachable
    /// (and on blocked cells). [Size: grid.len()]
    pub label: Vec<u32>,
    /// Index into `edge_cells[label]` of the skeleton cell the cell retracts
    /// to. [Size: grid.len()]
    pub source: Vec<u32>,
}

/// Label every free cell with its retraction edge; see [`Retraction`].
pub fn retraction(grid: &Grid, edge_cells: &[Vec<u32>]) -> Retraction {
    let n = grid.len();
    let mut label = vec![u32::MAX; n];
    let mut source = vec![u32::MAX; n];
    let mut frontier: Vec<u32> = Vec::new();
    for (e, cells) in edge_cells.iter().enumerate() {
        for (k, &c) in cells.iter().enumerate() {
            let c = c as usize;
            if c < n && !grid.blocked[c] && label[c] == u32::MAX {
                label[c] = e as u32;
                source[c] = k as u32;
                frontier.push(c as u32);
            }
        }
    }
    // Layered so that ties go to the lower (label, source) deterministically.
    while !frontier.is_empty() {
        let mut next: Vec<(u32, u32, u32)> = Vec::new();
        for &c in &frontier {
            for nb in neighbours4(grid, c) {
                if label[nb as usize] == u32::MAX {
                    next.push((nb, label[c as usize], source[c as usize]));
                }
            }
        }
        next.sort_unstable();
        next.dedup_by_key(|p| p.0);
        frontier = next
            .into_iter()
            .map(|(c, l, k)| {
                label[c as usize] = l;
                source[c as usize] = k;
                c
            })
            .collect();
    }
    Retraction { label, source }
}

/// Just the edge labels of [`retraction`].
pub fn retraction_labels(grid: &Grid, edge_cells: &[Vec<u32>]) -> Vec<u32> {
    retraction(grid, edge_cells).label
}

/// Free 4-neighbours of cell `c`.
pub fn neighbours4(grid: &Grid, c: u32) -> impl Iterator<Item = u32> + '_ {
    let w = grid.width;
    let (x, y) = (c % w, c / w);
    let mut out = [u32::MAX; 4];
    if x > 0 {
        out[0] = c - 1;
    }
    if x + 1 < w {
        out[1] = c + 1;
    }
    if y > 0 {
        out[2] = c - w;
    }
    if y + 1 < grid.height {
        out[3] = c + w;
    }
    out.into_iter()
        .filter(move |&n| n != u32::MAX && !grid.blocked[n as usize])
}

/// Per-thread scratch memory, reused across edges (stamped, never cleared).
#[derive(Debug)]
pub struct Scratch {
    epoch: u32,
    stamp: Vec<u32>,
    /// 1 accepted, 2 rejected in phase 1 (retried in phase 2), 3 pending in
    /// the current layer, 4 rejected for good.
    state: Vec<u8>,
    lo: Vec<u32>,
    hi: Vec<u32>,
}

impl Scratch {
    /// Scratch for a grid of `n` cells.
    pub fn new(n: usize) -> Scratch {
        Scratch {
            epoch: 0,
            stamp: vec![0; n],
            state: vec![0; n],
            lo: vec![0; n],
            hi: vec![0; n],
        }
    }
    fn state(&self, c: u32) -> u8 {
        if self.stamp[c as usize] == self.epoch {
            self.state[c as usize]
        } else {
            0
        }
    }
    fn set(&mut self, c: u32, s: u8) {
        self.stamp[c as usize] = self.epoch;
        self.state[c as usize] = s;
    }
}

/// Counters of one edge's expansion.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EdgeCounts {
    /// Line-of-sight tests made.
    pub los_tests: u64,
}

/// The interval machinery of one edge.
struct Edge<'a> {
    vis: &'a Visibility,
    path: &'a Path,
    samples: Samples,
    tests: u64,
}

impl Edge<'_> {
    fn see(&mut self, x: Point, k: u32) -> bool {
        self.tests += 1;
        self.vis.los(x, self.samples.pts[k as usize])
    }

    /// The run of visible samples of `x` inside `[a, b]`, scanning inward from
    /// both ends, checking the inside at the stride, extending outward when
    /// the run touches an end. `None` unless exactly one non-empty run.
    fn run_in(&mut self, x: Point, a: u32, b: u32) -> Option<(u32, u32)> {
        let last = self.samples.last();
        let mut f = a;
        while f <= b && !self.see(x, f) {
            f += 1;
        }
        if f > b {
            return None;
        }
        let mut l = b;
        while l > f && !self.see(x, l) {
            l -= 1;
        }
        // Inside check.
        let mut k = f + INNER_STRIDE;
        while k < l {
            if !self.see(x, k) {
                return None;
            }
            k += INNER_STRIDE;
        }
        if f == a {
            while f > 0 && self.see(x, f - 1) {
                f -= 1;
            }
        }
        if l == b {
            while l < last && self.see(x, l + 1) {
                l += 1;
            }
        }
        // A run of one sample is a grazing contact, not an interval.
        if l == f && last > 1 {
            return None;
        }
        // Outside check: no second piece anywhere else on π (f − 1 and l + 1
        // are known invisible, or off the ends).
        let mut k = 0;
        while k + 1 < f {
            if self.see(x, k) {
                return None;
            }
            k += OUTER_STRIDE;
        }
        let mut k = l + 2;
        while k <= last {
            if self.see(x, k) {
                return None;
            }
            k += OUTER_STRIDE;
        }
        Some((f, l))
    }

    /// The run containing sample `k0`, found outward from it.
    fn run_from(&mut self, x: Point, k0: u32) -> Option<(u32, u32)> {
        if !self.see(x, k0) {
            return None;
        }
        self.run_in(x, k0, k0)
    }

    /// Refined parameters `(s, t)` of the run `[f, l]`.
    fn refine(&mut self, x: Point, f: u32, l: u32) -> (f64, f64) {
        let u = &self.samples.u;
        let (uf, ul) = (u[f as usize], u[l as usize]);
        let before = (f > 0).then(|| u[f as usize - 1]);
        let after = (l < self.samples.last()).then(|| u[l as usize + 1]);
        let s = before.map_or(uf, |hidden| self.bisect_edge(x, uf, hidden));
        let t = after.map_or(ul, |hidden| self.bisect_edge(x, ul, hidden));
        (s, t.max(s))
    }

    /// Bisects between a parameter `seen` that `x` sees and a neighbouring
    /// one `hidden` that it does not, [`REFINE_STEPS`] times; returns the
    /// seen parameter nearest the edge of visibility.
    fn bisect_edge(&mut self, x: Point, mut seen: f64, mut hidden: f64) -> f64 {
        for _ in 0..REFINE_STEPS {
            let m = 0.5 * (seen + hidden);
            self.tests += 1;
            if self.vis.los(x, self.path.at(m)) {
                seen = m
            } else {
                hidden = m
            }
        }
        seen
    }
}

/// Build the MTR of one supporting path: see the module docs. `in_region`
/// tells the cells of its retraction region (phase 1); `seeds` are its
/// skeleton cells (if empty, the cells under the polyline's vertices).
pub fn expand_edge(
    grid: &Grid,
    vis: &Visibility,
    polyline: &[Point],
    seeds: &[u32],
    in_region: &dyn Fn(u32) -> bool,
    scratch: &mut Scratch,
) -> (Vec<MtrCell>, EdgeCounts) {
    let mut counts = EdgeCounts::default();
    let path = Path::new(polyline);
    if polyline.is_empty() {
        return (Vec::new(), counts);
    }
    let samples = Samples::new(&path, SAMPLE_SPACING_CELLS * grid.cell_size);
    let mut ed = Edge {
        vis,
        path: &path,
        samples,
        tests: 0,
    };
    scratch.epoch = scratch.epoch.wrapping_add(1);
    if scratch.epoch == 0 {
        scratch.stamp.iter_mut().for_each(|s| *s = u32::MAX);
        scratch.epoch = 1;
    }
    let mut seed_cells: Vec<u32> = seeds.to_vec();
    if seed_cells.is_empty() {
        for p in polyline {
            if let Some((c, r)) = grid.cell_of(*p) {
                seed_cells.push(grid.index(c, r) as u32);
            }
        }
    }
    seed_cells.retain(|&c| (c as usize) < grid.len() && !grid.blocked[c as usize]);
    seed_cells.sort_unstable();
    seed_cells.dedup();
    let center = |c: u32| {
        let (x, y) = grid.coords(c as usize);
        grid.center(x, y)
    };
    let mut accepted: Vec<u32> = Vec::new();
    let mut frontier: Vec<u32> = Vec::new();
    for &c in &seed_cells {
        let x = center(c);
        // Nearest sample.
        let mut k0 = 0u32;
        let mut best = f64::INFINITY;
        for (k, p) in ed.samples.pts.iter().enumerate() {
            let d = (p[0] - x[0]).powi(2) + (p[1] - x[1]).powi(2);
            if d < best {
                best = d;
                k0 = k as u32;
            }
        }
        if let Some((f, l)) = ed.run_from(x, k0) {
            scratch.set(c, 1);
            scratch.lo[c as usize] = f;
            scratch.hi[c as usize] = l;
            frontier.push(c);
            accepted.push(c);
        } else {
            scratch.set(c, 2);
        }
    }
    let max_layers = (EXPAND_BEYOND / grid.cell_size).ceil().max(1.0) as u32;
    for phase in 0..2 {
        let mut layer = 0u32;
        if phase == 1 {
            // Phase-1 rejections may be retried from the wider region.
            let mut fr = accepted.clone();
            fr.sort_unstable();
            frontier = fr;
        }
        while !frontier.is_empty() {
            if phase == 1 {
                if layer == max_layers {
                    break;
                }
                layer += 1;
            }
            let mut cand: Vec<u32> = Vec::new();
            for &c in &frontier {
                for nb in neighbours4(grid, c) {
                    let st = scratch.state(nb);
                    let retry = phase == 1 && st == 2;
                    if (st == 0 || retry) && (phase == 1 || in_region(nb)) {
                        scratch.set(nb, 3);
                        cand.push(nb);
                    }
                }
            }
            cand.sort_unstable();
            let mut results: Vec<(u32, Option<(u32, u32)>)> = Vec::with_capacity(cand.len());
            for &c in &cand {
                let mut a = u32::MAX;
                let mut b = 0u32;
                for nb in neighbours4(grid, c) {
                    if scratch.state(nb) == 1 {
                        a = a.min(scratch.lo[nb as usize]);
                        b = b.max(scratch.hi[nb as usize]);
                    }
                }
                let r = if a <= b {
                    ed.run_in(center(c), a, b)
                } else {
                    None
                };
                results.push((c, r));
            }
            frontier.clear();
            for (c, r) in results {
                match r {
                    Some((f, l)) => {
                        scratch.set(c, 1);
                        scratch.lo[c as usize] = f;
                        scratch.hi[c as usize] = l;
                        frontier.push(c);
                        accepted.push(c);
                    }
                    None => scratch.set(c, if phase == 0 { 2 } else { 4 }),
                }
            }
        }
    }
    accepted.sort_unstable();
    let mut cells = Vec::with_capacity(accepted.len());
    for &c in &accepted {
        let (s, t) = ed.refine(center(c), scratch.lo[c as usize], scratch.hi[c as usize]);
        cells.push(MtrCell { cell: c, s, t });
    }
    counts.los_tests = ed.tests;
    (cells, counts)
}

/// Full (unrestricted) interval of `x` against the samples of `path`: every
/// sample is tested. `Some((s, t))` iff they form one non-empty run; used by
/// the coverage pass for the few cells expansion left out.
pub fn full_interval(vis: &Visibility, path: &Path, spacing: f64, x: Point) -> Option<(f64, f64)> {
    let samples = Samples::new(path, spacing);
    let mut ed = Edge {
        vis,
        path,
        samples,
        tests: 0,
    };
    let last = ed.samples.last();
    let mut first = None;
    let mut end = 0;
    let mut prev = false;
    for k in 0..=last {
        let v = ed.see(x, k);
        if v && !prev && first.is_some() {
            return None;
        }
        if v {
            first.get_or_insert(k);
            end = k;
        }
        prev = v;
    }
    let f = first?;
    if f == end && last > 1 {
        return None;
    }
    Some(ed.refine(x, f, end))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(rows: &[&str]) -> Grid {
        Grid::from_ascii(rows)
    }

    #[test]
    fn path_at() {
        let p = Path::new(&[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]]);
        assert_eq!(p.length, 4.0);
        assert_eq!(p.at(0.0), [0.0, 0.0]);
        assert_eq!(p.at(0.25), [1.0, 0.0]);
        assert_eq!(p.at(0.75), [2.0, 1.0]);
        assert_eq!(p.at(1.0), [2.0, 2.0]);
    }

    /// An L-shaped corridor: the path along it, the region is the corridor.
    #[test]
    fn l_corridor() {
        let g = grid(&[
            "@@@@@@@@@@",
            "@.....@@@@",
            "@.....@@@@",
            "@@@@..@@@@",
            "@@@@..@@@@",
            "@@@@..@@@@",
            "@@@@@@@@@@",
        ]);
        // π along row 1.5 from x=1.5 to 4.5 then down x=4.5... use the centre
        // line of the corridor.
        let poly = vec![[1.5, 1.5], [5.0, 1.5], [5.0, 5.5]];
        let seeds: Vec<u32> = vec![11, 12, 13, 14, 15];
        let label = retraction_labels(&g, core::slice::from_ref(&seeds));
        let vis = Visibility::new(&g);
        let mut sc = Scratch::new(g.len());
        let (cells, counts) = expand_edge(
            &g,
            &vis,
            &poly,
            &seeds,
            &|c| label[c as usize] == 0,
            &mut sc,
        );
        assert_eq!(cells.len(), g.free_count(), "{cells:?}");
        assert!(counts.los_tests > 0);
        for c in &cells {
            assert!(0.0 <= c.s && c.s <= c.t && c.t <= 1.0);
        }
        // Cell (1,1) sees the horizontal arm only, not the bottom of the vertical.
        let c11 = cells.iter().find(|c| c.cell == 11).unwrap();
        assert!(c11.s == 0.0 && c11.t < 0.95, "{c11:?}");
        // Cell (4,5) (bottom of the vertical arm) sees the end of π.
        let c = cells.iter().find(|c| c.cell == 54).unwrap();
        assert!(c.t == 1.0 && c.s > 0.2, "{c:?}");
        // Deterministic with fresh scratch and a reused one.
        let (again, _) = expand_edge(
            &g,
            &vis,
            &poly,
            &seeds,
            &|c| label[c as usize] == 0,
            &mut sc,
        );
        assert_eq!(cells, again);
    }

    /// A pillar in front of the path: cells behind it see π in two pieces and
    /// are left out.
    #[test]
    fn pillar_splits() {
        let g = grid(&[
            "@@@@@@@@@@@@@",
            "@...........@",
            "@...........@",
            "@.....@.....@",
            "@...........@",
            "@...........@",
            "@...........@",
            "@@@@@@@@@@@@@",
        ]);
        let poly = vec![[1.5, 1.5], [11.5, 1.5]];
        let seeds: Vec<u32> = (14..=24).collect();
        let label = retraction_labels(&g, core::slice::from_ref(&seeds));
        let vis = Visibility::new(&g);
        let mut sc = Scratch::new(g.len());
        let (cells, _) = expand_edge(
            &g,
            &vis,
            &poly,
            &seeds,
            &|c| label[c as usize] == 0,
            &mut sc,
        );
        let has = |c: u32, r: u32| cells.iter().any(|m| m.cell == r * 13 + c);
        assert!(has(6, 2));
        assert!(!has(6, 6), "directly behind the pillar: two pieces");
        assert!(has(1, 6));
        // Each accepted cell: full brute-force interval agrees on one run.
        let path = Path::new(&poly);
        for m in &cells {
            let (x, y) = g.coords(m.cell as usize);
            let full = full_interval(&vis, &path, 0.5, g.center(x, y));
            let (s, t) = full.unwrap_or_else(|| panic!("two runs at {:?} {m:?}", (x, y)));
            assert!(
                (s - m.s).abs() < 0.06 && (t - m.t).abs() < 0.06,
                "{m:?} {s} {t}"
            );
        }
    }
}
