//! The prediction that follows each target's cell along
//! (`predict::advance_tracked`, what the planner runs n·h times a frame)
//! against the prediction step as it was written before it
//! (`reference_advance` below: three cell lookups per step, the square
//! root up front): the same positions, velocities and cells, bit for bit,
//! over 20-step predictions from random starts and velocities — slow and
//! fast, diagonal into corners, along walls, off the map, NaN and infinite
//! — on a walled ASCII map and on the bundled *bars* map. The planner's
//! form (`predict::advance_known`, which also carries whether the cell is
//! known free, so a step that stays in it reads no occupancy) against the
//! same reference.
// `!(a > b)` is the reference's own test: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[path = "planner_util/mod.rs"]
mod util;

use mtr_runtime::MtrMap;
use mtr_runtime::predict::{advance_known, advance_tracked};
use mtr_tests::Rng;
use mtrc::read::{ReadOptions, read_map};
use util::*;

fn free_at(map: &MtrMap, p: [f32; 2]) -> bool {
    map.cell_at(p).is_some_and(|c| map.is_free(c))
}

/// The prediction step before the tracked cells, verbatim in its rules.
fn reference_advance(map: &MtrMap, p: [f32; 2], v: [f32; 2], dt: f32) -> ([f32; 2], [f32; 2]) {
    let mut v = v;
    let mut p = p;
    let cs = map.cell_size();
    let dx = v[0] * dt;
    let dy = v[1] * dt;
    let len = (dx * dx + dy * dy).sqrt();
    if !(len > 0.0) || !(cs > 0.0) {
        return (p, [0.0, 0.0]);
    }
    if dx.abs() <= cs && dy.abs() <= cs {
        let q = [p[0] + dx, p[1] + dy];
        if let (Some(cp), Some(cq)) = (map.cell_at(p), map.cell_at(q))
            && map.is_free(cq)
        {
            let w = map.width();
            let (px, py, qx, qy) = (cp % w, cp / w, cq % w, cq / w);
            if px == qx || py == qy || (free_at(map, [q[0], p[1]]) && free_at(map, [p[0], q[1]])) {
                return (q, v);
            }
        }
    }
    let subs = (len / (0.5 * cs)).ceil().clamp(1.0, 16.0);
    let h = dt / subs;
    let mut k = 0.0;
    while k < subs {
        k += 1.0;
        let q = [p[0] + v[0] * h, p[1] + v[1] * h];
        if free_at(map, q) {
            p = q;
            continue;
        }
        let qx = [p[0] + v[0] * h, p[1]];
        let qy = [p[0], p[1] + v[1] * h];
        if v[0] != 0.0 && free_at(map, qx) {
            p = qx;
            v = [v[0], 0.0];
        } else if v[1] != 0.0 && free_at(map, qy) {
            p = qy;
            v = [0.0, v[1]];
        } else {
            return (p, [0.0, 0.0]);
        }
    }
    (p, v)
}

fn bits(p: [f32; 2]) -> [u32; 2] {
    [p[0].to_bits(), p[1].to_bits()]
}

fn value(r: &mut Rng, span: f32) -> f32 {
    match r.next_u64() % 24 {
        0 => f32::NAN,
        1 => f32::INFINITY,
        2 => -1e-30,
        3 => 0.0,
        // On a cell edge.
        4 => (r.next_u64() % (span as u64 + 1)) as f32,
        _ => (r.next_u64() % 100_000) as f32 / 100_000.0 * (span + 4.0) - 2.0,
    }
}

