//! The compile pipeline: map → distance transform → approximate medial axis →
//! retraction regions → one MTR per edge (parallel) → coverage pass →
//! dominated-MTR removal → overlaps and statistics.
//!
//! In: a [`Map`] and [`CompileParams`]. Out: a complete [`Compiled`] (graph,
//! MTRs with `cum_length`, overlaps, stats with phase timings, params,
//! source hash), or a [`CompileError`] naming what is wrong.
//!
//! Invariants: everything but `stats.phases` (wall times) is a function of the
//! map and the parameters only — the same whatever `params.threads` is (edges
//! are independent, results are collected in edge order, the coverage pass
//! works in rounds whose results depend only on the state at the round's
//! start); no MTR is a subset of another; every MTR cell sees one interval of
//! its path at the sampling resolution of [`crate::expand`].
//!
//! **Coverage pass.** Expansion only searches where Observation 5.2 points, so
//! it can stop short. Afterwards, in rounds: every uncovered free cell that is
//! 4-adjacent to a cell of MTR m is tested against *all* samples of m's path
//! ([`expand::full_interval`]); it joins every such m of which it sees exactly
//! one run. Rounds repeat until nothing joins. What stays uncovered is counted
//! in [`Diagnostics`]: cells of free components that have no medial-axis
//! edge, and cells that see every neighbouring MTR's path in several pieces or
//! not at all (see `docs/design/mtr.md`).
use crate::distance::distance_transform;
use crate::expand::{self, EdgeCounts, Path, Scratch};
use crate::map::Map;
use crate::medial_axis::{MaParams, MaParamsError, medial_axis};
use crate::model::{CompileParams, CompileStats, Compiled, Mtr, MtrCell};
use crate::prune;
use crate::visibility::Visibility;
use core::sync::atomic::{AtomicU64, Ordering};
use core::time::Duration;
use rayon::prelude::*;
use std::time::Instant;

