//! Each baseline camera on small scenes, with asserted outcomes.
use mtr_sim::camera::io::Io;
use mtr_sim::camera::reactive::Reactive;
use mtr_sim::camera::var::{Roadmap, RoadmapParams, Var};
use mtr_sim::camera::{Camera, CameraParams, Observation, Seen};
use mtr_sim::env::{Env, GridEnv, Pose, View};
use mtr_sim::geom;

fn open_room() -> GridEnv {
    let mut rows = vec!["#".repeat(40)];
    for _ in 0..38 {
        rows.push(format!("#{}#", ".".repeat(38)));
    }
    rows.push("#".repeat(40));
    let refs: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
    GridEnv::from_ascii(&refs)
}

fn params() -> CameraParams {
    CameraParams {
        view: View {
            angle: 90f32.to_radians(),
            r_near: 1.0,
            r_far: 15.0,
        },
        speed: 0.5,
        target_speed: 0.25,
        mtr_standoff: true,
    }
}

fn group(c: [f32; 2], n: usize) -> Vec<Seen> {
    (0..n)
        .map(|i| Seen {
            pos: [c[0] + (i % 3) as f32 * 0.7, c[1] + (i / 3) as f32 * 0.7],
            vel: [0.2, 0.0],
        })
        .collect()
}

#[test]
fn every_baseline_stays_when_it_sees_nothing() {
    let env = open_room();
    let p = params();
    let rm = Roadmap::new(
        &env,
        RoadmapParams {
            spacing: 3.0,
            rays: 8,
            max_range: 15.0,
        },
        1,
    );
    let pose = Pose {
        pos: [10.5, 10.5],
        heading: 0.3,
    };
    let cams: Vec<Box<dyn Camera>> = vec![
        Box::new(Reactive::new(&env, p)),
        Box::new(Io::new(&env, p, 5, 16, 1)),
        Box::new(Var::new(&env, p, &rm)),
    ];
    for mut c in cams {
        let next = c.step(&Observation {
            pose,
            seen: &[],
            group_size: 10,
            truth: &[],
        });
        assert_eq!(next, pose, "{}", c.name());
    }
}

#[test]
fn reactive_approaches_to_the_preferred_distance_and_centres_the_group() {
    let env = open_room();
    let p = params();
    let mut cam = Reactive::new(&env, p);
    let seen = group([30.0, 20.0], 9);
    let c = geom::centroid(seen.iter().map(|s| s.pos)).unwrap();
    let mut pose = Pose {
        pos: [5.5, 20.3],
        heading: 0.0,
    };
    for _ in 0..200 {
        let next = cam.step(&Observation {
            pose,
            seen: &seen,
            group_size: 9,
            truth: &[],
        });
        assert!(geom::dist(next.pos, pose.pos) <= p.speed + 1e-5);
        pose = next;
    }
    assert!(
        (geom::dist(pose.pos, c) - p.preferred_distance()).abs() < 0.6,
        "{:?}",
        pose
    );
    let seen_now = seen
        .iter()
        .filter(|s| env.sees(&pose, &p.view, s.pos))
        .count();
    assert_eq!(seen_now, 9);
}

#[test]
fn io_keeps_the_group_in_view_and_turns_toward_it() {
    let env = open_room();
    let p = params();
    let mut cam = Io::new(&env, p, 10, 24, 7);
    let seen = group([20.0, 20.0], 9);
    // Looking away: only the heading is wrong, the position is fine.
    let pose = Pose {
        pos: [12.0, 20.0],
        heading: core::f32::consts::PI,
    };
    let next = cam.step(&Observation {
        pose,
        seen: &seen,
        group_size: 9,
        truth: &[],
    });
    assert!(geom::dist(next.pos, pose.pos) <= p.speed + 1e-5);
    let seen_now = seen
        .iter()
        .filter(|s| env.sees(&next, &p.view, s.pos))
        .count();
    assert_eq!(seen_now, 9, "{next:?}");
}

