//! Randomized adversarial input for the planner: thousands of frames of
//! garbage on the four bundled maps (compiled fresh) and three degenerate
//! grids (one cell, a far-off corridor, one free cell among walls), three
//! capacity shapes (`Planner<1,1>`, `<4,3>`, `<64,20>`).
//!
//! Garbage: NaN / ±inf / ±huge / tiny / subnormal / negative positions and
//! velocities (and, mixed in, plausible ones on the map so the planner also
//! gets real work), more observations than capacity, group sizes 0,
//! `u32::MAX`, smaller than the seen count; configurations with zero,
//! negative, NaN, huge `dt`, speeds, horizons (0, 1, > H, `u32::MAX`), view
//! angles, `r_near > r_far`; start poses off the map, NaN, in obstacles.
//!
//! Each frame must return (no panic) with: a finite pose; a pose within
//! the map's rectangle whenever the start was (the planner only moves along
//! paths, towards path points or by its router, all inside the grid); the
//! camera's displacement within `camera_speed · dt` (of the sanitised
//! configuration) unless `unlimited_speed`; counts consistent with the
//! accessors and within capacity; `INVALID_INPUT` exactly when some
//! observation is non-finite or off the map; `CAPACITY_EXCEEDED` whenever
//! more valid observations than `N` came; `NO_TARGETS` exactly when no
//! target was used; `GHOSTS_USED` exactly when ghosts were placed. Every
//! fourth trial is also replayed and must give bit-identical outputs. A
//! last test plans on mutated `.mtr` files that still pass validation.
//! `PLANNER_GARBAGE_TRIALS=n` scales the run (default 160 trials × 120
//! frames per capacity; about 58 000 frames in all).

use mtr_runtime::{
    CameraPose, MtrMap, Planner, PlannerConfig, Status, StepOutput, TargetObs, View,
};
use mtr_tests::Rng;
use mtrc::map::{Grid, Map};
use mtrc::model::CompileParams;
use mtrc::read::{ReadOptions, read_map};
use rayon::prelude::*;
use std::path::PathBuf;

const FRAMES: usize = 120;

/// Degenerate grids: `(name, width, height, cell size, origin, blocked)`.
type Tiny = (&'static str, u32, u32, f64, [f64; 2], &'static [usize]);
const TINY: &[Tiny] = &[
    // One free cell: no room for any path.
    ("one-cell", 1, 1, 1.0, [0.0, 0.0], &[]),
    // A 4 × 1 corridor far from the origin, small cells.
    ("corridor", 4, 1, 0.25, [-1000.0, 500.0], &[]),
    // Everything blocked but the centre of a 3 × 3 grid.
    ("walled", 3, 3, 2.0, [0.0, 0.0], &[0, 1, 2, 3, 5, 6, 7, 8]),
];

/// The four bundled maps, then the degenerate grids of [`TINY`] that
/// compile (a compile error there is the compiler's answer, not ours).
fn maps() -> Vec<(String, Vec<u8>)> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../maps");
    let mut out: Vec<(String, Vec<u8>)> = ["disc", "bars", "islands", "rss"]
        .par_iter()
        .map(|name| {
            let m = read_map(
                &root.join(format!("{name}.geojson")),
                &ReadOptions::default(),
            )
            .expect("read bundled map");
            let c = mtrc::compile::compile(&m, &CompileParams::default()).expect("compile");
            (name.to_string(), mtrc::mtrfile::to_bytes(&c))
        })
        .collect();
    for &(name, w, h, cs, origin, blocked) in TINY {
        let mut grid = Grid::new_free(w, h, cs, origin);
        for &b in blocked {
            grid.blocked[b] = true;
        }
        let m = Map {
            name: name.into(),
            grid,
            polygons: None,
            source_hash: 0,
        };
        if let Ok(c) = mtrc::compile::compile(&m, &CompileParams::default()) {
            out.push((name.to_string(), mtrc::mtrfile::to_bytes(&c)));
        }
    }
    assert!(out.len() > 4, "no degenerate map compiled");
    let names: Vec<&str> = out.iter().map(|m| m.0.as_str()).collect();
    eprintln!("planner_garbage maps: {names:?}");
    out
}

struct Extent {
    o: [f32; 2],
    w: f32,
    h: f32,
}

