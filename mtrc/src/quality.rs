//! Is a compiled map fit to ship? The checks an asset pipeline runs after a
//! compile, before it writes anything.
//!
//! In: a [`Compiled`]. Out: a hard verdict ([`check_coverage`]: no MTR at
//! all, or a covered share of the free cells below a floor, is a
//! [`QualityError`]) and softer findings ([`assess`]: [`Warning`]s about a
//! large uncovered patch in one place and about free space that falls into
//! parts that do not touch). Connectivity is 4-neighbour everywhere: two
//! free cells that meet only at a corner leave no room to pass between.
use crate::map::Grid;
use crate::model::Compiled;
use std::collections::VecDeque;

/// The default floor of `--min-coverage`. [Unit: percent of free cells]
pub const DEFAULT_MIN_COVERAGE: f64 = 95.0;

/// An uncovered patch is reported when it holds at least this share of the
/// free cells… [Unit: fraction]
pub const PATCH_SHARE: f64 = 0.005;
/// …and at least this many cells. [Unit: cells]
pub const PATCH_MIN_CELLS: u64 = 9;

/// Why a compiled map must not be shipped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum QualityError {
    /// Not a single MTR was built: the runtime could not plan anywhere.
    #[error("no MTR was built ({free} free cells): the file would be of no use to the runtime")]
    NoMtrs {
        /// Free cells of the map. [Unit: cells]
        free: u64,
    },
    /// Too little of the free space is covered.
    #[error(
        "coverage {coverage:.2}% ({covered} of {free} free cells) is below the minimum of {min}%"
    )]
    LowCoverage {
        /// Covered share. [Unit: percent]
        coverage: f64,
        /// Covered free cells. [Unit: cells]
        covered: u64,
        /// Free cells. [Unit: cells]
        free: u64,
        /// The floor asked for. [Unit: percent]
        min: f64,
    },
}

/// Fails when `c` has no MTR, or covers less than `min_percent` of its free
/// cells.
///
/// # Errors
/// [`QualityError`] saying which.
pub fn check_coverage(c: &Compiled, min_percent: f64) -> Result<(), QualityError> {
    let s = &c.stats;
    if c.mtrs.is_empty() {
        return Err(QualityError::NoMtrs { free: s.free_cells });
    }
    let pct = 100.0 * s.coverage();
    if pct < min_percent {
        return Err(QualityError::LowCoverage {
            coverage: pct,
            covered: s.covered_cells,
            free: s.free_cells,
            min: min_percent,
        });
    }
    Ok(())
}

/// A doubtful but not fatal property of a compiled map.
#[derive(Debug, Clone, PartialEq)]
pub enum Warning {
    /// The largest 4-connected patch of free cells in no MTR.
    UncoveredPatch {
        /// Its cells. [Unit: cells]
        cells: u64,
        /// Its share of the free cells. [Unit: fraction]
        share: f64,
        /// Its bounding box, `[min, max]` corners. [Unit: world units]
        bbox: [[f64; 2]; 2],
    },
    /// The free cells form several 4-connected parts.
    Disconnected {
        /// Number of parts.
        parts: u64,
        /// Cells of the largest part. [Unit: cells]
        largest: u64,
        /// Free cells in all. [Unit: cells]
        free: u64,
    },
}

impl core::fmt::Display for Warning {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Warning::UncoveredPatch { cells, share, bbox } => write!(
                f,
                "{cells} free cells ({:.1}% of the free space) in one place, x {}..{}, y {}..{}, are in no MTR: the camera has no plan for a group there",
                100.0 * share,
                bbox[0][0],
                bbox[1][0],
                bbox[0][1],
                bbox[1][1]
            ),
            Warning::Disconnected {
                parts,
                largest,
                free,
            } => write!(
                f,
                "the free space falls into {parts} parts that do not touch (the largest holds {largest} of {free} free cells): a group cannot pass between them"
            ),
        }
    }
}

/// The soft findings about `c`, most important first (empty when none).
pub fn assess(c: &Compiled) -> Vec<Warning> {
    let g = &c.grid;
    let n = g.len();
    let mut covered = vec![false; n];
    for m in &c.mtrs {
        for x in &m.cells {
            if let Some(v) = covered.get_mut(x.cell as usize) {
                *v = true;
            }
        }
    }
    let free = g.free_count() as u64;
    let mut out = Vec::new();
    if free == 0 {
        return out;
    }
    // Largest uncovered patch.
    let uncovered = |i: usize| !g.blocked[i] && !covered[i];
    if let Some((cells, [c0, r0, c1, r1])) =
        components(g, uncovered).into_iter().max_by_key(|p| p.0)
    {
        let share = cells as f64 / free as f64;
        if cells >= PATCH_MIN_CELLS && share >= PATCH_SHARE {
            let cs = g.cell_size;
            let lo = [g.origin[0] + c0 as f64 * cs, g.origin[1] + r0 as f64 * cs];
            let hi = [
                g.origin[0] + (c1 + 1) as f64 * cs,
                g.origin[1] + (r1 + 1) as f64 * cs,
            ];
            out.push(Warning::UncoveredPatch {
                cells,
                share,
                bbox: [lo, hi],
            });
        }
    }
    let parts = components(g, |i| !g.blocked[i]);
    if parts.len() > 1 {
        out.push(Warning::Disconnected {
            parts: parts.len() as u64,
            largest: parts.iter().map(|p| p.0).max().unwrap_or(0),
            free,
        });
    }
    out
}

