//! Approximate medial axis of the free space of a grid, its one-cell-thin
//! skeleton, and the skeleton's graph (the supporting paths π of the MTRs).
//!
//! In: a [`Grid`], its [`DistanceField`] (exact EDT + feature transform, see
//! [`crate::distance`]) and [`MaParams`]. Out: a [`MedialAxis`]: the skeleton
//! cells, a [`MedialGraph`] (junction, end and loop nodes; edges as polylines
//! through free cell centres, in world units) and the skeleton cells of every
//! edge in path order.
//!
//! # Method (details and reasons in `docs/design/medial-axis.md`)
//!
//! 1. **Small obstacles are ignored.** An 8-connected blocked component that
//!    does not touch the grid border and whose bounding box has both sides
//!    ≤ [`MaParams::min_obstacle`] (world units) is treated as free space for
//!    steps 2–4, so it gets no loop of its own; the skeleton is still kept off
//!    its cells (they are removed first in the thinning; if one survives, the
//!    obstacle is re-instated and the axis recomputed).
//! 2. **λ-medial ridge (the pruning rule).** For every pair of 4-adjacent free
//!    cells `p`, `q` with nearest obstacle points `f(p)`, `f(q)` (feature
//!    transform, border ring included): if `|f(p) − f(q)| ≥ 2λ`, i.e. the
//!    smallest disc containing both nearest obstacle points has radius ≥ λ,
//!    the one of `p`, `q` nearer to the bisector of `f(p)`, `f(q)` is a
//!    ridge cell (both on a tie). This is the two-point form of the discrete
//!    λ-medial axis (Chazal & Lieutier; Chaussard, Couprie & Talbot 2011)
//!    computed in the integer-medial-axis manner (Hesselink & Roerdink
//!    2008). Ridge points whose two nearest obstacle points are closer than
//!    2λ — the hair the exact medial axis grows at every boundary bump — are
//!    not ridge cells. λ is in world units ([`MaParams::lambda`]).
//! 3. **Topology.** Distance-ordered homotopic thinning (Pudney 1998) of the
//!    free space with the ridge cells as anchors: free cells are removed in
//!    increasing distance order while they are *simple* (removing them changes
//!    neither the 4-connected free components nor the 8-connected obstacle
//!    components — the (4, 8) topology that matches the visibility rule: no
//!    path or sight line through a diagonal pinch). So the result has exactly
//!    one loop per (non-ignored) obstacle hole and stays connected inside each
//!    free component, also through passages too narrow to carry ridge cells.
//!    The first pass also keeps end cells of clearance below λ, so a
//!    dead-end passage too narrow to carry a ridge keeps its centreline
//!    (step 4 then judges it like any spur). A second pass thins the anchors
//!    to one cell, keeping end points.
//! 4. **Spurs.** An edge from an end node (clearance `r_e`) to a junction
//!    (clearance `r_j`, graph degree ≥ 3) is dropped when its length `L`
//!    satisfies `L < spur_factor·r_j + r_e` (it hardly leaves the junction's
//!    clearance disc: wall bumps, shallow alcoves, the forks at a corridor's
//!    dead end) or `L < spur_taper·(r_j − r_e)` (its clearance falls at
//!    least as fast as into a right-angled corner: wall steps and convex
//!    corners, all seen from the junction). Rounds repeat until nothing is
//!    dropped. All such spurs of a junction go at once (so a corridor's
//!    dead-end fork shrinks to a centred end instead of bending into one
//!    corner), except that when every edge of a junction is such a spur the
//!    longest stays, so no skeleton vanishes. Dead-end corridors (constant
//!    clearance, `L` large) are kept, and so is a spur whose clearance dips
//!    more than one cell below its end's (a room behind a door).
//! 5. **Graph.** Skeleton cells with ≥ 3 skeleton 4-neighbours are junction
//!    cells; 4-adjacent junction cells form one junction node (placed at its
//!    cell of largest clearance), and a 2-neighbour cell between two
//!    different junction nodes joins them (at most once per pair, so no loop
//!    is lost); cells with one neighbour are end nodes; chains of
//!    2-neighbour cells between nodes are edges; a closed chain with no node
//!    gets two [`NodeKind::Loop`] nodes half-way apart and becomes two open
//!    edges ([`MaParams::split_loops`]; one closed edge on a single Loop node
//!    when off), so that no cell sees its path across a seam at s = 0 = 1;
//!    an edge that leaves a junction and returns to it is split the same way.
//!    Each edge's cells form a 4-connected chain
//!    ([`MedialAxis::edge_cells`]); its polyline runs through the centres of
//!    those cells with the corner cell of each staircase step left out
//!    ([`MedialAxis::polyline_cells`]), so every vertex is a free cell
//!    centre, consecutive vertices are 8-neighbours and no diagonal step
//!    crosses a diagonal pinch. Components whose skeleton is a single cell
//!    (free pockets with no ridge and no hole) have no edge and are dropped
//!    from the skeleton.
//! 6. **Long edges are split** into pieces no longer than
//!    [`MaParams::max_edge_length`] (default 16 world units) at degree-2
//!    Loop nodes, after the spur rounds. An MTR is the set of cells that see
//!    one connected piece of its path; on shorter paths more cells qualify.
//!
//! **λ default: 1 world unit** (= one target with the default cell size).
//! A corridor one cell wide has wall centres 2 cells apart, so λ = 1 is the
//! largest λ that still gives it a ridge; with λ = 2 every corridor narrower
//! than 3 cells has no ridge and keeps its centreline only through the
//! narrow-end rule of step 3 (before that rule, a maze of one-cell corridors
//! had an empty graph at λ = 2). The hair that a small λ lets through is
//! removed by step 4.
//!
//! Invariants kept: every skeleton cell is free; the skeleton is one cell
//! thin (no simple non-end cell); each skeleton 4-component is one connected
//! graph component and the graph's cycle rank equals the number of
//! non-ignored obstacle holes; the output depends only on the inputs (all
//! orders are fixed, no parallelism). Time: O(N) for steps 2–6, N = cells
//! (the thinning uses a bucket queue over the exact integer squared
//! distances, ranked through a dense table of size max(dist²) + 1); step 1
//! adds one more distance transform when some obstacle is ignored.

use crate::distance::{DistanceField, distance_transform};
use crate::map::{Grid, Point};
use crate::model::{MaEdge, MaNode, MedialGraph, NodeKind};

/// Parameters of the approximate medial axis. All lengths in world units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaParams {
    /// λ: a ridge cell needs two nearest obstacle points at least 2λ apart.
    /// Passages narrower than about 2λ carry no ridge of their own; they stay
    /// in the skeleton where topology needs them and, as dead ends, through
    /// the narrow-end rule (module docs, step 3). Default 1.
    /// [Unit: world units, ≥ 0]
    pub lambda: f64,
    /// Obstacles whose bounding box fits in a `min_obstacle` × `min_obstacle`
    /// square (and that do not touch the grid border) get no loop.
    /// [Unit: world units, ≥ 0; 0 keeps every obstacle]
    pub min_obstacle: f64,
    /// Spur edges shorter than `spur_factor` × the junction's clearance are
    /// removed. [Unit: dimensionless, ≥ 0]
    pub spur_factor: f64,
    /// Spur edges shorter than `spur_taper` × (clearance at the junction −
    /// clearance at the end) are removed too: their clearance shrinks at
    /// least as fast as along the bisector of a right-angled corner (rate
    /// 1/√2 ≈ 1/1.41), so they run into a wall step, a bump or a convex
    /// corner that the junction sees anyway. [Unit: dimensionless, ≥ 0;
    /// `spur_factor = spur_taper = 0` keeps every spur]
    pub spur_taper: f64,
    /// Split a closed loop that has no junction into two edges between two
    /// [`NodeKind::Loop`] nodes half-way apart (default `true`). A supporting
    /// path is parameterized on [0, 1]; on one closed edge, a cell that sees
    /// the part of the loop across the seam would see two pieces, [0, a] and
    /// [b, 1], and could not join that MTR. `false` gives one closed edge
    /// from and to a single Loop node.
    pub split_loops: bool,
    /// Edges longer than this are split into pieces of about equal length
    /// at degree-2 [`NodeKind::Loop`] nodes (default 16). Shorter supporting
    /// paths are seen in one piece by more cells and cost fewer sight tests
    /// per cell: with 16, `mtrc compile` coverage went from 94.1 % to 99.5 %
    /// on brc202d and from 96.6 % to 99.96 % on AR0011SR, whose compile went
    /// from 24 s to 3 s (see `docs/design/medial-axis.md`).
    /// [Unit: world units; 0 = no splitting]
    pub max_edge_length: f64,
}

impl Default for MaParams {
    fn default() -> Self {
        MaParams::from_lambda(1.0)
    }
}

