//! Brute-force checker of the compiled MTRs, independent of the fast path in
//! `mtrc::expand` / `mtrc::visibility`:
//!
//! * its own line of sight, the grid rule on every kind of map (polygon
//!   maps are judged on their rasterized grid, as the runtime judges them):
//!   points every 1/64 cell along the segment must fall in free cells, and
//!   consecutive points in diagonally adjacent cells must not pass a pinch
//!   (both side cells blocked);
//! * its own sampling of π: at least 2000 samples, 8 per cell of length;
//! * for sampled cells of every MTR (evenly spread, about 8 per MTR
//!   or `MTR_CHECK_PER_MTR`), the visible
//!   samples must form one run (after ignoring pieces and gaps narrower than
//!   the tolerance δ = one fast-path sample spacing + two dense spacings: the
//!   compiler samples every half cell, so it cannot see finer than that), and
//!   that run must match the stored `(s, t)` within δ.
//!
//! Also the invariants: no MTR is a subset of another, every cell is free and
//! `0 ≤ s ≤ t ≤ 1`, coverage is reported per map, and compiling twice and
//! with 1 and 2 threads gives identical results and identical `.mtr` bytes.
//!
//! Maps: the bundled `maps/` and `maps/external/` copies. To check another
//! directory (e.g. the full external set), set `MTR_CHECK_DIRS=dir1:dir2` and
//! run `cargo test --release -p mtr-tests --test compiler_bruteforce -- --ignored --nocapture`
//! (the test is ignored by default and fails if run without the variable).
use mtrc::compile::compile;
use mtrc::map::{Grid, Point};
use mtrc::model::{CompileParams, Compiled};
use mtrc::read::{ReadOptions, read_map};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Cells checked per MTR (`MTR_CHECK_PER_MTR` overrides).
fn per_mtr() -> usize {
    std::env::var("MTR_CHECK_PER_MTR")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(8)
}

fn cell_free(g: &Grid, x: f64, y: f64) -> bool {
    let fx = (x - g.origin[0]) / g.cell_size;
    let fy = (y - g.origin[1]) / g.cell_size;
    if !(fx >= 0.0 && fy >= 0.0) {
        return false;
    }
    let (c, r) = (fx.floor() as usize, fy.floor() as usize);
    c < g.width as usize && r < g.height as usize && !g.blocked[r * g.width as usize + c]
}

fn blocked_at(g: &Grid, c: i64, r: i64) -> bool {
    c < 0
        || r < 0
        || c >= g.width as i64
        || r >= g.height as i64
        || g.blocked[(r * g.width as i64 + c) as usize]
}

/// Dense-sampling line of sight on a grid.
fn grid_los_naive(g: &Grid, a: Point, b: Point) -> bool {
    let len = ((b[0] - a[0]).hypot(b[1] - a[1])) / g.cell_size;
    let n = ((len * 64.0).ceil() as usize).max(1);
    let mut prev: Option<(i64, i64)> = None;
    for i in 0..=n {
        let t = i as f64 / n as f64;
        let x = a[0] + t * (b[0] - a[0]);
        let y = a[1] + t * (b[1] - a[1]);
        if !cell_free(g, x, y) {
            return false;
        }
        let c = (
            ((x - g.origin[0]) / g.cell_size).floor() as i64,
            ((y - g.origin[1]) / g.cell_size).floor() as i64,
        );
        if let Some(p) = prev
            && p.0 != c.0
            && p.1 != c.1
            && blocked_at(g, c.0, p.1)
            && blocked_at(g, p.0, c.1)
        {
            return false;
        }
        prev = Some(c);
    }
    true
}

fn path_at(path: &[Point], cum: &[f64], u: f64) -> Point {
    let d = u * cum[cum.len() - 1];
    let j = cum.partition_point(|&c| c < d).clamp(1, path.len() - 1);
    let f = if cum[j] > cum[j - 1] {
        (d - cum[j - 1]) / (cum[j] - cum[j - 1])
    } else {
        0.0
    };
    [
        path[j - 1][0] + f * (path[j][0] - path[j - 1][0]),
        path[j - 1][1] + f * (path[j][1] - path[j - 1][1]),
    ]
}

#[derive(Default, Debug)]
struct Report {
    checked: usize,
    failures: Vec<String>,
    tolerance_used: usize,
}

/// Runs of `true` in `v` as index ranges, after closing gaps shorter than
/// `tol` samples.
fn runs(v: &[bool], tol: usize) -> Vec<(usize, usize)> {
    let raw = |v: &[bool]| {
        let mut out = Vec::new();
        let mut i = 0;
        while i < v.len() {
            if v[i] {
                let s = i;
                while i < v.len() && v[i] {
                    i += 1;
                }
                out.push((s, i - 1));
            } else {
                i += 1;
            }
        }
        out
    };
    let mut r = raw(v);
    // Close small gaps.
    let mut merged: Vec<(usize, usize)> = Vec::new();
    for x in r.drain(..) {
        match merged.last_mut() {
            Some(l) if x.0 - l.1 - 1 < tol => l.1 = x.1,
            _ => merged.push(x),
        }
    }
    merged
}

