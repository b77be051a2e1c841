//! The approximate medial axis of every real map keeps its promises, checked
//! here with code independent of `mtrc::medial_axis`: skeleton cells are
//! free; each edge is a 4-connected chain of skeleton cells from node to
//! node; each polyline runs through free cell centres in 8-neighbour steps
//! without crossing a diagonal pinch; one graph component per free
//! component that has skeleton; cycle rank = obstacle holes − ignored small
//! obstacles (and only obstacles that fit in a λ square are ever ignored);
//! the distance field's features are at the stated distance.
//!
//! Maps: the project's `maps/` (if present) and the shared external set
//! (`../shared/maps/external` or `$MTR_EXTERNAL_MAPS`; the test fails, saying so,
//! where it is absent).
//! Grids above 300 000 cells are skipped to keep the debug-mode test short;
//! the benchmark (`docs/benchmarks/medial-axis.md`) runs them all.
use mtrc::distance::distance_transform;
use mtrc::map::Grid;
use mtrc::medial_axis::{MaParams, MedialAxis, medial_axis};
use mtrc::read::{ReadOptions, read_map};
use std::path::{Path, PathBuf};

fn map_files() -> Vec<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let ext_dir = mtr_tests::external_maps_dir();
    let mut files = Vec::new();
    let mut walk = |dir: &Path, depth: u32| {
        fn rec(dir: &Path, depth: u32, out: &mut Vec<PathBuf>) {
            let Ok(rd) = std::fs::read_dir(dir) else {
                return;
            };
            for e in rd.flatten() {
                let p = e.path();
                if p.is_dir() && depth > 0 {
                    rec(&p, depth - 1, out);
                } else if p.is_file() {
                    let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
                    if !matches!(ext, "md" | "mesh" | "txt" | "json" | "toml" | "svg" | "mtr") {
                        out.push(p);
                    }
                }
            }
        }
        rec(dir, depth, &mut files);
    };
    walk(&root.join("maps"), 2);
    walk(&ext_dir, 1);
    files.sort();
    files
}

fn read(path: &Path) -> Option<Grid> {
    let mut r = read_map(path, &ReadOptions::default());
    if let Err(mtrc::error::ReadError::TooLarge { .. }) = r {
        r = read_map(
            path,
            &ReadOptions {
                cell_size: Some(100.0),
                ..Default::default()
            },
        );
    }
    r.ok().map(|m| m.grid)
}

/// Labels of the components of `set` (4- or 8-adjacency).
fn components(w: usize, h: usize, set: &[bool], eight: bool) -> (Vec<u32>, u32) {
    let mut lab = vec![u32::MAX; w * h];
    let mut n = 0;
    let mut st = Vec::new();
    for s in 0..w * h {
        if !set[s] || lab[s] != u32::MAX {
            continue;
        }
        lab[s] = n;
        st.push(s);
        while let Some(i) = st.pop() {
            let (c, r) = ((i % w) as i64, (i / w) as i64);
            for (dc, dr) in [
                (1, 0),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ] {
                if !eight && dc != 0 && dr != 0 {
                    continue;
                }
                let (nc, nr) = (c + dc, r + dr);
                if nc < 0 || nr < 0 || nc >= w as i64 || nr >= h as i64 {
                    continue;
                }
                let j = nr as usize * w + nc as usize;
                if set[j] && lab[j] == u32::MAX {
                    lab[j] = n;
                    st.push(j);
                }
            }
        }
        n += 1;
    }
    (lab, n)
}