/// A parameter that is not a finite non-negative number.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("medial axis parameter `{name}` must be a finite number >= 0, got {value}")]
pub struct MaParamsError {
    /// The field's name.
    pub name: &'static str,
    /// The value given.
    pub value: f64,
}

impl MaParams {
    /// The defaults for a given λ: `min_obstacle = λ`, `spur_factor = 1`,
    /// `spur_taper = 1.5`, `split_loops`, `max_edge_length = 16`.
    pub fn from_lambda(lambda: f64) -> MaParams {
        MaParams {
            lambda,
            min_obstacle: lambda,
            spur_factor: 1.0,
            spur_taper: 1.5,
            split_loops: true,
            max_edge_length: 16.0,
        }
    }

    /// Checks that every field is finite and ≥ 0.
    pub fn validate(&self) -> Result<(), MaParamsError> {
        for (name, value) in [
            ("lambda", self.lambda),
            ("min_obstacle", self.min_obstacle),
            ("spur_factor", self.spur_factor),
            ("spur_taper", self.spur_taper),
            ("max_edge_length", self.max_edge_length),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(MaParamsError { name, value });
            }
        }
        Ok(())
    }

    /// Fields that fail [`MaParams::validate`] replaced by their defaults.
    fn sanitized(&self) -> MaParams {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        let lambda = if ok(self.lambda) { self.lambda } else { 1.0 };
        MaParams {
            lambda,
            min_obstacle: if ok(self.min_obstacle) {
                self.min_obstacle
            } else {
                lambda
            },
            spur_factor: if ok(self.spur_factor) {
                self.spur_factor
            } else {
                1.0
            },
            spur_taper: if ok(self.spur_taper) {
                self.spur_taper
            } else {
                1.5
            },
            split_loops: self.split_loops,
            max_edge_length: if ok(self.max_edge_length) {
                self.max_edge_length
            } else {
                16.0
            },
        }
    }
}

/// The approximate medial axis: skeleton, graph and per-edge cells.
#[derive(Clone, Debug, PartialEq)]
pub struct MedialAxis {
    /// `true` on skeleton cells. [Size: width·height, row-major]
    pub skeleton: Vec<bool>,
    /// The graph; edge `e` is supporting path π_e.
    pub graph: MedialGraph,
    /// All skeleton cells of each edge in path order, from node `a`'s cell
    /// to node `b`'s cell, consecutive cells 4-neighbours (a loop edge starts
    /// and ends with the same cell). Cells of a junction cluster can appear
    /// in several edges. [Size: graph.edges.len()]
    pub edge_cells: Vec<Vec<u32>>,
    /// The cells whose centres are the polyline's vertices:
    /// `graph.edges[e].polyline[k]` is the centre of `polyline_cells[e][k]`.
    /// A subsequence of `edge_cells[e]` with the same first and last cell:
    /// the corner cell of every staircase step is left out, so consecutive
    /// vertices are 8-neighbours, and a diagonal step never crosses a
    /// diagonal pinch (the left-out corner cell is free). [Size: graph.edges.len()]
    pub polyline_cells: Vec<Vec<u32>>,
    /// The cell each node sits on. [Size: graph.nodes.len()]
    pub node_cells: Vec<u32>,
    /// The λ-medial ridge cells (step 2, before thinning), for pictures and
    /// diagnostics. [Size: width·height]
    pub ridge: Vec<bool>,
    /// Number of obstacle components ignored as small (step 1).
    pub ignored_obstacles: u32,
}

/// Neighbour offsets in cyclic order E, NE, N, NW, W, SW, S, SE (`N` is
/// row − 1); bit `k` of a neighbourhood mask is offset `k`.
const OFFS: [(i32, i32); 8] = [
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
    (-1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
];

/// 4-neighbour directions E, N, W, S (indices into [`OFFS`]).
const FOUR: [usize; 4] = [0, 2, 4, 6];
/// Bits of the four 4-neighbours in a neighbourhood mask.
const FOUR_BITS: u8 = 0b0101_0101;

/// `SIMPLE[mask]`: is the centre of a 3×3 neighbourhood with foreground
/// neighbours `mask` a simple point for (4, 8) topology (4-connected
/// foreground = free space, 8-connected background = obstacles)? Yokoi's
/// connectivity number N4 == 1.
fn simple_table() -> [bool; 256] {
    let mut t = [false; 256];
    for (m, slot) in t.iter_mut().enumerate() {
        let x = |k: usize| ((m >> (k % 8)) & 1) as i32;
        let n4: i32 = FOUR
            .iter()
            .map(|&k| x(k) - x(k) * x(k + 1) * x(k + 2))
            .sum();
        *slot = n4 == 1;
    }
    t
}

/// Number of 4-neighbours set in a mask.
#[inline]
fn deg4(m: u8) -> u32 {
    (m & FOUR_BITS).count_ones()
}

/// Grid helper with fixed neighbour order.
#[derive(Clone, Copy)]
struct Dims {
    w: usize,
    h: usize,
}

impl Dims {
    #[inline]
    fn nb(&self, i: usize, k: usize) -> Option<usize> {
        let (c, r) = ((i % self.w) as i32, (i / self.w) as i32);
        let (dc, dr) = OFFS[k];
        let (nc, nr) = (c + dc, r + dr);
        if nc < 0 || nr < 0 || nc as usize >= self.w || nr as usize >= self.h {
            None
        } else {
            Some(nr as usize * self.w + nc as usize)
        }
    }
    #[inline]
    fn mask(&self, fg: &[bool], i: usize) -> u8 {
        let (c, r) = (i % self.w, i / self.w);
        let mut m = 0u8;
        if c > 0 && r > 0 && c + 1 < self.w && r + 1 < self.h {
            // Interior: no bounds checks on the offsets.
            let w = self.w;
            let at = [
                i + 1,
                i + 1 - w,
                i - w,
                i - w - 1,
                i - 1,
                i + w - 1,
                i + w,
                i + w + 1,
            ];
            for (k, &j) in at.iter().enumerate() {
                m |= (fg[j] as u8) << k;
            }
            return m;
        }
        for k in 0..8 {
            if let Some(j) = self.nb(i, k)
                && fg[j]
            {
                m |= 1 << k;
            }
        }
        m
    }
}

/// Computes the approximate medial axis; see the module docs. Parameters
/// that fail [`MaParams::validate`] are replaced by their defaults, and a
/// `df` whose size does not match `grid` is recomputed, so this never panics.
pub fn medial_axis(grid: &Grid, df: &DistanceField, params: &MaParams) -> MedialAxis {
    let params = params.sanitized();
    let w = grid.width as usize;
    let h = grid.height as usize;
    let n = w * h;
    if n == 0 || grid.blocked.len() != n {
        return MedialAxis {
            skeleton: vec![false; grid.blocked.len()],
            graph: MedialGraph::default(),
            edge_cells: Vec::new(),
            polyline_cells: Vec::new(),
            node_cells: Vec::new(),
            ridge: vec![false; grid.blocked.len()],
            ignored_obstacles: 0,
        };
    }
    let own_df;
    let df = if df.width == grid.width
        && df.height == grid.height
        && df.dist2.len() == n
        && df.feature.len() == n
    {
        df
    } else {
        own_df = distance_transform(grid);
        &own_df
    };
    let dims = Dims { w, h };
    let simple = simple_table();
    let cs = if grid.cell_size.is_finite() && grid.cell_size > 0.0 {
        grid.cell_size
    } else {
        1.0
    };
    let lambda_c = params.lambda / cs;

    // Step 1: small obstacle components.
    let (comp, comps) = obstacle_components(grid, dims);
    let mut ignore_comp: Vec<bool> = comps
        .iter()
        .map(|b| {
            !b.touches_border
                && params.min_obstacle > 0.0
                && (b.c1 - b.c0 + 1) as f64 * cs <= params.min_obstacle
                && (b.r1 - b.r0 + 1) as f64 * cs <= params.min_obstacle
        })
        .collect();

    let (skel, ridge, work_df) = loop {
        let ignored = |i: usize| grid.blocked[i] && ignore_comp[comp[i] as usize];
        let any_ignored = ignore_comp.iter().any(|&b| b);
        let mut work_grid = None;
        let work_df_owned;
        let work_df: &DistanceField = if any_ignored {
            let mut g = grid.clone();
            for (i, b) in g.blocked.iter_mut().enumerate() {
                if *b && ignore_comp[comp[i] as usize] {
                    *b = false;
                }
            }
            work_df_owned = distance_transform(&g);
            work_grid = Some(g);
            &work_df_owned
        } else {
            df
        };
        let free = |i: usize| !grid.blocked[i];
        let walls: &[bool] = work_grid.as_ref().map_or(&grid.blocked, |g| &g.blocked);
        let ridge = lambda_ridge(dims, work_df, lambda_c, &grid.blocked, walls);
        // Thinning keys: ignored obstacle cells first, then by clearance.
        let key: Vec<u64> = (0..n)
            .map(|i| {
                if ignored(i) {
                    0
                } else {
                    work_df.dist2[i] as u64 + 1
                }
            })
            .collect();
        let mut fg: Vec<bool> = (0..n).map(|i| free(i) || ignored(i)).collect();
        // Pass 1 keeps the ends of passages narrower than λ (clearance
        // below λ), which carry no ridge: a dead-end corridor too narrow for
        // the λ rule keeps its centreline, and step 4 decides about it.
        let narrow = (lambda_c * lambda_c).ceil().min(u64::MAX as f64 / 2.0) as u64 + 1;
        thin(&mut fg, dims, &key, Some(&ridge), narrow, &simple);
        thin(&mut fg, dims, &key, None, u64::MAX, &simple);
        // A surviving ignored-obstacle cell: re-instate that obstacle, redo.
        let mut redo = false;
        for i in 0..n {
            if fg[i] && grid.blocked[i] {
                ignore_comp[comp[i] as usize] = false;
                redo = true;
            }
        }
        if !redo {
            let wd = if any_ignored {
                work_df.clone()
            } else {
                df.clone()
            };
            break (fg, ridge, wd);
        }
    };
    let ignored_obstacles = ignore_comp.iter().filter(|&&b| b).count() as u32;
    let mut skel = skel;
    remove_isolated(&mut skel, dims);

    // Step 4: spur pruning, then the final graph.
    let mut ex = extract(grid, dims, &skel, &work_df, params.split_loops);
    let spur_key: Vec<u64> = work_df.dist2.iter().map(|&d| d as u64 + 1).collect();
    for _round in 0..64 {
        if params.spur_factor <= 0.0 && params.spur_taper <= 0.0 {
            break;
        }
        let mut gdeg = vec![0u32; ex.graph.nodes.len()];
        for e in &ex.graph.edges {
            gdeg[e.a as usize] += 1;
            gdeg[e.b as usize] += 1;
        }
        let mut cand: Vec<(u32, f64, usize)> = Vec::new();
        for (ei, e) in ex.graph.edges.iter().enumerate() {
            let is_end =
                |v: u32| ex.graph.nodes[v as usize].kind == NodeKind::End && gdeg[v as usize] == 1;
            let is_junc = |v: u32| gdeg[v as usize] >= 3;
            let j = if is_end(e.a) && is_junc(e.b) {
                e.b
            } else if is_end(e.b) && is_junc(e.a) {
                e.a
            } else {
                continue;
            };
            let end = if j == e.a { e.b } else { e.a };
            let r_j = work_df.dist2[ex.node_cells[j as usize] as usize].sqrt() * cs;
            let r_end = work_df.dist2[ex.node_cells[end as usize] as usize].sqrt() * cs;
            // A spur that passes a bottleneck narrower than its end leads
            // into a chamber (a room behind a door): never a spur to drop.
            let r_min = ex.edge_cells[ei]
                .iter()
                .map(|&c| work_df.dist2[c as usize])
                .fold(f64::INFINITY, f64::min)
                .sqrt()
                * cs;
            if r_min < r_end - cs {
                continue;
            }
            if e.length < params.spur_factor * r_j + r_end
                || e.length < params.spur_taper * (r_j - r_end)
            {
                cand.push((j, e.length, ei));
            }
        }
        if cand.is_empty() {
            break;
        }
        cand.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)).then(x.2.cmp(&y.2)));
        // All spurs of a junction go, unless every edge there is a spur: then
        // the longest one stays (so no skeleton vanishes).
        let mut spurs_at = vec![0u32; ex.graph.nodes.len()];
        for &(j, _, _) in &cand {
            spurs_at[j as usize] += 1;
        }
        let mut seen_at = vec![0u32; ex.graph.nodes.len()];
        for &(j, _, ei) in &cand {
            let j_us = j as usize;
            seen_at[j_us] += 1;
            if spurs_at[j_us] >= gdeg[j_us] && seen_at[j_us] == spurs_at[j_us] {
                continue;
            }
            for &c in &ex.edge_cells[ei] {
                if ex.node_of[c as usize] != j {
                    skel[c as usize] = false;
                }
            }
        }
        thin(&mut skel, dims, &spur_key, None, u64::MAX, &simple);
        remove_isolated(&mut skel, dims);
        ex = extract(grid, dims, &skel, &work_df, params.split_loops);
    }
    if params.max_edge_length > 0.0 {
        ex = split_long_edges(grid, ex, params.max_edge_length);
    }

    MedialAxis {
        skeleton: skel,
        graph: ex.graph,
        edge_cells: ex.edge_cells,
        polyline_cells: ex.polyline_cells,
        node_cells: ex.node_cells,
        ridge,
        ignored_obstacles,
    }
}

