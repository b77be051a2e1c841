//! Lookups of `MtrMap` against independent computations: the point at
//! parameter s by walking the polyline in f64, the nearest parameter by
//! dense sampling, cells by direct arithmetic, entries as written.
use mtr_format::write::{FileInput, MtrInput, write};
use mtr_runtime::MtrMap;

fn cum(p: &[[f64; 2]]) -> Vec<f64> {
    let mut c = vec![0.0];
    for w in p.windows(2) {
        let d = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
        c.push(c.last().unwrap() + d);
    }
    c
}

fn point_at(p: &[[f64; 2]], c: &[f64], s: f64) -> [f64; 2] {
    let l = c.last().unwrap() * s.clamp(0.0, 1.0);
    for i in 0..p.len() - 1 {
        if l <= c[i + 1] && c[i + 1] > c[i] {
            let u = (l - c[i]) / (c[i + 1] - c[i]);
            return [
                p[i][0] + (p[i + 1][0] - p[i][0]) * u,
                p[i][1] + (p[i + 1][1] - p[i][1]) * u,
            ];
        }
    }
    *p.last().unwrap()
}

fn file(paths: &[Vec<[f64; 2]>]) -> Vec<u8> {
    let cums: Vec<Vec<f64>> = paths.iter().map(|p| cum(p)).collect();
    let cells: Vec<Vec<(u32, f64, f64)>> = (0..paths.len())
        .map(|i| {
            vec![
                (i as u32, 0.1 * i as f64, 0.5 + 0.01 * i as f64),
                (30, 0.0, 1.0),
            ]
        })
        .collect();
    let mtrs: Vec<MtrInput> = paths
        .iter()
        .zip(&cums)
        .zip(&cells)
        .map(|((p, c), cells)| MtrInput {
            edge: 0,
            path: p,
            cum_length: c,
            cells,
        })
        .collect();
    let mut blocked = vec![false; 10 * 8];
    blocked[79] = true;
    // Every MTR has cell 30, so every pair overlaps (FORMAT.md §5.9: a
    // reader refuses MTRs that share a cell without listing each other).
    let n = paths.len() as u32;
    let ov: Vec<(u32, u32)> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .collect();
    write(&FileInput {
        name: "lookups",
        source_hash: 7,
        lambda: 1.5,
        width: 10,
        height: 8,
        cell_size: 0.5,
        origin: [-1.0, 2.0],
        blocked: &blocked,
        mtrs: &mtrs,
        overlaps: &ov,
    })
    .unwrap()
}

fn paths() -> Vec<Vec<[f64; 2]>> {
    vec![
        vec![[0.0, 3.0], [2.0, 3.0], [2.0, 5.0], [3.5, 5.5]],
        vec![[1.0, 4.0], [1.0, 4.0], [1.25, 4.5]], // repeated vertex
        vec![[0.5, 2.5]],                          // single vertex, |π| = 0
    ]
}

#[test]
fn path_point_matches_f64_walk() {
    let ps = paths();
    let b = file(&ps);
    let m = MtrMap::from_bytes(&b).unwrap();
    for (id, p) in ps.iter().enumerate() {
        let c = cum(p);
        assert!((f64::from(m.path_length(id as u32)) - c.last().unwrap()).abs() < 1e-5);
        for k in 0..=200 {
            let s = k as f64 / 200.0;
            let want = point_at(p, &c, s);
            let got = m.path_point(id as u32, s as f32);
            assert!(
                (f64::from(got[0]) - want[0]).abs() < 1e-4
                    && (f64::from(got[1]) - want[1]).abs() < 1e-4,
                "mtr {id} s {s}: {got:?} vs {want:?}"
            );
        }
        assert_eq!(m.path_point(id as u32, -1.0), m.path_point(id as u32, 0.0));
        assert_eq!(
            m.path_point(id as u32, f32::NAN),
            m.path_point(id as u32, 0.0)
        );
        assert_eq!(m.path_point(id as u32, 3.0), m.path_point(id as u32, 1.0));
        let verts: Vec<[f32; 2]> = m.path_vertices(id as u32).collect();
        assert_eq!(verts.len(), p.len());
    }
    assert!(m.path_point(3, 0.5)[0].is_nan());
    assert_eq!(m.path_vertices(3).count(), 0);
}

#[test]
fn path_param_is_nearest_by_dense_sampling() {
    let ps = paths();
    let b = file(&ps);
    let m = MtrMap::from_bytes(&b).unwrap();
    let p = &ps[0];
    let c = cum(p);
    let mut seed = 12345u32;
    for _ in 0..300 {
        seed = seed.wrapping_mul(1_103_515_245).wrapping_add(12345);
        let x = -1.0 + (seed >> 8) as f64 / (1u32 << 24) as f64 * 6.0;
        seed = seed.wrapping_mul(1_103_515_245).wrapping_add(12345);
        let y = 2.0 + (seed >> 8) as f64 / (1u32 << 24) as f64 * 5.0;
        let s = f64::from(m.path_param(0, [x as f32, y as f32]));
        let d = |s: f64| {
            let q = point_at(p, &c, s);
            ((q[0] - x).powi(2) + (q[1] - y).powi(2)).sqrt()
        };
        let best = (0..=20_000)
            .map(|k| d(k as f64 / 20_000.0))
            .fold(f64::INFINITY, f64::min);
        assert!(
            d(s) <= best + 1e-3,
            "({x}, {y}): s = {s}, d = {} > {best}",
            d(s)
        );
    }
    assert_eq!(m.path_param(2, [0.0, 0.0]), 0.0);
    assert_eq!(m.path_param(9, [0.0, 0.0]), 0.0);
}

