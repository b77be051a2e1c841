//! Render tests on hand-made scenes: every layer draws, colours land where
//! the model says, errors are reported, output is deterministic.
use super::*;
use crate::map::{Grid, Polygon, PolygonMap};
use crate::model::{MaEdge, MaNode, MedialGraph, Mtr, MtrCell, NodeKind};

fn scene_parts() -> (Grid, PolygonMap, MedialGraph, Vec<Mtr>) {
    let mut g = Grid::new_free(10, 6, 1.0, [0.0, 0.0]);
    for r in 2..4 {
        for c in 4..6 {
            let i = g.index(c, r);
            g.blocked[i] = true;
        }
    }
    let pm = PolygonMap {
        boundary: None,
        obstacles: vec![Polygon {
            outer: vec![[4.0, 2.0], [6.0, 2.0], [6.0, 4.0], [4.0, 4.0]],
            holes: vec![],
        }],
    };
    let graph = MedialGraph {
        nodes: vec![
            MaNode {
                pos: [1.0, 1.0],
                kind: NodeKind::End,
            },
            MaNode {
                pos: [9.0, 1.0],
                kind: NodeKind::Junction,
            },
        ],
        edges: vec![MaEdge {
            a: 0,
            b: 1,
            polyline: vec![[1.0, 1.0], [5.0, 1.0], [9.0, 1.0]],
            length: 8.0,
        }],
    };
    let path = vec![[1.0, 1.0], [9.0, 1.0]];
    let cells0: Vec<MtrCell> = (0..10)
        .map(|c| MtrCell {
            cell: c,
            s: c as f64 / 10.0,
            t: (c as f64 + 1.0) / 10.0,
        })
        .collect();
    let cells1: Vec<MtrCell> = (50..60)
        .map(|c| MtrCell {
            cell: c,
            s: 0.0,
            t: 1.0,
        })
        .collect();
    let mtrs = vec![
        Mtr {
            id: 0,
            edge: 0,
            path: path.clone(),
            cum_length: vec![0.0, 8.0],
            length: 8.0,
            cells: cells0,
        },
        Mtr {
            id: 1,
            edge: 0,
            path,
            cum_length: vec![0.0, 8.0],
            length: 8.0,
            cells: cells1,
        },
    ];
    (g, pm, graph, mtrs)
}

fn decode(png: &[u8]) -> (u32, u32, Vec<u8>) {
    let d = png::Decoder::new(std::io::Cursor::new(png));
    let mut r = d.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    (info.width, info.height, buf)
}

/// Colour of the picture pixel at the centre of cell (c, r).
/// The picture colour at the centre of cell `(c, r)` of a polygon map's
/// picture (drawn y up: row 0 at the bottom).
fn cell_pixel(png: &[u8], g: &Grid, opts: &RenderOptions, c: u32, r: u32) -> [u8; 3] {
    cell_pixel_rows(png, g, opts, c, g.height - 1 - r)
}

/// The picture colour at the centre of cell column `c`, picture row `pr`
/// (0 = top).
fn cell_pixel_rows(png: &[u8], g: &Grid, opts: &RenderOptions, c: u32, pr: u32) -> [u8; 3] {
    let (w, _, px) = decode(png);
    let ppc = (opts.max_px as f64 / g.width.max(g.height) as f64).min(32.0);
    let x = (MARGIN + (c as f64 + 0.5) * ppc) as usize;
    let y = (48.0 + (pr as f64 + 0.5) * ppc) as usize;
    let i = (y * w as usize + x) * 4;
    [px[i], px[i + 1], px[i + 2]]
}

#[test]
fn every_layer_renders_and_is_deterministic() {
    let (g, pm, graph, mtrs) = scene_parts();
    let scene = Scene {
        name: "t",
        grid: &g,
        polygons: Some(&pm),
        graph: Some(&graph),
        mtrs: &mtrs,
    };
    for layer in [
        Layer::Map,
        Layer::Grid,
        Layer::Ma,
        Layer::Mtr,
        Layer::Overview,
    ] {
        let o = RenderOptions {
            layer,
            mtr: Some(0),
            max_px: 300,
        };
        let a = render(&scene, &o).unwrap();
        let png = a.to_png();
        let (w, h, _) = decode(&png);
        assert_eq!((w, h), (a.width, a.height));
        assert_eq!(
            png,
            render(&scene, &o).unwrap().to_png(),
            "{layer:?} not deterministic"
        );
        let svg = a.to_svg();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
    }
}

