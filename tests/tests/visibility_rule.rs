//! One visibility rule from compiler to runtime, as a property: on every
//! bundled map (`maps/`, `maps/external/`) and every file of
//! `../shared/maps/external/` (or `$MTR_EXTERNAL_MAPS`; the test fails when
//! that folder is missing), the interval stored for a cell, as the runtime
//! reads it from the `.mtr` bytes, is what the runtime's line of sight says
//! from the supporting path to the cell's centre.
//!
//! Sampling is the test's own (a SplitMix64 stream seeded by the map's file
//! name, nothing shared with the compiler's half-cell samples of π): up to
//! [`CELLS_PER_MAP`] random free cells per map, every entry of each, and
//! [`POINTS_PER_ENTRY`] random parameters `u` per entry (a third uniform on
//! `[0, 1]`, a third inside the stored interval, a third within two cells of
//! arc length beyond one of its ends). For each, the runtime is asked
//! exactly what `mtr_runtime::sees` asks: `line_of_sight(path_point(mtr, u),
//! cell_center(cell))` (and the reverse, which must agree).
//!
//! Tolerance (the format's and the compiler's documented resolution,
//! `formats/FORMAT.md`, `mtrc::expand`, `docs/design/mtr.md`): interval ends
//! are stored as u16 fractions of |π| (error ≤ 1/131070 of |π|) and refined
//! by bisection to 1/32 cell of arc length, and the compiler looks at π
//! every `SAMPLE_SPACING_CELLS` = ½ cell, so a piece of π narrower than that
//! can be missed; and where π runs along a line through the cell's centre
//! and grid vertices (diagonal corridors of mazes), the rule's answer at a
//! point is decided by the rounding of that point (the compiler's `f64`
//! sample and the runtime's `f32` path point can round apart), which moves a
//! run's end by up to one more sample. So a sampled point where the stored
//! interval and the line of sight disagree is accepted iff the stretch of π
//! around it where they disagree (scanned at 1/64 cell) is shorter than
//! [`MAX_STRETCH_CELLS`] = 1 cell (two sample spacings), and such points
//! must stay rare (at most [`MAX_DISAGREE`] of the sampled points); both are
//! counted per map.
use mtr_runtime::MtrMap;
use mtrc::compile::compile;
use mtrc::model::{CompileParams, Compiled};
use mtrc::read::{ReadOptions, read_map};
use std::path::{Path, PathBuf};

/// Free cells sampled per map (all of them on small maps).
const CELLS_PER_MAP: usize = 300;
/// Parameters sampled per interval entry.
const POINTS_PER_ENTRY: usize = 24;
/// Largest accepted stretch of disagreement. [Unit: cells of arc length]
const MAX_STRETCH_CELLS: f64 = 1.0;
/// Largest accepted share of disagreeing sample points.
const MAX_DISAGREE: f64 = 0.02;

struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

#[derive(Default, Debug)]
struct Tally {
    points: usize,
    visible: usize,
    /// Disagreements within the stretch tolerance.
    tolerated: usize,
    failures: Vec<String>,
}

/// Checks sampled cells of `bytes` (see the module docs).
fn check(name: &str, bytes: &[u8]) -> Tally {
    let m = MtrMap::from_bytes(bytes).expect("compiled bytes load");
    let mut rng = SplitMix(name.bytes().fold(0x5EED, |h, b| {
        h.wrapping_mul(0x100_0000_01B3) ^ u64::from(b)
    }));
    let n = m.width() * m.height();
    let free: Vec<u32> = (0..n)
        .filter(|&c| m.is_free(c) && m.entries(c).next().is_some())
        .collect();
    let mut t = Tally::default();
    if free.is_empty() {
        t.failures.push(format!("{name}: no cell has an entry"));
        return t;
    }
    let picks: Vec<u32> = if free.len() <= CELLS_PER_MAP {
        free.clone()
    } else {
        (0..CELLS_PER_MAP)
            .map(|_| free[rng.below(free.len())])
            .collect()
    };
    let cs = f64::from(m.cell_size());
    for cell in picks {
        let x = m.cell_center(cell);
        for e in m.entries(cell) {
            let len = f64::from(m.path_length(e.mtr));
            let ok = (0.0 <= e.s && e.s <= e.t && e.t <= 1.0) && len > 0.0;
            if !ok {
                t.failures.push(format!(
                    "{name}: cell {cell} MTR {}: bad entry {e:?}",
                    e.mtr
                ));
                continue;
            }
            let stored = |u: f64| (f64::from(e.s)..=f64::from(e.t)).contains(&u);
            let sees = |u: f64| {
                let p = m.path_point(e.mtr, u as f32);
                m.line_of_sight(p, x)
            };
            for k in 0..POINTS_PER_ENTRY {
                let near = 2.0 * cs / len;
                let u = match k % 3 {
                    0 => rng.unit(),
                    1 => f64::from(e.s) + rng.unit() * f64::from(e.t - e.s),
                    // Within 2 cells of arc length beyond an end.
                    _ if rng.unit() < 0.5 => (f64::from(e.s) - rng.unit() * near).max(0.0),
                    _ => (f64::from(e.t) + rng.unit() * near).min(1.0),
                };
                let p = m.path_point(e.mtr, u as f32);
                let v = m.line_of_sight(p, x);
                if v != m.line_of_sight(x, p) {
                    t.failures.push(format!(
                        "{name}: cell {cell}: line of sight not symmetric to {p:?}"
                    ));
                }
                t.points += 1;
                t.visible += usize::from(v);
                if v == stored(u) {
                    continue;
                }
                // Measure the stretch of disagreement around u.
                let du = cs / 64.0 / len;
                let limit = MAX_STRETCH_CELLS * cs / len;
                let differs = |w: f64| sees(w) != stored(w);
                let mut lo = u;
                while u - lo < limit && lo > 0.0 && differs((lo - du).max(0.0)) {
                    lo = (lo - du).max(0.0);
                }
                let mut hi = u;
                while hi - u < limit && hi < 1.0 && differs((hi + du).min(1.0)) {
                    hi = (hi + du).min(1.0);
                }
                let stretch = (hi - lo + du) * len / cs;
                if stretch < MAX_STRETCH_CELLS {
                    t.tolerated += 1;
                } else {
                    t.failures.push(format!(
                        "{name}: cell {cell} {:?} MTR {}: stored {:.4}..{:.4}, the runtime {} u = {u:.4} \
                         (disagreement over {lo:.4}..{hi:.4} = {stretch:.2} cells)",
                        x,
                        e.mtr,
                        e.s,
                        e.t,
                        if v { "sees" } else { "does not see" },
                    ));
                }
            }
        }
    }
    if t.points > 0 && (t.tolerated as f64) > MAX_DISAGREE * t.points as f64 {
        t.failures.push(format!(
            "{name}: {} of {} sampled points disagree (within the stretch tolerance, but above {:.0}%)",
            t.tolerated,
            t.points,
            100.0 * MAX_DISAGREE
        ));
    }
    t
}

