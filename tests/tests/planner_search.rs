//! The searching camera (`PlannerConfig::search`, module
//! `mtr_runtime::planner::search`) on scripted scenarios whose outcomes
//! follow from the geometry:
//!
//! * **ring:** a group in a ring corridor sprints out of view round a
//!   corner (faster than the camera for a moment, so the camera loses it),
//!   then walks on at v_T. A camera twice as fast must see it again within
//!   the time it takes to gain a whole ring on it — ring length over the
//!   speed difference — with a margin of 1.5; and while it sees no one it
//!   never stands still.
//! * **fork:** out of view, the group splits at a fork, half into each
//!   branch, and stops at the branch ends; the camera must find targets on
//!   one of the branches within the time to walk both branches.
//! * **no search:** the same ring with the search off stays blind longer.

mod planner_util;

use mtr_runtime::planner::search::SEARCH_AFTER;
use mtr_runtime::{CameraPose, MtrMap, PlannerConfig, Status};
use planner_util::{Walker, ascii_map, compile_bytes, config, simulate_at};

/// A square ring corridor, 7 cells wide, round a 24 × 24 block.
fn ring_rows() -> Vec<String> {
    let n = 40;
    (0..n)
        .map(|r| {
            (0..n)
                .map(|c| {
                    let wall = r == 0 || c == 0 || r == n - 1 || c == n - 1;
                    let block = (8..32).contains(&r) && (8..32).contains(&c);
                    if wall || block { '#' } else { '.' }
                })
                .collect()
        })
        .collect()
}

/// Centre line of the ring, offset by `lane`, `laps` times round
/// counter-clockwise from the middle of the bottom side.
fn ring_way(laps: usize, lane: f32) -> Vec<[f32; 2]> {
    let (a, b) = (4.5 + lane, 35.5 - lane);
    let mut w = vec![[20.0, a]];
    for _ in 0..laps {
        w.extend([[b, a], [b, b], [a, b], [a, a], [20.0, a]]);
    }
    w
}

/// Ring centre-line length. [Unit: world units]
const RING: f32 = 4.0 * 31.0;

struct Outcome {
    /// Targets in view after each frame.
    visible: Vec<usize>,
    poses: Vec<CameraPose>,
    status: Vec<Status>,
}

/// Frames of one run with the walkers at `speed(frame)`; the camera's speed
/// limit and free space are checked every frame (`simulate_at`).
fn run(
    map: MtrMap,
    cfg: PlannerConfig,
    start: CameraPose,
    walkers: &mut [Walker],
    frames: usize,
    speed: impl Fn(usize) -> f32,
) -> Outcome {
    let r = simulate_at::<32, 20>(map, cfg, start, walkers, frames, speed);
    Outcome {
        poses: r.outputs.iter().map(|o| o.pose).collect(),
        status: r.outputs.iter().map(|o| o.status).collect(),
        visible: r.visible,
    }
}

/// The ring run: frames 0..60 walk at v_T with the camera behind the
/// group; 60..100 sprint at 2.5 v_C (the group vanishes round a corner);
/// then walk at v_T. Returns the outcome and the frame the group was lost.
fn ring(search: bool, frames: usize) -> (Outcome, usize) {
    let rows = ring_rows();
    let rows: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
    let bytes = compile_bytes(&ascii_map("ring", &rows));
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let cfg = PlannerConfig { search, ..config() };
    let mut walkers: Vec<Walker> = [-1.0f32, 0.0, 1.0, -0.5, 0.5]
        .iter()
        .map(|&l| Walker::new(&ring_way(12, l)))
        .collect();
    let start = CameraPose {
        pos: [10.0, 4.5],
        heading: 0.0,
    };
    let (vt, vc) = (cfg.target_speed, cfg.camera_speed);
    let out = run(map, cfg, start, &mut walkers, frames, |f| {
        if (60..100).contains(&f) { 2.5 * vc } else { vt }
    });
    let lost = (60..frames)
        .find(|&f| out.visible[f] == 0)
        .expect("the sprint must take the group out of view");
    (out, lost)
}

/// First frame at or after `from` with a target in view.
fn reacquired(out: &Outcome, from: usize) -> Option<usize> {
    (from..out.visible.len()).find(|&f| out.visible[f] > 0)
}