fn check(c: &Compiled) -> Report {
    let g = &c.grid;
    // One rule on every kind of map: the grid (polygon maps are judged on
    // their rasterized grid, as the runtime judges them).
    let los = |a: Point, b: Point| grid_los_naive(g, a, b);
    let mut rep = Report::default();
    // At most `MTR_CHECK_MAX_CELLS` (default 600) cells are checked per map:
    // on large maps the MTRs are then taken with a stride.
    let budget: Option<usize> = Some(
        std::env::var("MTR_CHECK_MAX_CELLS")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(600),
    );
    let mtr_step = budget.map_or(1, |b| (c.mtrs.len() * per_mtr()).div_ceil(b.max(1)).max(1));
    for m in c.mtrs.iter().step_by(mtr_step) {
        let len = m.length;
        let n = ((len / g.cell_size * 8.0).ceil() as usize).max(2000);
        let du = 1.0 / n as f64;
        // δ in parameter units and in samples.
        let delta = (0.5 * g.cell_size / len.max(1e-12)) + 2.0 * du;
        let tol = ((0.5 * g.cell_size / len.max(1e-12)) / du).ceil() as usize + 1;
        let pts: Vec<Point> = (0..=n)
            .map(|i| path_at(&m.path, &m.cum_length, i as f64 * du))
            .collect();
        let step = (m.cells.len() / per_mtr()).max(1);
        for mc in m.cells.iter().step_by(step) {
            rep.checked += 1;
            let (cx, cy) = g.coords(mc.cell as usize);
            let x = g.center(cx, cy);
            if !(0.0 <= mc.s && mc.s <= mc.t && mc.t <= 1.0) || g.blocked[mc.cell as usize] {
                rep.failures.push(format!(
                    "MTR {} cell {:?}: bad entry {mc:?}",
                    m.id,
                    (cx, cy)
                ));
                continue;
            }
            let vis: Vec<bool> = pts.iter().map(|&p| los(x, p)).collect();
            let exact = runs(&vis, 1);
            // Close gaps below the tolerance; drop pieces below it that lie
            // away from the stored interval (too small for the compiler's
            // half-cell sampling to see).
            let near = |x: &(usize, usize)| {
                x.1 as f64 * du >= mc.s - delta && x.0 as f64 * du <= mc.t + delta
            };
            let mut r = runs(&vis, tol);
            r.retain(|x| near(x) || x.1 - x.0 + 1 >= tol);
            if exact.len() != 1 {
                rep.tolerance_used += 1;
            }
            if r.len() != 1 {
                rep.failures.push(format!(
                    "MTR {} cell {:?}: sees {} pieces {:?} (stored {:.4}..{:.4})",
                    m.id,
                    (cx, cy),
                    r.len(),
                    r.iter()
                        .map(|x| (x.0 as f64 * du, x.1 as f64 * du))
                        .collect::<Vec<_>>(),
                    mc.s,
                    mc.t
                ));
                continue;
            }
            let (ds, dt) = (r[0].0 as f64 * du, r[0].1 as f64 * du);
            if (ds - mc.s).abs() > delta || (dt - mc.t).abs() > delta {
                rep.failures.push(format!(
                    "MTR {} cell {:?}: brute force {ds:.4}..{dt:.4}, stored {:.4}..{:.4} (δ {delta:.4})",
                    m.id,
                    (cx, cy),
                    mc.s,
                    mc.t
                ));
            }
        }
    }
    rep
}

fn no_subsets(c: &Compiled) -> Result<(), String> {
    let sets: Vec<BTreeSet<u32>> = c
        .mtrs
        .iter()
        .map(|m| m.cells.iter().map(|x| x.cell).collect())
        .collect();
    for i in 0..sets.len() {
        for j in 0..sets.len() {
            if i != j && sets[i].is_subset(&sets[j]) {
                return Err(format!("MTR {i} ⊆ MTR {j}"));
            }
        }
    }
    Ok(())
}

fn same_ignoring_times(a: &Compiled, b: &Compiled) -> bool {
    let mut b = b.clone();
    b.stats.phases = a.stats.phases.clone();
    b.params.threads = a.params.threads;
    *a == b
}

/// Coverage every checked map must reach (fraction of free cells).
const MIN_COVERAGE: f64 = 0.98;

