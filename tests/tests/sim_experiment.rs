//! The simulator on compiled maps (mtrc compile → .mtr bytes → mtr_sim):
//! the runtime-backed environment agrees with the simulator's own grid rule,
//! the flock never enters an obstacle of a real map, and a quick Fig. 6
//! table has every row with sane values. Run with `--release` (it simulates).
use mtr_sim::env::{Env, GridEnv, Pose, View};
use mtr_sim::experiment::{CameraKind, ExperimentSpec, Scene, SimParams, preset, run_experiment};
use mtr_sim::flock::{Flock, FlockParams};
use mtr_sim::mtr::MtrScene;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

fn compile(rel: &str) -> (MtrScene, mtrc::map::Grid) {
    let path = root().join(rel);
    let map = mtrc::read::read_map(&path, &mtrc::read::ReadOptions::default())
        .expect("bundled map reads");
    let compiled = mtrc::compile::compile(&map, &mtrc::model::CompileParams::default())
        .expect("bundled map compiles");
    let name = path.file_stem().unwrap().to_string_lossy().into_owned();
    (
        MtrScene::new(name, mtrc::mtrfile::to_bytes(&compiled)).expect(".mtr loads"),
        map.grid,
    )
}

fn grid_env(g: &mtrc::map::Grid) -> GridEnv {
    GridEnv {
        width: g.width,
        height: g.height,
        cell_size: g.cell_size as f32,
        origin: [g.origin[0] as f32, g.origin[1] as f32],
        blocked: g.blocked.clone(),
    }
}

#[test]
fn runtime_env_agrees_with_the_simulators_grid_rule() {
    // (sees: the runtime's `sees` against the oracle's cone test + grid rule)
    let (scene, grid) = compile("maps/external/arena.map");
    let loaded = scene.load().unwrap();
    let env = loaded.env();
    let oracle = grid_env(&grid);
    for c in 0..env.len() {
        assert_eq!(env.is_free(c), oracle.is_free(c), "cell {c}");
    }
    let mut rng = mtr_sim::rng::Rng::new(4);
    let (w, h) = (env.width() as f32, env.height() as f32);
    let mut disagree = 0;
    for _ in 0..20_000 {
        let a = [rng.range(0.0, w), rng.range(0.0, h)];
        let b = if rng.f32() < 0.3 {
            // Through grid vertices: the tie cases of the rule.
            [
                a[0].round() + (rng.below(9) as f32 - 4.0),
                a[1].round() + (rng.below(9) as f32 - 4.0),
            ]
        } else {
            [rng.range(0.0, w), rng.range(0.0, h)]
        };
        let a = if rng.f32() < 0.3 {
            [a[0].round(), a[1].round()]
        } else {
            a
        };
        if env.line_of_sight(a, b) != oracle.line_of_sight(a, b) {
            if disagree < 8 {
                eprintln!(
                    "{a:?} {b:?} runtime {} oracle {}",
                    env.line_of_sight(a, b),
                    oracle.line_of_sight(a, b)
                );
            }
            disagree += 1;
        }
    }
    assert_eq!(disagree, 0, "line-of-sight disagreements out of 20000");
    let view = View {
        angle: 1.5,
        r_near: 1.0,
        r_far: 20.0,
    };
    let pose = Pose {
        pos: [24.5, 24.5],
        heading: 0.3,
    };
    for _ in 0..2000 {
        let p = [rng.range(0.0, w), rng.range(0.0, h)];
        assert_eq!(
            env.sees(&pose, &view, p),
            oracle.sees(&pose, &view, p),
            "{p:?}"
        );
    }
}

#[test]
fn flock_never_enters_an_obstacle_of_the_bundled_maps() {
    for m in ["maps/islands.geojson", "maps/rss.geojson"] {
        let (scene, _) = compile(m);
        let loaded = scene.load().unwrap();
        let env = loaded.env();
        for (seed, speed) in [(1u64, 0.25f32), (2, 1.0)] {
            let mut f = Flock::new(env, FlockParams::new(50, speed), seed).unwrap();
            for step in 0..3000 {
                f.step(env);
                for t in &f.targets {
                    assert!(
                        env.free_at(t.pos),
                        "{m} seed {seed} step {step}: target at {:?}",
                        t.pos
                    );
                }
            }
            assert!(
                f.goals_reached >= 1,
                "{m} seed {seed}: no goal reached in 3000 steps"
            );
        }
    }
}

