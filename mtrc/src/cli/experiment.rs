//! `mtrc experiment fig6|fig7|fig8a|fig8b|maps`: runs one of the paper's
//! experiments (section 9.2) with the simulator and writes
//! `DIR/<name>.csv`, `DIR/<name>.md` and `DIR/<name>.svg`.
//!
//! Maps: `fig*` use the four bundled environments (`maps/disc.*`,
//! `maps/bars.*`, `maps/islands.*`, `maps/rss.*`), `maps` uses four real game
//! maps (`maps/external/…`); `--map` replaces either list. A map file is
//! compiled with the compile options (`--lambda`, `--cell-size`, …, the same
//! options and defaults as `mtrc compile`; a `.mtr` file is used as it is)
//! and the simulator gets only the `.mtr` bytes. Protocol: the paper's 32 runs ×
//! 10,000 steps per data point by default; `--quick` is 2 runs × 150 steps
//! and fewer sweep points (same table shape), for tests and CI.
use super::Ui;
use anyhow::{Context, bail};
use mtr_sim::experiment::{CameraKind, ExperimentSpec, Scene, SimParams, preset, run_experiment};
use mtr_sim::mtr::MtrScene;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The bundled environments of Fig. 5.
pub const BUNDLED: [&str; 4] = ["disc", "bars", "islands", "rss"];
/// The real game maps of the `maps` experiment (under `maps/external/`).
pub const EXTERNAL: [&str; 4] = [
    "arena.map",
    "den520d.map",
    "AR0011SR.map",
    "battleground.map",
];

#[derive(clap::Args, Debug)]
#[command(after_help = "\
Examples:
  mtrc experiment fig6 --quick --out out/fig6
  mtrc experiment fig8b --runs 32 --steps 10000 --out out/fig8b
  mtrc experiment fig8b --speed-ratios 1 --cameras mtr,upper --out out/equal-speed
  mtrc experiment fig6 --map maps/bars.geojson --cameras mtr,var --runs 4 --out out/bars
  mtrc experiment maps --map big.geojson --cell-size auto --quick --out out/big
  mtrc experiment fig6 --combine out/a/fig6.csv --combine out/b/fig6.csv --out out/all

Writes DIR/<name>.csv, DIR/<name>.md and DIR/<name>.svg.")]
pub struct Args {
    /// Which experiment: fig6, fig7, fig8a, fig8b or maps.
    pub name: String,
    /// Small preset (2 runs × 150 steps, 3 sweep points) that finishes in well under a minute.
    #[arg(long)]
    pub quick: bool,
    /// Runs per data point (default 32; 2 with --quick).
    #[arg(long)]
    pub runs: Option<u32>,
    /// Steps per run (default 10000; 150 with --quick; at most 1,000,000).
    #[arg(long, value_parser = super::parse_steps)]
    pub steps: Option<u32>,
    /// Experiment seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder.
    #[arg(long, short)]
    pub out: PathBuf,
    /// Maps to use instead of the experiment's default list (map files or .mtr files).
    #[arg(long = "map")]
    pub maps: Vec<PathBuf>,
    /// Only these cameras (comma separated: reactive,io-25,io-50,var,mtr,mtr-noghost,mtr-nosearch,upper,oracle).
    #[arg(long, value_delimiter = ',')]
    pub cameras: Vec<String>,
    /// Only these data points of the target-count sweep (comma separated,
    /// e.g. `fig8a --targets 10,100`). The flocks are those of the whole
    /// sweep, so the rows are the same.
    #[arg(long, value_delimiter = ',')]
    pub targets: Vec<u32>,
    /// Only these data points of the speed-ratio sweep (comma separated,
    /// e.g. `fig8b --speed-ratios 1`). The flocks are those of the whole
    /// sweep, so the rows are the same.
    #[arg(long, value_delimiter = ',')]
    pub speed_ratios: Vec<f32>,
    /// Worker threads, 1-512 (default: all cores). Results do not depend on it, timings do.
    #[arg(long, value_parser = super::parse_threads)]
    pub threads: Option<usize>,
    /// View and camera-speed settings.
    #[command(flatten)]
    pub view: ViewArgs,
    /// Do not simulate: combine the rows of these CSV files (e.g. camera
    /// subsets run separately) into one table and plot.
    #[arg(long)]
    pub combine: Vec<PathBuf>,
    /// Compile options for map files (λ, cell size, bitmap threshold,
    /// format), the same as `mtrc compile`'s.
    #[command(flatten)]
    pub compile: super::CompileArgs,
}

