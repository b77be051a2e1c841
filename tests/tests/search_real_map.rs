//! The searching camera on real game maps (bundled in `maps/external/`, 50
//! targets, speed ratio 0.5, the `mtrc replay` runs of the seeds named),
//! on runs that earlier forms of the search lost for good:
//!
//! * *AR0011SR*, seed 28 (the first of a sweep of 30 seeds with a run lost
//!   for good): once nearly every MTR was possible, what the camera had just
//!   cleared was possible again a few steps later and, being near, pulled
//!   it back: it went back and forth between two goals for the last 3,352
//!   steps while the group was across the map.
//! * *den520d*, seed 16: a goal chosen as the nearest as the crow flies was
//!   a midpoint behind a wall; the route search's best try led the camera
//!   to and fro below it, and then below a second one, for 5,000 steps.
//!
//! Asserted: the run is not lost (its last 1,000 steps see a target), and
//! in every blind spell of 200 steps or more the camera keeps moving onto
//! new ground — the cells it stands on number at least half the cells it
//! could cross at full speed in that time (a camera that walks back and
//! forth over one stretch stands on far fewer: 490 of 1,676 in the spell
//! that lost the AR0011SR run).

use std::collections::HashSet;
use std::path::PathBuf;

use mtr_sim::camera::Camera;
use mtr_sim::experiment::{CameraKind, Scene, SimParams, run_seed};
use mtr_sim::flock::FlockParams;
use mtr_sim::mtr::MtrScene;
use mtr_sim::run::{Frame, RunConfig, run};
use mtrc::compile::compile;
use mtrc::model::CompileParams;
use mtrc::read::{ReadOptions, read_map};

fn bundled(name: &str) -> MtrScene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../maps/external")
        .join(format!("{name}.map"));
    let map = read_map(&path, &ReadOptions::default()).expect("bundled map reads");
    let c = compile(&map, &CompileParams::default()).expect("bundled map compiles");
    MtrScene::new(name, mtrc::mtrfile::to_bytes(&c)).expect("loads")
}

#[test]
fn the_blind_camera_does_not_dither_between_two_goals_on_ar0011sr() {
    keeps_searching("AR0011SR", 28);
}

#[test]
fn the_blind_camera_does_not_shuttle_below_a_goal_behind_a_wall_on_den520d() {
    keeps_searching("den520d", 16);
}

/// Runs the replay of `seed` on the bundled map `name` and checks it.
fn keeps_searching(name: &str, seed: u64) {
    let scene = bundled(name);
    let loaded = scene.load().expect("loads");
    let env = loaded.env();
    let cam = SimParams::default().camera(env.cell_size(), 0.5);
    let steps = 10_000;
    let cfg = RunConfig {
        flock: FlockParams::new(50, cam.target_speed),
        camera: cam,
        steps,
        seed: run_seed(seed, name, 0),
    };
    let mut poses = Vec::new();
    let mut seen = Vec::new();
    let mut record = |f: &Frame| {
        poses.push(f.pose.pos);
        seen.push(f.visible.iter().filter(|v| **v).count());
    };
    let r = run(
        env,
        &cfg,
        |start| {
            loaded
                .mtr_camera(CameraKind::Mtr, &cam, start)
                .expect("an MTR camera on a compiled map") as Box<dyn Camera + '_>
        },
        Some(&mut record),
    )
    .expect("runs");
    let cs = env.cell_size();
    let mut f = 0;
    let mut spells = 0;
    while f < seen.len() {
        if seen[f] > 0 {
            f += 1;
            continue;
        }
        let end = (f..seen.len()).find(|&g| seen[g] > 0).unwrap_or(seen.len());
        let len = end - f;
        if len >= 200 {
            spells += 1;
            let cells: HashSet<(i32, i32)> = poses[f..end]
                .iter()
                .map(|p| ((p[0] / cs).floor() as i32, (p[1] / cs).floor() as i32))
                .collect();
            let could = len as f32 * cam.speed / cs;
            eprintln!(
                "blind spell at step {f}: {len} steps, {} cells, could cross {could:.0}",
                cells.len()
            );
            assert!(
                cells.len() as f32 >= 0.5 * could,
                "blind spell from step {f} ({len} steps): the camera stood on {} cells, \
                 fewer than half the {could:.0} it could cross",
                cells.len()
            );
        }
        f = end;
    }
    assert!(
        !r.loss.lost,
        "lost for good: nothing in view in the last 1,000 steps (longest blind spell {} steps)",
        r.loss.longest_blind
    );
    eprintln!(
        "{spells} blind spells of 200 steps or more; visibility {}",
        r.visibility
    );
}