#[test]
fn colours_are_where_the_model_puts_them() {
    let (g, pm, graph, mtrs) = scene_parts();
    let scene = Scene {
        name: "t",
        grid: &g,
        polygons: Some(&pm),
        graph: Some(&graph),
        mtrs: &mtrs,
    };
    let o = RenderOptions {
        layer: Layer::Map,
        mtr: None,
        max_px: 300,
    };
    let png = render(&scene, &o).unwrap().to_png();
    assert_eq!(cell_pixel(&png, &g, &o, 0, 4), [255, 255, 255]);
    // Blocked cell (4, 2) away from the outline's stroke.
    let p = cell_pixel(&png, &g, &o, 4, 2);
    assert!(p[0] < 80 && p[2] < 90, "{p:?}");
    // The same grid without polygons (a grid map) is drawn y down: row 2
    // is picture row 2, and the flipped position is free.
    let grid_only = Scene {
        polygons: None,
        ..scene
    };
    let png_down = render(&grid_only, &o).unwrap().to_png();
    let p = cell_pixel_rows(&png_down, &g, &o, 4, 2);
    assert!(p[0] < 80 && p[2] < 90, "{p:?}");
    // Every cell: the y-down picture's row r is the y-up picture's row H-1-r,
    // and its colour is the cell's state.
    for r in 0..g.height {
        for c in 0..g.width {
            let down = cell_pixel_rows(&png_down, &g, &o, c, r);
            let blocked = down[0] < 80 && down[2] < 90;
            assert_eq!(blocked, g.is_blocked(c as i64, r as i64), "({c}, {r})");
            let up = cell_pixel(&png, &g, &o, c, r);
            assert_eq!(up[0] < 80 && up[2] < 90, blocked, "({c}, {r}) flipped");
        }
    }
    // MTR layer: cell (3, 0) of MTR 0 has s = 0.3, t = 0.4. The path runs
    // along y = 1 (a row boundary), so row 0's centres are clear of it.
    let o = RenderOptions {
        layer: Layer::Mtr,
        mtr: Some(0),
        max_px: 300,
    };
    let png = render(&scene, &o).unwrap().to_png();
    let want = st_color(0.3, 0.4);
    assert_eq!(cell_pixel(&png, &g, &o, 3, 0), [want.0, want.1, want.2]);
    // Overview: row 5 covered once, row 3 col 0 uncovered.
    let o = RenderOptions {
        layer: Layer::Overview,
        mtr: None,
        max_px: 300,
    };
    let png = render(&scene, &o).unwrap().to_png();
    let c1 = count_color(1, 1);
    assert_eq!(cell_pixel(&png, &g, &o, 2, 5), [c1.0, c1.1, c1.2]);
    assert_eq!(
        cell_pixel(&png, &g, &o, 0, 3),
        [UNCOVERED.0, UNCOVERED.1, UNCOVERED.2]
    );
}

#[test]
fn missing_data_and_bad_ids_are_errors() {
    let (g, _, graph, mtrs) = scene_parts();
    let scene = Scene {
        name: "t",
        grid: &g,
        polygons: None,
        graph: None,
        mtrs: &[],
    };
    let o = |layer, mtr| RenderOptions {
        layer,
        mtr,
        max_px: 200,
    };
    assert!(matches!(
        render(&scene, &o(Layer::Ma, None)),
        Err(RenderError::Missing { .. })
    ));
    assert!(matches!(
        render(&scene, &o(Layer::Overview, None)),
        Err(RenderError::Missing { .. })
    ));
    let scene = Scene {
        name: "t",
        grid: &g,
        polygons: None,
        graph: Some(&graph),
        mtrs: &mtrs,
    };
    assert_eq!(
        render(&scene, &o(Layer::Mtr, Some(7))).unwrap_err(),
        RenderError::NoSuchMtr { id: 7, count: 2 }
    );
}

#[test]
fn path_points_and_nice_steps() {
    let (_, _, _, mtrs) = scene_parts();
    assert_eq!(path_point(&mtrs[0], 0.5), [5.0, 1.0]);
    assert_eq!(path_point(&mtrs[0], 1.0), [9.0, 1.0]);
    assert_eq!(nice_step(3.2), 5.0);
    assert_eq!(nice_step(10.0), 10.0);
    assert_eq!(nice_step(0.013), 0.02);
}
