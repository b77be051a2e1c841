//! Compiler benchmarks: per-phase median times over repeated compiles, grids
//! scaled by nearest neighbour, and the fitted time-vs-size exponent.
//!
//! In: maps and [`CompileParams`]. Out: [`BenchResult`]s (medians in
//! seconds) — never used by the compile itself.
use crate::compile::{CompileError, compile};
use crate::map::{Grid, Map};
use crate::model::{CompileParams, CompileStats};
use std::time::Instant;

/// Medians of one map's repeated compiles.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchResult {
    /// Map name.
    pub name: String,
    /// Grid size. [Unit: cells]
    pub width: u32,
    /// See `width`.
    pub height: u32,
    /// Free cells. [Unit: cells]
    pub free_cells: u64,
    /// Threads used (`None` = rayon's default).
    pub threads: Option<usize>,
    /// Compiles timed.
    pub repeat: usize,
    /// Median wall time of each phase. [Unit: s]
    pub phases: Vec<(String, f64)>,
    /// Median wall time of the whole compile. [Unit: s]
    pub total: f64,
    /// Median CPU time (user + system, all threads) of one compile, when the
    /// OS reports it (Linux `/proc/self/stat`). Unlike wall time it hardly
    /// changes when other processes share the cores. [Unit: s]
    pub cpu: Option<f64>,
    /// Statistics of the last compile.
    pub stats: CompileStats,
}

/// The median of `v` (mean of the middle two for an even count; 0 if empty).
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Compile `map` `repeat` times (at least once) and take medians.
pub fn bench_map(
    map: &Map,
    params: &CompileParams,
    repeat: usize,
) -> Result<BenchResult, CompileError> {
    let repeat = repeat.max(1);
    let mut totals = Vec::new();
    let mut cpus = Vec::new();
    let mut per_phase: Vec<(String, Vec<f64>)> = Vec::new();
    let mut last = None;
    for _ in 0..repeat {
        let t = Instant::now();
        let c0 = cpu_seconds();
        let c = compile(map, params)?;
        totals.push(t.elapsed().as_secs_f64());
        if let (Some(a), Some(b)) = (c0, cpu_seconds()) {
            cpus.push(b - a);
        }
        for (i, (name, d)) in c.stats.phases.iter().enumerate() {
            if per_phase.len() <= i {
                per_phase.push((name.clone(), Vec::new()));
            }
            per_phase[i].1.push(d.as_secs_f64());
        }
        last = Some(c.stats);
    }
    let stats = last.unwrap_or_default();
    Ok(BenchResult {
        name: map.name.clone(),
        width: map.grid.width,
        height: map.grid.height,
        free_cells: stats.free_cells,
        threads: params.threads,
        repeat,
        phases: per_phase
            .into_iter()
            .map(|(n, mut v)| (n, median(&mut v)))
            .collect(),
        total: median(&mut totals),
        cpu: if cpus.len() == repeat {
            Some(median(&mut cpus))
        } else {
            None
        },
        stats,
    })
}

/// CPU time used so far by this process (user + system), from
/// `/proc/self/stat` (clock ticks at the Linux USER_HZ of 100). `None`
/// elsewhere. [Unit: s]
pub fn cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesized command name; utime, stime are 14, 15.
    let rest = &s[s.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ut: f64 = f.get(11)?.parse().ok()?;
    let st: f64 = f.get(12)?.parse().ok()?;
    Some((ut + st) / 100.0)
}

/// `grid` resampled to `w × h` cells by nearest neighbour (cell size kept, so
/// the world grows or shrinks with the grid).
pub fn scale_grid(grid: &Grid, w: u32, h: u32) -> Grid {
    let mut out = Grid::new_free(w, h, grid.cell_size, grid.origin);
    for r in 0..h {
        let sr = ((r as u64 * grid.height as u64) / h.max(1) as u64) as u32;
        for c in 0..w {
            let sc = ((c as u64 * grid.width as u64) / w.max(1) as u64) as u32;
            out.blocked[r as usize * w as usize + c as usize] = grid.blocked[grid.index(sc, sr)];
        }
    }
    out
}

/// Least-squares slope of `ln y` against `ln x`: the exponent `k` of
/// `y ≈ a·x^k`. `None` with fewer than two usable points.
pub fn fit_exponent(points: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx == 0.0 { None } else { Some(sxy / sxx) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponent_and_median() {
        let pts: Vec<(f64, f64)> = [1.0, 2.0, 4.0, 8.0]
            .iter()
            .map(|&x: &f64| (x, 3.0 * x.powf(1.5)))
            .collect();
        assert!((fit_exponent(&pts).unwrap() - 1.5).abs() < 1e-9);
        assert_eq!(fit_exponent(&[(1.0, 1.0)]), None);
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
    }

    #[test]
    fn scaling_is_nearest_neighbour() {
        let mut g = Grid::new_free(2, 2, 1.0, [0.0, 0.0]);
        g.blocked[1] = true;
        let s = scale_grid(&g, 4, 4);
        assert_eq!(s.blocked.iter().filter(|b| **b).count(), 4);
        assert!(s.blocked[2] && s.blocked[3] && s.blocked[6] && s.blocked[7]);
        assert_eq!(scale_grid(&s, 2, 2), g);
    }
}