/// Bounding box of one 8-connected obstacle component.
struct ObstacleBox {
    c0: u32,
    c1: u32,
    r0: u32,
    r1: u32,
    touches_border: bool,
}

/// Labels 8-connected blocked components (`u32::MAX` on free cells).
fn obstacle_components(grid: &Grid, d: Dims) -> (Vec<u32>, Vec<ObstacleBox>) {
    let n = d.w * d.h;
    let mut comp = vec![u32::MAX; n];
    let mut boxes = Vec::new();
    let mut stack = Vec::new();
    for s in 0..n {
        if !grid.blocked[s] || comp[s] != u32::MAX {
            continue;
        }
        let id = boxes.len() as u32;
        let (c, r) = ((s % d.w) as u32, (s / d.w) as u32);
        let mut b = ObstacleBox {
            c0: c,
            c1: c,
            r0: r,
            r1: r,
            touches_border: false,
        };
        comp[s] = id;
        stack.push(s);
        while let Some(i) = stack.pop() {
            let (c, r) = ((i % d.w) as u32, (i / d.w) as u32);
            b.c0 = b.c0.min(c);
            b.c1 = b.c1.max(c);
            b.r0 = b.r0.min(r);
            b.r1 = b.r1.max(r);
            if c == 0 || r == 0 || c as usize == d.w - 1 || r as usize == d.h - 1 {
                b.touches_border = true;
            }
            for k in 0..8 {
                if let Some(j) = d.nb(i, k)
                    && grid.blocked[j]
                    && comp[j] == u32::MAX
                {
                    comp[j] = id;
                    stack.push(j);
                }
            }
        }
        boxes.push(b);
    }
    (comp, boxes)
}

/// Step 2: λ-medial ridge cells (see the module docs).
///
/// The feature transform gives one nearest obstacle cell per cell, so in a
/// corridor one cell wide (no free pair across it) the pair test never
/// fires. There the cell's nearest obstacle points are its blocked
/// 4-neighbours (all at distance 1), so a cell at distance 1 with blocked
/// cells on two opposite sides (walls 2 apart) is a ridge cell when
/// 2 ≥ 2λ — the λ-medial axis rule with the cell's whole projection set.
/// `blocked`: the real obstacles (ridge cells are free); `walls`: the
/// obstacles the distance field was computed for (ignored ones left out).
fn lambda_ridge(
    d: Dims,
    df: &DistanceField,
    lambda_c: f64,
    blocked: &[bool],
    walls: &[bool],
) -> Vec<bool> {
    let n = d.w * d.h;
    let mut ridge = vec![false; n];
    let min_sep2 = 4.0 * lambda_c * lambda_c;
    let wall = |j: Option<usize>| j.is_none_or(|j| walls[j]);
    for i in 0..n {
        if blocked[i] {
            continue;
        }
        if df.dist2[i] == 1.0
            && 4.0 >= min_sep2
            && ((wall(d.nb(i, 0)) && wall(d.nb(i, 4))) || (wall(d.nb(i, 2)) && wall(d.nb(i, 6))))
        {
            ridge[i] = true;
        }
        let (pc, pr) = ((i % d.w) as i64, (i / d.w) as i64);
        let fp = df.feature[i];
        for k in [0usize, 6] {
            // E and S: every 4-adjacent pair once.
            let Some(j) = d.nb(i, k) else { continue };
            if blocked[j] {
                continue;
            }
            let fq = df.feature[j];
            if fp == fq {
                continue;
            }
            let (dx, dy) = ((fp[0] - fq[0]) as i64, (fp[1] - fq[1]) as i64);
            if ((dx * dx + dy * dy) as f64) < min_sep2 {
                continue;
            }
            let (qc, qr) = ((j % d.w) as i64, (j / d.w) as i64);
            // g(m) = |m − f(q)|² − |m − f(p)|² at the midpoint m of p and q, times 2.
            let g = dx * (pc + qc - fp[0] as i64 - fq[0] as i64)
                + dy * (pr + qr - fp[1] as i64 - fq[1] as i64);
            if g >= 0 {
                ridge[j] = true; // m on p's side: q is nearer the bisector
            }
            if g <= 0 {
                ridge[i] = true;
            }
        }
    }
    ridge
}