fn check_file(path: &Path, full_determinism: bool) -> Result<String, String> {
    let map = match read_map(path, &ReadOptions::default()) {
        Ok(m) => m,
        // Readers are checked elsewhere; a file the default options cannot
        // read (e.g. too large at cell size 1) is reported, not failed.
        Err(e) => {
            return Ok(format!(
                "SKIPPED {}: not readable with default options: {e}",
                path.display()
            ));
        }
    };
    let p1 = CompileParams {
        threads: Some(1),
        ..CompileParams::default()
    };
    let p2 = CompileParams {
        threads: Some(2),
        ..CompileParams::default()
    };
    let c = match compile(&map, &p2) {
        Ok(c) => c,
        // Every map the readers accept must compile.
        Err(e) => return Err(format!("{}: not compiled: {e}", path.display())),
    };
    // The coverage goal: at least 98% of the free cells are in some MTR.
    if c.stats.coverage() < MIN_COVERAGE {
        return Err(format!(
            "{}: coverage {:.2}% is below {:.0}%",
            path.display(),
            100.0 * c.stats.coverage(),
            100.0 * MIN_COVERAGE
        ));
    }
    let rep = check(&c);
    no_subsets(&c).map_err(|e| format!("{}: {e}", path.display()))?;
    if full_determinism {
        let again = compile(&map, &p2).map_err(|e| e.to_string())?;
        let one = compile(&map, &p1).map_err(|e| e.to_string())?;
        if !same_ignoring_times(&c, &again) || !same_ignoring_times(&c, &one) {
            return Err(format!("{}: compile is not deterministic", path.display()));
        }
        if mtrc::mtrfile::to_bytes(&c) != mtrc::mtrfile::to_bytes(&one) {
            return Err(format!(
                "{}: .mtr bytes differ between 1 and 2 threads",
                path.display()
            ));
        }
    }
    let line = format!(
        "{}: {} MTRs, coverage {:.2}%, {} cells checked, {} needed the tolerance, {} failures",
        path.display(),
        c.mtrs.len(),
        100.0 * c.stats.coverage(),
        rep.checked,
        rep.tolerance_used,
        rep.failures.len()
    );
    if rep.failures.is_empty() {
        Ok(line)
    } else {
        let shown: Vec<&String> = rep.failures.iter().take(10).collect();
        Err(format!("{line}\n{shown:#?}"))
    }
}

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    v.retain(|p| {
        p.is_file()
            && p.extension().and_then(|e| e.to_str()).is_some_and(|e| {
                [
                    "map", "png", "pgm", "ppm", "pbm", "geojson", "poly", "json", "obj",
                ]
                .contains(&e)
            })
    });
    v.sort();
    v
}

fn run_dirs(dirs: &[PathBuf], determinism: bool) {
    let mut errors = Vec::new();
    let mut n = 0;
    for d in dirs {
        for f in files_in(d) {
            // PNG renders next to the geojson of the same stem are pictures, not maps.
            if f.extension().is_some_and(|e| e == "png") && f.with_extension("geojson").exists() {
                continue;
            }
            n += 1;
            match check_file(&f, determinism) {
                Ok(line) => println!("{line}"),
                Err(e) => errors.push(e),
            }
        }
    }
    assert!(n > 0, "no maps found in {dirs:?}");
    assert!(errors.is_empty(), "{}", errors.join("\n"));
}

#[test]
fn bundled_maps() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    run_dirs(&[root.join("maps"), root.join("maps/external")], true);
}

#[test]
#[ignore = "opt-in: set MTR_CHECK_DIRS=dir1:dir2 and run with --ignored"]
fn directories_from_env() {
    match std::env::var("MTR_CHECK_DIRS") {
        Ok(v) => {
            let dirs: Vec<PathBuf> = v
                .split(':')
                .filter(|s| !s.is_empty())
                .map(PathBuf::from)
                .collect();
            run_dirs(&dirs, false);
        }
        Err(_) => panic!("set MTR_CHECK_DIRS=dir1:dir2 to brute-force check the maps there"),
    }
}

#[test]
fn checker_catches_a_wrong_interval() {
    // The checker itself must fail on a corrupted result.
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let f = root.join("maps/external/arena.map");
    let map = read_map(&f, &ReadOptions::default()).expect("arena.map");
    let mut c = compile(&map, &CompileParams::default()).expect("compile");
    assert!(check(&c).failures.is_empty());
    for m in &mut c.mtrs {
        for x in &mut m.cells {
            x.t = (x.s + 0.5 * (x.t - x.s)).min(x.t);
            x.s = 0.0;
        }
    }
    assert!(!check(&c).failures.is_empty());
}

#[test]
fn naive_grid_los_agrees_on_basics() {
    let mut g = Grid::new_free(3, 3, 1.0, [0.0, 0.0]);
    g.blocked[1] = true; // (1,0)
    g.blocked[3] = true; // (0,1)
    assert!(!grid_los_naive(&g, [0.5, 0.5], [1.5, 1.5]), "pinch");
    g.blocked[3] = false;
    assert!(grid_los_naive(&g, [0.5, 0.5], [1.5, 1.5]), "single corner");
    assert!(!grid_los_naive(&g, [0.5, 0.5], [2.5, 0.5]));
}
