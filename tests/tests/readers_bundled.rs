//! Every map bundled in `maps/` and `maps/external/` reads without error,
//! and the four paper environments have the shape `maps/README.md` promises:
//! one connected free space (4-neighbour flood fill, an independent check
//! of the rasterizer's output), a size that fits 10-100 one-cell targets,
//! and the narrow gaps / passages their descriptions name.
use mtrc::map::Grid;
use mtrc::read::{ReadOptions, read_map};
use std::path::PathBuf;

fn maps_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../maps")
}

/// Sizes of the 4-connected components of free cells, largest first.
fn components(g: &Grid) -> Vec<usize> {
    let mut seen = vec![false; g.len()];
    let mut sizes = Vec::new();
    for start in 0..g.len() {
        if g.blocked[start] || seen[start] {
            continue;
        }
        let mut stack = vec![start];
        seen[start] = true;
        let mut n = 0;
        while let Some(i) = stack.pop() {
            n += 1;
            let (c, r) = g.coords(i);
            for (dc, dr) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
                let (nc, nr) = (c as i64 + dc, r as i64 + dr);
                if !g.is_blocked(nc, nr) {
                    let j = g.index(nc as u32, nr as u32);
                    if !seen[j] {
                        seen[j] = true;
                        stack.push(j);
                    }
                }
            }
        }
        sizes.push(n);
    }
    sizes.sort_unstable_by(|a, b| b.cmp(a));
    sizes
}

#[test]
fn every_bundled_map_reads() {
    let mut n = 0;
    for dir in [maps_dir(), maps_dir().join("external")] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        for f in files {
            let ext = f.extension().and_then(|e| e.to_str()).unwrap_or("");
            if matches!(ext, "md" | "png") || f.is_dir() {
                continue;
            }
            let m = read_map(&f, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
            assert!(m.grid.free_count() > 0, "{}", f.display());
            n += 1;
        }
    }
    assert!(n >= 10, "only {n} maps");
}

#[test]
fn paper_environments_have_their_promised_shape() {
    for (name, min_free, max_cells) in [
        ("disc", 6000, 12_000),
        ("bars", 8000, 12_000),
        ("islands", 7000, 12_000),
        ("rss", 2000, 10_000),
    ] {
        let m = read_map(
            &maps_dir().join(format!("{name}.geojson")),
            &ReadOptions::default(),
        )
        .unwrap();
        let g = &m.grid;
        assert!(
            g.free_count() >= min_free && g.len() <= max_cells,
            "{name}: {} free of {}",
            g.free_count(),
            g.len()
        );
        let comps = components(g);
        assert_eq!(comps.len(), 1, "{name}: free space splits into {comps:?}");
        assert!(m.polygons.is_some());
    }
    // bars: three fences cut by 2, 1 and 2 gaps = 8 bars; islands: many obstacles.
    let bars = read_map(&maps_dir().join("bars.geojson"), &ReadOptions::default()).unwrap();
    assert_eq!(bars.polygons.as_ref().unwrap().obstacles.len(), 8);
    let islands = read_map(&maps_dir().join("islands.geojson"), &ReadOptions::default()).unwrap();
    assert!(islands.polygons.as_ref().unwrap().obstacles.len() >= 60);
    // rss: the 5-unit passage holds a free 3x3 block but nowhere a 5x5 one.
    let rss = read_map(&maps_dir().join("rss.geojson"), &ReadOptions::default()).unwrap();
    let g = &rss.grid;
    let block_free = |c0: u32, r0: u32, k: u32| {
        (0..k).all(|dr| (0..k).all(|dc| !g.blocked[g.index(c0 + dc, r0 + dr)]))
    };
    let has_block =
        |k: u32| (0..g.height - k).any(|r| (0..g.width - k).any(|c| block_free(c, r, k)));
    assert!(has_block(3), "rss passage narrower than 3 cells");
    assert!(!has_block(5), "rss passage wider than intended");
}

#[test]
fn reading_is_deterministic_and_hash_tracks_options() {
    let p = maps_dir().join("islands.geojson");
    let a = read_map(&p, &ReadOptions::default()).unwrap();
    let b = read_map(&p, &ReadOptions::default()).unwrap();
    assert_eq!(a, b);
    let c = read_map(
        &p,
        &ReadOptions {
            cell_size: Some(0.5),
            ..Default::default()
        },
    )
    .unwrap();
    assert_ne!(a.source_hash, c.source_hash);
    assert_eq!((c.grid.width, c.grid.height), (200, 200));
}

/// A text map saved with a UTF-8 byte-order mark (as some editors do)
/// reads as the same map without it, in every text format among the maps
/// in `maps/` and `maps/external/`
/// (regression: a `.map` with a mark was refused, a `.json` was taken for
/// the wrong format).
#[test]
fn a_byte_order_mark_is_skipped() {
    let dir = std::env::temp_dir().join(format!("mtr-bom-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut checked = std::collections::BTreeSet::new();
    let files = std::fs::read_dir(maps_dir())
        .unwrap()
        .chain(std::fs::read_dir(maps_dir().join("external")).unwrap());
    for e in files {
        let p = e.unwrap().path();
        let ext = p.extension().and_then(|x| x.to_str()).unwrap_or("");
        if !["map", "geojson", "json", "poly", "obj", "mesh"].contains(&ext) {
            continue;
        }
        let plain = read_map(&p, &ReadOptions::default()).unwrap();
        let mut bytes = b"\xEF\xBB\xBF".to_vec();
        bytes.extend(std::fs::read(&p).unwrap());
        let q = dir.join(p.file_name().unwrap());
        std::fs::write(&q, bytes).unwrap();
        let marked = read_map(&q, &ReadOptions::default())
            .unwrap_or_else(|e| panic!("{} with a mark: {e}", p.display()));
        assert_eq!(marked.grid.blocked, plain.grid.blocked, "{}", p.display());
        assert_eq!(
            (marked.grid.width, marked.grid.height, marked.source_hash),
            (plain.grid.width, plain.grid.height, plain.source_hash),
            "{}",
            p.display()
        );
        checked.insert(ext.to_string());
    }
    // GeoJSON, Moving AI, earcut JSON, Polyanya .poly and OBJ at least.
    assert!(
        checked.len() >= 5,
        "only {checked:?} among the bundled maps"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