impl Extent {
    fn of(m: &MtrMap) -> Extent {
        Extent {
            o: m.origin(),
            w: m.width() as f32 * m.cell_size(),
            h: m.height() as f32 * m.cell_size(),
        }
    }
    fn inside(&self, p: [f32; 2]) -> bool {
        // A tolerance of a millionth of the extent for rounding on borders.
        let e = 1e-5 * self.w.max(self.h);
        p[0] >= self.o[0] - e
            && p[0] <= self.o[0] + self.w + e
            && p[1] >= self.o[1] - e
            && p[1] <= self.o[1] + self.h + e
    }
    /// A position: garbage, or (mostly) a point of the map or just beyond.
    fn pos(&self, r: &mut Rng) -> [f32; 2] {
        if r.one_in(3) {
            [r.nasty(-10.0, 10.0), r.nasty(-10.0, 10.0)]
        } else {
            let m = 0.1 * self.w.max(self.h);
            [
                r.range(self.o[0] - m, self.o[0] + self.w + m),
                r.range(self.o[1] - m, self.o[1] + self.h + m),
            ]
        }
    }
}

fn config(r: &mut Rng, cs: f32) -> PlannerConfig {
    let d = PlannerConfig::default();
    let mut pick = |plain: f32, lo: f32, hi: f32| {
        if r.one_in(2) { plain } else { r.nasty(lo, hi) }
    };
    let dt = pick(0.1, 0.0, 1.0);
    let camera_speed = pick(20.0 * cs, 0.0, 40.0 * cs);
    let target_speed = pick(10.0 * cs, 0.0, 20.0 * cs);
    let angle = pick(d.view.angle, 0.0, 7.0);
    let r_near = pick(0.0, 0.0, 10.0 * cs);
    let r_far = pick(30.0 * cs, 0.0, 60.0 * cs);
    let horizon = match r.below(7) {
        0 => 0,
        1 => 1,
        2 => u32::MAX,
        3 => 21 + r.below(100) as u32,
        _ => r.below(21) as u32,
    };
    PlannerConfig {
        horizon,
        dt,
        camera_speed,
        target_speed,
        view: View {
            angle,
            r_near,
            r_far,
        },
        ghosts: !r.one_in(3),
        unlimited_speed: r.one_in(6),
        standoff: !r.one_in(3),
        search: !r.one_in(3),
    }
}

fn obs(r: &mut Rng, ext: &Extent, cs: f32) -> Vec<TargetObs> {
    let n = match r.below(10) {
        0 => 0,
        1 => 100 + r.below(100) as usize, // far beyond every capacity
        _ => r.below(12) as usize,
    };
    // A loose group around one centre, with stray garbage mixed in.
    let c = ext.pos(r);
    (0..n)
        .map(|_| {
            let pos = if r.one_in(4) {
                ext.pos(r)
            } else {
                [
                    c[0] + r.range(-3.0, 3.0) * cs,
                    c[1] + r.range(-3.0, 3.0) * cs,
                ]
            };
            let vel = if r.one_in(4) {
                [r.nasty(-50.0, 50.0), r.nasty(-50.0, 50.0)]
            } else {
                [r.range(-10.0, 10.0) * cs, r.range(-10.0, 10.0) * cs]
            };
            TargetObs { pos, vel }
        })
        .collect()
}

fn group(r: &mut Rng, seen: usize) -> u32 {
    match r.below(6) {
        0 => 0,
        1 => u32::MAX,
        2 => seen.saturating_sub(1 + r.below(3) as usize) as u32,
        _ => (seen + r.below(30) as usize) as u32,
    }
}