/// Distance-ordered homotopic thinning of `fg` (4-connected foreground,
/// 8-connected background, outside = background): removes simple cells in
/// increasing `(key, index)` order, never an `anchor` cell, and never an end
/// cell (one neighbour) whose key is in `1..keep_ends_below` (so `0` keeps
/// no end, `u64::MAX` every end but key-0 cells). On return no removable
/// cell is left.
fn thin(
    fg: &mut [bool],
    d: Dims,
    key: &[u64],
    anchor: Option<&[bool]>,
    keep_ends_below: u64,
    simple: &[bool; 256],
) {
    let n = d.w * d.h;
    let is_anchor = |i: usize| anchor.is_some_and(|a| a[i]);
    // Bucket queue over the distinct keys of the foreground (exact integer
    // keys, so the order is fixed): a cell re-queued with a key below the
    // current level goes into the current bucket. Within a bucket, FIFO.
    // Rank of each key among the distinct keys: a dense table when the keys
    // are small (always for squared distances: max ≤ (w² + h²)/4 + 1), else
    // binary search in the sorted distinct keys.
    let max_key = (0..n).filter(|&i| fg[i]).map(|i| key[i]).max().unwrap_or(0);
    let dense = max_key as usize <= 4 * n + 1024;
    let (rank, levels): (Vec<u32>, Vec<u64>) = if dense {
        let mut rank = vec![u32::MAX; max_key as usize + 1];
        for i in 0..n {
            if fg[i] {
                rank[key[i] as usize] = 0;
            }
        }
        let mut levels = Vec::new();
        for (k, r) in rank.iter_mut().enumerate() {
            if *r == 0 {
                *r = levels.len() as u32;
                levels.push(k as u64);
            }
        }
        (rank, levels)
    } else {
        let mut levels: Vec<u64> = (0..n).filter(|&i| fg[i]).map(|i| key[i]).collect();
        levels.sort_unstable();
        levels.dedup();
        (Vec::new(), levels)
    };
    // Level of every foreground cell, once (cells only ever leave `fg`).
    let lvl: Vec<u32> = (0..n)
        .map(|i| match (fg[i], dense) {
            (false, _) => 0,
            (true, true) => rank[key[i] as usize],
            (true, false) => levels.partition_point(|&k| k < key[i]) as u32,
        })
        .collect();
    drop(rank);
    let level_of = |i: usize| lvl[i] as usize;
    let mut buckets: Vec<Vec<u32>> = vec![Vec::new(); levels.len()];
    let mut inq = vec![false; n];
    for i in 0..n {
        if fg[i] && !is_anchor(i) {
            let m = d.mask(fg, i);
            // Only border cells (an 8-neighbour in the background) can be simple.
            if m != 0xFF {
                inq[i] = true;
                buckets[level_of(i)].push(i as u32);
            }
        }
    }
    // Cells re-queued below the current level: processed first (LIFO), as a
    // priority queue would.
    let mut urgent: Vec<u32> = Vec::new();
    for cur in 0..levels.len() {
        let mut head = 0;
        loop {
            let i = if let Some(i) = urgent.pop() {
                i as usize
            } else if head < buckets[cur].len() {
                head += 1;
                buckets[cur][head - 1] as usize
            } else {
                break;
            };
            inq[i] = false;
            if !fg[i] {
                continue;
            }
            let m = d.mask(fg, i);
            if !simple[m as usize] || (deg4(m) <= 1 && key[i] >= 1 && key[i] < keep_ends_below) {
                continue;
            }
            fg[i] = false;
            for k in 0..8 {
                if let Some(j) = d.nb(i, k)
                    && fg[j]
                    && !is_anchor(j)
                    && !inq[j]
                {
                    inq[j] = true;
                    let l = level_of(j);
                    if l < cur {
                        urgent.push(j as u32);
                    } else {
                        buckets[l].push(j as u32);
                    }
                }
            }
        }
        buckets[cur] = Vec::new();
    }
}

/// Drops skeleton cells with no skeleton neighbour.
fn remove_isolated(skel: &mut [bool], d: Dims) {
    for i in 0..d.w * d.h {
        if skel[i] && deg4(d.mask(skel, i)) == 0 {
            skel[i] = false;
        }
    }
}

/// The graph of a thin skeleton plus bookkeeping.
struct Extracted {
    graph: MedialGraph,
    edge_cells: Vec<Vec<u32>>,
    polyline_cells: Vec<Vec<u32>>,
    node_cells: Vec<u32>,
    /// Node id of each node cell (junction cluster cells included), else `u32::MAX`.
    node_of: Vec<u32>,
}

