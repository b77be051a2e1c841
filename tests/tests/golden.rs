//! Golden `.mtr` files and round trips.
//!
//! * `golden_bundled_maps`: every bundled map (`maps/*.geojson`) compiled
//!   with default parameters must equal `tests/golden/<name>.mtr` byte for
//!   byte, and its `mtrc inspect` text must equal `tests/golden/<name>.txt`.
//!   `UPDATE_GOLDEN=1 cargo test -p mtr-tests --release --test golden`
//!   rewrites them deliberately (review the diff of the `.txt` files).
//! * For those maps and for every external map, the runtime's lookups
//!   on the written bytes are checked against the compiler's in-memory
//!   `Compiled` for every cell (free flag, entry list with s, t within the
//!   stated quantization), every MTR (path vertices, length, points at the
//!   vertices' parameters, overlaps); and the lazy walk the planner reads
//!   cells with (`CellEntries::next_lazy`) against the decoder, every cell.
use mtr_runtime::MtrMap;
use mtrc::model::{CompileParams, Compiled};
use mtrc::read::{ReadOptions, read_map};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Quantization bound of FORMAT.md §5.4 plus f32 rounding of the division.
const Q: f64 = 0.5 / 65535.0 + 1e-6;

/// Runtime lookups on `bytes` equal the compiler's `c`, for every cell.
pub fn check_lookups(c: &Compiled, bytes: &[u8]) {
    let m = MtrMap::from_bytes(bytes).unwrap_or_else(|e| panic!("{}: {e}", c.name));
    let file = mtr_format::read::MtrFile::parse(bytes).unwrap();
    let g = &c.grid;
    assert_eq!((m.width(), m.height()), (g.width, g.height));
    assert_eq!(m.cell_size(), g.cell_size as f32);
    assert_eq!(m.origin(), [g.origin[0] as f32, g.origin[1] as f32]);
    assert_eq!(m.mtr_count() as usize, c.mtrs.len());
    assert_eq!(m.source_hash(), c.source_hash);
    let n = g.blocked.len();
    let mut per_cell: Vec<Vec<(u32, f64, f64)>> = vec![Vec::new(); n];
    for mtr in &c.mtrs {
        for x in &mtr.cells {
            per_cell[x.cell as usize].push((mtr.id, x.s, x.t));
        }
    }
    for (i, want) in per_cell.iter_mut().enumerate() {
        let cell = i as u32;
        assert_eq!(
            m.is_free(cell),
            !g.blocked[i],
            "{}: cell {i} free flag",
            c.name
        );
        want.sort_by_key(|e| e.0);
        let got: Vec<_> = m.entries(cell).collect();
        assert_eq!(got.len(), want.len(), "{}: cell {i} entry count", c.name);
        for (e, w) in got.iter().zip(want.iter()) {
            assert_eq!(e.mtr, w.0, "{}: cell {i}", c.name);
            assert!(
                (f64::from(e.s) - w.1).abs() <= Q,
                "{}: cell {i} mtr {} s {} vs {}",
                c.name,
                w.0,
                e.s,
                w.1
            );
            assert!(
                (f64::from(e.t) - w.2).abs() <= Q,
                "{}: cell {i} mtr {} t {} vs {}",
                c.name,
                w.0,
                e.t,
                w.2
            );
        }
        if i % 7 == 0 {
            assert_eq!(m.cell_at(m.cell_center(cell)), Some(cell));
        }
        // The planner's walk (ids, ends read on demand) reads the stored
        // entries the decoder reads.
        let decoded: Vec<_> = file.cell_entries(cell).collect();
        let mut lazy = file.cell_entries(cell);
        let mut walked = Vec::new();
        while let Some((mtr, ends)) = lazy.next_lazy() {
            let (s, t) = ends.get();
            walked.push(mtr_format::layout::RawEntry { mtr, s, t });
        }
        assert_eq!(walked, decoded, "{}: cell {i} lazy walk", c.name);
    }
    for mtr in &c.mtrs {
        let id = mtr.id;
        let verts: Vec<[f32; 2]> = m.path_vertices(id).collect();
        let want: Vec<[f32; 2]> = mtr
            .path
            .iter()
            .map(|p| [p[0] as f32, p[1] as f32])
            .collect();
        assert_eq!(verts, want, "{}: mtr {id} path", c.name);
        let len = f64::from(m.path_length(id));
        assert!(
            (len - mtr.length).abs() <= 1e-5 * (1.0 + mtr.length),
            "{}: mtr {id} length {len} vs {}",
            c.name,
            mtr.length
        );
        for (k, p) in mtr.path.iter().enumerate() {
            if mtr.length <= 0.0 {
                break;
            }
            let s = (mtr.cum_length[k] / mtr.length) as f32;
            let q = m.path_point(id, s);
            let tol = 1e-3 * (1.0 + mtr.length);
            assert!(
                (f64::from(q[0]) - p[0]).abs() <= tol && (f64::from(q[1]) - p[1]).abs() <= tol,
                "{}: mtr {id} vertex {k}: {q:?} vs {p:?}",
                c.name
            );
        }
        let mut ov: Vec<u32> = c
            .overlaps
            .iter()
            .filter_map(|&(a, b)| {
                if a == id {
                    Some(b)
                } else if b == id {
                    Some(a)
                } else {
                    None
                }
            })
            .collect();
        ov.sort_unstable();
        ov.dedup();
        assert_eq!(
            m.overlapping(id).collect::<Vec<_>>(),
            ov,
            "{}: mtr {id} overlaps",
            c.name
        );
    }
}

fn bundled_maps() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("maps"))
        .into_iter()
        .flatten()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "geojson"))
        .collect();
    v.sort();
    v
}

