//! `mtrc demo [--out DIR]`: the tour. Compiles the four bundled maps, runs
//! a shortened Fig. 6 experiment ([`DEMO_CAMERAS`], every environment,
//! [`DEMO_RUNS`] runs × [`DEMO_STEPS`] steps: long enough that the cameras
//! rank as at the paper's protocol, short enough for about a minute on two
//! cores), draws a replay of the MTR camera, and prints what each output
//! is, where it is, and how its protocol differs from the paper's.
use super::Ui;
use super::experiment::{BUNDLED, bundled_map, run_named};
use anyhow::Context;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
#[command(after_help = "\
Examples:
  mtrc demo                       everything under demo-out/
  mtrc demo --out /tmp/tour --steps 300")]
pub struct Args {
    /// Output folder.
    #[arg(long, short, default_value = "demo-out")]
    pub out: PathBuf,
    /// Steps per run of the short experiment (at most 1,000,000).
    #[arg(long, default_value_t = DEMO_STEPS, value_parser = super::parse_steps)]
    pub steps: u32,
    /// Runs per data point of the short experiment.
    #[arg(long, default_value_t = DEMO_RUNS)]
    pub runs: u32,
}

/// The demo's cameras. Left out: the IO cameras (their planning costs
/// about 19× the MTR camera's at IO-25, so they alone would take the minute) and
/// the MTR camera without ghosts (whether ghosts help depends on whether a
/// run loses the group for good, which takes many runs to measure: in 4 runs
/// it came out either way; `mtrc experiment fig7`).
pub const DEMO_CAMERAS: [&str; 5] = ["reactive", "var", "mtr", "upper", "oracle"];
/// Runs per data point of the demo's experiment.
pub const DEMO_RUNS: u32 = 4;
/// Steps per run of the demo's experiment.
pub const DEMO_STEPS: u32 = 5000;