#[test]
fn search_finds_a_group_lost_round_a_corner_of_a_ring() {
    let cfg = config();
    // Gaining a whole ring on the group at v_C − v_T, plus a margin.
    let bound = (1.5 * RING / ((cfg.camera_speed - cfg.target_speed) * cfg.dt)) as usize;
    let (out, lost) = ring(true, 200 + bound);
    let again = reacquired(&out, lost)
        .unwrap_or_else(|| panic!("never saw the group again (lost at frame {lost})"));
    assert!(
        again - lost <= bound,
        "saw it again {} frames after losing it; bound {bound}",
        again - lost
    );
    // While blind (after the ghosts' turn), the camera searches and moves:
    // no ten blind frames in a row without moving a tenth of a step.
    let step = cfg.camera_speed * cfg.dt;
    let mut still = 0;
    for f in lost + SEARCH_AFTER as usize + 1..again {
        assert!(
            out.status[f].contains(Status::SEARCHING),
            "frame {f}: blind but not searching"
        );
        let p = out.poses[f - 1].pos;
        let q = out.poses[f].pos;
        if (q[0] - p[0]).hypot(q[1] - p[1]) < 0.1 * step {
            still += 1;
            assert!(still < 10, "frame {f}: the blind camera stands still");
        } else {
            still = 0;
        }
    }
}

#[test]
fn without_the_search_the_ring_stays_blind_longer() {
    let cfg = config();
    let frames = 200 + (1.5 * RING / ((cfg.camera_speed - cfg.target_speed) * cfg.dt)) as usize;
    let (with, lost_w) = ring(true, frames);
    let (without, lost_wo) = ring(false, frames);
    let blind = |o: &Outcome, from: usize| o.visible[from..].iter().filter(|&&v| v == 0).count();
    let (bw, bwo) = (blind(&with, lost_w), blind(&without, lost_wo));
    assert!(bw < bwo, "blind frames with search {bw}, without {bwo}");
    assert!(
        without
            .status
            .iter()
            .all(|s| !s.contains(Status::SEARCHING)),
        "search off must never search"
    );
}

/// A corridor from the left (rows 6–8) that forks into an upper branch
/// (rows 1–2) and a lower branch (rows 12–13), joined by diagonal stretches
/// 3 cells wide; both branches end at column 47.
fn fork_rows() -> Vec<String> {
    let (w, h) = (50usize, 15usize);
    let mut g = vec![vec!['#'; w]; h];
    let mut carve = |r: usize, c0: usize, c1: usize| g[r][c0..c1].fill('.');
    for r in 6..9 {
        carve(r, 1, 33);
    }
    for k in 0..4 {
        carve(5 - k, 30 + k, 34 + k);
        carve(9 + k, 30 + k, 34 + k);
    }
    for r in [1, 2] {
        carve(r, 33, 48);
    }
    for r in [12, 13] {
        carve(r, 33, 48);
    }
    g.into_iter().map(|r| r.into_iter().collect()).collect()
}

#[test]
fn a_group_that_splits_at_a_fork_is_found_on_a_branch() {
    let rows = fork_rows();
    let rows: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
    let bytes = compile_bytes(&ascii_map("fork", &rows));
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let cfg = config();
    // Half the group takes the upper branch, half the lower, round the
    // bends to the far ends of the branches, where they stop.
    let up = [[3.0, 7.5], [31.0, 7.0], [35.0, 2.0], [47.0, 2.0]];
    let down = [[3.0, 7.5], [31.0, 8.0], [35.0, 13.0], [47.0, 13.0]];
    let mut walkers: Vec<Walker> = (0..6)
        .map(|k| {
            let w = if k % 2 == 0 { &up } else { &down };
            let mut w: Vec<[f32; 2]> = w.to_vec();
            w[0][0] += 0.6 * k as f32;
            Walker::new(&w)
        })
        .collect();
    let start = CameraPose {
        pos: [1.5, 7.5],
        heading: 0.0,
    };
    // The group sprints away at 3 v_C for 60 frames (out of view, past the
    // fork), then walks to the branch ends.
    let (vt, vc) = (cfg.target_speed, cfg.camera_speed);
    let frames = 900;
    let out = run(map, cfg, start, &mut walkers, frames, |f| {
        if f < 60 { 3.0 * vc } else { vt }
    });
    let lost = (0..frames)
        .find(|&f| out.visible[f] == 0)
        .expect("the sprint must take the group out of view");
    // Walking the corridor and both branches end to end (≈ 2 × 65 units)
    // at v_C, with a margin of 1.5.
    let bound = (1.5 * 130.0 / (vc * cfg.dt)) as usize;
    let again = reacquired(&out, lost).expect("never found a branch's targets");
    assert!(again - lost <= bound, "{} frames > {bound}", again - lost);
    // Found on a branch: the camera is past the fork when it sees them.
    assert!(out.poses[again].pos[0] > 31.0, "{:?}", out.poses[again]);
}
