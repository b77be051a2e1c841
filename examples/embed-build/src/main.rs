//! Loads the `.mtr` compiled by `build.rs` (embedded in the binary) and
//! prints a few lookups: which MTRs cover a free cell near the map centre,
//! with their intervals and supporting-path points.
use mtr_runtime::MtrMap;

/// Aligned to 4 bytes (not required by the format, it reads at any address).
#[repr(C, align(4))]
struct Aligned<const N: usize>([u8; N]);
static MAP: &Aligned<{ include_bytes!(concat!(env!("OUT_DIR"), "/map.mtr")).len() }> =
    &Aligned(*include_bytes!(concat!(env!("OUT_DIR"), "/map.mtr")));

fn main() {
    let map = match MtrMap::from_bytes(&MAP.0) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("embedded map is invalid: {e}");
            std::process::exit(1);
        }
    };
    println!(
        "map {:?}: {} x {} cells of {} units, {} MTRs, {} bytes embedded",
        map.name(),
        map.width(),
        map.height(),
        map.cell_size(),
        map.mtr_count(),
        MAP.0.len()
    );
    // The covered free cell nearest the grid centre (row-major scan outwards).
    let (w, h) = (map.width(), map.height());
    let centre = map.cell_center((h / 2) * w + w / 2);
    let cell = (0..w * h)
        .filter(|&c| map.is_free(c) && map.entries(c).next().is_some())
        .min_by(|&a, &b| {
            let d = |c: u32| {
                let p = map.cell_center(c);
                (p[0] - centre[0]).powi(2) + (p[1] - centre[1]).powi(2)
            };
            d(a).total_cmp(&d(b))
        });
    let Some(cell) = cell else {
        println!("no covered cell");
        return;
    };
    let p = map.cell_center(cell);
    println!(
        "point ({:.2}, {:.2}) is in cell {} (free: {})",
        p[0],
        p[1],
        cell,
        map.is_free(cell)
    );
    for e in map.entries(cell) {
        let a = map.path_point(e.mtr, e.s);
        let b = map.path_point(e.mtr, e.t);
        println!(
            "  MTR {}: sees s = {:.4} .. t = {:.4} of a path {:.2} long, from ({:.2}, {:.2}) to ({:.2}, {:.2}); visible: {}",
            e.mtr,
            e.s,
            e.t,
            map.path_length(e.mtr),
            a[0],
            a[1],
            b[0],
            b[1],
            map.line_of_sight(p, map.path_point(e.mtr, (e.s + e.t) / 2.0))
        );
    }
}