fn check(map: &MtrMap, trials: u32, seed: u64) -> (u32, u32) {
    let mut r = Rng(seed);
    let span = map.width().max(map.height()) as f32 * map.cell_size();
    let mut slow_paths = 0;
    let mut stayed = 0;
    for _ in 0..trials {
        let mut p = [value(&mut r, span), value(&mut r, span)];
        // Velocities from still to four cells a step (Δt 0.1 s).
        let speed = [0.0, 3.0, 10.0, 14.0, 40.0][(r.next_u64() % 5) as usize];
        let a = (r.next_u64() % 3600) as f32 / 3600.0 * core::f32::consts::TAU;
        let mut v = if r.next_u64().is_multiple_of(10) {
            [value(&mut r, 50.0), value(&mut r, 50.0)]
        } else {
            [speed * a.cos(), speed * a.sin()]
        };
        if r.next_u64().is_multiple_of(4) {
            // Axis-aligned and exact diagonals: the corner cases.
            v = [[speed, 0.0], [0.0, -speed], [speed, speed], [-speed, speed]]
                [(r.next_u64() % 4) as usize];
        }
        let (mut tp, mut tv) = (p, v);
        let mut cp = map.cell_xy(tp);
        // The planner's form: what each step learnt of its cell carried on.
        let (mut kp, mut kv, mut kc, mut kfree) = (p, v, cp, false);
        for step in 0..20 {
            let (rp, rv) = reference_advance(map, p, v, 0.1);
            let (np, nv, nc) = advance_tracked(map, tp, cp, tv, 0.1);
            let known = advance_known(map, kp, kc, kfree, kv, 0.1);
            assert_eq!(
                (bits(known.0), bits(known.1), known.2),
                (bits(rp), bits(rv), map.cell_xy(rp)),
                "known-free step {step} from {p:?}, v {v:?}"
            );
            if known.3 {
                // It says free only of a free cell.
                let cell = known.2.map(|(c, r)| map.cell_index(c, r));
                assert!(cell.is_some_and(|c| map.is_free(c)), "step {step}");
            }
            // Steps that took the shortcut: a moving target staying in a
            // cell known free.
            if kfree && known.2 == kc && bits(known.0) != bits(kp) {
                stayed += 1;
            }
            (kp, kv, kc, kfree) = known;
            assert_eq!(
                bits(np),
                bits(rp),
                "position at step {step} from {p:?}, v {v:?}"
            );
            assert_eq!(
                bits(nv),
                bits(rv),
                "velocity at step {step} from {p:?}, v {v:?}"
            );
            assert_eq!(nc, map.cell_xy(rp), "cell at step {step}");
            assert_eq!(
                nc.map(|(c, r)| map.cell_index(c, r)),
                map.cell_at(rp),
                "index at step {step}"
            );
            if bits(rv) != bits(v) {
                slow_paths += 1;
            }
            (p, v) = (rp, rv);
            (tp, tv, cp) = (np, nv, nc);
        }
    }
    (slow_paths, stayed)
}

#[test]
fn tracked_prediction_matches_the_reference_on_a_walled_map() {
    const ROWS: &[&str] = &[
        "##################",
        "#........#.......#",
        "#..##....#...#...#",
        "#..##........#...#",
        "#.......##.......#",
        "#.#.#...##...###.#",
        "#................#",
        "##################",
    ];
    let bytes = compile_bytes(&ascii_map("walled", ROWS));
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let (slid, stayed) = check(&map, 4000, 0x5eed_0001);
    // The walls must have been hit (velocities changed by sliding or
    // stopping), or the slow path went untested; and moving targets must
    // have stayed in cells known free, or the shortcut went untested.
    assert!(slid > 1000, "only {slid} steps slid or stopped");
    assert!(stayed > 1000, "only {stayed} steps stayed in a known cell");
}

#[test]
fn tracked_prediction_matches_the_reference_on_bars() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../maps/bars.geojson");
    let map = read_map(&path, &ReadOptions::default()).expect("bundled bars map");
    let bytes = compile_bytes(&map);
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let (slid, stayed) = check(&map, 2000, 0x5eed_0002);
    assert!(slid > 200, "only {slid} steps slid or stopped");
    assert!(stayed > 1000, "only {stayed} steps stayed in a known cell");
}
