//! `.mtr` benchmarks (no criterion: plain timing loops, medians of repeats).
//!
//! For every external Moving AI game map (`*.map` under the shared external
//! set, or `$MTR_EXTERNAL_MAPS`): compile with default parameters, then
//! report file size, bytes per free cell, entries per free cell, the
//! `from_bytes` validation cost (µs and MB/s), the point-lookup cost
//! (random world point → `cell_at` → iterate `entries`, ns) and the
//! line-of-sight cost between random free cell centres (ns).
//!
//! `cargo bench -p mtr-tests --bench format` (all maps) or
//! `cargo bench -p mtr-tests --bench format -- AR0011SR battleground`
//! (maps whose name contains one of the words).
use core::hint::black_box;
use mtr_runtime::MtrMap;
use mtrc::model::CompileParams;
use mtrc::read::{ReadOptions, read_map};
use std::path::PathBuf;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

struct Lcg(u64);
impl Lcg {
    fn unit(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32) / (1u64 << 24) as f32
    }
}

fn main() {
    let filters: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let dir = mtr_tests::external_maps_dir();
    let mut maps: Vec<PathBuf> = std::fs::read_dir(&dir)
        .into_iter()
        .flatten()
        .flat_map(|d| std::fs::read_dir(d.unwrap().path()).into_iter().flatten())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "map"))
        .filter(|p| {
            filters.is_empty()
                || filters
                    .iter()
                    .any(|f| p.to_string_lossy().contains(f.as_str()))
        })
        .collect();
    maps.sort_by_key(|p| p.file_name().map(|n| n.to_os_string()));
    maps.dedup_by_key(|p| p.file_name().map(|n| n.to_os_string()));
    println!(
        "| map | size | free cells | MTRs | entries/free cell | file bytes | bytes/free cell | index B, delta | from_bytes µs | MB/s | lookup ns | LOS ns |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|");
    for p in &maps {
        let map = match read_map(p, &ReadOptions::default()) {
            Ok(m) => m,
            Err(e) => {
                eprintln!("skip {}: {e}", p.display());
                continue;
            }
        };
        let c = match mtrc::compile::compile(&map, &CompileParams::default()) {
            Ok(c) => c,
            Err(e) => {
                eprintln!("skip {}: {e}", p.display());
                continue;
            }
        };
        let bytes = mtrc::mtrfile::to_bytes(&c);
        let free = c.grid.free_count();
        let m = MtrMap::from_bytes(&bytes).unwrap();
        // from_bytes: repeat to ~0.2 s per sample, 7 samples.
        let reps = ((2e5 / bytes.len() as f64) as usize).clamp(3, 2000);
        let mut load = Vec::new();
        for _ in 0..7 {
            let t = Instant::now();
            for _ in 0..reps {
                black_box(MtrMap::from_bytes(black_box(&bytes)).unwrap());
            }
            load.push(t.elapsed().as_secs_f64() / reps as f64);
        }
        let load = median(load);
        // Point lookups: 1M random points over the grid's bounding box.
        let (w, h) = (
            m.width() as f32 * m.cell_size(),
            m.height() as f32 * m.cell_size(),
        );
        let o = m.origin();
        let mut rng = Lcg(1);
        let pts: Vec<[f32; 2]> = (0..1 << 20)
            .map(|_| [o[0] + rng.unit() * w, o[1] + rng.unit() * h])
            .collect();
        let mut look = Vec::new();
        for _ in 0..7 {
            let t = Instant::now();
            let mut acc = 0u32;
            for &q in &pts {
                if let Some(cell) = m.cell_at(black_box(q)) {
                    for e in m.entries(cell) {
                        acc = acc.wrapping_add(e.mtr).wrapping_add(e.s.to_bits());
                    }
                }
            }
            black_box(acc);
            look.push(t.elapsed().as_secs_f64() * 1e9 / pts.len() as f64);
        }
        // Line of sight between random free cell centres.
        let free_cells: Vec<u32> = (0..m.width() * m.height())
            .filter(|&i| m.is_free(i))
            .collect();
        let pairs: Vec<([f32; 2], [f32; 2])> = (0..20_000)
            .map(|_| {
                let a =
                    free_cells[(rng.unit() * free_cells.len() as f32) as usize % free_cells.len()];
                let b =
                    free_cells[(rng.unit() * free_cells.len() as f32) as usize % free_cells.len()];
                (m.cell_center(a), m.cell_center(b))
            })
            .collect();
        let mut los = Vec::new();
        for _ in 0..5 {
            let t = Instant::now();
            let mut vis = 0u32;
            for &(a, b) in &pairs {
                vis += u32::from(m.line_of_sight(black_box(a), black_box(b)));
            }
            black_box(vis);
            los.push(t.elapsed().as_secs_f64() * 1e9 / pairs.len() as f64);
        }
        let f = m.file();
        println!(
            "| {} | {}×{} | {} | {} | {:.2} | {} | {:.2} | {}, {} | {:.0} | {:.0} | {:.1} | {:.0} |",
            p.file_stem().unwrap().to_string_lossy(),
            m.width(),
            m.height(),
            free,
            m.mtr_count(),
            f.entry_count() as f64 / free.max(1) as f64,
            bytes.len(),
            bytes.len() as f64 / free.max(1) as f64,
            1u32 << f.block_shift(),
            if f.flags() & mtr_format::layout::FLAG_WIDE_DELTAS != 0 {
                "u16"
            } else {
                "u8"
            },
            load * 1e6,
            bytes.len() as f64 / load / 1e6,
            median(look),
            median(los),
        );
    }
}
