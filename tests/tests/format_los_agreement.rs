//! The runtime's line of sight (`mtr_runtime`, fixed-point walk) and the
//! compiler's (`mtrc::visibility::grid_los`, f64 DDA) implement the team's
//! grid rule independently. On the queries the compiler makes (cell centre
//! to cell centre, and cell centre to points along the segment between two
//! centres) they must agree. (Where the rule is silent they differ in
//! measure-zero cases only: an endpoint exactly on a pinch vertex, and a
//! segment lying exactly on a grid line; see docs/design/format.md.)
use mtr_runtime::MtrMap;
use mtrc::read::{ReadOptions, read_map};
use mtrc::visibility::grid_los;
use std::path::PathBuf;

struct Lcg(u64);
impl Lcg {
    fn below(&mut self, n: u64) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 33) % n
    }
}

#[test]
fn runtime_and_compiler_agree_on_cell_centres() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf();
    let mut maps: Vec<PathBuf> = [
        "maps/bars.geojson",
        "maps/islands.geojson",
        "maps/external/maze-32-32-2.map",
        "maps/external/random-32-32-20.map",
        "maps/external/arena.map",
    ]
    .iter()
    .map(|p| root.join(p))
    .filter(|p| p.is_file())
    .collect();
    maps.sort();
    assert!(!maps.is_empty());
    let mut rng = Lcg(7);
    let mut checked = 0u32;
    let mut visible = 0u32;
    for p in &maps {
        let map = read_map(p, &ReadOptions::default()).unwrap();
        let g = &map.grid;
        // A file with the grid only: the runtime's view of the same cells.
        let bytes = mtr_format::write::write(&mtr_format::write::FileInput {
            name: "los",
            source_hash: 0,
            lambda: 1.0,
            width: g.width,
            height: g.height,
            cell_size: g.cell_size,
            origin: g.origin,
            blocked: &g.blocked,
            mtrs: &[],
            overlaps: &[],
        })
        .unwrap();
        let m = MtrMap::from_bytes(&bytes).unwrap();
        let free: Vec<u32> = (0..g.blocked.len() as u32)
            .filter(|&i| !g.blocked[i as usize])
            .collect();
        for _ in 0..20_000 {
            let a = free[rng.below(free.len() as u64) as usize];
            let b = free[rng.below(free.len() as u64) as usize];
            let (ca, cb) = (g.coords(a as usize), g.coords(b as usize));
            let pa = g.center(ca.0, ca.1);
            let pb = g.center(cb.0, cb.1);
            // Also a point a quarter of the way between the centres.
            let pq = [
                pa[0] + (pb[0] - pa[0]) * 0.25,
                pa[1] + (pb[1] - pa[1]) * 0.25,
            ];
            // Skip the measure-zero cases where the two readings differ.
            let on_line = |q: [f64; 2]| {
                ((q[0] - g.origin[0]) / g.cell_size).fract() == 0.0
                    || ((q[1] - g.origin[1]) / g.cell_size).fract() == 0.0
            };
            let pairs: &[([f64; 2], [f64; 2])] = if on_line(pq) {
                &[(pa, pb)]
            } else {
                &[(pa, pb), (pb, pq)]
            };
            for &(x, y) in pairs {
                let want = grid_los(g, x, y);
                let got = m.line_of_sight([x[0] as f32, x[1] as f32], [y[0] as f32, y[1] as f32]);
                assert_eq!(got, want, "{}: {x:?} -> {y:?}", p.display());
                checked += 1;
                visible += u32::from(got);
            }
        }
    }
    assert!(
        visible > checked / 20 && visible < checked * 19 / 20,
        "{visible}/{checked}"
    );
}