#[test]
fn cells_entries_overlaps() {
    let ps = paths();
    let b = file(&ps);
    let m = MtrMap::from_bytes(&b).unwrap();
    assert_eq!(
        (m.width(), m.height(), m.cell_size(), m.origin()),
        (10, 8, 0.5, [-1.0, 2.0])
    );
    // params_hash = FNV-1a 64 of λ = 1.5 and cell size 0.5 as f64 LE
    // (FORMAT.md §5.11), computed outside Rust: 0x5841e68f9112a5ad.
    assert_eq!(
        (m.source_hash(), m.params_hash(), m.name()),
        (7, 0x5841_e68f_9112_a5ad, "lookups")
    );
    for cell in 0..80 {
        let c = m.cell_center(cell);
        assert_eq!(m.cell_at(c), Some(cell));
        let (cc, rr) = (cell % 10, cell / 10);
        assert_eq!(
            c,
            [
                -1.0 + (cc as f32 + 0.5) * 0.5,
                2.0 + (rr as f32 + 0.5) * 0.5
            ]
        );
        assert_eq!(m.is_free(cell), cell != 79);
        assert_eq!(m.cell_xy(c), Some((cc, rr)));
        assert_eq!(m.cell_center_xy(cc, rr), c);
    }
    assert!(!m.is_free(80));
    assert_eq!(m.cell_at([-1.0, 2.0]), Some(0));
    assert_eq!(m.cell_at([4.0, 2.0]), None); // x = origin + W·cs is outside
    assert_eq!(m.cell_at([-1.01, 2.0]), None);
    assert_eq!(m.cell_at([f32::NAN, 3.0]), None);
    assert_eq!(m.cell_at([f32::INFINITY, 3.0]), None);
    let e: Vec<_> = m.entries(30).collect();
    assert_eq!(e.iter().map(|e| e.mtr).collect::<Vec<_>>(), vec![0, 1, 2]);
    assert!(e.iter().all(|e| e.s == 0.0 && e.t == 1.0));
    let e1: Vec<_> = m.entries(1).collect();
    assert_eq!(e1.len(), 1);
    assert!((e1[0].s - 0.1).abs() < 1e-5 && (e1[0].t - 0.51).abs() < 1e-5);
    assert_eq!(m.entries(5).count(), 0);
    assert_eq!(m.entries(1000).count(), 0);
    assert_eq!(m.overlapping(0).collect::<Vec<_>>(), vec![1, 2]);
    assert_eq!(m.overlapping(2).collect::<Vec<_>>(), vec![0, 1]);
    assert_eq!(m.overlapping(7).count(), 0);
}

/// Free-rank indexing across 64-cell words: random occupancy on a grid
/// whose width is not a multiple of 64, an entry per free cell whose
/// values encode the cell, every cell checked.
#[test]
#[allow(clippy::needless_range_loop)] // indices are cell ids, used for two arrays
fn entries_of_every_cell_on_random_occupancy() {
    for (w, h, seed) in [(70u32, 9u32, 1u64), (64, 3, 2), (1, 130, 3), (129, 2, 4)] {
        let n = (w * h) as usize;
        let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        let blocked: Vec<bool> = (0..n)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                x % 3 == 0
            })
            .collect();
        let path = [[0.0, 0.0], [1.0, 0.0]];
        let cum = [0.0, 1.0];
        let mut cells: Vec<Vec<(u32, f64, f64)>> = vec![Vec::new(); 3];
        for c in 0..n {
            if !blocked[c] {
                // One to three entries; MTR 0 always, 1 and 2 sometimes.
                for m in 0..3 {
                    if m == 0 || c % (m + 2) == 0 {
                        cells[m].push((c as u32, (c % 1000) as f64 / 1000.0, 1.0));
                    }
                }
            }
        }
        let mtrs: Vec<MtrInput> = cells
            .iter()
            .map(|cl| MtrInput {
                edge: 0,
                path: &path,
                cum_length: &cum,
                cells: cl,
            })
            .collect();
        let bytes = write(&FileInput {
            name: "rank",
            source_hash: 0,
            lambda: 1.0,
            width: w,
            height: h,
            cell_size: 1.0,
            origin: [0.0, 0.0],
            blocked: &blocked,
            mtrs: &mtrs,
            overlaps: &[(0, 1), (0, 2), (1, 2)],
        })
        .unwrap();
        let m = MtrMap::from_bytes(&bytes).unwrap();
        for c in 0..n {
            let got: Vec<_> = m.entries(c as u32).collect();
            if blocked[c] {
                assert!(got.is_empty());
                continue;
            }
            let want: Vec<u32> = (0..3)
                .filter(|&k| k == 0 || c % (k as usize + 2) == 0)
                .collect();
            assert_eq!(
                got.iter().map(|e| e.mtr).collect::<Vec<_>>(),
                want,
                "{w}x{h} cell {c}"
            );
            for e in &got {
                assert!((f64::from(e.s) - (c % 1000) as f64 / 1000.0).abs() < 1e-5);
                assert_eq!(e.t, 1.0);
            }
        }
    }
}
