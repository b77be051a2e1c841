//! `Compiled` ⇄ `.mtr` bytes, and human/JSON dumps of a `.mtr` file.
//!
//! In: a [`Compiled`] (from `compile`) or `.mtr` bytes. Out: canonical
//! `.mtr` bytes ([`to_bytes`], deterministic: same `Compiled` → same bytes),
//! a `Compiled` rebuilt from a file ([`decode`]: grid, MTRs with paths,
//! cumulative lengths and quantized intervals, overlaps, hashes; the
//! medial-axis graph and the statistics other than counts are not in the
//! file and come back empty) and a text report ([`inspect_text`]; the JSON
//! dump is [`crate::inspect::write_json`]).
//!
//! Everything read goes through `mtr-runtime`'s validating loader, so these
//! functions see exactly what a game would see. Values in the file are
//! `f32` and interval ends are `u16` fractions of |π| (error ≤ 1/131070 of
//! |π|); decoded values are those, widened to `f64`.

use crate::map::Grid;
use crate::model::{CompileParams, CompileStats, Compiled, MedialGraph, Mtr, MtrCell};
use core::fmt::Write as _;
use mtr_format::write::{FileInput, MtrInput, WriteError};
use mtr_runtime::{LoadError, MtrMap};

/// Errors of this module.
#[derive(Debug, thiserror::Error)]
pub enum MtrFileError {
    /// The bytes are not a valid `.mtr` file.
    #[error("invalid .mtr file: {0}")]
    Load(#[from] LoadError),
    /// The `Compiled` value cannot be written.
    #[error("cannot write .mtr: {0}")]
    Write(#[from] WriteError),
}

/// FNV-1a 64 of `bytes`.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The compile-parameters section of a `.mtr` file (FORMAT.md §5.11): λ
/// and the cell size, each `f64` little-endian. The thread count is not in
/// it: it never changes the output.
pub fn params_bytes(params: &CompileParams, cell_size: f64) -> [u8; 16] {
    let mut b = [0u8; 16];
    b[..8].copy_from_slice(&params.lambda.to_le_bytes());
    b[8..].copy_from_slice(&cell_size.to_le_bytes());
    b
}

/// The header's parameter hash: FNV-1a 64 of [`params_bytes`].
pub fn params_hash(params: &CompileParams, cell_size: f64) -> u64 {
    fnv1a64(&params_bytes(params, cell_size))
}

/// Encodes `c` as `.mtr` bytes.
///
/// # Errors
/// When `c` breaks its own invariants (cells out of range or blocked,
/// `s > t`, empty path, inconsistent cumulative lengths, a grid side above
/// 65536).
pub fn try_to_bytes(c: &Compiled) -> Result<Vec<u8>, MtrFileError> {
    let cells: Vec<Vec<(u32, f64, f64)>> = c
        .mtrs
        .iter()
        .map(|m| m.cells.iter().map(|x| (x.cell, x.s, x.t)).collect())
        .collect();
    let mtrs: Vec<MtrInput<'_>> = c
        .mtrs
        .iter()
        .zip(&cells)
        .map(|(m, cells)| MtrInput {
            edge: m.edge,
            path: &m.path,
            cum_length: &m.cum_length,
            cells,
        })
        .collect();
    let input = FileInput {
        name: &c.name,
        source_hash: c.source_hash,
        lambda: c.params.lambda,
        width: c.grid.width,
        height: c.grid.height,
        cell_size: c.grid.cell_size,
        origin: c.grid.origin,
        blocked: &c.grid.blocked,
        mtrs: &mtrs,
        overlaps: &c.overlaps,
    };
    Ok(mtr_format::write::write(&input)?)
}

/// Encodes `c` as `.mtr` bytes (deterministic).
///
/// # Panics
/// Only if `c` breaks the invariants of [`Compiled`] (see [`try_to_bytes`],
/// which returns them as an error).
pub fn to_bytes(c: &Compiled) -> Vec<u8> {
    match try_to_bytes(c) {
        Ok(b) => b,
        Err(e) => panic!("Compiled value breaks its invariants: {e}"),
    }
}

/// Rebuilds a [`Compiled`] from `.mtr` bytes (validated first).
///
/// The graph is empty, `params` holds the stored λ (threads `None`),
/// and the statistics hold the counts the file implies (cells, free cells,
/// MTRs, covered cells, entries), no timings.
///
/// # Errors
/// [`MtrFileError::Load`] for an invalid file.
pub fn decode(bytes: &[u8]) -> Result<Compiled, MtrFileError> {
    let m = MtrMap::from_bytes(bytes)?;
    let w = m.width();
    let h = m.height();
    let n = w as usize * h as usize;
    let blocked: Vec<bool> = (0..n as u32).map(|i| !m.is_free(i)).collect();
    let grid = Grid {
        width: w,
        height: h,
        cell_size: f64::from(m.cell_size()),
        origin: [f64::from(m.origin()[0]), f64::from(m.origin()[1])],
        blocked,
    };
    let mut cells: Vec<Vec<MtrCell>> = vec![Vec::new(); m.mtr_count() as usize];
    let mut covered = 0u64;
    for cell in 0..n as u32 {
        let mut any = false;
        for e in m.entries(cell) {
            any = true;
            if let Some(v) = cells.get_mut(e.mtr as usize) {
                v.push(MtrCell {
                    cell,
                    s: f64::from(e.s),
                    t: f64::from(e.t),
                });
            }
        }
        covered += u64::from(any);
    }
    let mut mtrs = Vec::with_capacity(m.mtr_count() as usize);
    let mut overlaps = Vec::new();
    for (id, cells) in (0..m.mtr_count()).zip(cells) {
        let path: Vec<[f64; 2]> = m
            .path_vertices(id)
            .map(|p| [f64::from(p[0]), f64::from(p[1])])
            .collect();
        let cum_length: Vec<f64> = m.path_cum_lengths(id).map(f64::from).collect();
        overlaps.extend(m.overlapping(id).filter(|&j| j > id).map(|j| (id, j)));
        mtrs.push(Mtr {
            id,
            edge: m.mtr_edge(id),
            path,
            cum_length,
            length: f64::from(m.path_length(id)),
            cells,
        });
    }
    let stats = CompileStats {
        cells: n as u64,
        free_cells: grid.free_count() as u64,
        mtrs_before_pruning: 0,
        covered_cells: covered,
        entries: u64::from(m.file().entry_count()),
        ..CompileStats::default()
    };
    Ok(Compiled {
        name: m.name().to_string(),
        grid,
        graph: MedialGraph::default(),
        mtrs,
        overlaps,
        stats,
        params: CompileParams {
            lambda: m.lambda(),
            threads: None,
        },
        source_hash: m.source_hash(),
    })
}

/// A text report of a `.mtr` file: header, sections with sizes, statistics.
///
/// # Errors
/// [`MtrFileError::Load`] for an invalid file.
pub fn inspect_text(bytes: &[u8]) -> Result<String, MtrFileError> {
    inspect_text_limited(bytes, None)
}

/// Files with more MTRs than this get a summary from `mtrc inspect`
/// (without `--all`): the first [`SUMMARY_MTRS`] MTRs and a count of the rest.
pub const SUMMARY_ABOVE: u32 = 256;
/// MTRs listed in a summary.
pub const SUMMARY_MTRS: u32 = 32;

/// [`inspect_text`] listing at most `max_mtrs` MTRs (all with `None`),
/// followed by a line saying how many were left out.
///
/// # Errors
/// [`MtrFileError::Load`] for an invalid file.
pub fn inspect_text_limited(bytes: &[u8], max_mtrs: Option<u32>) -> Result<String, MtrFileError> {
    let m = MtrMap::from_bytes(bytes)?;
    let f = m.file();
    let mut s = String::new();
    let n = u64::from(f.cell_count());
    let free = (0..f.cell_count()).filter(|&i| m.is_free(i)).count() as u64;
    let covered = (0..f.cell_count())
        .filter(|&i| m.entries(i).next().is_some())
        .count() as u64;
    let o = m.origin();
    let _ = writeln!(
        s,
        "file: .mtr version {}, {} bytes",
        mtr_format::layout::VERSION,
        bytes.len()
    );
    let _ = writeln!(s, "name: {:?}", m.name());
    let _ = writeln!(s, "source hash: {:016x}", m.source_hash());
    let _ = writeln!(
        s,
        "compile parameters: lambda {}, cell size {} (params hash {:016x})",
        m.lambda(),
        m.params_cell_size(),
        m.params_hash()
    );
    let _ = writeln!(
        s,
        "flags: {:#x}{}",
        f.flags(),
        if f.flags() & mtr_format::layout::FLAG_WIDE_DELTAS != 0 {
            " wide-deltas"
        } else {
            ""
        }
    );
    let _ = writeln!(
        s,
        "grid: {} x {} cells, cell size {}, origin ({}, {})",
        m.width(),
        m.height(),
        m.cell_size(),
        o[0],
        o[1]
    );
    let _ = writeln!(
        s,
        "free cells per offset block: {}",
        1u32 << f.block_shift()
    );
    let _ = writeln!(s, "sections:");
    let _ = writeln!(s, "  {:<20} {:>10} {:>10}", "kind", "offset", "bytes");
    let _ = writeln!(
        s,
        "  {:<20} {:>10} {:>10}",
        "header+table",
        0,
        f.sections()[0].0
    );
    for (i, (off, len)) in f.sections().iter().enumerate() {
        let _ = writeln!(
            s,
            "  {:<20} {:>10} {:>10}",
            mtr_format::layout::kind::name(i as u32 + 1),
            off,
            len
        );
    }
    let _ = writeln!(s, "statistics:");
    let _ = writeln!(s, "  cells: {n}");
    let _ = writeln!(s, "  free cells: {free}");
    let _ = writeln!(s, "  mtrs: {}", m.mtr_count());
    let _ = writeln!(s, "  interval entries: {}", f.entry_count());
    let _ = writeln!(s, "  path vertices: {}", f.vertex_count());
    let _ = writeln!(s, "  overlapping pairs: {}", f.overlap_count() / 2);
    let pct = if free == 0 {
        100.0
    } else {
        100.0 * covered as f64 / free as f64
    };
    let _ = writeln!(s, "  covered free cells: {covered} ({pct:.2}%)");
    let per = if free == 0 {
        0.0
    } else {
        f.entry_count() as f64 / free as f64
    };
    let _ = writeln!(s, "  entries per free cell: {per:.3}");
    let bpf = if free == 0 {
        0.0
    } else {
        bytes.len() as f64 / free as f64
    };
    let _ = writeln!(s, "  bytes per free cell: {bpf:.3}");
    let _ = writeln!(s, "mtrs:");
    let mut per_mtr = vec![0u64; m.mtr_count() as usize];
    for c in 0..f.cell_count() {
        for e in m.entries(c) {
            if let Some(k) = per_mtr.get_mut(e.mtr as usize) {
                *k += 1;
            }
        }
    }
    let listed = max_mtrs.map_or(m.mtr_count(), |k| k.min(m.mtr_count()));
    for id in 0..listed {
        let cells = per_mtr.get(id as usize).copied().unwrap_or(0);
        let _ = writeln!(
            s,
            "  {id}: edge {}, length {}, {} vertices, {} cells, overlaps [{}]",
            m.mtr_edge(id),
            m.path_length(id),
            m.path_vertices(id).count(),
            cells,
            m.overlapping(id)
                .map(|j| j.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    if listed < m.mtr_count() {
        let _ = writeln!(
            s,
            "  … {} more MTRs (--all lists every one, --json dumps everything)",
            m.mtr_count() - listed
        );
    }
    Ok(s)
}

/// A small hand-built [`Compiled`] (7×5 grid, a wall, three MTRs) for tests
/// and examples that must not depend on the compiler pipeline.
#[doc(hidden)]
pub fn sample_compiled() -> Compiled {
    let mut grid = Grid::new_free(7, 5, 1.0, [0.0, 0.0]);
    for r in 1..4 {
        grid.blocked[r * 7 + 3] = true;
    }
    let path = |pts: &[[f64; 2]]| -> (Vec<[f64; 2]>, Vec<f64>, f64) {
        let mut cum = vec![0.0];
        for w in pts.windows(2) {
            let d = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
            cum.push(cum.last().copied().unwrap_or(0.0) + d);
        }
        let l = *cum.last().unwrap_or(&0.0);
        (pts.to_vec(), cum, l)
    };
    let mk = |id: u32, pts: &[[f64; 2]], cells: Vec<MtrCell>| {
        let (path, cum_length, length) = path(pts);
        Mtr {
            id,
            edge: id + 10,
            path,
            cum_length,
            length,
            cells,
        }
    };
    let cell = |c: u32, r: u32, s: f64, t: f64| MtrCell {
        cell: r * 7 + c,
        s,
        t,
    };
    let m0 = mk(
        0,
        &[[0.5, 0.5], [3.5, 0.5], [6.5, 0.5]],
        vec![
            cell(0, 0, 0.0, 0.4),
            cell(1, 0, 0.0, 0.6),
            cell(2, 0, 0.1, 0.8),
            cell(4, 0, 0.3, 1.0),
            cell(0, 1, 0.0, 0.33),
        ],
    );
    let m1 = mk(
        1,
        &[[1.5, 0.5], [1.5, 4.5]],
        vec![
            cell(1, 0, 0.0, 1.0),
            cell(1, 1, 0.0, 1.0),
            cell(1, 2, 0.123456, 0.987654),
            cell(2, 4, 0.5, 0.5),
        ],
    );
    let m2 = mk(2, &[[5.0, 1.0]], vec![cell(5, 2, 0.0, 0.0)]);
    let mtrs = vec![m0, m1, m2];
    Compiled {
        name: "sample".into(),
        grid,
        graph: MedialGraph::default(),
        mtrs,
        overlaps: vec![(0, 1)],
        stats: CompileStats::default(),
        params: CompileParams::default(),
        source_hash: 0x1234_5678_9abc_def0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compile_parameters_are_stored_and_hashed_as_the_spec_says() {
        let mut c = sample_compiled();
        let b = to_bytes(&c);
        let m = MtrMap::from_bytes(&b).unwrap();
        // FNV-1a 64 of 1.0 and 1.0 as f64 LE (FORMAT.md §5.11), computed
        // outside Rust.
        assert_eq!(m.params_hash(), 0x2be2_cbea_19a8_27c5);
        assert_eq!((m.lambda(), m.params_cell_size()), (1.0, 1.0));
        c.params.lambda = 2.5;
        let b = to_bytes(&c);
        let d = decode(&b).unwrap();
        assert_eq!(d.params.lambda, 2.5);
        let text = inspect_text(&b).unwrap();
        assert!(
            text.contains("compile parameters: lambda 2.5, cell size 1 (params hash "),
            "{text}"
        );
        let mut out = Vec::new();
        crate::inspect::write_json(&b, &mut out, false).unwrap();
        let j: serde_json::Value = serde_json::from_slice(&out).unwrap();
        assert_eq!(j["params"]["lambda"], 2.5);
        assert_eq!(j["params"]["cell_size"], 1.0);
    }

    #[test]
    fn round_trip_sample() {
        let c = sample_compiled();
        let b = to_bytes(&c);
        assert_eq!(b, to_bytes(&c.clone()), "deterministic");
        let d = decode(&b).unwrap();
        assert_eq!(d.grid, c.grid);
        assert_eq!(d.name, c.name);
        assert_eq!(d.source_hash, c.source_hash);
        assert_eq!(d.overlaps, c.overlaps);
        assert_eq!(d.mtrs.len(), c.mtrs.len());
        for (a, b) in c.mtrs.iter().zip(&d.mtrs) {
            assert_eq!(a.id, b.id);
            assert_eq!(a.edge, b.edge);
            assert_eq!(a.path, b.path);
            assert_eq!(a.cum_length, b.cum_length);
            assert!((a.length - b.length).abs() < 1e-5);
            assert_eq!(a.cells.len(), b.cells.len());
            for (x, y) in a.cells.iter().zip(&b.cells) {
                assert_eq!(x.cell, y.cell);
                assert!((x.s - y.s).abs() <= 0.5 / 65535.0 + 1e-7);
                assert!((x.t - y.t).abs() <= 0.5 / 65535.0 + 1e-7);
            }
        }
        // Decoding then encoding again is a fixed point.
        let mut d2 = d.clone();
        d2.params = c.params.clone();
        assert_eq!(to_bytes(&d2), b);
    }

    #[test]
    fn text_report_and_summary() {
        let b = to_bytes(&sample_compiled());
        let t = inspect_text(&b).unwrap();
        assert!(t.contains("grid: 7 x 5 cells"), "{t}");
        assert!(t.contains("mtrs: 3"), "{t}");
        assert!(t.contains("  2: edge 12"), "{t}");
        let short = inspect_text_limited(&b, Some(1)).unwrap();
        assert!(short.contains("  0: edge 10"), "{short}");
        assert!(!short.contains("  1: edge 11"), "{short}");
        assert!(short.contains("2 more MTRs"), "{short}");
        assert_eq!(inspect_text_limited(&b, Some(3)).unwrap(), t);
    }

    #[test]
    fn invalid_compiled_is_an_error() {
        let mut c = sample_compiled();
        c.mtrs[0].cells.push(MtrCell {
            cell: 7 + 3,
            s: 0.0,
            t: 0.1,
        }); // blocked cell
        assert!(try_to_bytes(&c).is_err());
        let mut c = sample_compiled();
        c.mtrs[1].cells[0].s = 0.9;
        c.mtrs[1].cells[0].t = 0.1;
        assert!(try_to_bytes(&c).is_err());
        let mut c = sample_compiled();
        c.overlaps.push((1, 1));
        assert!(try_to_bytes(&c).is_err());
    }
}
