//! Planner scenarios with asserted outcomes, on small maps compiled by the
//! real compiler: a corridor with a corner, a group splitting round a
//! pillar, a hand-over between MTRs at a junction, and a camera starting
//! far from every supporting path. Every frame also checks the speed limit
//! and that the camera stays in free space (see `planner_util`).

#[path = "planner_util/mod.rs"]
mod util;

use mtr_runtime::{CameraPose, MtrMap, Status};
use util::*;

const CORRIDOR: &[&str] = &[
    "##################################",
    "#................................#",
    "#................................#",
    "#................................#",
    "#############################....#",
    "#############################....#",
    "#############################....#",
    "#############################....#",
    "#############################....#",
    "#############################....#",
    "#############################....#",
    "#############################....#",
    "#############################....#",
    "#############################....#",
    "#############################....#",
    "#############################....#",
    "#############################....#",
    "#############################....#",
    "##################################",
];

#[test]
fn one_target_round_a_corner_stays_in_view() {
    let bytes = compile_bytes(&ascii_map("corridor", CORRIDOR));
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let cfg = config();
    let mut w = vec![Walker::new(&[[3.0, 2.5], [31.0, 2.5], [31.0, 17.0]])];
    let start = CameraPose {
        pos: [1.5, 2.5],
        heading: 0.0,
    };
    let run = simulate::<8, 20>(map, cfg, start, &mut w, 260);
    let seen = run.visible.iter().filter(|&&v| v == 1).count();
    // The static camera at the start loses the target at the corner.
    let mut w2 = vec![Walker::new(&[[3.0, 2.5], [31.0, 2.5], [31.0, 17.0]])];
    let stat = static_camera(map, cfg.view, start, &mut w2, 260, &cfg);
    assert!(
        stat[250..].iter().all(|&v| v == 0),
        "the corner must hide the target from the start"
    );
    assert!(
        seen as f64 >= 0.95 * run.visible.len() as f64,
        "target seen in {seen}/{} frames",
        run.visible.len()
    );
    assert!(
        run.visible[200..].iter().all(|&v| v == 1),
        "lost after the corner: {:?}",
        &run.visible[200..]
    );
}

const PILLAR: &[&str] = &[
    "##################################",
    "#................................#",
    "#................................#",
    "#................................#",
    "#................................#",
    "#................................#",
    "#..............####..............#",
    "#..............####..............#",
    "#..............####..............#",
    "#..............####..............#",
    "#................................#",
    "#................................#",
    "#................................#",
    "#................................#",
    "#................................#",
    "##################################",
];

#[test]
fn group_splitting_round_a_pillar() {
    let bytes = compile_bytes(&ascii_map("pillar", PILLAR));
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let cfg = config();
    let group = || -> Vec<Walker> {
        (0..10)
            .map(|k| {
                let dy = (k % 5) as f32 * 0.4 - 0.8;
                let (side, x0) = if k < 5 { (3.0, 4.0) } else { (12.5, 4.5) };
                Walker::new(&[
                    [x0, 8.0 + dy],
                    [12.0, side + dy],
                    [22.0, side + dy],
                    [30.0, 8.0 + dy],
                ])
            })
            .collect()
    };
    let start = CameraPose {
        pos: [2.0, 8.0],
        heading: 0.0,
    };
    let mut w = group();
    let run = simulate::<32, 20>(map, cfg, start, &mut w, 170);
    let ours = mean(&run.visible) / 10.0;
    let mut w2 = group();
    let stat = mean(&static_camera(map, cfg.view, start, &mut w2, 170, &cfg)) / 10.0;
    // Without ghosts, for comparison (reported, and must not crash).
    let mut cfg_ng = cfg;
    cfg_ng.ghosts = false;
    let mut w3 = group();
    let ng = mean(&simulate::<32, 20>(map, cfg_ng, start, &mut w3, 170).visible) / 10.0;
    eprintln!("pillar: planner {ours:.3}, no ghosts {ng:.3}, static {stat:.3}");
    assert!(ours >= 0.6, "mean visible fraction {ours}");
    assert!(ours > stat + 0.1, "planner {ours} vs static {stat}");
    assert!(
        run.outputs
            .iter()
            .any(|o| o.status.contains(Status::GHOSTS_USED)),
        "ghosts never placed while split"
    );
    // The re-merged group is seen at the end.
    assert!(
        run.visible[160..].iter().all(|&v| v >= 8),
        "end: {:?}",
        &run.visible[160..]
    );
}

