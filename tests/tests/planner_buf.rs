//! The planner over caller memory (`BufPlanner`) against the inline one
//! (`Planner<N, H>`): the same poses, bit for bit, on the golden scenario
//! of every golden map, at several capacities and horizons (the tables'
//! strides differ between the two forms when the horizon is below `H`);
//! and every way the caller's memory can be wrong gets its error.

use mtr_runtime::scenario::{self, Camera};
use mtr_runtime::{
    BufError, BufPlanner, MAX_CAPACITY, MAX_HORIZON, MtrMap, Planner, PlannerConfig, PlannerLayout,
    StepOutput, TargetObs,
};
use std::path::PathBuf;

const FRAMES: u32 = 300;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn maps() -> Vec<(String, Vec<u8>)> {
    let mut out = vec![(
        "firmware/data/map.mtr".to_string(),
        std::fs::read(root().join("firmware/data/map.mtr")).expect("firmware map"),
    )];
    let dir = root().join("tests/golden");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .expect("tests/golden")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "mtr"))
        .collect();
    names.sort();
    for p in names {
        out.push((p.display().to_string(), std::fs::read(&p).unwrap()));
    }
    assert!(out.len() >= 4, "golden maps missing");
    out
}

/// Poses as bits, frame by frame.
fn poses<C: Camera>(map: MtrMap, camera: &mut C) -> Vec<[u32; 3]> {
    let mut v = Vec::new();
    scenario::run_with(map, camera, FRAMES, |_, o: &StepOutput| {
        v.push([
            o.pose.pos[0].to_bits(),
            o.pose.pos[1].to_bits(),
            o.pose.heading.to_bits(),
        ]);
    });
    v
}

/// 4-byte aligned memory of at least `bytes` bytes.
fn words(bytes: usize) -> Vec<u32> {
    vec![0xdead_beef; bytes.div_ceil(4)]
}

fn buf_poses(map: MtrMap, cfg: PlannerConfig, cap: usize) -> Vec<[u32; 3]> {
    let layout = PlannerLayout::new(cap, cfg.horizon as usize).unwrap();
    let mut mem = words(layout.bytes);
    let bytes: &mut [u8] = zerocopy::IntoBytes::as_mut_bytes(&mut mem[..]);
    let mut p = BufPlanner::new(map, cfg, scenario::start_pose(&map), cap, bytes).unwrap();
    assert_eq!(p.capacity(), cap);
    poses(map, &mut p)
}

#[test]
fn buf_planner_gives_the_inline_planners_poses() {
    for (name, bytes) in maps() {
        let map = MtrMap::from_bytes(&bytes).unwrap();
        let start = scenario::start_pose(&map);
        let cfg = scenario::config(&map);
        let inline16 = poses(map, &mut Planner::<16, 20>::new(map, cfg, start));
        assert_eq!(buf_poses(map, cfg, 16), inline16, "{name}: capacity 16");
        // Capacity beyond the group changes nothing.
        assert_eq!(buf_poses(map, cfg, 300), inline16, "{name}: capacity 300");
        // Capacity below the group: both drop the same ghosts.
        let inline4 = poses(map, &mut Planner::<4, 20>::new(map, cfg, start));
        assert_eq!(buf_poses(map, cfg, 4), inline4, "{name}: capacity 4");
        // A shorter horizon: the inline tables keep stride 20, the caller's
        // memory stride 7.
        let short = PlannerConfig { horizon: 7, ..cfg };
        let inline7 = poses(map, &mut Planner::<16, 20>::new(map, short, start));
        assert_eq!(buf_poses(map, short, 16), inline7, "{name}: horizon 7");
        let moved = inline16.windows(2).filter(|w| w[0] != w[1]).count();
        assert!(moved > 50, "{name}: the camera hardly moves");
    }
}

#[test]
fn buf_planner_rejects_bad_memory() {
    let bytes = std::fs::read(root().join("tests/golden/bars.mtr")).unwrap();
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let cfg = PlannerConfig::default();
    let start = scenario::start_pose(&map);
    let need = PlannerLayout::new(32, 20).unwrap();
    // Per target: cells 4·h, slot 0's intervals 8·h, four [f32; 2] rows,
    // the heading angle, the switch-slot mask.
    assert_eq!(need.bytes, 32 * (4 * 20 + 8 * 20 + 4 * 8 + 4 + 8));
    assert_eq!(need.align, 4);
    let mut mem = words(need.bytes + 8);
    let all: &mut [u8] = zerocopy::IntoBytes::as_mut_bytes(&mut mem[..]);
    // One byte short.
    let e = BufPlanner::new(map, cfg, start, 32, &mut all[..need.bytes - 1]).unwrap_err();
    assert_eq!(
        e,
        BufError::TooSmall {
            need: need.bytes,
            got: need.bytes - 1
        }
    );
    // Misaligned start.
    let e = BufPlanner::new(map, cfg, start, 32, &mut all[1..need.bytes + 1]).unwrap_err();
    assert_eq!(e, BufError::Misaligned { align: 4 });
    // Capacities out of range.
    for cap in [0, MAX_CAPACITY + 1] {
        let e = BufPlanner::new(map, cfg, start, cap, &mut all[..]).unwrap_err();
        assert_eq!(e, BufError::BadCapacity, "capacity {cap}");
        assert_eq!(PlannerLayout::new(cap, 20), None);
    }
    assert_eq!(PlannerLayout::new(8, 0), None);
    assert_eq!(PlannerLayout::new(8, MAX_HORIZON + 1), None);
    // A horizon above the most is clamped, and the memory sized for it.
    let long = PlannerConfig {
        horizon: 1000,
        ..cfg
    };
    let need_max = PlannerLayout::new(4, MAX_HORIZON).unwrap().bytes;
    let mut p = BufPlanner::new(map, long, start, 4, &mut all[..need_max]).unwrap();
    assert_eq!(p.config().horizon, 1000);
    let seen = [TargetObs {
        pos: start.pos,
        vel: [0.5, 0.0],
    }];
    for _ in 0..30 {
        let out = p.step(&seen, 1);
        assert!(out.plan_len as usize <= MAX_HORIZON);
    }
}

#[test]
fn buf_planner_size_is_a_constant_of_the_horizon_part() {
    // The value holds only what grows with the horizon; the per-target
    // tables are in the caller's memory.
    let buf = size_of::<BufPlanner<'static, 'static>>();
    let inline16 = size_of::<Planner<'static, 16, 20>>();
    let table16 = PlannerLayout::new(16, 20).unwrap().bytes;
    eprintln!("BufPlanner: {buf} B + {table16} B for 16 targets; Planner<16, 20>: {inline16} B");
    assert!(buf < inline16);
    assert!(
        inline16 <= buf + table16 + 64,
        "inline {inline16} vs {buf} + {table16}"
    );
}