/// Why a compile failed.
#[derive(Debug, thiserror::Error)]
pub enum CompileError {
    /// The map has no free cell at all. (What to try depends on the input
    /// kind; the command line adds it.)
    #[error("map `{0}` has no free cells: nothing to compile")]
    NoFreeCells(String),
    /// The grid's fields disagree with each other.
    #[error("map `{name}`: malformed grid: {what}")]
    BadGrid {
        /// Map name.
        name: String,
        /// What is wrong.
        what: String,
    },
    /// A medial-axis parameter is out of range.
    #[error("bad compile parameter: {0}")]
    BadParams(#[from] MaParamsError),
    /// `threads` was 0 or the pool could not start.
    #[error("cannot start {0} worker threads: {1}")]
    Threads(usize, String),
}

/// Supporting paths are at most this long: longer medial-axis edges are cut
/// into equal pieces, each with its own MTR. [Unit: cells of arc length]
/// Bounds the samples per path, so the per-cell work of the one-interval test
/// is bounded and the compile time grows linearly with the free cells.
pub const MAX_PATH_CELLS: f64 = 32.0;
/// Deepest halving of an edge in the split pass (pieces of 1/2^k of it).
pub const MAX_SPLIT_LEVELS: u32 = 10;
/// The split pass makes no piece shorter than this. [Unit: cells]
///
/// One cell: in corridors one cell wide (mazes) and around small blocks a
/// cell sees a bend of its edge's path in pieces, and only pieces about a
/// cell long are seen whole (`maze512-1-0`: 98.40 % covered with a floor
/// of 6 cells and 6 levels, 99.91 % with 1 and 10; the files 7 % larger).
/// Pieces are made only where cells are left uncovered, so a fully covered
/// map compiles as before.
pub const MIN_PIECE_CELLS: f64 = 1.0;

/// One MTR to build: the part `lo..hi` (fractions of arc length) of an edge.
#[derive(Clone, Copy, Debug)]
struct Job {
    edge: u32,
    lo: f64,
    hi: f64,
}

/// Arc-length fraction of each skeleton cell of an edge: that of the closest
/// point of the polyline to the cell centre, searched a few segments ahead of
/// the previous cell's (the cells are in path order).
fn skeleton_fractions(map: &Map, path: &Path, cells: &[u32]) -> Vec<f64> {
    let g = &map.grid;
    let mut out = Vec::with_capacity(cells.len());
    let n = path.pts.len();
    let mut seg = 0usize;
    for &c in cells {
        if n < 2 || path.length <= 0.0 {
            out.push(0.0);
            continue;
        }
        let (x, y) = g.coords(c as usize);
        let p = g.center(x, y);
        let mut best = (f64::INFINITY, seg, 0.0);
        for s in seg..(seg + 8).min(n - 1) {
            let (a, b) = (path.pts[s], path.pts[s + 1]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let l2 = d[0] * d[0] + d[1] * d[1];
            let t = if l2 > 0.0 {
                (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let q = [a[0] + t * d[0] - p[0], a[1] + t * d[1] - p[1]];
            let dist = q[0] * q[0] + q[1] * q[1];
            if dist < best.0 {
                best = (dist, s, t);
            }
        }
        seg = best.1;
        let len = path.cum[seg] + best.2 * (path.cum[seg + 1] - path.cum[seg]);
        out.push((len / path.length).clamp(0.0, 1.0));
    }
    out
}

/// Extra counts of one compile, beyond [`CompileStats`].
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Diagnostics {
    /// Cells of retraction regions over all edges. [Unit: cells]
    pub region_cells: u64,
    /// Of those, cells left out of their own edge's MTR (two pieces or none).
    pub region_left_out: u64,
    /// Cells added by the coverage pass. [Unit: cells]
    pub coverage_added: u64,
    /// Rounds of the coverage pass.
    pub coverage_rounds: u64,
    /// Uncovered free cells whose free component has no medial-axis edge.
    pub uncovered_no_edge: u64,
    /// Uncovered free cells next to an MTR but seeing its path in pieces or
    /// not at all. [Unit: cells]
    pub uncovered_pieces: u64,
    /// Uncovered free cells not next to any MTR (enclosed by uncovered cells).
    pub uncovered_other: u64,
    /// Empty MTRs removed (edges whose own cells see nothing of them).
    pub empty_removed: u64,
    /// Extra MTRs built on pieces of edges by the split pass.
    pub split_mtrs: u64,
    /// Line-of-sight tests made by expansion and the coverage pass.
    pub los_tests: u64,
}

/// Compile without progress reports.
pub fn compile(map: &Map, params: &CompileParams) -> Result<Compiled, CompileError> {
    compile_with_progress(map, params, &|_, _, _| {})
}

/// Compile, calling `progress(phase, done, total)` as phases advance (from
/// worker threads too).
pub fn compile_with_progress(
    map: &Map,
    params: &CompileParams,
    progress: &(dyn Fn(&str, u64, u64) + Sync),
) -> Result<Compiled, CompileError> {
    compile_detailed(map, params, progress).map(|(c, _)| c)
}

/// Compile and also return the [`Diagnostics`].
pub fn compile_detailed(
    map: &Map,
    params: &CompileParams,
    progress: &(dyn Fn(&str, u64, u64) + Sync),
) -> Result<(Compiled, Diagnostics), CompileError> {
    let g = &map.grid;
    let bad = |what: String| CompileError::BadGrid {
        name: map.name.clone(),
        what,
    };
    if g.blocked.len() != g.width as usize * g.height as usize {
        return Err(bad(format!(
            "{}×{} cells but {} occupancy values",
            g.width,
            g.height,
            g.blocked.len()
        )));
    }
    if !(g.cell_size.is_finite() && g.cell_size > 0.0) {
        return Err(bad(format!(
            "cell size {} is not a positive number",
            g.cell_size
        )));
    }
    if !(g.origin[0].is_finite() && g.origin[1].is_finite()) {
        return Err(bad(format!("origin {:?} is not finite", g.origin)));
    }
    if g.len() >= u32::MAX as usize {
        return Err(bad(format!(
            "{} cells do not fit 32-bit cell indices",
            g.len()
        )));
    }
    let ma_params = MaParams::from_lambda(params.lambda);
    ma_params.validate()?;
    let free_cells = g.free_count() as u64;
    if free_cells == 0 {
        return Err(CompileError::NoFreeCells(map.name.clone()));
    }
    let pool = match params.threads {
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| CompileError::Threads(n, e.to_string()))
                .and_then(|p| {
                    if n == 0 {
                        Err(CompileError::Threads(0, "need at least 1".into()))
                    } else {
                        Ok(p)
                    }
                })?,
        ),
        None => None,
    };
    let run = || pipeline(map, params, &ma_params, progress);
    Ok(match pool {
        Some(p) => p.install(run),
        None => run(),
    })
}

fn pipeline(
    map: &Map,
    params: &CompileParams,
    ma_params: &MaParams,
    progress: &(dyn Fn(&str, u64, u64) + Sync),
) -> (Compiled, Diagnostics) {
    let g = &map.grid;
    let mut phases: Vec<(String, Duration)> = Vec::new();
    let mut diag = Diagnostics::default();
    let mut clock = Instant::now();
    let mut lap = |name: &str, phases: &mut Vec<(String, Duration)>| {
        let now = Instant::now();
        phases.push((name.to_string(), now - clock));
        clock = now;
    };

    progress("distance", 0, 1);
    let df = distance_transform(g);
    lap("distance", &mut phases);
    progress("distance", 1, 1);

    progress("medial axis", 0, 1);
    let ma = medial_axis(g, &df, ma_params);
    drop(df);
    lap("medial axis", &mut phases);
    progress("medial axis", 1, 1);

    let vis = Visibility::for_map(map);
    let ret = expand::retraction(g, &ma.edge_cells);
    lap("retraction", &mut phases);

    let n_edges = ma.graph.edges.len();
    let edge_paths: Vec<Path> = ma
        .graph
        .edges
        .iter()
        .map(|e| Path::new(&e.polyline))
        .collect();
    // Arc-length fraction along its edge of every skeleton cell of the edge.
    let cell_frac: Vec<Vec<f64>> = (0..n_edges)
        .map(|e| skeleton_fractions(map, &edge_paths[e], &ma.edge_cells[e]))
        .collect();
    let frac_of = |c: usize| -> f64 {
        let e = ret.label[c] as usize;
        cell_frac[e]
            .get(ret.source[c] as usize)
            .copied()
            .unwrap_or(0.0)
    };

    // Level 0: one job per edge, the whole edge.
    // Level 0: every edge cut into pieces of at most MAX_PATH_CELLS.
    let base_pieces: Vec<u32> = edge_paths
        .iter()
        .map(|p| ((p.length / (MAX_PATH_CELLS * g.cell_size)).ceil() as u32).clamp(1, 1 << 20))
        .collect();
    let mut jobs: Vec<Job> = Vec::new();
    for (e, &n) in base_pieces.iter().enumerate() {
        for j in 0..n {
            jobs.push(Job {
                edge: e as u32,
                lo: j as f64 / n as f64,
                hi: (j + 1) as f64 / n as f64,
            });
        }
    }
    let mut cells: Vec<Vec<MtrCell>> = Vec::new();
    let mut paths: Vec<Path> = Vec::new();
    let mut edge_of: Vec<u32> = Vec::new();
    let done = AtomicU64::new(0);
    let mut level = 0u32;
    // The MTR phase's three parts, summed over the split levels.
    let (mut t_expand, mut t_cover, mut t_split) = (Duration::ZERO, Duration::ZERO, Duration::ZERO);
    loop {
        let t0 = Instant::now();
        let total = jobs.len() as u64;
        progress("mtrs", 0, total);
        done.store(0, Ordering::Relaxed);
        let results: Vec<(Path, Vec<MtrCell>, EdgeCounts)> = jobs
            .par_iter()
            .map_init(
                || Scratch::new(g.len()),
                |sc, job| {
                    let e = job.edge as usize;
                    let whole = job.lo == 0.0 && job.hi == 1.0;
                    let path = if whole {
                        edge_paths[e].clone()
                    } else {
                        Path::new(&edge_paths[e].sub(job.lo, job.hi))
                    };
                    let seeds: Vec<u32> = ma.edge_cells[e]
                        .iter()
                        .zip(&cell_frac[e])
                        .filter(|(_, f)| whole || (**f >= job.lo && **f <= job.hi))
                        .map(|(c, _)| *c)
                        .collect();
                    let in_region = |c: u32| {
                        ret.label[c as usize] == job.edge
                            && (whole || {
                                let f = frac_of(c as usize);
                                f >= job.lo && f <= job.hi
                            })
                    };
                    let (cs, k) = expand::expand_edge(g, &vis, &path.pts, &seeds, &in_region, sc);
                    let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                    progress("mtrs", d, total);
                    (path, cs, k)
                },
            )
            .collect();
        for (job, (p, c, k)) in jobs.iter().zip(results) {
            diag.los_tests += k.los_tests;
            paths.push(p);
            cells.push(c);
            edge_of.push(job.edge);
        }
        if level == 0 {
            let mut own = vec![false; g.len()];
            for (cs, &e) in cells.iter().zip(&edge_of) {
                for c in cs {
                    if ret.label[c.cell as usize] == e {
                        own[c.cell as usize] = true;
                    }
                }
            }
            for (c, &l) in ret.label.iter().enumerate() {
                if l != u32::MAX {
                    diag.region_cells += 1;
                    if !own[c] {
                        diag.region_left_out += 1;
                    }
                }
            }
        }
        let t1 = Instant::now();
        coverage_pass(map, &vis, &paths, &mut cells, &mut diag, progress);
        let t2 = Instant::now();
        (t_expand, t_cover) = (t_expand + (t1 - t0), t_cover + (t2 - t1));
        // Split pass: an edge that leaves cells of its own retraction region
        // uncovered gets MTRs on halves, quarters, ... of its path, only for
        // the pieces whose part of the region holds an uncovered cell.
        level += 1;
        if level > MAX_SPLIT_LEVELS {
            break;
        }
        let mut covered = vec![false; g.len()];
        for cs in &cells {
            for c in cs {
                covered[c.cell as usize] = true;
            }
        }
        let mut want: Vec<(u32, u32)> = Vec::new();
        #[allow(clippy::needless_range_loop)] // c indexes three arrays and is a cell id
        for c in 0..g.len() {
            if g.blocked[c] || covered[c] || ret.label[c] == u32::MAX {
                continue;
            }
            let e = ret.label[c];
            let pieces = base_pieces[e as usize] << level;
            if edge_paths[e as usize].length / (pieces as f64) < MIN_PIECE_CELLS * g.cell_size {
                continue;
            }
            let j = ((frac_of(c) * pieces as f64) as u32).min(pieces - 1);
            want.push((e, j));
        }
        want.sort_unstable();
        want.dedup();
        if want.is_empty() {
            break;
        }
        jobs = want
            .into_iter()
            .map(|(e, j)| {
                let pieces = (base_pieces[e as usize] << level) as f64;
                Job {
                    edge: e,
                    lo: j as f64 / pieces,
                    hi: (j + 1) as f64 / pieces,
                }
            })
            .collect();
        diag.split_mtrs += jobs.len() as u64;
        t_split += t2.elapsed();
    }
    lap("mtrs", &mut phases);
    // Told apart (the laps still sum to the compile's time): the expansion
    // of every job, the coverage passes, and the split levels' bookkeeping
    // (with the last round's, which ends the loop).
    if let Some((_, d)) = phases.pop() {
        let rest = d.saturating_sub(t_expand + t_cover + t_split);
        phases.push(("mtrs: expansion".into(), t_expand));
        phases.push(("mtrs: coverage".into(), t_cover));
        phases.push(("mtrs: splits".into(), t_split + rest));
    }

    explain_uncovered(map, &ret.label, &cells, &mut diag);
    let ids: Vec<Vec<u32>> = cells
        .iter()
        .map(|cs| cs.iter().map(|c| c.cell).collect())
        .collect();
    let keep = prune::dominated(&ids, g.len());
    diag.empty_removed = ids.iter().filter(|c| c.is_empty()).count() as u64;
    let mut mtrs = Vec::new();
    for (e, (cs, k)) in cells.into_iter().zip(&keep).enumerate() {
        if !*k {
            continue;
        }
        let p = &paths[e];
        mtrs.push(Mtr {
            id: mtrs.len() as u32,
            edge: edge_of[e],
            path: p.pts.clone(),
            cum_length: p.cum.clone(),
            length: p.length,
            cells: cs,
        });
    }
    lap("prune", &mut phases);
    let kept_ids: Vec<Vec<u32>> = mtrs
        .iter()
        .map(|m| m.cells.iter().map(|c| c.cell).collect())
        .collect();
    let overlaps = prune::overlaps(&kept_ids, g.len());
    let mut covered = vec![false; g.len()];
    for m in &kept_ids {
        for &c in m {
            covered[c as usize] = true;
        }
    }
    lap("overlaps", &mut phases);

    let stats = CompileStats {
        cells: g.len() as u64,
        free_cells: g.free_count() as u64,
        ma_nodes: ma.graph.nodes.len() as u64,
        ma_edges: n_edges as u64,
        mtrs_before_pruning: ids.len() as u64,
        dominated_removed: (ids.len() - mtrs.len()) as u64,
        covered_cells: covered.iter().filter(|c| **c).count() as u64,
        entries: kept_ids.iter().map(|m| m.len() as u64).sum(),
        phases,
    };
    let compiled = Compiled {
        name: map.name.clone(),
        grid: g.clone(),
        graph: ma.graph,
        mtrs,
        overlaps,
        stats,
        params: params.clone(),
        source_hash: map.source_hash,
    };
    (compiled, diag)
}

/// The coverage pass of the module docs. Keeps each MTR's cells sorted.
fn coverage_pass(
    map: &Map,
    vis: &Visibility,
    paths: &[Path],
    cells: &mut [Vec<MtrCell>],
    diag: &mut Diagnostics,
    progress: &(dyn Fn(&str, u64, u64) + Sync),
) {
    let g = &map.grid;
    let spacing = expand::SAMPLE_SPACING_CELLS * g.cell_size;
    // Cell → MTRs holding it.
    let mut owners: Vec<Vec<u32>> = vec![Vec::new(); g.len()];
    for (m, cs) in cells.iter().enumerate() {
        for c in cs {
            owners[c.cell as usize].push(m as u32);
        }
    }
    // A (cell, MTR) pair is tried once: failures are remembered.
    let mut tried: std::collections::BTreeSet<(u32, u32)> = Default::default();
    let mut added_total = 0u64;
    loop {
        // Candidates: uncovered free cells with their neighbouring MTRs.
        let mut cand: Vec<(u32, u32)> = Vec::new();
        for c in 0..g.len() as u32 {
            if g.blocked[c as usize] || !owners[c as usize].is_empty() {
                continue;
            }
            let mut ms: Vec<u32> = expand::neighbours4(g, c)
                .flat_map(|n| owners[n as usize].iter().copied())
                .collect();
            ms.sort_unstable();
            ms.dedup();
            for m in ms {
                if !tried.contains(&(c, m)) {
                    cand.push((c, m));
                }
            }
        }
        if cand.is_empty() {
            break;
        }
        diag.coverage_rounds += 1;
        progress("coverage", diag.coverage_rounds, 0);
        let results: Vec<Option<(f64, f64)>> = cand
            .par_iter()
            .map(|&(c, m)| {
                let (x, y) = g.coords(c as usize);
                expand::full_interval(vis, &paths[m as usize], spacing, g.center(x, y))
            })
            .collect();
        let mut newly: Vec<(u32, MtrCell)> = Vec::new();
        for (&(c, m), r) in cand.iter().zip(results) {
            tried.insert((c, m));
            if let Some((s, t)) = r {
                newly.push((m, MtrCell { cell: c, s, t }));
            }
        }
        if newly.is_empty() {
            break;
        }
        for (m, mc) in newly {
            owners[mc.cell as usize].push(m);
            let v = &mut cells[m as usize];
            let at = v.partition_point(|x| x.cell < mc.cell);
            v.insert(at, mc);
            added_total += 1;
        }
    }
    diag.coverage_added += added_total;
}

/// Counts the uncovered free cells by reason (see [`Diagnostics`]).
fn explain_uncovered(map: &Map, label: &[u32], cells: &[Vec<MtrCell>], diag: &mut Diagnostics) {
    let g = &map.grid;
    let mut owners = vec![false; g.len()];
    for cs in cells {
        for c in cs {
            owners[c.cell as usize] = true;
        }
    }
    for c in 0..g.len() {
        if g.blocked[c] || owners[c] {
            continue;
        }
        if label[c] == u32::MAX {
            diag.uncovered_no_edge += 1;
        } else if expand::neighbours4(g, c as u32).any(|n| owners[n as usize]) {
            diag.uncovered_pieces += 1;
        } else {
            diag.uncovered_other += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Grid;

    fn map(rows: &[&str]) -> Map {
        Map {
            name: "t".into(),
            grid: Grid::from_ascii(rows),
            polygons: None,
            source_hash: 7,
        }
    }

    #[test]
    fn errors() {
        let m = map(&["@@", "@@"]);
        assert!(matches!(
            compile(&m, &CompileParams::default()),
            Err(CompileError::NoFreeCells(_))
        ));
        let m = map(&["..", ".."]);
        let p = CompileParams {
            lambda: f64::NAN,
            threads: None,
        };
        assert!(matches!(compile(&m, &p), Err(CompileError::BadParams(_))));
        let p = CompileParams {
            lambda: 1.0,
            threads: Some(0),
        };
        assert!(compile(&m, &p).is_err());
        let mut m = map(&["..", ".."]);
        m.grid.blocked.pop();
        assert!(matches!(
            compile(&m, &CompileParams::default()),
            Err(CompileError::BadGrid { .. })
        ));
    }

    #[test]
    fn room_with_pillars() {
        let m = map(&[
            "@@@@@@@@@@@@@@@@@@@@",
            "@..................@",
            "@..................@",
            "@....@@......@@....@",
            "@....@@......@@....@",
            "@..................@",
            "@..................@",
            "@........@@........@",
            "@..................@",
            "@@@@@@@@@@@@@@@@@@@@",
        ]);
        let p1 = CompileParams {
            lambda: 1.0,
            threads: Some(1),
        };
        let p2 = CompileParams {
            lambda: 1.0,
            threads: Some(2),
        };
        let (a, d) = compile_detailed(&m, &p1, &|_, _, _| {}).unwrap();
        let (mut b, _) = compile_detailed(&m, &p2, &|_, _, _| {}).unwrap();
        b.stats.phases = a.stats.phases.clone();
        b.params = a.params.clone();
        assert_eq!(a, b);
        assert!(!a.mtrs.is_empty());
        assert!(a.stats.coverage() > 0.9, "{:?} {d:?}", a.stats);
        for m in &a.mtrs {
            assert_eq!(m.cum_length.len(), m.path.len());
            assert!(m.cells.windows(2).all(|w| w[0].cell < w[1].cell));
        }
    }
}