fn check(name: &str, g: &Grid, ma: &MedialAxis, params: &MaParams) {
    let (w, h) = (g.width as usize, g.height as usize);
    let n = w * h;
    for i in 0..n {
        assert!(
            !ma.skeleton[i] || !g.blocked[i],
            "{name}: blocked skeleton cell"
        );
    }
    let graph = &ma.graph;
    // Union–find over nodes.
    let mut uf: Vec<usize> = (0..graph.nodes.len()).collect();
    fn find(uf: &mut [usize], x: usize) -> usize {
        let mut x = x;
        while uf[x] != x {
            uf[x] = uf[uf[x]];
            x = uf[x];
        }
        x
    }
    for (ei, e) in graph.edges.iter().enumerate() {
        assert_ne!(
            e.a, e.b,
            "{name}: edge {ei} is closed (loops are split by default)"
        );
        let cells = &ma.edge_cells[ei];
        assert_eq!(
            cells[0], ma.node_cells[e.a as usize],
            "{name}: edge {ei} start"
        );
        assert_eq!(
            *cells.last().unwrap(),
            ma.node_cells[e.b as usize],
            "{name}: edge {ei} end"
        );
        for k in 1..cells.len() {
            let (a, b) = (cells[k - 1] as usize, cells[k] as usize);
            let step = (a % w).abs_diff(b % w) + (a / w).abs_diff(b / w);
            assert_eq!(step, 1, "{name}: edge {ei} cells not 4-connected");
        }
        assert!(
            cells.iter().all(|&c| ma.skeleton[c as usize]),
            "{name}: edge {ei} off skeleton"
        );
        let vc = &ma.polyline_cells[ei];
        assert_eq!(vc.len(), e.polyline.len());
        let mut len = 0.0;
        for (k, &c) in vc.iter().enumerate() {
            let (cc, rr) = (c % g.width, c / g.width);
            assert!(!g.blocked[c as usize], "{name}: vertex on a blocked cell");
            assert_eq!(
                e.polyline[k],
                g.center(cc, rr),
                "{name}: vertex not at a cell centre"
            );
            if k > 0 {
                let p = vc[k - 1];
                let (pc, pr) = (p % g.width, p / g.width);
                let (dc, dr) = (pc.abs_diff(cc), pr.abs_diff(rr));
                assert!(
                    dc <= 1 && dr <= 1 && dc + dr > 0,
                    "{name}: edge {ei} polyline jumps"
                );
                if dc == 1 && dr == 1 {
                    assert!(
                        !(g.is_blocked(pc as i64, rr as i64) && g.is_blocked(cc as i64, pr as i64)),
                        "{name}: edge {ei} crosses a diagonal pinch"
                    );
                }
                len += ((dc * dc + dr * dr) as f64).sqrt() * g.cell_size;
            }
        }
        assert!(
            (len - e.length).abs() < 1e-6 * len.max(1.0),
            "{name}: edge {ei} length"
        );
        let (a, b) = (find(&mut uf, e.a as usize), find(&mut uf, e.b as usize));
        if a != b {
            uf[a.max(b)] = a.min(b);
        }
    }
    let roots: Vec<usize> = (0..graph.nodes.len()).map(|i| find(&mut uf, i)).collect();
    let mut distinct = roots.clone();
    distinct.sort();
    distinct.dedup();
    let free: Vec<bool> = g.blocked.iter().map(|&b| !b).collect();
    let (flab, _) = components(w, h, &free, false);
    let mut comp_root = std::collections::HashMap::new();
    for (k, &r) in roots.iter().enumerate() {
        let fc = flab[ma.node_cells[k] as usize];
        assert_eq!(
            *comp_root.entry(fc).or_insert(r),
            r,
            "{name}: two graph parts in one free component"
        );
    }
    // Holes and small obstacles.
    let (olab, no) = components(w, h, &g.blocked, true);
    let mut touches = vec![false; no as usize];
    let mut bbox = vec![(u32::MAX, 0u32, u32::MAX, 0u32); no as usize];
    for (i, &o) in olab.iter().enumerate() {
        if g.blocked[i] {
            let (c, r) = ((i % w) as u32, (i / w) as u32);
            let o = o as usize;
            touches[o] |= c == 0 || r == 0 || c as usize == w - 1 || r as usize == h - 1;
            let b = &mut bbox[o];
            *b = (b.0.min(c), b.1.max(c), b.2.min(r), b.3.max(r));
        }
    }
    let holes = touches.iter().filter(|&&t| !t).count() as i64;
    let small = (0..no as usize)
        .filter(|&o| {
            let b = bbox[o];
            !touches[o]
                && ((b.1 - b.0 + 1) as f64 * g.cell_size) <= params.min_obstacle
                && ((b.3 - b.2 + 1) as f64 * g.cell_size) <= params.min_obstacle
        })
        .count() as u32;
    assert!(
        ma.ignored_obstacles <= small,
        "{name}: ignored a large obstacle"
    );
    let rank = graph.edges.len() as i64 - graph.nodes.len() as i64 + distinct.len() as i64;
    assert_eq!(
        rank,
        holes - ma.ignored_obstacles as i64,
        "{name}: cycle rank"
    );
}

#[test]
fn medial_axis_of_every_map() {
    let files = map_files();
    assert!(
        !files.is_empty(),
        "no maps found under maps/ or the shared set"
    );
    let params = MaParams::default();
    let mut done = 0;
    for f in &files {
        let Some(g) = read(f) else { continue };
        if g.len() > 300_000 {
            continue;
        }
        let name = f.display().to_string();
        let df = distance_transform(&g);
        // Feature check on a sample of cells: the feature is blocked (or
        // outside) and at exactly the stored distance.
        for i in (0..g.len()).step_by(97) {
            let [fc, fr] = df.feature[i];
            assert!(
                g.is_blocked(fc as i64, fr as i64),
                "{name}: feature not blocked"
            );
            let (c, r) = ((i as u32 % g.width) as i64, (i as u32 / g.width) as i64);
            let d2 = (fc as i64 - c).pow(2) + (fr as i64 - r).pow(2);
            assert_eq!(d2 as f64, df.dist2[i], "{name}: feature distance");
        }
        let ma = medial_axis(&g, &df, &params);
        check(&name, &g, &ma, &params);
        if done == 0 {
            assert_eq!(
                ma,
                medial_axis(&g, &df, &params),
                "{name}: not deterministic"
            );
        }
        done += 1;
    }
    eprintln!("checked {done} maps");
}