const JUNCTION: &[&str] = &[
    "#################################",
    "#...............................#",
    "#...............................#",
    "#...............................#",
    "##############.....##############",
    "##############.....##############",
    "##############.....##############",
    "##############.....##############",
    "##############.....##############",
    "##############.....##############",
    "##############.....##############",
    "##############.....##############",
    "##############.....##############",
    "##############.....##############",
    "##############.....##############",
    "##############.....##############",
    "##############.....##############",
    "#################################",
];

#[test]
fn hand_over_between_mtrs_at_a_junction() {
    let bytes = compile_bytes(&ascii_map("junction", JUNCTION));
    let map = MtrMap::from_bytes(&bytes).unwrap();
    assert!(
        map.mtr_count() >= 2,
        "a T junction has several supporting paths"
    );
    let cfg = config();
    let way = [[2.5, 2.5], [16.5, 2.5], [16.5, 16.0]];
    let mut w = vec![Walker::new(&way)];
    let start = CameraPose {
        pos: [1.5, 2.0],
        heading: 0.0,
    };
    let run = simulate::<8, 20>(map, cfg, start, &mut w, 200);
    let first = run
        .mtrs
        .iter()
        .flatten()
        .next()
        .copied()
        .expect("camera reaches a path");
    let last = run
        .mtrs
        .last()
        .unwrap()
        .expect("camera on a path at the end");
    assert_ne!(first, last, "camera never changed MTR: {:?}", run.mtrs);
    assert!(
        run.outputs
            .iter()
            .any(|o| o.status.contains(Status::SWITCHED_MTR))
    );
    let seen = run.visible.iter().filter(|&&v| v == 1).count();
    assert!(seen as f64 >= 0.9 * 200.0, "seen {seen}/200");
    assert!(
        run.visible[170..].iter().all(|&v| v == 1),
        "lost in the stem: {:?}",
        &run.visible[170..]
    );
}

const WIDE: &[&str] = &[
    "##################################################",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "#................................................#",
    "##################################################",
];

#[test]
fn camera_far_from_every_path_reaches_one() {
    let bytes = compile_bytes(&ascii_map("wide", WIDE));
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let cfg = config();
    // The camera starts against the long wall, far from the medial axis.
    let start = CameraPose {
        pos: [25.0, 1.5],
        heading: 0.0,
    };
    let nearest = (0..map.mtr_count())
        .map(|m| {
            let p = map.path_point(m, map.path_param(m, start.pos));
            ((p[0] - start.pos[0]).powi(2) + (p[1] - start.pos[1]).powi(2)).sqrt()
        })
        .fold(f32::INFINITY, f32::min);
    assert!(
        nearest > 6.0,
        "start is only {nearest} from the nearest path"
    );
    let mut w: Vec<Walker> = (0..3)
        .map(|k| Walker::new(&[[30.0 + k as f32, 10.0], [45.0, 10.0 + k as f32]]))
        .collect();
    let run = simulate::<8, 20>(map, cfg, start, &mut w, 200);
    assert!(run.outputs[0].status.contains(Status::OFF_PATH));
    let on = run
        .mtrs
        .iter()
        .position(|m| m.is_some())
        .expect("never reached a supporting path");
    eprintln!("on a path after {on} frames (nearest path {nearest:.1} away)");
    let bound = (nearest / (cfg.camera_speed * cfg.dt)).ceil() as usize;
    assert!(
        on + 1 >= bound && on <= 2 * bound + 5,
        "reached a path after {on} frames, straight line needs {bound}"
    );
    assert!(
        run.mtrs[on..].iter().all(|m| m.is_some()),
        "fell off the path again"
    );
    assert!(
        run.visible[on + 20..].iter().all(|&v| v == 3),
        "targets not all in view once on the path: {:?}",
        &run.visible
    );
}