/// One trial; returns every output (for the replay comparison).
fn trial<const N: usize, const H: usize>(map: MtrMap, seed: u64, label: &str) -> Vec<StepOutput> {
    let mut r = Rng::new(seed);
    let ext = Extent::of(&map);
    let cs = map.cell_size();
    let cfg = config(&mut r, cs);
    let start = CameraPose {
        pos: ext.pos(&mut r),
        heading: r.nasty(-7.0, 7.0),
    };
    let start_inside =
        start.pos[0].is_finite() && start.pos[1].is_finite() && ext.inside(start.pos);
    let mut p: Planner<N, H> = Planner::new(map, cfg, start);
    let used = *p.config();
    // The sanitised configuration is usable.
    assert!(used.dt.is_finite() && used.dt > 0.0, "{label}: dt {used:?}");
    assert!(
        used.camera_speed.is_finite() && used.camera_speed > 0.0,
        "{label}: {used:?}"
    );
    assert!(
        used.target_speed.is_finite() && used.target_speed >= 0.0,
        "{label}: {used:?}"
    );
    assert!(
        used.view.r_near >= 0.0 && used.view.r_far >= used.view.r_near,
        "{label}: {used:?}"
    );
    assert!(used.view.angle > 0.0, "{label}: {used:?}");
    // A NaN start is documented to go to the map's origin (inside).
    let mut inside = start_inside || !(start.pos[0].is_finite() && start.pos[1].is_finite());
    let mut prev = p.pose();
    assert!(prev.pos[0].is_finite() && prev.pos[1].is_finite());
    let mut outs = Vec::with_capacity(FRAMES);
    for f in 0..FRAMES {
        let seen = obs(&mut r, &ext, cs);
        let g = group(&mut r, seen.len());
        let out = p.step(&seen, g);
        let at = format!(
            "{label} frame {f}: {out:?} (cfg {used:?}, seen {})",
            seen.len()
        );
        let q = out.pose.pos;
        assert!(
            q[0].is_finite() && q[1].is_finite() && out.pose.heading.is_finite(),
            "{at}"
        );
        assert_eq!(out.pose, p.pose(), "{at}");
        if inside {
            assert!(ext.inside(q), "{at}: left the map");
        }
        inside |= ext.inside(q);
        if !used.unlimited_speed {
            let d = ((q[0] - prev.pos[0]).powi(2) + (q[1] - prev.pos[1]).powi(2)).sqrt();
            let lim = used.camera_speed * used.dt;
            assert!(d <= lim * 1.001 + 1e-4 * cs, "{at}: moved {d} > {lim}");
        }
        // Counts and accessors.
        assert!(
            out.targets as usize <= N && out.ghosts <= out.targets,
            "{at}"
        );
        assert_eq!(p.targets().len(), out.targets as usize, "{at}");
        assert_eq!(p.ghosts().len(), out.ghosts as usize, "{at}");
        assert!(
            out.plan_len as usize <= H && p.plan().len() == out.plan_len as usize,
            "{at}"
        );
        for x in p.plan().iter().chain(p.targets()) {
            assert!(x[0].is_finite() && x[1].is_finite(), "{at}: {x:?}");
        }
        for t in p.targets() {
            assert!(map.cell_at(*t).is_some(), "{at}: target {t:?} off the map");
        }
        if let Some(m) = p.current_mtr() {
            assert!(m < map.mtr_count(), "{at}");
        }
        // Status flags.
        let valid = seen.iter().filter(|o| map.cell_at(o.pos).is_some()).count();
        // Observations are read in order until the (N+1)-th valid one (the
        // capacity overflow stops the scan): an invalid one in that prefix
        // sets INVALID_INPUT, one beyond it may go unreported.
        let mut k = 0;
        let mut invalid_in_prefix = false;
        for o in &seen {
            if map.cell_at(o.pos).is_none() {
                invalid_in_prefix = true;
            } else if k == N {
                break;
            } else {
                k += 1;
            }
        }
        let s = out.status;
        assert_eq!(s.contains(Status::INVALID_INPUT), invalid_in_prefix, "{at}");
        if valid > N {
            assert!(s.contains(Status::CAPACITY_EXCEEDED), "{at}");
        }
        assert_eq!(s.contains(Status::NO_TARGETS), out.targets == 0, "{at}");
        assert_eq!(s.contains(Status::GHOSTS_USED), out.ghosts > 0, "{at}");
        if out.ghosts > 0 {
            assert!(used.ghosts, "{at}: ghosts while disabled");
        }
        assert_eq!(
            s.contains(Status::OFF_PATH),
            p.current_mtr().is_none(),
            "{at}"
        );
        assert_eq!(s.0 & !0x7ff, 0, "{at}: unknown flag");
        if s.contains(Status::SEARCHING) {
            assert!(used.search, "{at}: searching while disabled");
            assert_eq!(out.targets, 0, "{at}: searching with targets");
        }
        if s.contains(Status::SEARCH_LIMITED) {
            assert!(s.contains(Status::SEARCHING), "{at}");
        }
        let vis = out.targets - out.ghosts;
        assert!(vis as usize <= valid.min(N), "{at}");
        if out.ghosts > 0 {
            assert!(
                (out.targets as u64) <= u64::from(g).max(vis as u64),
                "{at}: more than the group"
            );
        }
        prev = out.pose;
        outs.push(out);
    }
    outs
}