#[test]
fn quick_fig6_table_has_every_row_with_sane_values() {
    let names = ["disc", "bars", "islands", "rss"];
    let scenes: Vec<MtrScene> = names
        .iter()
        .map(|n| compile(&format!("maps/{n}.geojson")).0)
        .collect();
    let refs: Vec<&dyn Scene> = scenes.iter().map(|s| s as &dyn Scene).collect();
    let (scenarios, _) = preset("fig6", scenes.len(), true).unwrap();
    let spec = ExperimentSpec {
        name: "fig6".into(),
        scenarios,
        runs: 2,
        steps: 40,
        seed: 1,
        sim: SimParams::default(),
    };
    let rows = run_experiment(&refs, &spec, &|_, _| {}).unwrap();
    let cams: Vec<String> = CameraKind::ALL.iter().map(|c| c.name()).collect();
    assert_eq!(rows.len(), names.len() * cams.len());
    for n in names {
        for c in &cams {
            let r = rows
                .iter()
                .find(|r| r.env == n && &r.camera == c)
                .unwrap_or_else(|| panic!("missing row {n} {c}"));
            assert!((0.0..=1.0).contains(&r.visibility_mean), "{r:?}");
            assert!(
                r.visibility_std >= 0.0
                    && r.plan_us_median.is_finite()
                    && r.plan_us_p99 >= r.plan_us_median * 0.99,
                "{r:?}"
            );
            // The planner's own speed limit and free-space claims are checked by the simulator.
            assert_eq!(r.violations, 0, "{r:?}");
            if c != "upper" {
                assert!(r.distance_per_step <= 0.5 + 1e-4, "{r:?}");
            }
            assert_eq!((r.runs, r.steps, r.targets), (2, 40, 50));
        }
    }
    let csv = mtr_sim::report::csv(&rows);
    assert!(csv.starts_with(
        "env,camera,targets,speed_ratio,runs,steps,visibility_mean,visibility_std,plan_us_median"
    ));
    assert_eq!(csv.lines().count(), rows.len() + 1);
}

#[test]
fn mtr_cameras_follow_a_group_in_an_open_room() {
    // A plain open room: every MTR camera should keep a slow group mostly in view.
    let (scene, _) = compile("maps/disc.geojson");
    let refs: [&dyn Scene; 1] = [&scene];
    let scenarios = [CameraKind::Mtr, CameraKind::MtrNoGhost, CameraKind::Upper]
        .iter()
        .map(|&camera| mtr_sim::experiment::Scenario {
            env: 0,
            camera,
            targets: 30,
            speed_ratio: 0.5,
        })
        .collect();
    let spec = ExperimentSpec {
        name: "t".into(),
        scenarios,
        runs: 2,
        steps: 300,
        seed: 2,
        sim: SimParams::default(),
    };
    let rows = run_experiment(&refs, &spec, &|_, _| {}).unwrap();
    for r in &rows {
        assert!(
            r.visibility_mean > 0.2,
            "{} sees too little: {r:?}",
            r.camera
        );
        assert_eq!(r.violations, 0, "{r:?}");
    }
}

#[test]
fn a_narrowed_sweep_gives_the_whole_sweeps_rows() {
    // `--speed-ratios` / `--targets` promise the very flocks of the whole
    // sweep: the oracle is the whole sweep run with the same seed.
    let (scene, _) = compile("maps/bars.geojson");
    let refs: Vec<&dyn Scene> = vec![&scene];
    let cams = [CameraKind::Reactive, CameraKind::Mtr];
    let run = |scenarios| {
        let spec = ExperimentSpec {
            name: "fig8b".into(),
            scenarios,
            runs: 2,
            steps: 60,
            seed: 3,
            sim: SimParams::default(),
        };
        run_experiment(&refs, &spec, &|_, _| {}).unwrap()
    };
    let (all, _) = preset("fig8b", 1, true).unwrap();
    let all = mtr_sim::experiment::select_cameras(all, &cams);
    let whole = run(all.clone());
    let narrow = run(mtr_sim::experiment::select_points(all.clone(), &[], &[1.0]).unwrap());
    assert_eq!(narrow.len(), cams.len());
    for r in &narrow {
        assert_eq!(r.speed_ratio, 1.0);
        let w = whole
            .iter()
            .find(|w| w.camera == r.camera && w.speed_ratio == 1.0)
            .unwrap();
        // Everything but the timing columns.
        assert_eq!(
            (
                r.visibility_mean,
                r.visibility_std,
                r.distance_per_step,
                r.runs_lost
            ),
            (
                w.visibility_mean,
                w.visibility_std,
                w.distance_per_step,
                w.runs_lost
            ),
            "{}",
            r.camera
        );
    }
    // A value that is no data point is refused, naming the preset's values.
    let err = mtr_sim::experiment::select_points(all.clone(), &[], &[0.6]).unwrap_err();
    assert!(err.contains("0.6") && err.contains("0.5, 1, 2"), "{err}");
    let err = mtr_sim::experiment::select_points(all, &[10], &[]).unwrap_err();
    assert!(err.contains("--targets 10") && err.contains("50"), "{err}");
}
