//! `mtrc replay MAP [--camera mtr] [--steps N] [--seed S] -o OUT.svg|OUT.png`:
//! runs one simulation and draws it — an animated SVG (`.svg`, loops in a
//! browser) or a strip of PNG frames (`.png`). Frames show obstacles, the
//! targets (filled when the camera sees them, hollow when not), ghost
//! targets (orange rings), the camera and the region it actually sees (its
//! view cone clipped by the obstacles), the path it follows (for MTR cameras
//! the supporting path of its current MTR, via `MtrMap::path_vertices`), and
//! the flock's goal (which the camera does not know); below the map, a
//! timeline of the run's blind steps, and a legend. A map file is compiled
//! with the same compile options and defaults as `mtrc compile`.
use super::Ui;
use super::experiment::load_scene;
use anyhow::Context;
use mtr_sim::experiment::{CameraKind, Scene, SimParams, make_camera, roadmap_for, run_seed};
use mtr_sim::flock::FlockParams;
use mtr_sim::run::{Frame, RunConfig, run as run_sim};
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
#[command(after_help = "\
Examples:
  mtrc replay maps/rss.geojson --camera mtr -o rss-replay.svg
  mtrc replay maps/islands.geojson --camera var --steps 600 --seed 3 -o islands-var.png
  mtrc replay bars.mtr --targets 20 --speed-ratio 1 -o bars-fast.svg
  mtrc replay big-level.geojson --cell-size auto -o big.svg")]
pub struct Args {
    /// The map: a map file (compiled on the fly) or a `.mtr` file.
    pub map: PathBuf,
    /// Camera: reactive, io-25, io-50, var, mtr, mtr-noghost, mtr-nosearch, upper or oracle.
    #[arg(long, default_value = "mtr")]
    pub camera: String,
    /// Steps to simulate (1 to 1,000,000).
    #[arg(long, default_value_t = 1200, value_parser = super::parse_steps)]
    pub steps: u32,
    /// Seed (same seed, same flock, whatever the camera).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Number of targets.
    #[arg(long, default_value_t = 50)]
    pub targets: u32,
    /// Target max speed / camera max speed.
    #[arg(long, default_value_t = 0.5)]
    pub speed_ratio: f32,
    /// Frames to draw (default 120 for SVG, 12 for PNG; at least 1, at
    /// most the steps), evenly spaced over the run.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub frames: Option<u32>,
    /// View and camera-speed settings.
    #[command(flatten)]
    pub view: super::experiment::ViewArgs,
    /// Output file, `.svg` (animated) or `.png` (strip of frames); `-`:
    /// standard output (an SVG).
    #[arg(short, long)]
    pub out: PathBuf,
    /// Compile options for a map file (λ, cell size, bitmap threshold,
    /// format), the same as `mtrc compile`'s.
    #[command(flatten)]
    pub compile: super::CompileArgs,
}

/// What a replay run produced.
#[derive(Debug)]
pub struct ReplayResult {
    pub visibility: f64,
}

/// Runs and draws one replay (a map file compiled with `compile`).
#[allow(clippy::too_many_arguments)]
pub fn replay(
    map: &Path,
    camera: &str,
    steps: u32,
    seed: u64,
    targets: u32,
    speed_ratio: f32,
    frames: Option<u32>,
    out: &Path,
    sim: SimParams,
    compile: &super::CompileArgs,
    ui: Ui,
) -> anyhow::Result<ReplayResult> {
    super::refuse_same_file(&[map], out)?;
    let kind = CameraKind::parse(camera)
        .with_context(|| format!("unknown camera `{camera}`"))
        .map_err(super::bad_input)?;
    let png = match out.extension().and_then(|e| e.to_str()) {
        _ if super::is_stdout(out) => false,
        Some("svg") => false,
        Some("png") => true,
        _ => {
            return Err(super::bad_input(anyhow::anyhow!(
                "{}: the output must end in .svg or .png",
                out.display()
            )));
        }
    };
    if steps == 0 || targets == 0 || !(speed_ratio > 0.0 && speed_ratio.is_finite()) {
        return Err(super::bad_input(anyhow::anyhow!(
            "--steps and --targets must be at least 1 and --speed-ratio positive"
        )));
    }
    let scene = load_scene(map, compile, ui)?;
    let roadmap = if kind == CameraKind::Var {
        Some(roadmap_for(&scene, &sim, seed).map_err(super::bad_input)?)
    } else {
        None
    };
    let loaded = scene
        .load()
        .map_err(|e| super::bad_input(anyhow::anyhow!("{}: {e}", map.display())))?;
    let env = loaded.env();
    let cam = sim.camera(env.cell_size(), speed_ratio);
    let cfg = RunConfig {
        flock: FlockParams::new(targets, cam.target_speed),
        camera: cam,
        steps,
        seed: run_seed(seed, scene.name(), 0),
    };
    let nframes = frames.unwrap_or(if png { 12 } else { 120 }).clamp(1, steps);
    let every = (steps / nframes).max(1);
    let mut recorded: Vec<Frame> = Vec::new();
    let mut timeline: Vec<u32> = Vec::with_capacity(steps.min(1 << 16) as usize);
    let mut rec = |f: &Frame| {
        timeline.push(f.visible.iter().filter(|v| **v).count() as u32);
        if f.step.is_multiple_of(every) && recorded.len() < nframes as usize {
            recorded.push(f.clone());
        }
    };
    let mut missing = false;
    let res = run_sim(
        env,
        &cfg,
        |start| match make_camera(
            kind,
            &*loaded,
            roadmap.as_ref(),
            &cam,
            &sim,
            start,
            cfg.seed,
        ) {
            Some(c) => c,
            None => {
                missing = true;
                Box::new(mtr_sim::camera::Still)
            }
        },
        Some(&mut rec),
    )
    // A run fails only when the map cannot hold the flock: bad input.
    .map_err(|e| super::bad_input(anyhow::anyhow!("{}: {e}", map.display())))?;
    if missing {
        return Err(super::bad_input(anyhow::anyhow!(
            "{}: camera `{camera}` is not available for this map",
            map.display()
        )));
    }
    let title = format!(
        "{} · camera {} · {} targets · speed ratio {} · seed {} · visibility {:.3}",
        scene.name(),
        kind.name(),
        targets,
        speed_ratio,
        seed,
        res.visibility
    );
    let bytes = if png {
        mtr_sim::replay::png_strip(env, &cam.view, &recorded, &timeline, 4, 360)
            .context("cannot encode the PNG")?
    } else {
        mtr_sim::replay::svg(env, &cam.view, &recorded, &timeline, &title, 0.15).into_bytes()
    };
    super::write_output(out, &bytes)?;
    ui.summary(format!(
        "{title}: {} frames → {}",
        recorded.len(),
        out.display()
    ));
    Ok(ReplayResult {
        visibility: res.visibility,
    })
}

pub fn run(a: Args, ui: Ui) -> anyhow::Result<()> {
    replay(
        &a.map,
        &a.camera,
        a.steps,
        a.seed,
        a.targets,
        a.speed_ratio,
        a.frames,
        &a.out,
        a.view.sim()?,
        &a.compile,
        ui,
    )?;
    Ok(())
}