fn compile_bytes(path: &Path) -> Result<(Compiled, Vec<u8>), String> {
    let mut r = read_map(path, &ReadOptions::default());
    if let Err(mtrc::error::ReadError::TooLarge { .. }) = r {
        // random-300.poly spans 100000 units: read it at a coarser cell size.
        r = read_map(
            path,
            &ReadOptions {
                cell_size: Some(100.0),
                ..Default::default()
            },
        );
    }
    let map = r.map_err(|e| format!("{}: not readable: {e}", path.display()))?;
    let c = compile(&map, &CompileParams::default())
        .map_err(|e| format!("{}: not compiled: {e}", path.display()))?;
    let bytes = mtrc::mtrfile::to_bytes(&c);
    Ok((c, bytes))
}

fn map_files(dir: &Path, recurse: bool) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let rd = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() && recurse {
            out.extend(map_files(&p, true));
        } else if p.is_file()
            && p.extension().and_then(|e| e.to_str()).is_some_and(|e| {
                [
                    "map", "png", "pgm", "ppm", "pbm", "pnm", "geojson", "poly", "json", "obj",
                    "mesh",
                ]
                .contains(&e)
            })
            // A PNG next to a map of the same stem is its picture.
            && !(p.extension().is_some_and(|e| e == "png")
                && ["geojson", "map", "poly"]
                    .iter()
                    .any(|x| p.with_extension(x).exists()))
        {
            out.push(p);
        }
    }
    out.sort();
    out
}

fn run(files: &[PathBuf]) {
    assert!(!files.is_empty(), "no map files");
    let mut failures = Vec::new();
    for f in files {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        match compile_bytes(f) {
            Ok((_, bytes)) => {
                let t = check(&name, &bytes);
                println!(
                    "{name}: {} points ({} visible), {} disagreements within the tolerance, {} failures",
                    t.points,
                    t.visible,
                    t.tolerated,
                    t.failures.len()
                );
                failures.extend(t.failures.into_iter().take(5));
            }
            Err(e) => failures.push(e),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn stored_intervals_are_the_runtime_rule_on_bundled_maps() {
    let mut files = map_files(&root().join("maps"), false);
    files.extend(map_files(&root().join("maps/external"), false));
    run(&files);
}

#[test]
fn stored_intervals_are_the_runtime_rule_on_shared_external_maps() {
    // Panics with a clear message when the shared map set is missing.
    let dir = mtr_tests::external_maps_dir();
    let files: Vec<PathBuf> = mtr_tests::external_map_files(&dir)
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e != "md"))
        .collect();
    assert!(
        files.len() >= 30,
        "{}: only {} maps",
        dir.display(),
        files.len()
    );
    run(&files);
}

/// The check fails on intervals that are not the runtime's: every interval
/// of a compiled map cut to its first half.
#[test]
fn the_check_catches_wrong_intervals() {
    let f = root().join("maps/bars.geojson");
    let (mut c, bytes) = compile_bytes(&f).unwrap();
    assert!(check("bars", &bytes).failures.is_empty());
    for m in &mut c.mtrs {
        for x in &mut m.cells {
            x.t = x.s + 0.5 * (x.t - x.s);
        }
    }
    let t = check("bars", &mtrc::mtrfile::to_bytes(&c));
    assert!(t.failures.len() > 10, "{t:?}");
}