#[test]
fn io_moves_out_of_an_occluded_spot() {
    // A wall stub hides half of the group from the camera's current cell.
    let env = GridEnv::from_ascii(&[
        "####################",
        "#..................#",
        "#..................#",
        "#.......#..........#",
        "#.......#..........#",
        "#..................#",
        "#..................#",
        "#..................#",
        "####################",
    ]);
    let p = CameraParams {
        view: View {
            angle: 120f32.to_radians(),
            r_near: 0.5,
            r_far: 15.0,
        },
        speed: 0.5,
        target_speed: 0.1,
        mtr_standoff: true,
    };
    let seen: Vec<Seen> = [
        [12.5, 1.5],
        [12.5, 2.5],
        [12.5, 3.5],
        [12.5, 4.5],
        [12.5, 5.5],
        [12.5, 6.5],
    ]
    .iter()
    .map(|&pos| Seen {
        pos,
        vel: [0.0, 0.0],
    })
    .collect();
    let mut pose = Pose {
        pos: [4.5, 2.5],
        heading: 0.0,
    };
    let before = seen
        .iter()
        .filter(|s| env.sees(&pose, &p.view, s.pos))
        .count();
    let mut cam = Io::new(&env, p, 10, 32, 3);
    for _ in 0..20 {
        pose = cam.step(&Observation {
            pose,
            seen: &seen,
            group_size: 6,
            truth: &[],
        });
    }
    let after = seen
        .iter()
        .filter(|s| env.sees(&pose, &p.view, s.pos))
        .count();
    assert!(
        before < 6 && after > before,
        "before {before} after {after} at {pose:?}"
    );
}

#[test]
fn roadmap_discs_are_free_and_visibility_is_symmetric_and_blocked_by_walls() {
    let env = GridEnv::from_ascii(&[
        "#################",
        "#.......#.......#",
        "#.......#.......#",
        "#.......#.......#",
        "#.......#.......#",
        "#.......#.......#",
        "#.......#.......#",
        "#...............#",
        "#...............#",
        "#################",
    ]);
    let rm = Roadmap::new(
        &env,
        RoadmapParams {
            spacing: 2.0,
            rays: 32,
            max_range: 20.0,
        },
        5,
    );
    assert!(!rm.discs.is_empty());
    for d in &rm.discs {
        for k in 0..16 {
            let a = k as f32 * core::f32::consts::TAU / 16.0;
            let q = [
                d.c[0] + 0.999 * d.r * a.cos(),
                d.c[1] + 0.999 * d.r * a.sin(),
            ];
            assert!(env.free_at(q), "disc {:?} leaves free space", d);
        }
    }
    let n = rm.discs.len() as u32;
    let left = (0..n)
        .find(|&i| rm.discs[i as usize].c[0] < 5.0 && rm.discs[i as usize].c[1] < 4.0)
        .unwrap();
    let right = (0..n)
        .find(|&i| rm.discs[i as usize].c[0] > 12.0 && rm.discs[i as usize].c[1] < 4.0)
        .unwrap();
    assert_eq!(rm.visibility(left, right), 0.0);
    for a in 0..n {
        for b in 0..n {
            assert_eq!(rm.visibility(a, b), rm.visibility(b, a));
        }
    }
    // A* from the left room to the right one goes under the wall.
    let path = rm.plan(left, right, 0.0, 1.0).expect("connected");
    assert!(
        path.iter().any(|&i| rm.discs[i as usize].c[1] > 7.0),
        "path must go round the wall"
    );
    for w in path.windows(2) {
        assert!(env.line_of_sight(rm.discs[w[0] as usize].c, rm.discs[w[1] as usize].c));
    }
}

#[test]
fn var_with_few_targets_visible_heads_round_the_wall() {
    let env = GridEnv::from_ascii(&[
        "#################",
        "#.......#.......#",
        "#.......#.......#",
        "#.......#.......#",
        "#.......#.......#",
        "#.......#.......#",
        "#.......#.......#",
        "#...............#",
        "#...............#",
        "#################",
    ]);
    let p = CameraParams {
        view: View {
            angle: 120f32.to_radians(),
            r_near: 0.5,
            r_far: 20.0,
        },
        speed: 0.5,
        target_speed: 0.25,
        mtr_standoff: true,
    };
    let rm = Roadmap::new(
        &env,
        RoadmapParams {
            spacing: 2.0,
            rays: 16,
            max_range: 20.0,
        },
        5,
    );
    let mut cam = Var::new(&env, p, &rm);
    // One of ten targets visible, at the bottom of the right room; the group heads up the right room.
    let seen = [Seen {
        pos: [11.5, 7.5],
        vel: [0.0, -0.25],
    }];
    let mut pose = Pose {
        pos: [3.5, 3.5],
        heading: 0.0,
    };
    let start = pose;
    for _ in 0..12 {
        pose = cam.step(&Observation {
            pose,
            seen: &seen,
            group_size: 10,
            truth: &[],
        });
        assert!(env.free_at(pose.pos));
    }
    assert!(!cam.support_path().is_empty());
    assert!(
        pose.pos[1] > start.pos[1] + 2.0,
        "camera should go down round the wall: {pose:?}"
    );
}