/// The camera's view and speed (defaults: docs/design/sim.md).
#[derive(clap::Args, Debug, Clone)]
pub struct ViewArgs {
    /// Full view angle. [Unit: degrees]
    #[arg(long, default_value_t = 90.0)]
    pub view_angle: f32,
    /// Near view distance. [Unit: cells]
    #[arg(long, default_value_t = 1.0)]
    pub r_near: f32,
    /// Far view distance. [Unit: cells]
    #[arg(long, default_value_t = 40.0)]
    pub r_far: f32,
    /// Camera maximum speed. [Unit: cells per step]
    #[arg(long, default_value_t = 0.5)]
    pub camera_speed: f32,
    /// MTR cameras: no stand-off from the group (the planner as it was
    /// before the stand-off; for comparisons).
    #[arg(long)]
    pub no_standoff: bool,
}

impl ViewArgs {
    /// The simulator settings, checked.
    pub fn sim(&self) -> anyhow::Result<SimParams> {
        let ok = |x: f32| x.is_finite() && x >= 0.0;
        if !(ok(self.view_angle) && self.view_angle > 0.0 && self.view_angle <= 360.0) {
            return Err(super::bad_input(anyhow::anyhow!(
                "--view-angle must be in (0, 360] degrees"
            )));
        }
        if !(ok(self.r_near) && ok(self.r_far) && self.r_far > self.r_near) {
            return Err(super::bad_input(anyhow::anyhow!(
                "--r-near and --r-far must satisfy 0 <= r_near < r_far"
            )));
        }
        if !(ok(self.camera_speed) && self.camera_speed > 0.0) {
            return Err(super::bad_input(anyhow::anyhow!(
                "--camera-speed must be positive"
            )));
        }
        let mut sim = SimParams {
            view_angle: self.view_angle.to_radians(),
            r_near: self.r_near,
            r_far: self.r_far,
            camera_speed: self.camera_speed,
            mtr_standoff: !self.no_standoff,
            ..SimParams::default()
        };
        sim.roadmap.max_range = self.r_far;
        Ok(sim)
    }
}

/// Writes the CSV, Markdown and SVG of `rows`; returns the paths.
fn write_tables(
    name: &str,
    title: &str,
    rows: &[mtr_sim::experiment::Row],
    sweep: mtr_sim::experiment::Sweep,
    out: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out)
        .with_context(|| format!("{}: cannot create the output folder", out.display()))?;
    let files = [
        (out.join(format!("{name}.csv")), mtr_sim::report::csv(rows)),
        (
            out.join(format!("{name}.md")),
            mtr_sim::report::markdown(title, rows, sweep),
        ),
        (
            out.join(format!("{name}.svg")),
            mtr_sim::report::svg(title, rows, sweep),
        ),
    ];
    for (p, s) in &files {
        super::write_output(p, s.as_bytes())?;
    }
    Ok(files.into_iter().map(|(p, _)| p).collect())
}

fn combine(
    name: &str,
    inputs: &[PathBuf],
    select: &Selection,
    out: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    let Some((_, sweep)) = preset(name, 0, false) else {
        return Err(super::bad_input(anyhow::anyhow!(
            "unknown experiment `{name}` (expected fig6, fig7, fig8a, fig8b or maps)"
        )));
    };
    let mut rows = Vec::new();
    for p in inputs {
        let text = std::fs::read_to_string(p)
            .with_context(|| format!("{}: cannot read", p.display()))
            .map_err(super::bad_input)?;
        rows.extend(
            mtr_sim::report::parse_csv(&text)
                .map_err(|e| super::bad_input(anyhow::anyhow!("{}: {e}", p.display())))?,
        );
    }
    rows.retain(|r| {
        (select.cameras.is_empty() || select.cameras.contains(&r.camera))
            && (select.targets.is_empty() || select.targets.contains(&r.targets))
            && (select.speed_ratios.is_empty() || select.speed_ratios.contains(&r.speed_ratio))
    });
    if rows.is_empty() {
        return Err(super::bad_input(anyhow::anyhow!(
            "no row of the CSV files matches the --cameras, --targets and --speed-ratios given; nothing written"
        )));
    }
    mtr_sim::report::sort_rows(&mut rows);
    let mut protocols: Vec<String> = Vec::new();
    for r in &rows {
        let p = format!("{} runs × {} steps", r.runs, r.steps);
        if !protocols.contains(&p) {
            protocols.push(p);
        }
    }
    let title = if protocols.len() > 1 {
        format!(
            "{name}: normalized visibility ({} per point; see the runs and steps columns)",
            protocols.join(" / ")
        )
    } else {
        format!(
            "{name}: normalized visibility, {} per point (combined from several runs of the command)",
            protocols.join("")
        )
    };
    write_tables(name, &title, &rows, sweep, out)
}

/// The repository's `maps/` folder: `./maps` if it exists, else the one next to this crate.
pub fn maps_dir() -> PathBuf {
    let here = PathBuf::from("maps");
    if here.is_dir() {
        return here;
    }
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("maps")
}