fn compare_or_update(path: &Path, bytes: &[u8], update: bool, what: &str) {
    if update {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        mtrc::fsutil::write_atomic(path, bytes).unwrap();
        return;
    }
    let old = std::fs::read(path).unwrap_or_else(|_| {
        panic!(
            "missing {}: run UPDATE_GOLDEN=1 cargo test -p mtr-tests --release --test golden",
            path.display()
        )
    });
    assert!(
        old == bytes,
        "{what} {} differs from a fresh compile (UPDATE_GOLDEN=1 refreshes it deliberately)",
        path.display()
    );
}

#[test]
fn golden_bundled_maps() {
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    let maps = bundled_maps();
    let golden_dir = root().join("tests/golden");
    let have_golden = std::fs::read_dir(&golden_dir)
        .into_iter()
        .flatten()
        .any(|e| e.unwrap().path().extension().is_some_and(|x| x == "mtr"));
    if maps.is_empty() {
        assert!(
            !have_golden,
            "golden files exist but the bundled maps/ are missing"
        );
        eprintln!("no bundled maps yet; nothing to compare");
        return;
    }
    for p in &maps {
        let map = read_map(p, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        let c = mtrc::compile::compile(&map, &CompileParams::default())
            .unwrap_or_else(|e| panic!("{e}"));
        let bytes = mtrc::mtrfile::to_bytes(&c);
        let stem = p.file_stem().unwrap().to_str().unwrap();
        compare_or_update(
            &golden_dir.join(format!("{stem}.mtr")),
            &bytes,
            update,
            "golden file",
        );
        let text = mtrc::mtrfile::inspect_text(&bytes).unwrap();
        compare_or_update(
            &golden_dir.join(format!("{stem}.txt")),
            text.as_bytes(),
            update,
            "golden dump",
        );
        check_lookups(&c, &bytes);
        // Decoding the file and encoding again gives the same bytes.
        let mut d = mtrc::mtrfile::decode(&bytes).unwrap();
        d.params = c.params.clone();
        assert!(
            mtrc::mtrfile::to_bytes(&d) == bytes,
            "{stem}: decode → encode is not a fixed point"
        );
    }
}

/// Every external map file the readers accept (all formats, default
/// options; `TooLarge` ones at a coarser cell size as in
/// `readers_external.rs`): compile → write → load → every lookup equals the
/// compiler's result. Fails, saying so, where the shared map set is absent.
#[test]
fn roundtrip_every_external_map() {
    let dir = mtr_tests::external_maps_dir();
    let mut files = mtr_tests::external_map_files(&dir);
    files.retain(|p| p.extension().is_some_and(|e| e != "md" && e != "mesh"));
    let mut done = 0;
    for p in &files {
        let mut r = read_map(p, &ReadOptions::default());
        if let Err(mtrc::error::ReadError::TooLarge { .. }) = r {
            r = read_map(
                p,
                &ReadOptions {
                    cell_size: Some(100.0),
                    ..Default::default()
                },
            );
        }
        let Ok(map) = r else { continue };
        // Bounded CI time: grids up to 512² cells (the benchmark size); the
        // larger ones are covered by `cargo bench --bench format`'s loads.
        if map.grid.len() > 512 * 512 {
            eprintln!("skip {} ({} cells)", p.display(), map.grid.len());
            continue;
        }
        let t = std::time::Instant::now();
        let c = match mtrc::compile::compile(&map, &CompileParams::default()) {
            Ok(c) => c,
            Err(e) => panic!("{}: {e}", p.display()),
        };
        let bytes = mtrc::mtrfile::to_bytes(&c);
        check_lookups(&c, &bytes);
        if c.grid.width <= 64 && c.grid.height <= 64 {
            let one = CompileParams {
                threads: Some(1),
                ..CompileParams::default()
            };
            let again = mtrc::mtrfile::to_bytes(&mtrc::compile::compile(&map, &one).unwrap());
            assert!(
                again == bytes,
                "{}: .mtr bytes differ between thread counts",
                p.display()
            );
        }
        eprintln!(
            "ok {} ({} cells, {:.1} s)",
            p.display(),
            map.grid.len(),
            t.elapsed().as_secs_f64()
        );
        done += 1;
    }
    assert!(done >= 15, "only {done} external maps round-tripped");
}

/// Small valid files that seed the fuzzer (`.ci/fuzz.sh`): the hand-built
/// sample and two small external maps from `maps/external/`. They must
/// load (a format change shows here); `UPDATE_GOLDEN=1` recompiles them.
/// Unlike the golden files they need not match the current compiler.
#[test]
fn fuzz_seeds_load() {
    let dir = root().join("fuzz/seeds/from_bytes");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        let sample = mtrc::mtrfile::to_bytes(&mtrc::mtrfile::sample_compiled());
        compare_or_update(&dir.join("sample.mtr"), &sample, true, "fuzz seed");
        for name in ["maze-32-32-2.map", "random-32-32-20.map"] {
            let p = root().join("maps/external").join(name);
            if !p.is_file() {
                continue;
            }
            let map = read_map(&p, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
            let c = mtrc::compile::compile(&map, &CompileParams::default())
                .unwrap_or_else(|e| panic!("{e}"));
            let bytes = mtrc::mtrfile::to_bytes(&c);
            check_lookups(&c, &bytes);
            compare_or_update(
                &dir.join(name.replace(".map", ".mtr")),
                &bytes,
                true,
                "fuzz seed",
            );
        }
    }
    let mut n = 0;
    for f in std::fs::read_dir(&dir).unwrap() {
        let p = f.unwrap().path();
        let b = std::fs::read(&p).unwrap();
        MtrMap::from_bytes(&b).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        n += 1;
    }
    assert!(n >= 1, "no fuzz seeds");
}