/// Step 5: graph of the skeleton (see the module docs).
fn extract(
    grid: &Grid,
    d: Dims,
    skel: &[bool],
    df: &DistanceField,
    split_loops: bool,
) -> Extracted {
    let n = d.w * d.h;
    let deg: Vec<u8> = (0..n)
        .map(|i| {
            if skel[i] {
                deg4(d.mask(skel, i)) as u8
            } else {
                0
            }
        })
        .collect();
    let mut node_of = vec![u32::MAX; n];
    let mut nodes: Vec<MaNode> = Vec::new();
    let mut node_cells: Vec<u32> = Vec::new();
    let mut clusters: Vec<Vec<u32>> = Vec::new();
    let center = |i: u32| -> Point { grid.center(i % grid.width, i / grid.width) };

    // Junction cells: ≥ 3 skeleton 4-neighbours, plus "bridge" cells: a
    // 2-neighbour cell between two different junction clusters joins them
    // into one (never two bridges between the same pair, which would close
    // a loop and change the cycle rank).
    let mut jcell: Vec<bool> = (0..n).map(|i| skel[i] && deg[i] >= 3).collect();
    {
        let mut uf: Vec<u32> = (0..n as u32).collect();
        fn find(uf: &mut [u32], x: u32) -> u32 {
            let mut x = x;
            while uf[x as usize] != x {
                uf[x as usize] = uf[uf[x as usize] as usize];
                x = uf[x as usize];
            }
            x
        }
        for i in 0..n {
            if jcell[i] {
                for k in [0usize, 6] {
                    if let Some(j) = d.nb(i, k)
                        && jcell[j]
                    {
                        let (a, b) = (find(&mut uf, i as u32), find(&mut uf, j as u32));
                        uf[a.max(b) as usize] = a.min(b);
                    }
                }
            }
        }
        for i in 0..n {
            if !skel[i] || deg[i] != 2 {
                continue;
            }
            let mut nbs = [0usize; 4];
            let mut cnt = 0;
            for k in FOUR {
                if let Some(j) = d.nb(i, k)
                    && skel[j]
                {
                    nbs[cnt] = j;
                    cnt += 1;
                }
            }
            if cnt == 2 && deg[nbs[0]] >= 3 && deg[nbs[1]] >= 3 {
                let (a, b) = (find(&mut uf, nbs[0] as u32), find(&mut uf, nbs[1] as u32));
                if a != b {
                    uf[a.max(b) as usize] = a.min(b);
                    jcell[i] = true;
                    uf[i] = a.min(b);
                }
            }
        }
    }

    for s in 0..n {
        if !skel[s] || deg[s] == 0 || node_of[s] != u32::MAX || (deg[s] == 2 && !jcell[s]) {
            continue;
        }
        let id = nodes.len() as u32;
        let mut cells = vec![s as u32];
        node_of[s] = id;
        let kind = if jcell[s] {
            let mut head = 0;
            while head < cells.len() {
                let i = cells[head] as usize;
                head += 1;
                for k in FOUR {
                    if let Some(j) = d.nb(i, k)
                        && jcell[j]
                        && node_of[j] == u32::MAX
                    {
                        node_of[j] = id;
                        cells.push(j as u32);
                    }
                }
            }
            NodeKind::Junction
        } else {
            NodeKind::End
        };
        let rep = *cells
            .iter()
            .max_by(|&&a, &&b| {
                df.dist2[a as usize]
                    .total_cmp(&df.dist2[b as usize])
                    .then(b.cmp(&a))
            })
            .unwrap_or(&(s as u32));
        nodes.push(MaNode {
            pos: center(rep),
            kind,
        });
        node_cells.push(rep);
        clusters.push(cells);
    }

    let mut visited = vec![false; n];
    let mut parent = vec![u32::MAX; n];
    let mut out = EdgeOut::default();
    // Path inside a node's cluster from `from` to `to` (BFS, fixed order).
    let mut cluster_path = |node: u32, from: u32, to: u32, node_of: &[u32]| -> Vec<u32> {
        if from == to {
            return vec![from];
        }
        let mut queue = vec![from];
        parent[from as usize] = from;
        let mut head = 0;
        while head < queue.len() {
            let i = queue[head] as usize;
            head += 1;
            if i == to as usize {
                break;
            }
            for k in FOUR {
                if let Some(j) = d.nb(i, k)
                    && node_of[j] == node
                    && parent[j] == u32::MAX
                {
                    parent[j] = i as u32;
                    queue.push(j as u32);
                }
            }
        }
        let mut path = vec![to];
        let mut cur = to;
        while cur != from && parent[cur as usize] != u32::MAX && parent[cur as usize] != cur {
            cur = parent[cur as usize];
            path.push(cur);
        }
        for &q in &queue {
            parent[q as usize] = u32::MAX;
        }
        path.reverse();
        path
    };

    let push_edge =
        |a: u32, b: u32, cells: Vec<u32>, out: &mut EdgeOut| push_edge_to(grid, a, b, cells, out);

    // Edges that leave a node and come back to it (a loop through one
    // junction), split below like loops without a junction.
    let mut self_loops: Vec<(u32, Vec<u32>)> = Vec::new();
    for nid in 0..nodes.len() as u32 {
        let rep = node_cells[nid as usize];
        for &u in &clusters[nid as usize] {
            for k in FOUR {
                let Some(v) = d.nb(u as usize, k) else {
                    continue;
                };
                if !skel[v] || node_of[v] == nid {
                    continue;
                }
                if node_of[v] != u32::MAX {
                    let m = node_of[v];
                    if nid < m {
                        let mut cells = cluster_path(nid, rep, u, &node_of);
                        cells.extend(cluster_path(m, v as u32, node_cells[m as usize], &node_of));
                        push_edge(nid, m, cells, &mut out);
                    }
                    continue;
                }
                if visited[v] {
                    continue;
                }
                let mut cells = cluster_path(nid, rep, u, &node_of);
                let (mut prev, mut cur) = (u as usize, v);
                visited[cur] = true;
                cells.push(cur as u32);
                let end = loop {
                    let next = FOUR
                        .iter()
                        .filter_map(|&k| d.nb(cur, k))
                        .find(|&x| skel[x] && x != prev);
                    let Some(next) = next else { break None };
                    if node_of[next] != u32::MAX {
                        break Some(next);
                    }
                    if visited[next] {
                        break None; // cannot happen on a thin skeleton; guard
                    }
                    visited[next] = true;
                    cells.push(next as u32);
                    prev = cur;
                    cur = next;
                };
                if let Some(e) = end {
                    let m = node_of[e];
                    cells.extend(cluster_path(m, e as u32, node_cells[m as usize], &node_of));
                    if m == nid && split_loops && cells.len() >= 5 {
                        self_loops.push((nid, cells));
                    } else {
                        push_edge(nid, m, cells, &mut out);
                    }
                }
            }
        }
    }

    for (nid, mut cells) in self_loops {
        let mid = cells.len() / 2;
        let id2 = nodes.len() as u32;
        let mc = cells[mid];
        nodes.push(MaNode {
            pos: center(mc),
            kind: NodeKind::Loop,
        });
        node_cells.push(mc);
        node_of[mc as usize] = id2;
        let second = cells[mid..].to_vec();
        cells.truncate(mid + 1);
        push_edge(nid, id2, cells, &mut out);
        push_edge(id2, nid, second, &mut out);
    }

    // Closed chains with no node: one Loop node each.
    for s in 0..n {
        if !skel[s] || deg[s] != 2 || visited[s] || node_of[s] != u32::MAX {
            continue;
        }
        let id = nodes.len() as u32;
        nodes.push(MaNode {
            pos: center(s as u32),
            kind: NodeKind::Loop,
        });
        node_cells.push(s as u32);
        node_of[s] = id;
        visited[s] = true;
        let mut cells = vec![s as u32];
        let mut prev = s;
        let mut cur = FOUR
            .iter()
            .filter_map(|&k| d.nb(s, k))
            .find(|&x| skel[x])
            .unwrap_or(s);
        let mut closed = false;
        while cur != s && !visited[cur] {
            visited[cur] = true;
            cells.push(cur as u32);
            let next = FOUR
                .iter()
                .filter_map(|&k| d.nb(cur, k))
                .find(|&x| skel[x] && x != prev);
            let Some(next) = next else { break };
            prev = cur;
            cur = next;
            if cur == s {
                closed = true;
            }
        }
        if closed {
            cells.push(s as u32);
            if split_loops && cells.len() >= 5 {
                // Two Loop nodes half-way apart, two open edges.
                let mid = cells.len() / 2;
                let id2 = nodes.len() as u32;
                let mc = cells[mid];
                nodes.push(MaNode {
                    pos: center(mc),
                    kind: NodeKind::Loop,
                });
                node_cells.push(mc);
                node_of[mc as usize] = id2;
                let second = cells[mid..].to_vec();
                cells.truncate(mid + 1);
                push_edge(id, id2, cells, &mut out);
                push_edge(id2, id, second, &mut out);
            } else {
                push_edge(id, id, cells, &mut out);
            }
        }
    }

    Extracted {
        graph: MedialGraph {
            nodes,
            edges: out.edges,
        },
        edge_cells: out.edge_cells,
        polyline_cells: out.polyline_cells,
        node_cells,
        node_of,
    }
}

/// Appends edge `a`–`b` through `cells` (a 4-connected chain): polyline
/// with the staircase corners cut, and its length.
fn push_edge_to(grid: &Grid, a: u32, b: u32, cells: Vec<u32>, out: &mut EdgeOut) {
    let vcells = cut_corners(&cells, grid.width as usize);
    let polyline: Vec<Point> = vcells
        .iter()
        .map(|&c| grid.center(c % grid.width, c / grid.width))
        .collect();
    let length = polyline
        .windows(2)
        .map(|s| ((s[1][0] - s[0][0]).powi(2) + (s[1][1] - s[0][1]).powi(2)).sqrt())
        .sum();
    out.edges.push(MaEdge {
        a,
        b,
        polyline,
        length,
    });
    out.edge_cells.push(cells);
    out.polyline_cells.push(vcells);
}

/// Splits every edge longer than `max_len` (world units) into
/// ⌈length / max_len⌉ pieces of about equal length, at new
/// [`NodeKind::Loop`] (degree-2 split) nodes on its cells.
fn split_long_edges(grid: &Grid, ex: Extracted, max_len: f64) -> Extracted {
    let Extracted {
        mut graph,
        edge_cells,
        polyline_cells: _,
        mut node_cells,
        mut node_of,
    } = ex;
    let mut out = EdgeOut::default();
    let edges = core::mem::take(&mut graph.edges);
    for (e, cells) in edges.into_iter().zip(edge_cells) {
        let pieces = (e.length / max_len).ceil();
        if pieces.is_nan() || pieces < 2.0 || cells.len() < 3 {
            push_edge_to(grid, e.a, e.b, cells, &mut out);
            continue;
        }
        // Split indices by arc length along the chain (unit steps).
        let k = (pieces as usize).min(cells.len() - 1);
        let last = cells.len() - 1;
        let mut start = 0usize;
        let mut from = e.a;
        for p in 1..=k {
            let (end, to) = if p == k {
                (last, e.b)
            } else {
                let idx = (last * p / k).clamp(start + 1, last - 1);
                let c = cells[idx];
                let id = graph.nodes.len() as u32;
                graph.nodes.push(MaNode {
                    pos: grid.center(c % grid.width, c / grid.width),
                    kind: NodeKind::Loop,
                });
                node_cells.push(c);
                node_of[c as usize] = id;
                (idx, id)
            };
            if end > start {
                push_edge_to(grid, from, to, cells[start..=end].to_vec(), &mut out);
            }
            start = end;
            from = to;
        }
    }
    graph.edges = out.edges;
    Extracted {
        graph,
        edge_cells: out.edge_cells,
        polyline_cells: out.polyline_cells,
        node_cells,
        node_of,
    }
}

/// Edges being collected by [`extract`].
#[derive(Default)]
struct EdgeOut {
    edges: Vec<MaEdge>,
    edge_cells: Vec<Vec<u32>>,
    polyline_cells: Vec<Vec<u32>>,
}