/// 4-connected components of the cells where `inside` holds: their sizes
/// and cell bounding boxes `[c0, r0, c1, r1]`, in scan order.
fn components(g: &Grid, inside: impl Fn(usize) -> bool) -> Vec<(u64, [u32; 4])> {
    let (w, h) = (g.width as usize, g.height as usize);
    let mut seen = vec![false; g.len()];
    let mut out = Vec::new();
    let mut queue = VecDeque::new();
    for start in 0..g.len() {
        if seen[start] || !inside(start) {
            continue;
        }
        seen[start] = true;
        queue.push_back(start);
        let mut count = 0u64;
        let mut bb = [u32::MAX, u32::MAX, 0, 0];
        while let Some(i) = queue.pop_front() {
            count += 1;
            let (c, r) = (i % w, i / w);
            bb = [
                bb[0].min(c as u32),
                bb[1].min(r as u32),
                bb[2].max(c as u32),
                bb[3].max(r as u32),
            ];
            let mut visit = |j: usize| {
                if !seen[j] && inside(j) {
                    seen[j] = true;
                    queue.push_back(j);
                }
            };
            if c > 0 {
                visit(i - 1);
            }
            if c + 1 < w {
                visit(i + 1);
            }
            if r > 0 {
                visit(i - w);
            }
            if r + 1 < h {
                visit(i + w);
            }
        }
        out.push((count, bb));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mtrfile::sample_compiled;

    #[test]
    fn verdicts() {
        let mut c = sample_compiled();
        // The sample's three MTRs cover 9 distinct cells of 32 free ones.
        c.stats.free_cells = 32;
        c.stats.covered_cells = 9;
        assert!(check_coverage(&c, 28.0).is_ok());
        match check_coverage(&c, 95.0) {
            Err(QualityError::LowCoverage {
                covered: 9,
                free: 32,
                ..
            }) => {}
            other => panic!("{other:?}"),
        }
        c.mtrs.clear();
        assert_eq!(
            check_coverage(&c, 0.0),
            Err(QualityError::NoMtrs { free: 32 })
        );
    }

    /// Components against a brute-force flood fill by repeated relaxation.
    #[test]
    fn components_match_brute_force() {
        let mut rng = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..50 {
            let (w, h) = (9u32, 7u32);
            let mut g = Grid::new_free(w, h, 1.0, [0.0, 0.0]);
            for b in &mut g.blocked {
                rng ^= rng << 13;
                rng ^= rng >> 7;
                rng ^= rng << 17;
                *b = rng.is_multiple_of(3);
            }
            let comps = components(&g, |i| !g.blocked[i]);
            // Brute force: label = min index reachable, by relaxation to a fixed point.
            let n = g.len();
            let mut label: Vec<usize> = (0..n).collect();
            loop {
                let mut changed = false;
                for i in 0..n {
                    if g.blocked[i] {
                        continue;
                    }
                    let (c, r) = ((i % 9) as i32, (i / 9) as i32);
                    for (dc, dr) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                        let (x, y) = (c + dc, r + dr);
                        if x < 0 || y < 0 || x >= 9 || y >= 7 {
                            continue;
                        }
                        let j = (y * 9 + x) as usize;
                        if !g.blocked[j] && label[j] < label[i] {
                            label[i] = label[j];
                            changed = true;
                        }
                    }
                }
                if !changed {
                    break;
                }
            }
            let mut sizes: Vec<u64> = Vec::new();
            let mut roots: Vec<usize> =
                (0..n).filter(|&i| !g.blocked[i] && label[i] == i).collect();
            roots.sort_unstable();
            for r in roots {
                sizes.push((0..n).filter(|&i| !g.blocked[i] && label[i] == r).count() as u64);
            }
            let got: Vec<u64> = comps.iter().map(|c| c.0).collect();
            assert_eq!(got, sizes);
        }
    }

    #[test]
    fn warnings_name_the_patch_and_the_parts() {
        // A 10×4 room split by a wall at column 4; one MTR covers the left part.
        let mut c = sample_compiled();
        let mut g = Grid::new_free(10, 4, 2.0, [100.0, 0.0]);
        for r in 0..4 {
            g.blocked[r * 10 + 4] = true;
        }
        c.grid = g;
        c.mtrs.truncate(1);
        c.mtrs[0].cells = (0..4)
            .flat_map(|r| (0..4).map(move |col| r * 10 + col))
            .map(|cell| crate::model::MtrCell {
                cell,
                s: 0.0,
                t: 1.0,
            })
            .collect();
        let w = assess(&c);
        assert_eq!(
            w,
            vec![
                Warning::UncoveredPatch {
                    cells: 20,
                    share: 20.0 / 36.0,
                    bbox: [[110.0, 0.0], [120.0, 8.0]],
                },
                Warning::Disconnected {
                    parts: 2,
                    largest: 20,
                    free: 36
                },
            ]
        );
        assert!(w[0].to_string().contains("x 110..120, y 0..8"), "{}", w[0]);
    }
}