pub fn run(a: Args, ui: Ui) -> anyhow::Result<()> {
    let t0 = Instant::now();
    let out = &a.out;
    if super::is_stdout(out) || (out.exists() && !out.is_dir()) {
        return Err(super::bad_input(anyhow::anyhow!(
            "{}: --out must name a folder (the demo writes several files)",
            out.display()
        )));
    }
    std::fs::create_dir_all(out.join("maps"))
        .with_context(|| format!("{}: cannot create the output folder", out.display()))?;
    println!("MTR camera demo — following a group of targets among obstacles (Vo & Lien 2010).\n");
    println!(
        "1. Compiling the four bundled environments into .mtr files (medial axis → monotonic tracking regions):"
    );
    let mut mtr_paths = Vec::new();
    for stem in BUNDLED {
        let src = bundled_map(stem)?;
        let t = Instant::now();
        let map = mtrc::read::read_map(&src, &mtrc::read::ReadOptions::default())
            .map_err(super::bad_input)?;
        let compiled = mtrc::compile::compile(&map, &mtrc::model::CompileParams::default())
            .with_context(|| format!("{}: cannot compile", src.display()))?;
        let bytes = mtrc::mtrfile::try_to_bytes(&compiled)
            .with_context(|| format!("{}: cannot encode the compiled map", src.display()))?;
        let dst = out.join("maps").join(format!("{stem}.mtr"));
        super::write_output(&dst, &bytes)?;
        println!(
            "   {:<8} {:>4}×{:<4} cells, {:>4} MTRs, {:>5.1}% of free space covered, {:>7} bytes, {:.2} s  → {}",
            stem,
            compiled.grid.width,
            compiled.grid.height,
            compiled.mtrs.len(),
            100.0 * compiled.stats.coverage(),
            bytes.len(),
            t.elapsed().as_secs_f64(),
            dst.display()
        );
        mtr_paths.push(dst);
    }
    if a.runs == 0 || a.steps == 0 {
        return Err(super::bad_input(anyhow::anyhow!(
            "--runs and --steps must be at least 1"
        )));
    }
    println!(
        "\n2. A shortened version of the paper's Fig. 6: 50 targets, {} cameras, 4 environments, {} runs × {} steps per data point.",
        DEMO_CAMERAS.len(),
        a.runs,
        a.steps
    );
    println!(
        "   The paper's protocol is 32 runs × 10,000 steps with the IO-25 and IO-50 cameras too (`mtrc experiment fig6 --out DIR`,"
    );
    println!(
        "   about an hour on two cores; RESULTS.md). Here: {:.0}× fewer simulated steps per data point, no IO cameras (their planning",
        (32.0 * 10_000.0) / (a.runs as f64 * a.steps as f64)
    );
    println!(
        "   alone costs about 19× the MTR camera's) and no mtr-noghost (whether ghosts help shows only over many runs: `experiment fig7`)."
    );
    println!(
        "   Few but long runs keep the cameras in RESULTS.md's order; the numbers themselves move by a few hundredths."
    );
    let select = super::experiment::Selection {
        cameras: DEMO_CAMERAS.iter().map(|c| c.to_string()).collect(),
        ..Default::default()
    };
    let files = run_named(
        "fig6",
        &mtr_paths,
        a.runs,
        a.steps,
        1,
        &select,
        true,
        out,
        None,
        mtr_sim::experiment::SimParams::default(),
        &super::CompileArgs::default(),
        ui,
    )?;
    let md = std::fs::read_to_string(&files[1]).unwrap_or_default();
    let table: String = md
        .split("## ")
        .nth(1)
        .map(|s| {
            s.lines()
                .skip(2)
                .take_while(|l| l.starts_with('|'))
                .collect::<Vec<_>>()
                .join("\n")
        })
        .unwrap_or_default();
    println!(
        "\n   Normalized visibility (fraction of target-steps the camera sees; higher is better):\n"
    );
    for l in table.lines() {
        println!("   {l}");
    }
    println!(
        "\n   Cameras: reactive = centre what you see; io-k = sample k predicted futures; var = disc roadmap with"
    );
    println!(
        "   occlusion risk; mtr = the runtime planner on the compiled MTRs, with ghost targets;"
    );
    println!(
        "   upper = the MTR planner with no speed limit (the paper's upper bound); oracle = knows where every"
    );
    println!(
        "   target is, moves instantly and takes the best pose each step (a ceiling for every camera)."
    );
    println!("\n3. A replay of the MTR camera following the group in `islands`:");
    let islands = &mtr_paths[2];
    let svg = out.join("replay-islands-mtr.svg");
    let png = out.join("replay-islands-mtr.png");
    let r = super::replay::replay(
        islands,
        "mtr",
        1200,
        1,
        50,
        0.5,
        None,
        &svg,
        mtr_sim::experiment::SimParams::default(),
        &super::CompileArgs::default(),
        ui,
    )?;
    super::replay::replay(
        islands,
        "mtr",
        1200,
        1,
        50,
        0.5,
        Some(12),
        &png,
        mtr_sim::experiment::SimParams::default(),
        &super::CompileArgs::default(),
        ui,
    )?;
    println!(
        "   visibility over the run {:.3}; blue dots = targets the camera sees, hollow = hidden, orange rings = ghost",
        r.visibility
    );
    println!(
        "   targets (where the planner guesses hidden ones are), red dot = camera, pink = what it sees (its view cone"
    );
    println!(
        "   clipped by the walls), blue line = the supporting path of the MTR the camera follows, green × = the group's"
    );
    println!(
        "   goal (unknown to the camera); the bar below: red where the camera saw no target, over the whole run."
    );
    println!("\nOutputs:");
    println!("   table   {}", files[1].display());
    println!("   data    {}", files[0].display());
    println!("   plot    {}", files[2].display());
    println!("   replay  {} (animated, open in a browser)", svg.display());
    println!("   frames  {}", png.display());
    println!("   maps    {}", out.join("maps").display());
    println!(
        "\nDone in {:.1} s. Full results and the comparison with the paper: RESULTS.md.",
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
