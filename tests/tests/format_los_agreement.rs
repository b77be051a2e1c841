//! The one visibility rule (`mtr_runtime::los`, a fixed-point walk), which
//! the compiler asks through `mtrc::visibility` and the runtime applies,
//! against an independent brute force of the same rule (the simulator's
//! `GridEnv`, clipping the segment against every blocked cell near it), on
//! the queries the compiler makes (cell centre to cell centre, and cell
//! centre to points along the segment between two centres), on the grids of
//! polygon and grid maps. The compiler's adapter must give the runtime's
//! answer on the same points.
use mtr_runtime::MtrMap;
use mtr_sim::env::{Env, GridEnv};
use mtrc::read::{ReadOptions, read_map};
use mtrc::visibility::Visibility;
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
fn one_rule_matches_brute_force_on_compiler_queries() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf();
    let maps: Vec<PathBuf> = [
        "maps/bars.geojson",
        "maps/islands.geojson",
        "maps/external/maze-32-32-2.map",
        "maps/external/random-32-32-20.map",
        "maps/external/arena.map",
    ]
    .iter()
    .map(|p| root.join(p))
    .collect();
    for p in &maps {
        assert!(p.is_file(), "{}: bundled map missing", p.display());
    }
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
        let oracle = GridEnv {
            width: g.width,
            height: g.height,
            cell_size: g.cell_size as f32,
            origin: [g.origin[0] as f32, g.origin[1] as f32],
            blocked: g.blocked.clone(),
        };
        let adapter = Visibility::new(g);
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
            for (x, y) in [(pa, pb), (pb, pq)] {
                let (xf, yf) = ([x[0] as f32, x[1] as f32], [y[0] as f32, y[1] as f32]);
                let got = m.line_of_sight(xf, yf);
                assert_eq!(
                    got,
                    oracle.line_of_sight(xf, yf),
                    "{}: {x:?} -> {y:?}",
                    p.display()
                );
                assert_eq!(adapter.los(x, y), got, "{}: {x:?} -> {y:?}", p.display());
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