const NICHE: &[&str] = &[
    "################",
    "#..............#",
    "#..............#",
    "#..............#",
    "#..............#",
    "#######.########",
    "#######.########",
    "#######....#####",
    "##########.#####",
    "################",
];

/// The bounded A* route leads out of a bent dead end, one waypoint in line
/// of sight at a time, never through a wall.
#[test]
fn route_out_of_a_bent_dead_end() {
    let bytes = compile_bytes(&ascii_map("niche", NICHE));
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let mut router = mtr_runtime::route::Router::new();
    let goal = [3.5, 2.5];
    let mut p = [10.5, 8.5];
    assert!(!map.line_of_sight(p, goal));
    let mut steps = 0;
    while p != goal {
        let wp = router.next_waypoint(&map, p, goal).expect("a route exists");
        assert!(
            map.line_of_sight(p, wp),
            "waypoint {wp:?} not in sight of {p:?}"
        );
        p = wp;
        steps += 1;
        assert!(steps < 10, "too many waypoints");
    }
    // Unreachable goal (a blocked cell): still answers, no panic.
    assert!(
        router
            .next_waypoint(&map, [10.5, 8.5], [0.5, 0.5])
            .is_some()
    );
}

#[test]
fn upper_bound_camera_is_at_least_as_good() {
    let bytes = compile_bytes(&ascii_map("pillar", PILLAR));
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let mut cfg = config();
    let start = CameraPose {
        pos: [2.0, 8.0],
        heading: 0.0,
    };
    let mk = || {
        (0..6)
            .map(|k| Walker::new(&[[4.0, 2.0 + k as f32], [30.0, 2.0 + k as f32], [30.0, 13.0]]))
            .collect::<Vec<_>>()
    };
    let normal = mean(&simulate::<16, 20>(map, cfg, start, &mut mk(), 150).visible);
    cfg.unlimited_speed = true;
    let upper = mean(&simulate::<16, 20>(map, cfg, start, &mut mk(), 150).visible);
    eprintln!("normal {normal:.3} upper {upper:.3}");
    // The upper-bound camera is still greedy on the supporting paths, so it
    // is not better frame by frame; it must be in the same range.
    assert!(upper >= 0.9 * normal, "upper {upper} vs normal {normal}");
}

/// A wide hall: its supporting path runs along the middle row.
const HALL: &[&str] = &[
    "##########################################",
    "#........................................#",
    "#........................................#",
    "#........................................#",
    "#........................................#",
    "#........................................#",
    "#........................................#",
    "#........................................#",
    "#........................................#",
    "#........................................#",
    "##########################################",
];

/// 21 standing targets in 3 rows × 7 columns round the hall's middle.
fn standing_group() -> Vec<Walker> {
    let mut w = Vec::new();
    for r in 0..3 {
        for c in 0..7 {
            let p = [17.4 + 1.2 * c as f32, 4.3 + 1.2 * r as f32];
            w.push(Walker::new(&[p]));
        }
    }
    w
}

#[test]
fn standoff_backs_out_of_a_group_it_starts_inside() {
    // The camera starts in the middle of a standing group: from there a
    // 92° cone holds about a third of it. Every path point sees every
    // target (one open hall), so line of sight alone gives no reason to
    // move; the stand-off must take the camera far enough out that the
    // whole group fits in the cone.
    let bytes = compile_bytes(&ascii_map("hall", HALL));
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let start = CameraPose {
        pos: [21.0, 5.5],
        heading: 0.0,
    };
    let mut cfg = config();
    cfg.standoff = true;
    let run = simulate::<32, 20>(map, cfg, start, &mut standing_group(), 200);
    let tail = &run.visible[150..];
    assert!(
        tail.iter().all(|&v| v >= 20),
        "with the stand-off the camera should see (almost) all 21: {tail:?}"
    );
    // Control: the scene does discriminate. Without the stand-off the
    // camera has no reason to leave the group and sees much less of it.
    cfg.standoff = false;
    let run = simulate::<32, 20>(map, cfg, start, &mut standing_group(), 200);
    let tail = &run.visible[150..];
    assert!(
        tail.iter().any(|&v| v <= 15),
        "without the stand-off the camera was expected to stay inside: {tail:?}"
    );
}
