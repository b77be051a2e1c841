//! Runs one baseline camera on a built-in grid scene and writes a PNG strip
//! and an animated SVG: `cargo run --release -p mtr-sim --example grid_replay -- var /tmp/out`.
use mtr_sim::camera::var::{Roadmap, RoadmapParams, Var};
use mtr_sim::camera::{Camera, io::Io, reactive::Reactive};
use mtr_sim::env::GridEnv;
use mtr_sim::experiment::SimParams;
use mtr_sim::flock::FlockParams;
use mtr_sim::run::{Frame, RunConfig, run};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let cam_name = args.get(1).map_or("var", |s| s.as_str()).to_string();
    let out = args
        .get(2)
        .map_or("/tmp/grid_replay", |s| s.as_str())
        .to_string();
    let mut rows = vec!["#".repeat(64)];
    for r in 0..46 {
        let mut row: Vec<u8> = format!("#{}#", ".".repeat(62)).into_bytes();
        for (c, cell) in row.iter_mut().enumerate().take(63).skip(1) {
            if (r % 12 == 6 && c % 16 > 4 && c % 16 < 12)
                || (c % 20 == 10 && r % 15 > 3 && r % 15 < 9)
            {
                *cell = b'#';
            }
        }
        rows.push(String::from_utf8(row).unwrap());
    }
    rows.push("#".repeat(64));
    let refs: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
    let env = GridEnv::from_ascii(&refs);
    let sim = SimParams::default();
    let cam = sim.camera(1.0, 0.5);
    let cfg = RunConfig {
        flock: FlockParams::new(50, cam.target_speed),
        camera: cam,
        steps: 1200,
        seed: 3,
    };
    let rm = Roadmap::new(
        &env,
        RoadmapParams {
            max_range: 20.0,
            ..sim.roadmap
        },
        1,
    );
    let mut frames: Vec<Frame> = Vec::new();
    let mut timeline: Vec<u32> = Vec::new();
    let mut rec = |f: &Frame| {
        timeline.push(f.visible.iter().filter(|v| **v).count() as u32);
        if std::env::var("DBG").is_ok() && f.step <= 40 {
            eprintln!(
                "{} {:?} seen {}",
                f.step,
                f.pose,
                f.visible.iter().filter(|v| **v).count()
            );
        }
        if f.step.is_multiple_of(100) {
            frames.push(f.clone());
        }
    };
    let res = run(
        &env,
        &cfg,
        |_| -> Box<dyn Camera> {
            match cam_name.as_str() {
                "reactive" => Box::new(Reactive::new(&env, cam)),
                "io" => Box::new(Io::new(&env, cam, 25, 32, 1)),
                _ => Box::new(Var::new(&env, cam, &rm)),
            }
        },
        Some(&mut rec),
    )
    .unwrap();
    println!(
        "visibility {:.3} dist/step {:.3} goals {} violations {}",
        res.visibility, res.distance_per_step, res.goals_reached, res.violations
    );
    std::fs::write(
        format!("{out}.png"),
        mtr_sim::replay::png_strip(&env, &cam.view, &frames, &timeline, 4, 320).unwrap(),
    )
    .unwrap();
    std::fs::write(
        format!("{out}.svg"),
        mtr_sim::replay::svg(&env, &cam.view, &frames, &timeline, "grid", 0.5),
    )
    .unwrap();
}