fn run_all<const N: usize, const H: usize>(seed0: u64) {
    let maps = maps();
    let trials: u64 = std::env::var("PLANNER_GARBAGE_TRIALS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(160);
    (0..trials).into_par_iter().for_each(|t| {
        let (name, bytes) = &maps[t as usize % maps.len()];
        let map = MtrMap::from_bytes(bytes).unwrap();
        let seed = seed0 ^ (t + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15);
        let label = format!("Planner<{N},{H}> map {name} trial {t} seed {seed:#x}");
        let a = trial::<N, H>(map, seed, &label);
        if t % 4 == 0 {
            let b = trial::<N, H>(map, seed, &label);
            let bits = |o: &[StepOutput]| {
                o.iter()
                    .map(|s| {
                        (
                            s.pose.pos[0].to_bits(),
                            s.pose.pos[1].to_bits(),
                            s.pose.heading.to_bits(),
                            s.status.0,
                        )
                    })
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&a), bits(&b), "{label}: replay differs");
        }
    });
}

#[test]
fn garbage_capacity_1_1() {
    run_all::<1, 1>(0x1111);
}

#[test]
fn garbage_capacity_4_3() {
    run_all::<4, 3>(0x4343);
}

#[test]
fn garbage_capacity_64_20() {
    run_all::<64, 20>(0x6420);
}

/// Maps that pass validation but hold odd numbers: valid `.mtr` files with a
/// few random bytes changed (and the length and CRC-32 patched so the
/// change reaches the section validation, as in `fuzz/from_bytes`). Every
/// one that loads must plan without panicking, with a finite pose.
#[test]
fn mutated_maps_that_load() {
    let maps = maps();
    let tries: u64 = std::env::var("PLANNER_GARBAGE_TRIALS")
        .ok()
        .and_then(|s| s.parse().ok())
        .map_or(3000, |t: u64| t * 20);
    let loaded: u64 = (0..tries)
        .into_par_iter()
        .map(|t| {
            let mut r = Rng::new(0x3a3a ^ (t + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15));
            let (name, orig) = &maps[t as usize % maps.len()];
            let mut v = orig.clone();
            for _ in 0..1 + r.below(4) {
                // Past the 24-byte fixed header start (magic, version, CRC, length).
                let i = 24 + r.below(v.len() as u64 - 24) as usize;
                v[i] = match r.below(3) {
                    0 => v[i] ^ (1 << r.below(8)),
                    1 => 0xff,
                    _ => r.next_u64() as u8,
                };
            }
            let len = (v.len() as u32).to_le_bytes();
            v[20..24].copy_from_slice(&len);
            let crc = mtr_format::crc32::crc32(&v[20..]);
            v[16..20].copy_from_slice(&crc.to_le_bytes());
            let Ok(map) = MtrMap::from_bytes(&v) else {
                return 0;
            };
            let ext = Extent::of(&map);
            let cs = map.cell_size();
            let cfg = config(&mut r, if cs.is_finite() { cs } else { 1.0 });
            let start = CameraPose {
                pos: ext.pos(&mut r),
                heading: 0.0,
            };
            let mut p: Planner<16, 20> = Planner::new(map, cfg, start);
            for f in 0..30 {
                let seen = obs(&mut r, &ext, cs);
                let g = group(&mut r, seen.len());
                let out = p.step(&seen, g);
                let q = out.pose.pos;
                assert!(
                    q[0].is_finite() && q[1].is_finite() && out.pose.heading.is_finite(),
                    "mutated {name} try {t} frame {f}: {out:?}"
                );
                assert!(p.plan().len() <= 20 && p.targets().len() <= 16);
            }
            1
        })
        .sum();
    eprintln!("mutated_maps_that_load: {loaded} of {tries} mutated maps loaded");
    assert!(loaded > 0, "no mutated map loaded: the test tests nothing");
}