/// Finds `maps/<stem>.<ext>` for a bundled environment (any map format, not `.mtr`).
pub fn bundled_map(stem: &str) -> anyhow::Result<PathBuf> {
    let dir = maps_dir();
    let mut found: Vec<PathBuf> = std::fs::read_dir(&dir)
        .with_context(|| format!("{}: cannot list the bundled maps", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_stem().is_some_and(|s| s == stem)
                && p.extension()
                    .is_some_and(|e| e != "mtr" && e != "png" && e != "svg" && e != "md")
        })
        .collect();
    found.sort();
    found
        .into_iter()
        .next()
        .with_context(|| format!("{}: no bundled map `{stem}.*`", dir.display()))
}

/// Loads a map for the simulator: a `.mtr` file as it is, any other map
/// file read and compiled with `compile` (warning where `mtrc compile`
/// would refuse the result).
pub fn load_scene(path: &Path, compile: &super::CompileArgs, ui: Ui) -> anyhow::Result<MtrScene> {
    let name = path.file_stem().map_or_else(
        || path.display().to_string(),
        |s| s.to_string_lossy().into_owned(),
    );
    let bytes = if path.extension().is_some_and(|e| e == "mtr") {
        std::fs::read(path)
            .with_context(|| format!("{}: cannot read", path.display()))
            .map_err(super::bad_input)?
    } else {
        let t0 = Instant::now();
        let built = super::compile_map(path, compile, None, ui)?;
        super::warn_doubtful(&built, path, Some(mtrc::quality::DEFAULT_MIN_COVERAGE), ui);
        let compiled = built.compiled;
        ui.note(format!(
            "compiled {} in {:.1} s ({})",
            path.display(),
            t0.elapsed().as_secs_f64(),
            mtrc::error::count(compiled.mtrs.len(), "MTR")
        ));
        mtrc::mtrfile::try_to_bytes(&compiled)
            .with_context(|| format!("{}: cannot encode the compiled map", path.display()))?
    };
    // Named by its path, as `mtrc inspect` names an invalid file.
    MtrScene::new(name, bytes).map_err(|e| {
        super::bad_input(anyhow::anyhow!(
            "{}: invalid .mtr file: {e}",
            path.display()
        ))
    })
}

/// Which data points of a preset to run: cameras, target counts and speed
/// ratios (an empty list keeps the preset's).
#[derive(Clone, Debug, Default)]
pub struct Selection {
    /// Camera names as `--cameras` takes them.
    pub cameras: Vec<String>,
    /// Target counts of the sweep to keep.
    pub targets: Vec<u32>,
    /// Speed ratios of the sweep to keep.
    pub speed_ratios: Vec<f32>,
}

/// The default maps of an experiment.
pub fn default_maps(name: &str) -> anyhow::Result<Vec<PathBuf>> {
    if name == "maps" {
        let dir = maps_dir().join("external");
        Ok(EXTERNAL.iter().map(|f| dir.join(f)).collect())
    } else {
        BUNDLED.iter().map(|s| bundled_map(s)).collect()
    }
}

/// Runs an experiment and writes its files; returns the paths written. Map
/// files are compiled with `compile`.
#[allow(clippy::too_many_arguments)]
pub fn run_named(
    name: &str,
    maps: &[PathBuf],
    runs: u32,
    steps: u32,
    seed: u64,
    select: &Selection,
    quick: bool,
    out: &Path,
    threads: Option<usize>,
    sim: SimParams,
    compile: &super::CompileArgs,
    ui: Ui,
) -> anyhow::Result<Vec<PathBuf>> {
    // Own pool: the MTR planner is a large no-heap struct, so workers get big stacks.
    let mut pool = rayon::ThreadPoolBuilder::new().stack_size(64 << 20);
    if let Some(n) = threads {
        pool = pool.num_threads(n.max(1));
    }
    let pool = pool.build().context("cannot start the worker threads")?;
    pool.install(|| {
        run_named_in_pool(
            name, maps, runs, steps, seed, select, quick, out, sim, compile, ui,
        )
    })
}

