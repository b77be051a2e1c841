//! Robustness and determinism of the planner: garbage input never panics
//! and keeps the pose finite and in free space; the same inputs give
//! bit-identical outputs; a golden run of 400 frames reproduces stored
//! camera poses on a frozen map (`UPDATE_GOLDEN=1` rewrites
//! `tests/golden/planner_robust.mtr` and `tests/golden/planner_poses.txt`).

#[path = "planner_util/mod.rs"]
mod util;

use mtr_runtime::{CameraPose, MtrMap, Planner, PlannerConfig, TargetObs, View};
use std::path::PathBuf;
use util::*;

use mtr_tests::Rng;

/// The original trial mix: mostly plain values, some NaN/inf/huge/tiny/zero.
fn f(r: &mut Rng) -> f32 {
    match r.next_u64() % 16 {
        0 => f32::NAN,
        1 => f32::INFINITY,
        2 => f32::NEG_INFINITY,
        3 => 1e30,
        4 => -1e-30,
        5 => 0.0,
        _ => (r.next_u64() % 4000) as f32 / 100.0 - 5.0,
    }
}

const MAP: &[&str] = &[
    "########################",
    "#......................#",
    "#...##.........##......#",
    "#...##.........##......#",
    "#......................#",
    "#########....###########",
    "#########....###########",
    "########################",
];

#[test]
fn garbage_never_panics() {
    let bytes = compile_bytes(&ascii_map("robust", MAP));
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let mut rng = Rng(0x1234_5678_9abc_def1);
    for trial in 0..40 {
        let cfg = PlannerConfig {
            horizon: (rng.next_u64() % 40) as u32,
            dt: f(&mut rng),
            camera_speed: f(&mut rng),
            target_speed: f(&mut rng),
            view: View {
                angle: f(&mut rng),
                r_near: f(&mut rng),
                r_far: f(&mut rng),
            },
            ghosts: rng.next_u64().is_multiple_of(2),
            unlimited_speed: rng.next_u64().is_multiple_of(5),
            standoff: rng.next_u64().is_multiple_of(3),
            search: !rng.next_u64().is_multiple_of(3),
        };
        let start = CameraPose {
            pos: [f(&mut rng), f(&mut rng)],
            heading: f(&mut rng),
        };
        let mut p: Planner<16, 20> = Planner::new(map, cfg, start);
        for _ in 0..150 {
            let n = (rng.next_u64() % 24) as usize;
            let obs: Vec<TargetObs> = (0..n)
                .map(|_| TargetObs {
                    pos: [f(&mut rng), f(&mut rng)],
                    vel: [f(&mut rng), f(&mut rng)],
                })
                .collect();
            let group = (rng.next_u64() % 40) as u32;
            let out = p.step(&obs, group);
            assert!(
                out.pose.pos[0].is_finite() && out.pose.pos[1].is_finite(),
                "trial {trial}: {out:?}"
            );
            assert!(out.pose.heading.is_finite());
            assert!(p.ghosts().len() <= 16 && p.plan().len() <= 20);
        }
    }
}

/// Degenerate capacities answer too (no targets room, no horizon room).
#[test]
fn tiny_capacities() {
    let bytes = compile_bytes(&ascii_map("robust", MAP));
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let obs = [TargetObs {
        pos: [3.5, 1.5],
        vel: [1.0, 0.0],
    }; 3];
    let start = CameraPose {
        pos: [1.5, 1.5],
        heading: 0.0,
    };
    let mut a: Planner<0, 0> = Planner::new(map, config(), start);
    let mut b: Planner<0, 4> = Planner::new(map, config(), start);
    let mut c: Planner<1, 1> = Planner::new(map, config(), start);
    let mut d: Planner<4, 0> = Planner::new(map, config(), start);
    for _ in 0..50 {
        assert!(
            a.step(&obs, 5)
                .status
                .contains(mtr_runtime::Status::CAPACITY_EXCEEDED)
        );
        assert!(
            b.step(&obs, 5)
                .status
                .contains(mtr_runtime::Status::CAPACITY_EXCEEDED)
        );
        assert!(c.step(&obs, 5).pose.pos[0].is_finite());
        assert!(d.step(&obs, 5).pose.pos[0].is_finite());
    }
}

/// The golden scenario: a group of 12 walking a loop round the pillars.
fn golden_run(map: MtrMap) -> Vec<CameraPose> {
    let cfg = config();
    let mut walkers: Vec<Walker> = (0..12)
        .map(|k| {
            let dy = (k % 3) as f32 * 0.6;
            let dx = (k / 3) as f32 * 0.6;
            Walker::new(&[
                [2.0 + dx, 1.5 + dy],
                [20.0 + dx, 1.5 + dy],
                [21.0, 4.0],
                [10.5, 4.0],
                [10.5, 6.0],
                [3.0, 4.0],
                [2.0, 1.5],
            ])
        })
        .collect();
    let start = CameraPose {
        pos: [1.5, 4.5],
        heading: 0.0,
    };
    let mut planner: Planner<32, 20> = Planner::new(map, cfg, start);
    let mut pose = start;
    let mut poses = vec![];
    for _ in 0..400 {
        let seen: Vec<TargetObs> = walkers
            .iter()
            .filter(|w| mtr_runtime::sees(&map, &pose, &cfg.view, w.pos))
            .map(|w| TargetObs {
                pos: w.pos,
                vel: w.vel,
            })
            .collect();
        pose = planner.step(&seen, 12).pose;
        poses.push(pose);
        for w in walkers.iter_mut() {
            w.step(cfg.target_speed, cfg.dt);
        }
    }
    poses
}

fn bits(p: &[CameraPose]) -> String {
    p.iter()
        .map(|c| {
            format!(
                "{:08x} {:08x} {:08x}\n",
                c.pos[0].to_bits(),
                c.pos[1].to_bits(),
                c.heading.to_bits()
            )
        })
        .collect()
}

#[test]
fn deterministic_and_golden() {
    // The map is frozen in `tests/golden/planner_robust.mtr` so that compiler
    // changes do not move the planner's golden poses (rewritten, from a
    // fresh compile, only with UPDATE_GOLDEN=1).
    let mtr_path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("golden/planner_robust.mtr");
    let bytes = if std::env::var_os("UPDATE_GOLDEN").is_some() {
        let b = compile_bytes(&ascii_map("robust", MAP));
        std::fs::write(&mtr_path, &b).unwrap();
        b
    } else {
        std::fs::read(&mtr_path).expect("frozen map (UPDATE_GOLDEN=1 to create)")
    };
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let a = bits(&golden_run(map));
    let b = bits(&golden_run(map));
    assert_eq!(a, b, "two runs differ");
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("golden/planner_poses.txt");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, &a).unwrap();
    }
    let want = std::fs::read_to_string(&path).expect("golden file (UPDATE_GOLDEN=1 to create)");
    assert_eq!(a, want, "camera poses differ from {}", path.display());
}