/// The polyline vertices of a 4-connected cell chain: the corner cell of a
/// staircase step is left out when its two chain neighbours are diagonal
/// neighbours (that corner cell is free, so the diagonal crosses no pinch).
fn cut_corners(cells: &[u32], w: usize) -> Vec<u32> {
    let diag = |a: u32, b: u32| {
        let (a, b) = (a as usize, b as usize);
        (a % w).abs_diff(b % w) == 1 && (a / w).abs_diff(b / w) == 1
    };
    let mut out = Vec::with_capacity(cells.len());
    out.push(cells[0]);
    for k in 1..cells.len() {
        if k + 1 < cells.len() {
            let prev = out[out.len() - 1];
            if diag(prev, cells[k + 1]) {
                continue;
            }
        }
        out.push(cells[k]);
    }
    out
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// xorshift64* so that tests need no dependency.
    struct Rng(u64);
    impl Rng {
        fn new(seed: u64) -> Rng {
            Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
        }
        fn below(&mut self, n: u64) -> u64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) % n
        }
    }

    /// A room `w × h` with a one-cell wall around it.
    pub(crate) fn room(w: u32, h: u32) -> Grid {
        let mut g = Grid::new_free(w, h, 1.0, [0.0, 0.0]);
        for r in 0..h {
            for c in 0..w {
                if r == 0 || c == 0 || r == h - 1 || c == w - 1 {
                    let i = g.index(c, r);
                    g.blocked[i] = true;
                }
            }
        }
        g
    }

    fn block_free(g: &mut Grid, c0: u32, r0: u32, c1: u32, r1: u32) {
        for r in r0..=r1 {
            for c in c0..=c1 {
                let i = g.index(c, r);
                g.blocked[i] = false;
            }
        }
    }

    pub(crate) fn block(g: &mut Grid, c0: u32, r0: u32, c1: u32, r1: u32) {
        for r in r0..=r1 {
            for c in c0..=c1 {
                let i = g.index(c, r);
                g.blocked[i] = true;
            }
        }
    }

    /// Labels of the components of `set` (4- or 8-adjacency), `u32::MAX` off the set.
    fn components(w: usize, h: usize, set: &[bool], eight: bool) -> (Vec<u32>, u32) {
        let mut lab = vec![u32::MAX; w * h];
        let mut n = 0;
        for s in 0..w * h {
            if !set[s] || lab[s] != u32::MAX {
                continue;
            }
            lab[s] = n;
            let mut st = vec![s];
            while let Some(i) = st.pop() {
                let (c, r) = ((i % w) as i64, (i / w) as i64);
                for dr in -1..=1i64 {
                    for dc in -1..=1i64 {
                        if (dr == 0 && dc == 0) || (!eight && dr != 0 && dc != 0) {
                            continue;
                        }
                        let (nc, nr) = (c + dc, r + dr);
                        if nc < 0 || nr < 0 || nc >= w as i64 || nr >= h as i64 {
                            continue;
                        }
                        let j = nr as usize * w + nc as usize;
                        if set[j] && lab[j] == u32::MAX {
                            lab[j] = n;
                            st.push(j);
                        }
                    }
                }
            }
            n += 1;
        }
        (lab, n)
    }

    /// (# 4-components of fg, # 8-components of the background with a ring
    /// of background around the grid).
    fn topology(w: usize, h: usize, fg: &[bool]) -> (u32, u32) {
        let (pw, ph) = (w + 2, h + 2);
        let mut pad_fg = vec![false; pw * ph];
        for r in 0..h {
            for c in 0..w {
                pad_fg[(r + 1) * pw + c + 1] = fg[r * w + c];
            }
        }
        let bg: Vec<bool> = pad_fg.iter().map(|&b| !b).collect();
        (
            components(pw, ph, &pad_fg, false).1,
            components(pw, ph, &bg, true).1,
        )
    }

    #[test]
    fn simple_table_matches_the_local_definition() {
        let t = simple_table();
        for (m, &simple_m) in t.iter().enumerate() {
            // Neighbourhood as a 3×3 picture, centre removed.
            let mut fg = [false; 9];
            for (k, &(dc, dr)) in OFFS.iter().enumerate() {
                fg[((dr + 1) * 3 + dc + 1) as usize] = (m >> k) & 1 == 1;
            }
            // T4: 4-components of foreground neighbours 4-adjacent to the centre.
            let (lab, _) = components(3, 3, &fg, false);
            let mut t4: Vec<u32> = [1usize, 3, 5, 7]
                .iter()
                .filter(|&&i| fg[i])
                .map(|&i| lab[i])
                .collect();
            t4.sort();
            t4.dedup();
            // T8 of the background: 8-components of background neighbours
            // (centre excluded) — all are 8-adjacent to the centre.
            let mut bg: Vec<bool> = fg.iter().map(|&b| !b).collect();
            bg[4] = false;
            let (_, nbg) = components(3, 3, &bg, true);
            let want = t4.len() == 1 && nbg == 1;
            assert_eq!(simple_m, want, "mask {m:08b}");
        }
    }

    #[test]
    fn thinning_keeps_topology_on_random_grids() {
        let simple = simple_table();
        let mut rng = Rng::new(5);
        for case in 0..200 {
            let w = 2 + rng.below(20) as usize;
            let h = 2 + rng.below(20) as usize;
            let dens = [5, 15, 30, 50][case % 4];
            let mut fg: Vec<bool> = (0..w * h).map(|_| rng.below(100) >= dens).collect();
            let anchor: Vec<bool> = (0..w * h).map(|i| fg[i] && rng.below(100) < 3).collect();
            let key: Vec<u64> = (0..w * h).map(|_| rng.below(50)).collect();
            let before = topology(w, h, &fg);
            let d = Dims { w, h };
            thin(&mut fg, d, &key, Some(&anchor), 0, &simple);
            assert_eq!(topology(w, h, &fg), before, "case {case}");
            for i in 0..w * h {
                assert!(!anchor[i] || fg[i], "anchor removed");
                if fg[i] && !anchor[i] {
                    assert!(!simple[d.mask(&fg, i) as usize], "a simple cell is left");
                }
            }
            thin(&mut fg, d, &key, None, u64::MAX, &simple);
            assert_eq!(topology(w, h, &fg), before, "case {case}, pass 2");
        }
    }

    /// Number of connected components of the graph (union–find on nodes).
    fn graph_components(g: &MedialGraph) -> (Vec<usize>, usize) {
        let mut p: Vec<usize> = (0..g.nodes.len()).collect();
        fn find(p: &mut [usize], x: usize) -> usize {
            let mut x = x;
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        for e in &g.edges {
            let (a, b) = (find(&mut p, e.a as usize), find(&mut p, e.b as usize));
            if a != b {
                p[a.max(b)] = a.min(b);
            }
        }
        let roots: Vec<usize> = (0..g.nodes.len()).map(|i| find(&mut p, i)).collect();
        let mut r = roots.clone();
        r.sort();
        r.dedup();
        (roots, r.len())
    }

    pub(crate) fn cycle_rank(g: &MedialGraph) -> i64 {
        g.edges.len() as i64 - g.nodes.len() as i64 + graph_components(g).1 as i64
    }

    /// Every property the module promises, checked independently.
    pub(crate) fn check_invariants(grid: &Grid, ma: &MedialAxis) {
        let (w, h) = (grid.width as usize, grid.height as usize);
        let n = w * h;
        assert_eq!(ma.skeleton.len(), n);
        for i in 0..n {
            assert!(
                !ma.skeleton[i] || !grid.blocked[i],
                "skeleton cell {i} is blocked"
            );
        }
        let g = &ma.graph;
        assert_eq!(ma.edge_cells.len(), g.edges.len());
        assert_eq!(ma.node_cells.len(), g.nodes.len());
        let mut on_edge = vec![false; n];
        assert_eq!(ma.polyline_cells.len(), g.edges.len());
        for (ei, (e, cells)) in g.edges.iter().zip(&ma.edge_cells).enumerate() {
            assert!(cells.len() >= 2, "edge {ei} has fewer than two cells");
            assert_eq!(
                cells[0], ma.node_cells[e.a as usize],
                "edge {ei} does not start at node a"
            );
            assert_eq!(
                *cells.last().unwrap(),
                ma.node_cells[e.b as usize],
                "edge {ei} does not end at node b"
            );
            for (k, &c) in cells.iter().enumerate() {
                assert!(ma.skeleton[c as usize], "edge {ei} leaves the skeleton");
                on_edge[c as usize] = true;
                if k > 0 {
                    let (cc, rr) = grid.coords(c as usize);
                    let (pc, pr) = grid.coords(cells[k - 1] as usize);
                    let step = (pc as i64 - cc as i64).abs() + (pr as i64 - rr as i64).abs();
                    assert_eq!(step, 1, "edge {ei} cells jump at {k}");
                }
            }
            if e.a != e.b {
                // An open edge never repeats a cell.
                let mut s = cells.clone();
                s.sort();
                s.dedup();
                assert_eq!(s.len(), cells.len(), "edge {ei} repeats a cell");
            }
            // The polyline: vertices at the centres of a subsequence of the
            // edge's cells, same ends, 8-neighbour steps, no pinch crossed.
            let vc = &ma.polyline_cells[ei];
            assert_eq!(e.polyline.len(), vc.len());
            assert!(vc.len() >= 2);
            assert_eq!(vc[0], cells[0]);
            assert_eq!(vc.last(), cells.last());
            let mut it = cells.iter();
            for &v in vc {
                assert!(
                    it.any(|&c| c == v),
                    "edge {ei}: polyline cells not a subsequence"
                );
            }
            let mut len = 0.0;
            for (k, &c) in vc.iter().enumerate() {
                let (cc, rr) = grid.coords(c as usize);
                assert_eq!(e.polyline[k], grid.center(cc, rr));
                if k > 0 {
                    let (pc, pr) = grid.coords(vc[k - 1] as usize);
                    let (dc, dr) = (pc.abs_diff(cc), pr.abs_diff(rr));
                    assert!(
                        dc <= 1 && dr <= 1 && dc + dr >= 1,
                        "edge {ei} polyline jumps at {k}"
                    );
                    if dc == 1 && dr == 1 {
                        let pinch = grid.is_blocked(pc as i64, rr as i64)
                            && grid.is_blocked(cc as i64, pr as i64);
                        assert!(!pinch, "edge {ei} crosses a diagonal pinch at {k}");
                    }
                    len += ((dc * dc + dr * dr) as f64).sqrt() * grid.cell_size;
                }
            }
            assert!((e.length - len).abs() < 1e-9);
        }
        for (i, &on) in on_edge.iter().enumerate() {
            assert!(!ma.skeleton[i] || on, "skeleton cell {i} is on no edge");
        }
        for (k, node) in g.nodes.iter().enumerate() {
            let c = ma.node_cells[k] as usize;
            assert!(ma.skeleton[c]);
            let (cc, rr) = grid.coords(c);
            assert_eq!(node.pos, grid.center(cc, rr));
        }
        // One graph component per free component that holds skeleton.
        let free: Vec<bool> = grid.blocked.iter().map(|&b| !b).collect();
        let (flab, _) = components(w, h, &free, false);
        let (roots, _) = graph_components(g);
        let mut root_of_comp = std::collections::HashMap::new();
        for (k, &r) in roots.iter().enumerate() {
            let fc = flab[ma.node_cells[k] as usize];
            let prev = root_of_comp.insert(fc, r);
            assert!(
                prev.is_none() || prev == Some(r),
                "free component {fc} holds two graph components"
            );
        }
        // Thin: no skeleton cell is simple unless it is an end.
        let simple = simple_table();
        let d = Dims { w, h };
        for i in 0..n {
            if ma.skeleton[i] {
                let m = d.mask(&ma.skeleton, i);
                assert!(
                    !simple[m as usize] || deg4(m) <= 1,
                    "skeleton not thin at {:?}",
                    grid.coords(i)
                );
            }
        }
    }

    /// Holes of the free space: obstacle 8-components not touching the border.
    fn holes(grid: &Grid) -> u32 {
        let (w, h) = (grid.width as usize, grid.height as usize);
        let (lab, n) = components(w, h, &grid.blocked, true);
        let mut touches = vec![false; n as usize];
        for i in 0..w * h {
            let (c, r) = (i % w, i / w);
            if grid.blocked[i] && (c == 0 || r == 0 || c == w - 1 || r == h - 1) {
                touches[lab[i] as usize] = true;
            }
        }
        touches.iter().filter(|&&t| !t).count() as u32
    }

    /// Defaults without long-edge splitting, for tests of the graph's shape.
    fn unsplit() -> MaParams {
        MaParams {
            max_edge_length: 0.0,
            ..MaParams::default()
        }
    }

    fn run(grid: &Grid, params: &MaParams) -> MedialAxis {
        let df = distance_transform(grid);
        let ma = medial_axis(grid, &df, params);
        check_invariants(grid, &ma);
        if params.split_loops {
            assert!(
                ma.graph.edges.iter().all(|e| e.a != e.b),
                "closed edge left"
            );
        }
        ma
    }

    #[test]
    fn straight_corridor_is_one_centred_edge() {
        // Free rows 1..=7 (centre row 4), columns 1..=58.
        let g = room(60, 9);
        let ma = run(&g, &unsplit());
        assert_eq!(ma.graph.edges.len(), 1, "{:?}", ma.graph.nodes);
        assert_eq!(ma.graph.nodes.len(), 2);
        assert!(ma.graph.nodes.iter().all(|n| n.kind == NodeKind::End));
        let cells = &ma.edge_cells[0];
        for c in 8..52u32 {
            let i = g.index(c, 4);
            assert!(
                cells.contains(&(i as u32)),
                "centreline cell ({c}, 4) missing"
            );
        }
        for &c in cells {
            let (cc, rr) = g.coords(c as usize);
            if (8..52).contains(&cc) {
                assert_eq!(rr, 4, "off-centre cell ({cc}, {rr})");
            }
        }
    }

    #[test]
    fn pillar_gives_one_loop() {
        let mut g = room(40, 40);
        block(&mut g, 17, 17, 22, 22);
        let ma = run(&g, &MaParams::default());
        assert_eq!(cycle_rank(&ma.graph), 1);
        assert_eq!(graph_components(&ma.graph).1, 1);
    }

    #[test]
    fn k_pillars_give_cycle_rank_k() {
        let mut g = room(90, 50);
        block(&mut g, 10, 10, 19, 19);
        block(&mut g, 40, 20, 49, 35);
        block(&mut g, 70, 8, 75, 40);
        let ma = run(&g, &MaParams::default());
        assert_eq!(cycle_rank(&ma.graph), 3);
        assert_eq!(graph_components(&ma.graph).1, 1);
    }

    #[test]
    fn small_obstacles_are_ignored_unless_asked() {
        let mut g = room(40, 30);
        block(&mut g, 10, 10, 11, 11); // 2×2: small for λ = 2, not for λ = 1
        block(&mut g, 25, 15, 25, 15); // single cell
        let ma = run(&g, &MaParams::from_lambda(2.0));
        assert_eq!(ma.ignored_obstacles, 2);
        assert_eq!(cycle_rank(&ma.graph), 0);
        let ma = run(&g, &MaParams::default());
        assert_eq!(ma.ignored_obstacles, 1);
        assert_eq!(cycle_rank(&ma.graph), 1);
        let keep_all = MaParams {
            min_obstacle: 0.0,
            ..MaParams::default()
        };
        let ma = run(&g, &keep_all);
        assert_eq!(cycle_rank(&ma.graph), 2);
    }

    #[test]
    fn narrow_dead_end_corridors_keep_their_axis() {
        // A room (rows 1..=10) with four one-cell-wide dead-end corridors of
        // length 12 going up from its top wall, and one 2 wide.
        let mut g = Grid::new_free(40, 26, 1.0, [0.0, 0.0]);
        g.blocked.iter_mut().for_each(|b| *b = true);
        for r in 13..25 {
            for c in 1..39 {
                let i = g.index(c, r);
                g.blocked[i] = false;
            }
        }
        let corridors: [(u32, u32); 5] = [(5, 5), (12, 12), (20, 20), (28, 28), (33, 34)];
        for &(c0, c1) in &corridors {
            for r in 1..13 {
                for c in c0..=c1 {
                    let i = g.index(c, r);
                    g.blocked[i] = false;
                }
            }
        }
        let ma = run(&g, &MaParams::default());
        assert_eq!(cycle_rank(&ma.graph), 0);
        for &(c0, c1) in &corridors {
            // The skeleton reaches the corridor's last three rows.
            let reached = (1..4).any(|r| (c0..=c1).any(|c| ma.skeleton[g.index(c, r)]));
            assert!(reached, "corridor at column {c0} lost its axis");
        }
        // Every corridor end is an end node.
        let ends = ma
            .graph
            .nodes
            .iter()
            .filter(|n| n.kind == NodeKind::End)
            .count();
        assert!(ends >= corridors.len());
        // With λ = 2 they carry no ridge, but pass 1 keeps their ends.
        let ma = run(&g, &MaParams::from_lambda(2.0));
        for &(c0, c1) in &corridors {
            let reached = (1..4).any(|r| (c0..=c1).any(|c| ma.skeleton[g.index(c, r)]));
            assert!(reached, "λ = 2: corridor at column {c0} lost its axis");
        }
    }

    #[test]
    fn no_short_spur_survives() {
        // Rooms with bumpy walls: every End–junction edge left must fail
        // both spur rules (the clearance here is the plain distance field,
        // as no obstacle is small enough to be ignored with these grids).
        let mut rng = Rng::new(21);
        for _case in 0..20 {
            let mut g = room(70, 50);
            for _ in 0..30 {
                // Bumps on the walls and pillars of 3×3 or more.
                let c = 1 + rng.below(66) as u32;
                let r = 1 + rng.below(46) as u32;
                let s = 2 + rng.below(3) as u32;
                block(&mut g, c, r, (c + s).min(68), (r + s).min(48));
            }
            let p = unsplit();
            let df = distance_transform(&g);
            let ma = medial_axis(&g, &df, &p);
            check_invariants(&g, &ma);
            if ma.ignored_obstacles > 0 {
                continue;
            }
            let gr = &ma.graph;
            let mut deg = vec![0u32; gr.nodes.len()];
            for e in &gr.edges {
                deg[e.a as usize] += 1;
                deg[e.b as usize] += 1;
            }
            for e in &gr.edges {
                for (j, end) in [(e.a, e.b), (e.b, e.a)] {
                    if deg[j as usize] >= 3
                        && deg[end as usize] == 1
                        && gr.nodes[end as usize].kind == NodeKind::End
                    {
                        let rj = df.dist(ma.node_cells[j as usize] as usize);
                        let re = df.dist(ma.node_cells[end as usize] as usize);
                        assert!(e.length >= p.spur_factor * rj + re, "short spur left");
                        assert!(e.length >= p.spur_taper * (rj - re), "tapering spur left");
                    }
                }
            }
        }
    }

    #[test]
    fn finer_grid_same_topology() {
        // The same room and pillars at cell size 1 and 0.5 (λ in world units).
        let mut g = room(60, 40);
        block(&mut g, 10, 10, 17, 17);
        block(&mut g, 35, 20, 44, 30);
        let mut f = Grid::new_free(120, 80, 0.5, [0.0, 0.0]);
        for r in 0..80 {
            for c in 0..120 {
                let i = f.index(c, r);
                f.blocked[i] = g.blocked[g.index(c / 2, r / 2)];
            }
        }
        let a = run(&g, &MaParams::default());
        let b = run(&f, &MaParams::default());
        assert_eq!(cycle_rank(&a.graph), 2);
        assert_eq!(cycle_rank(&b.graph), 2);
        // Total length of the axis agrees within 15 %.
        let len = |m: &MedialAxis| m.graph.edges.iter().map(|e| e.length).sum::<f64>();
        let (la, lb) = (len(&a), len(&b));
        assert!((la - lb).abs() < 0.15 * la, "{la} vs {lb}");
    }

    #[test]
    fn a_pure_loop_is_split_in_two_open_edges() {
        // Square room, square pillar: the corner spurs taper and go, leaving
        // a loop with no junction.
        let mut g = room(32, 32);
        block(&mut g, 11, 11, 20, 20);
        let ma = run(&g, &unsplit());
        assert_eq!(cycle_rank(&ma.graph), 1);
        assert_eq!(ma.graph.nodes.len(), 2, "{:?}", ma.graph.nodes);
        assert!(ma.graph.nodes.iter().all(|n| n.kind == NodeKind::Loop));
        assert_eq!(ma.graph.edges.len(), 2);
        assert!(ma.graph.edges.iter().all(|e| e.a != e.b));
        // The halves have about equal length.
        let (l0, l1) = (ma.graph.edges[0].length, ma.graph.edges[1].length);
        assert!((l0 - l1).abs() <= 2.0, "{l0} vs {l1}");
        let one = MaParams {
            split_loops: false,
            ..unsplit()
        };
        let ma = run(&g, &one);
        assert_eq!(ma.graph.nodes.len(), 1);
        assert_eq!(ma.graph.edges.len(), 1);
        let e = &ma.graph.edges[0];
        assert_eq!(e.a, e.b);
        assert_eq!(e.polyline.first(), e.polyline.last());
    }

    #[test]
    fn a_loop_through_one_junction_is_split_too() {
        // A pillar in a room with a long dead-end corridor: the loop around
        // the pillar starts and ends at the corridor's junction.
        let mut g = Grid::new_free(60, 32, 1.0, [0.0, 0.0]);
        g.blocked.iter_mut().for_each(|b| *b = true);
        block_free(&mut g, 1, 1, 30, 30);
        block(&mut g, 11, 11, 20, 20);
        block_free(&mut g, 31, 14, 58, 16);
        let ma = run(&g, &unsplit());
        assert_eq!(cycle_rank(&ma.graph), 1);
        let one = MaParams {
            split_loops: false,
            ..unsplit()
        };
        let closed = run(&g, &one);
        assert!(closed.graph.edges.iter().any(|e| e.a == e.b));
        assert_eq!(ma.graph.edges.len(), closed.graph.edges.len() + 1);
    }

    #[test]
    fn long_edges_split_on_request() {
        let g = room(60, 9);
        let p = MaParams {
            max_edge_length: 10.0,
            ..MaParams::default()
        };
        let whole = run(&g, &unsplit());
        let ma = run(&g, &p);
        let total = |m: &MedialAxis| m.graph.edges.iter().map(|e| e.length).sum::<f64>();
        assert!(ma.graph.edges.len() >= (whole.graph.edges[0].length / 10.0).ceil() as usize);
        assert!(ma.graph.edges.iter().all(|e| e.length <= 10.0 + 2.0));
        assert!((total(&ma) - total(&whole)).abs() < 2.0 * ma.graph.edges.len() as f64);
        assert_eq!(cycle_rank(&ma.graph), 0);
        // Loops keep their cycle rank.
        let mut g = room(40, 40);
        block(&mut g, 17, 17, 22, 22);
        let ma = run(&g, &p);
        assert_eq!(cycle_rank(&ma.graph), 1);
        assert!(ma.graph.edges.iter().all(|e| e.length <= 12.0));
    }

    #[test]
    fn separate_rooms_give_separate_components() {
        let mut g = room(60, 30);
        block(&mut g, 30, 0, 31, 29); // a full wall
        let ma = run(&g, &MaParams::default());
        assert_eq!(graph_components(&ma.graph).1, 2);
        assert_eq!(cycle_rank(&ma.graph), 0);
    }

    #[test]
    fn random_maps_keep_invariants_and_topology() {
        let mut rng = Rng::new(9);
        for case in 0..60 {
            let w = 10 + rng.below(50) as u32;
            let h = 10 + rng.below(50) as u32;
            let mut g = Grid::new_free(w, h, 1.0, [0.0, 0.0]);
            // Random rectangles.
            for _ in 0..(1 + rng.below(12)) {
                let c0 = rng.below(w as u64) as u32;
                let r0 = rng.below(h as u64) as u32;
                let c1 = (c0 + rng.below(8) as u32).min(w - 1);
                let r1 = (r0 + rng.below(8) as u32).min(h - 1);
                block(&mut g, c0, r0, c1, r1);
            }
            let keep_all = MaParams {
                min_obstacle: 0.0,
                ..MaParams::from_lambda([0.0, 1.0, 2.0, 3.5][case % 4])
            };
            let ma = run(&g, &keep_all);
            assert_eq!(cycle_rank(&ma.graph), holes(&g) as i64, "case {case}");
            let split = MaParams {
                max_edge_length: 4.0,
                ..MaParams::default()
            };
            let ma3 = run(&g, &split);
            assert_eq!(
                cycle_rank(&ma3.graph),
                holes(&g) as i64 - ma3.ignored_obstacles as i64,
                "case {case}, split"
            );
            let ma2 = run(&g, &MaParams::default());
            assert_eq!(
                cycle_rank(&ma2.graph),
                holes(&g) as i64 - ma2.ignored_obstacles as i64,
                "case {case}"
            );
        }
    }

    #[test]
    fn deterministic_and_no_panic_on_odd_input() {
        let mut g = room(50, 40);
        block(&mut g, 20, 10, 30, 20);
        let df = distance_transform(&g);
        let p = MaParams::default();
        assert_eq!(medial_axis(&g, &df, &p), medial_axis(&g, &df, &p));
        // NaN parameters fall back to defaults; a stale field is recomputed.
        let bad = MaParams {
            lambda: f64::NAN,
            min_obstacle: -1.0,
            spur_factor: f64::INFINITY,
            spur_taper: -0.5,
            split_loops: true,
            max_edge_length: f64::NAN,
        };
        assert!(bad.validate().is_err());
        assert_eq!(medial_axis(&g, &df, &bad), medial_axis(&g, &df, &p));
        let other = distance_transform(&room(3, 3));
        assert_eq!(medial_axis(&g, &other, &p), medial_axis(&g, &df, &p));
        // Empty and all-blocked grids.
        let e = Grid::new_free(0, 0, 1.0, [0.0, 0.0]);
        assert!(
            medial_axis(&e, &distance_transform(&e), &p)
                .graph
                .edges
                .is_empty()
        );
        let mut full = Grid::new_free(5, 5, 1.0, [0.0, 0.0]);
        full.blocked.iter_mut().for_each(|b| *b = true);
        let ma = medial_axis(&full, &distance_transform(&full), &p);
        assert!(ma.graph.nodes.is_empty() && ma.skeleton.iter().all(|&s| !s));
    }
}
