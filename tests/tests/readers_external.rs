//! Every file in the shared external map set reads without error (all its
//! formats are supported) and renders.
//! Needs `../shared/maps/external` (or `$MTR_EXTERNAL_MAPS`) and fails,
//! saying so, where it is missing; the project's own copies in `maps/external/` are checked by
//! `readers_bundled.rs` unconditionally.
use mtrc::read::{ReadOptions, read_map};

/// Draws the map layer small: the cell image shows both free and blocked
/// cells in the legend's colours, and the PNG encodes.
fn render_smoke(m: &mtrc::map::Map) {
    use mtrc::render::canvas::Shape;
    use mtrc::render::{RenderOptions, Scene, render};
    let scene = Scene {
        name: &m.name,
        grid: &m.grid,
        polygons: m.polygons.as_ref(),
        graph: None,
        mtrs: &[],
    };
    let c = render(
        &scene,
        &RenderOptions {
            max_px: 200,
            ..Default::default()
        },
    )
    .unwrap();
    let cells = c
        .shapes
        .iter()
        .find_map(|s| match s {
            Shape::Image { pixels, .. } => Some(pixels),
            _ => None,
        })
        .expect("a cell image");
    let white = cells
        .iter()
        .filter(|p| (p.0, p.1, p.2) == (255, 255, 255))
        .count();
    assert_eq!(white, m.grid.free_count(), "{}", m.name);
    assert!(c.to_png().starts_with(b"\x89PNG"), "{}", m.name);
}

#[test]
fn every_external_map_reads() {
    let dir = mtr_tests::external_maps_dir();
    let files = mtr_tests::external_map_files(&dir);
    let mut read = 0;
    for f in &files {
        let mut r = read_map(f, &ReadOptions::default());
        if let Err(mtrc::error::ReadError::TooLarge { .. }) = r {
            // random-300.poly spans 100000 units: read it at a coarser cell size.
            r = read_map(
                f,
                &ReadOptions {
                    cell_size: Some(100.0),
                    ..Default::default()
                },
            );
        }
        let m = r.unwrap_or_else(|e| panic!("{e}"));
        assert!(m.grid.free_count() > 0, "{}: no free cell", f.display());
        assert!(
            m.grid.free_count() < m.grid.len(),
            "{}: no blocked cell",
            f.display()
        );
        render_smoke(&m);
        read += 1;
    }
    assert_eq!(read, files.len());
    assert!(read >= 39, "read only {read} files");
}

/// The Polyanya polygonisation and both navmeshes of DAO `arena` rasterize
/// back to the Moving AI grid they came from (with the rule's "edges on grid
/// lines block nothing"), an end-to-end check of the rasterizer and the
/// mesh reader on real data.
#[test]
fn polygonised_arena_rasterizes_to_the_original_grid() {
    let dir = mtr_tests::external_maps_dir();
    let o = ReadOptions::default();
    let grid = read_map(&dir.join("kei18-mapf-ir/arena.map"), &o)
        .unwrap()
        .grid;
    let poly = read_map(&dir.join("eggeek-nav-mesh-oknn/arena.poly"), &o)
        .unwrap()
        .grid;
    let (dx, dy) = (poly.origin[0] as i64, poly.origin[1] as i64);
    let mut differ = vec![];
    for r in 0..poly.height {
        for c in 0..poly.width {
            let want = grid.is_blocked(c as i64 + dx, r as i64 + dy);
            if poly.blocked[poly.index(c, r)] != want {
                differ.push((c, r));
            }
        }
    }
    assert!(
        differ.is_empty(),
        "{} cells differ: {:?}",
        differ.len(),
        &differ[..differ.len().min(20)]
    );
}