#[allow(clippy::too_many_arguments)]
fn run_named_in_pool(
    name: &str,
    maps: &[PathBuf],
    runs: u32,
    steps: u32,
    seed: u64,
    select: &Selection,
    quick: bool,
    out: &Path,
    sim: SimParams,
    compile: &super::CompileArgs,
    ui: Ui,
) -> anyhow::Result<Vec<PathBuf>> {
    let Some(_) = preset(name, 0, quick) else {
        return Err(super::bad_input(anyhow::anyhow!(
            "unknown experiment `{name}` (expected fig6, fig7, fig8a, fig8b or maps)"
        )));
    };
    let mut filter = Vec::new();
    for c in &select.cameras {
        filter.push(
            CameraKind::parse(c)
                .with_context(|| format!("unknown camera `{c}`"))
                .map_err(super::bad_input)?,
        );
    }
    // Refuse a data point the preset does not have before any map is
    // read: compiling large maps takes seconds.
    let (one_env, _) = preset(name, 1, quick).expect("checked above");
    mtr_sim::experiment::select_points(one_env, &select.targets, &select.speed_ratios)
        .map_err(|e| super::bad_input(anyhow::anyhow!(e)))?;
    let t0 = Instant::now();
    let scenes: Vec<MtrScene> = maps
        .iter()
        .map(|p| load_scene(p, compile, ui))
        .collect::<anyhow::Result<_>>()?;
    ui.note(format!("maps ready in {:.1} s", t0.elapsed().as_secs_f64()));
    let (mut scenarios, sweep) = preset(name, scenes.len(), quick).expect("checked above");
    scenarios = mtr_sim::experiment::select_cameras(scenarios, &filter);
    scenarios =
        mtr_sim::experiment::select_points(scenarios, &select.targets, &select.speed_ratios)
            .map_err(|e| super::bad_input(anyhow::anyhow!(e)))?;
    let spec = ExperimentSpec {
        name: name.into(),
        scenarios,
        runs,
        steps,
        seed,
        sim,
    };
    let refs: Vec<&dyn Scene> = scenes.iter().map(|s| s as &dyn Scene).collect();
    let bar = super::progress(ui, (spec.scenarios.len() as u64) * runs as u64, name);
    let t1 = Instant::now();
    // Every experiment error is about a map (too small for the flock, a
    // camera that needs a compiled map): bad input.
    let rows =
        run_experiment(&refs, &spec, &|d, _| bar.set_position(d)).map_err(super::bad_input)?;
    bar.finish_and_clear();
    let title = format!(
        "{name}: normalized visibility, {runs} runs × {steps} steps per point (seed {seed})"
    );
    let files = write_tables(name, &title, &rows, sweep, out)?;
    ui.summary(format!(
        "{name}: {} data points × {runs} runs × {steps} steps in {:.1} s",
        rows.len(),
        t1.elapsed().as_secs_f64()
    ));
    Ok(files)
}

/// Usage checks on `--out` before anything runs: it names a folder (not
/// standard output, not an existing file), and none of the files to be
/// written there is an input (`--map`, `--combine`).
fn check_out(args: &Args) -> anyhow::Result<()> {
    let out = &args.out;
    if super::is_stdout(out) {
        return Err(super::bad_input(anyhow::anyhow!(
            "--out names a folder for three files; standard output (-) is not possible here"
        )));
    }
    if out.exists() && !out.is_dir() {
        return Err(super::bad_input(anyhow::anyhow!(
            "{}: --out must name a folder, and this is an existing file",
            out.display()
        )));
    }
    let inputs: Vec<&Path> = args
        .maps
        .iter()
        .chain(&args.combine)
        .map(PathBuf::as_path)
        .collect();
    for ext in ["csv", "md", "svg"] {
        super::refuse_same_file(&inputs, &out.join(format!("{}.{ext}", args.name)))?;
    }
    Ok(())
}

pub fn run(args: Args, ui: Ui) -> anyhow::Result<()> {
    let runs = args.runs.unwrap_or(if args.quick { 2 } else { 32 });
    let steps = args.steps.unwrap_or(if args.quick { 150 } else { 10_000 });
    if runs == 0 || steps == 0 {
        bail!(super::bad_input(anyhow::anyhow!(
            "--runs and --steps must be at least 1"
        )));
    }
    check_out(&args)?;
    let select = Selection {
        cameras: args.cameras.clone(),
        targets: args.targets.clone(),
        speed_ratios: args.speed_ratios.clone(),
    };
    if !args.combine.is_empty() {
        let files = combine(&args.name, &args.combine, &select, &args.out)?;
        list_outputs(&files, ui);
        return Ok(());
    }
    let maps = if args.maps.is_empty() {
        default_maps(&args.name)?
    } else {
        args.maps.clone()
    };
    let files = run_named(
        &args.name,
        &maps,
        runs,
        steps,
        args.seed,
        &select,
        args.quick,
        &args.out,
        args.threads,
        args.view.sim()?,
        &args.compile,
        ui,
    )?;
    list_outputs(&files, ui);
    Ok(())
}

/// The files written, one a line on standard output (not with `--quiet`).
fn list_outputs(files: &[PathBuf], ui: Ui) {
    if !ui.quiet {
        for f in files {
            println!("{}", f.display());
        }
    }
}
