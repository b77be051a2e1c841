//! The searching camera on a real game map, a run on which it used to go
//! back and forth between two goals for the last 3,700 steps (*AR0011SR*,
//! the map bundled in `maps/external/`, 50 targets, speed ratio 0.5: the
//! `mtrc replay` run with seed 28, the first of a sweep of 30 seeds with a
//! run lost for good). Once nearly every MTR was possible, what the camera
//! had just cleared was possible again a few steps later and, being near,
//! pulled it back: the belief kept it in one corridor while the group was
//! across the map.
//!
//! Asserted: the run is not lost (its last 1,000 steps see a target), and
//! in every blind spell of 200 steps or more the camera keeps moving onto
//! new ground — the cells it stands on number at least half the cells it
//! could cross at full speed in that time (a camera that walks back and
//! forth over one stretch stands on far fewer: 490 of 1,676 in the spell
//! that lost this run).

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

fn ar0011sr() -> MtrScene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../maps/external/AR0011SR.map");
    let map = read_map(&path, &ReadOptions::default()).expect("bundled map reads");
    let c = compile(&map, &CompileParams::default()).expect("bundled map compiles");
    MtrScene::new("AR0011SR", mtrc::mtrfile::to_bytes(&c)).expect("loads")
}

#[test]
fn the_blind_camera_does_not_dither_between_two_goals_on_ar0011sr() {
    let scene = ar0011sr();
    let loaded = scene.load().expect("loads");
    let env = loaded.env();
    let cam = SimParams::default().camera(env.cell_size(), 0.5);
    let steps = 10_000;
    let cfg = RunConfig {
        flock: FlockParams::new(50, cam.target_speed),
        camera: cam,
        steps,
        seed: run_seed(28, "AR0011SR", 0),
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
