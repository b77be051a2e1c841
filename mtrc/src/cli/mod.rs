//! Command-line parsing and dispatch. Exit status: 0 success, 2 bad input or
//! usage, 1 internal failure.
//!
//! Conventions (after Cargo and ripgrep): results go to files or stdout;
//! progress bars, notes and the one-line summary go to stderr; `--quiet`
//! silences everything but errors; errors print as `error: <what>` with the
//! file, line and column first. Helpers every subcommand uses:
//! [`progress`] (a bar hidden when quiet or when stderr is not a terminal),
//! [`Ui::note`], [`Ui::summary`], [`Ui::warn`], [`bad_input`] (marks an
//! error as exit status 2), [`write_output`] (atomic write, see
//! [`mtrc::fsutil`]; `-` is standard output) and [`refuse_same_file`] (an
//! output that is an input is refused before anything is read).
//!
//! Every command that compiles a map takes the same [`CompileArgs`] (λ and
//! the reader options), with the same defaults, and compiles through
//! [`compile_map`], so a picture, a replay or an experiment is made from
//! exactly the file `mtrc compile` would write.
use clap::{Parser, Subcommand};
use std::io::IsTerminal;

pub mod bench;
pub mod compile;
pub mod demo;
pub mod experiment;
pub mod inspect;
pub mod render;
pub mod replay;

/// The MTR compiler: monotonic tracking regions for group-following cameras.
#[derive(Parser, Debug)]
#[command(
    name = "mtrc",
    version,
    about,
    long_about = None,
    after_help = "\
Examples:
  mtrc compile maps/bars.geojson -o bars.mtr     compile a bundled map
  mtrc inspect bars.mtr                          summarize a compiled map
  mtrc render maps/bars.geojson -o bars.png      draw the map and its grid
  mtrc render bars.mtr --layer mtr --mtr 3 -o mtr3.svg

Map formats: Moving AI .map, PNG, PGM/PPM/PBM, GeoJSON, Polyanya and acd2d
.poly, Polyanya .mesh, earcut .json, Wavefront .obj, Tiled .tmx/.tmj (see
`mtrc render --help`).
Exit status: 0 success, 2 bad input or usage, 1 internal failure."
)]
pub struct Cli {
    /// Print nothing but errors.
    #[arg(long, short, global = true, conflicts_with = "verbose")]
    pub quiet: bool,
    /// Print more detail (phase timings, per-file notes).
    #[arg(long, short, global = true)]
    pub verbose: bool,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Compile a map into a .mtr file.
    Compile(compile::Args),
    /// Print what a .mtr file holds.
    Inspect(inspect::Args),
    /// Draw a map or a compiled .mtr as PNG or SVG.
    Render(render::Args),
    /// Time the compiler per phase on maps.
    Bench(bench::Args),
    /// Run one of the paper's experiments.
    Experiment(experiment::Args),
    /// Run one simulation and write a replay picture.
    Replay(replay::Args),
    /// Compile the bundled maps, run a short experiment and a replay.
    Demo(demo::Args),
}

/// Output settings shared by every subcommand.
#[derive(Clone, Copy, Debug)]
pub struct Ui {
    /// `--quiet`: print nothing but errors.
    pub quiet: bool,
    /// `--verbose`: print details (phase timings, notes).
    pub verbose: bool,
}

impl Ui {
    /// Prints a detail line to stderr, only with `--verbose`.
    pub fn note(&self, msg: impl core::fmt::Display) {
        if self.verbose && !self.quiet {
            eprintln!("note: {msg}");
        }
    }
    /// Prints the closing summary line to stderr, unless `--quiet`.
    pub fn summary(&self, msg: impl core::fmt::Display) {
        if !self.quiet {
            eprintln!("{msg}");
        }
    }
    /// Prints `warning: <msg>` to stderr, unless `--quiet`.
    pub fn warn(&self, msg: impl core::fmt::Display) {
        if !self.quiet {
            eprintln!("warning: {msg}");
        }
    }
}

/// A progress bar of `len` steps labelled `msg`, drawn on stderr; hidden when
/// `--quiet` or when stderr is not a terminal (so logs and tests stay clean).
/// Call `.inc(n)` / `.set_position(n)`, then `.finish_and_clear()`.
pub fn progress(ui: Ui, len: u64, msg: &str) -> indicatif::ProgressBar {
    if ui.quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    let style = indicatif::ProgressStyle::with_template(
        "{msg:>12.cyan.bold} [{bar:30}] {pos}/{len} ({elapsed})",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
    .progress_chars("=> ");
    bar.set_style(style);
    bar.set_message(msg.to_string());
    bar
}

/// How to read a map file: the options every map-reading subcommand takes
/// (`#[command(flatten)] pub map: super::MapArgs`).
#[derive(clap::Args, Debug, Clone)]
pub struct MapArgs {
    /// Cell size for rasterizing polygon maps, or the world size of one
    /// character / pixel of grid and bitmap maps [default: 1]. `auto`: 1 if
    /// the grid fits, else the cell size the too-large error suggests.
    #[arg(long, value_name = "UNITS|auto", value_parser = parse_cell_size)]
    pub cell_size: Option<CellSizeArg>,
    /// Bitmaps: grey level 0-255 that separates obstacle from free.
    #[arg(long, default_value_t = 128, value_name = "0-255")]
    pub threshold: u8,
    /// Bitmaps: which side of the threshold is obstacle.
    #[arg(long, value_enum, default_value_t = ObstacleSide::Dark)]
    pub obstacle: ObstacleSide,
    /// Force the input format instead of guessing it from the extension: one
    /// of movingai, png, pnm, geojson, earcut, poly, acd2d, obj, mesh, tiled.
    #[arg(long, value_name = "FORMAT", value_parser = parse_format)]
    pub format: Option<mtrc::read::Format>,
    /// Tiled levels: a layer (or group) whose tiles and objects all block,
    /// instead of the collides/collision/solid/blocked property convention.
    /// Repeat for several layers.
    #[arg(long = "tiled-layer", value_name = "NAME")]
    pub tiled_layer: Vec<String>,
    /// GeoJSON without a boundary feature: `bbox` bounds the map by the
    /// obstacles' box plus a margin (with a warning); by default such a map
    /// is refused.
    #[arg(long, value_enum, value_name = "bbox")]
    pub boundary: Option<BoundaryArg>,
}

/// What bounds a GeoJSON map without a boundary feature.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoundaryArg {
    /// The obstacles' bounding box plus a margin.
    Bbox,
}

/// `--cell-size`: a number of world units, or `auto`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CellSizeArg {
    /// This many world units per cell.
    Units(f64),
    /// 1 if the grid fits, else the suggested cell size.
    Auto,
}

fn parse_cell_size(s: &str) -> Result<CellSizeArg, String> {
    if s == "auto" {
        return Ok(CellSizeArg::Auto);
    }
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(CellSizeArg::Units(v)),
        _ => Err("expected a positive number of world units or `auto`".into()),
    }
}

/// Upper bound of `--steps` (`replay`, `experiment`): a run keeps a few
/// dozen bytes a step (timings, counts, camera positions), so this is at
/// most some tens of MB, and a million steps of 0.1 s is more than a day
/// of simulated time (the paper's runs are 10,000 steps).
pub const MAX_STEPS: u32 = 1_000_000;

/// Parses `--steps`: a whole number from 1 to [`MAX_STEPS`].
pub fn parse_steps(s: &str) -> Result<u32, String> {
    whole_from_1(s, MAX_STEPS, "steps")
}

/// Upper bound of `--threads`: more workers than this only cost start-up time.
pub const MAX_THREADS: usize = 512;

/// Parses `--threads`: a whole number from 1 to [`MAX_THREADS`].
pub fn parse_threads(s: &str) -> Result<usize, String> {
    whole_from_1(s, MAX_THREADS, "worker threads")
}

/// A whole number of `what` from 1 to `max`, or the message saying so.
fn whole_from_1<T>(s: &str, max: T, what: &str) -> Result<T, String>
where
    T: core::str::FromStr + PartialOrd + From<u8> + core::fmt::Display,
{
    match s.parse::<T>() {
        Ok(n) if n >= T::from(1) && n <= max => Ok(n),
        _ => Err(format!("expected a whole number of {what} from 1 to {max}")),
    }
}

/// What kind of grid an input makes, for hints that name only the options
/// that apply to it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    /// A character grid: one cell per character, the cell size only scales it.
    Grid,
    /// A bitmap: one cell per pixel, `--threshold` and `--obstacle` apply.
    Bitmap,
    /// Geometry rasterized at `--cell-size`.
    Rasterized,
}

impl InputKind {
    /// The kind of the map file `path` (by `--format`, else its extension).
    pub fn of(path: &std::path::Path, format: Option<mtrc::read::Format>) -> InputKind {
        use mtrc::read::Format as F;
        let f = format.or_else(|| mtrc::read::detect_format(&path.display().to_string(), b"").ok());
        match f {
            Some(F::Png | F::Pnm) => InputKind::Bitmap,
            Some(F::MovingAi) => InputKind::Grid,
            _ => InputKind::Rasterized,
        }
    }
    /// What to try when a map compiles to no free cells.
    pub fn no_free_cells_hint(self) -> &'static str {
        match self {
            InputKind::Bitmap => "check --obstacle dark|light and --threshold",
            InputKind::Grid => "every cell of the grid is blocked",
            InputKind::Rasterized => {
                "a cell is blocked if any part of it lies in an obstacle or outside the boundary: check the boundary, or use a smaller --cell-size"
            }
        }
    }
    /// What to try when too little of the map is covered.
    pub fn low_coverage_hint(self) -> &'static str {
        match self {
            InputKind::Bitmap | InputKind::Grid => {
                "try a smaller --lambda, or check that the map is more than a few cells across"
            }
            InputKind::Rasterized => {
                "try a smaller --cell-size (more cells across each room) or a smaller --lambda"
            }
        }
    }
}

/// Which bitmap pixels are obstacles.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObstacleSide {
    /// Pixels darker than the threshold.
    Dark,
    /// Pixels at least as light as the threshold.
    Light,
}

fn parse_format(s: &str) -> Result<mtrc::read::Format, String> {
    mtrc::read::Format::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = mtrc::read::Format::ALL.iter().map(|f| f.name()).collect();
        format!("expected one of {}", names.join(", "))
    })
}

impl MapArgs {
    /// The reader options these flags ask for (`auto` reads as the default).
    pub fn read_options(&self) -> mtrc::read::ReadOptions {
        mtrc::read::ReadOptions {
            cell_size: match self.cell_size {
                Some(CellSizeArg::Units(v)) => Some(v),
                Some(CellSizeArg::Auto) | None => None,
            },
            threshold: self.threshold,
            obstacle_dark: self.obstacle == ObstacleSide::Dark,
            format: self.format,
            tiled_layers: self.tiled_layer.clone(),
            boundary: match self.boundary {
                Some(BoundaryArg::Bbox) => mtrc::read::Boundary::Bbox,
                None => mtrc::read::Boundary::Required,
            },
        }
    }
    /// Reads a map; errors are bad input (exit status 2). With
    /// `--cell-size auto`, a map too large at cell size 1 is read again at
    /// the suggested cell size, and the choice is printed. A GeoJSON map
    /// bounded by `--boundary bbox` gets a `warning:` line on stderr.
    pub fn read(&self, path: &std::path::Path, ui: Ui) -> anyhow::Result<mtrc::map::Map> {
        let map = self.read_auto(path, ui)?;
        if self.boundary == Some(BoundaryArg::Bbox)
            && map.polygons.as_ref().is_some_and(|p| p.boundary.is_none())
        {
            eprintln!(
                "warning: {}: no boundary feature; the map is bounded by the obstacles' box plus a margin of {}% of its larger side (--boundary bbox)",
                path.display(),
                mtrc::raster::MARGIN_FRACTION * 100.0
            );
        }
        Ok(map)
    }

    fn read_auto(&self, path: &std::path::Path, ui: Ui) -> anyhow::Result<mtrc::map::Map> {
        let opts = self.read_options();
        let first = mtrc::read::read_map(path, &opts);
        if self.cell_size != Some(CellSizeArg::Auto) {
            return first.map_err(bad_input);
        }
        let map = match first {
            Ok(m) => m,
            Err(e) => match e.suggested_cell_size() {
                Some(cs) => {
                    let opts = mtrc::read::ReadOptions {
                        cell_size: Some(cs),
                        ..opts
                    };
                    mtrc::read::read_map(path, &opts).map_err(bad_input)?
                }
                None => return Err(bad_input(e)),
            },
        };
        ui.summary(format_args!(
            "note: --cell-size auto: {} world units per cell ({}x{} cells)",
            mtrc::error::number(map.grid.cell_size),
            map.grid.width,
            map.grid.height
        ));
        Ok(map)
    }
}

/// The compile options every command that compiles a map takes, with one
/// set of defaults (`#[command(flatten)] pub compile: super::CompileArgs`).
#[derive(clap::Args, Debug, Clone)]
pub struct CompileArgs {
    /// Medial-axis pruning parameter λ: obstacles smaller than this get no
    /// loop of the medial axis. [world units]
    #[arg(long, default_value_t = mtrc::model::CompileParams::default().lambda, value_name = "UNITS", allow_hyphen_values = true)]
    pub lambda: f64,
    /// Reader options (cell size, bitmap threshold, format).
    #[command(flatten)]
    pub read: MapArgs,
}

impl Default for CompileArgs {
    /// The defaults the command line gives when no option is passed (taken
    /// from the argument definitions themselves, so there is one place for
    /// them).
    fn default() -> Self {
        #[derive(clap::Parser)]
        struct Defaults {
            #[command(flatten)]
            compile: CompileArgs,
        }
        use clap::Parser as _;
        Defaults::try_parse_from(["mtrc"])
            .map(|d| d.compile)
            .unwrap_or_else(|e| unreachable!("compile options without defaults: {e}"))
    }
}

/// A map read and compiled by [`compile_map`].
#[derive(Debug)]
pub struct Built {
    /// The map as read.
    pub map: mtrc::map::Map,
    /// The compile's result.
    pub compiled: mtrc::model::Compiled,
    /// Its extra counts.
    pub diag: mtrc::compile::Diagnostics,
    /// What kind of input it was.
    pub kind: InputKind,
}

/// Reads and compiles the map at `path` with `args` (a progress bar on
/// stderr). Every error is bad input, with a hint that fits the input kind,
/// except a failure to start the worker threads.
pub fn compile_map(
    path: &std::path::Path,
    args: &CompileArgs,
    threads: Option<usize>,
    ui: Ui,
) -> anyhow::Result<Built> {
    use anyhow::Context as _;
    let kind = InputKind::of(path, args.read.format);
    let map = args.read.read(path, ui)?;
    mtrc::read::check_encodable(&path.display().to_string(), &map.grid).map_err(bad_input)?;
    ui.note(format_args!(
        "read {}: {}x{} cells, {} free",
        path.display(),
        map.grid.width,
        map.grid.height,
        map.grid.free_count()
    ));
    let params = mtrc::model::CompileParams {
        lambda: args.lambda,
        threads,
    };
    let bar = std::sync::Mutex::new((progress(ui, 1, "compiling"), String::new()));
    let report = |phase: &str, done: u64, total: u64| {
        if let Ok(mut b) = bar.lock() {
            if b.1 != phase {
                b.1 = phase.to_string();
                b.0.set_message(phase.to_string());
                b.0.set_position(0);
            }
            b.0.set_length(total.max(done).max(1));
            b.0.set_position(done);
        }
    };
    let result = mtrc::compile::compile_detailed(&map, &params, &report);
    if let Ok(b) = bar.lock() {
        b.0.finish_and_clear();
    }
    let (compiled, diag) = match result {
        Ok(r) => r,
        Err(e @ mtrc::compile::CompileError::Threads(..)) => return Err(e.into()),
        Err(e @ mtrc::compile::CompileError::NoFreeCells(_)) => {
            return Err(bad_input(anyhow::anyhow!(
                "{}: cannot compile: {e}; {}",
                path.display(),
                kind.no_free_cells_hint()
            )));
        }
        Err(e) => {
            return Err(bad_input(e))
                .with_context(|| format!("{}: cannot compile", path.display()));
        }
    };
    Ok(Built {
        map,
        compiled,
        diag,
        kind,
    })
}

/// Prints the `warning:` lines of [`mtrc::quality::assess`] for `b`, and,
/// with `coverage_floor`, one when the coverage is below it or there is no
/// MTR (commands that use a compile in memory warn where `compile` fails).
pub fn warn_doubtful(b: &Built, path: &std::path::Path, coverage_floor: Option<f64>, ui: Ui) {
    if let Some(min) = coverage_floor
        && let Err(e) = mtrc::quality::check_coverage(&b.compiled, min)
    {
        ui.warn(format_args!(
            "{}: {e}; {}",
            path.display(),
            b.kind.low_coverage_hint()
        ));
    }
    for w in mtrc::quality::assess(&b.compiled) {
        ui.warn(format_args!("{}: {w}", path.display()));
    }
}

/// `true` for the output path `-`, and for a path that names the file
/// standard output already is (`/dev/stdout`, `/proc/self/fd/1`, or the
/// file the shell redirected it to): both write to standard output, with
/// the statistics on stderr and the terminal guard, instead of replacing
/// that file by a rename.
pub fn is_stdout(path: &std::path::Path) -> bool {
    path.as_os_str() == "-" || names_stdout(path)
}

/// Whether `path` is the same file (device and inode) as standard output.
#[cfg(unix)]
fn names_stdout(path: &std::path::Path) -> bool {
    use std::os::fd::AsFd as _;
    use std::os::unix::fs::MetadataExt as _;
    let Ok(target) = std::fs::metadata(path) else {
        return false;
    };
    let Ok(fd) = std::io::stdout().as_fd().try_clone_to_owned() else {
        return false;
    };
    match std::fs::File::from(fd).metadata() {
        Ok(out) => out.dev() == target.dev() && out.ino() == target.ino(),
        Err(_) => false,
    }
}

/// Whether `path` is standard output (only `-` off Unix).
#[cfg(not(unix))]
fn names_stdout(_path: &std::path::Path) -> bool {
    false
}

/// `true` when `a` and `b` name the same existing file (also through a
/// symbolic or hard link).
pub fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt as _;
        if ma.dev() == mb.dev() && ma.ino() == mb.ino() {
            return true;
        }
    }
    let _ = (ma, mb);
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Refuses (bad input) an output path that is one of the inputs, so no
/// command ever overwrites its own source. Call before reading anything.
pub fn refuse_same_file(
    inputs: &[&std::path::Path],
    output: &std::path::Path,
) -> anyhow::Result<()> {
    if is_stdout(output) {
        return Ok(());
    }
    for i in inputs {
        if same_file(i, output) {
            return Err(bad_input(anyhow::anyhow!(
                "{}: the output is the input {}; refusing to overwrite it (name another output file)",
                output.display(),
                i.display()
            )));
        }
    }
    Ok(())
}

/// Marks an error as bad input (exit status 2). The marker is not printed.
/// Use as `read_map(p, &o).map_err(bad_input)?`.
pub fn bad_input(e: impl Into<anyhow::Error>) -> anyhow::Error {
    e.into().context(BadInput)
}

/// Writes an output file atomically (`-`: standard output); a failure
/// names the file. A path that
/// cannot be written (missing directory, no permission, a directory in the
/// way) is a usage error (exit status 2); anything else (disk full, I/O
/// error) is exit status 1.
pub fn write_output(path: &std::path::Path, bytes: &[u8]) -> anyhow::Result<()> {
    use std::io::ErrorKind as K;
    if is_stdout(path) {
        use std::io::Write as _;
        let mut out = std::io::stdout().lock();
        return out
            .write_all(bytes)
            .and_then(|_| out.flush())
            .map_err(|e| anyhow::anyhow!("cannot write to standard output: {e}"));
    }
    mtrc::fsutil::write_atomic(path, bytes).map_err(|e| {
        let usage = matches!(
            e.kind(),
            K::NotFound
                | K::PermissionDenied
                | K::IsADirectory
                | K::NotADirectory
                | K::InvalidInput
        );
        let err = anyhow::anyhow!("{}: cannot write: {e}", path.display());
        if usage { bad_input(err) } else { err }
    })
}

/// The message of an error chain without the [`BadInput`] marker and
/// without repeating a cause that the previous message already ends with.
pub fn error_message(e: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    let marker = BadInput.to_string();
    for c in e.chain().filter(|c| !c.is::<BadInput>()) {
        let m = c.to_string();
        if m == marker {
            continue;
        }
        if parts.last().is_some_and(|p| p.ends_with(&m)) {
            continue;
        }
        parts.push(m);
    }
    parts.join(": ")
}

pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    let ui = Ui {
        quiet: cli.quiet,
        verbose: cli.verbose,
    };
    let r = match cli.command {
        Command::Compile(a) => compile::run(a, ui),
        Command::Inspect(a) => inspect::run(a, ui),
        Command::Render(a) => render::run(a, ui),
        Command::Bench(a) => bench::run(a, ui),
        Command::Experiment(a) => experiment::run(a, ui),
        Command::Replay(a) => replay::run(a, ui),
        Command::Demo(a) => demo::run(a, ui),
    };
    match r {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {}", error_message(&e));
            exit_code(&e)
        }
    }
}

/// Marks an error as bad input or usage (exit status 2).
#[derive(Debug)]
pub struct BadInput;

impl core::fmt::Display for BadInput {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("bad input")
    }
}
impl core::error::Error for BadInput {}

/// 2 when the error chain says bad input, else 1. (`anyhow` hides a
/// context value inside its own wrapper, so `downcast_ref` is asked as well
/// as every link of the chain.)
pub fn exit_code(e: &anyhow::Error) -> i32 {
    if e.downcast_ref::<BadInput>().is_some() || e.chain().any(|c| c.is::<BadInput>()) {
        2
    } else {
        1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compile_defaults_are_the_library_defaults() {
        let d = CompileArgs::default();
        assert_eq!(d.lambda, mtrc::model::CompileParams::default().lambda);
        assert_eq!(d.read.read_options(), mtrc::read::ReadOptions::default());
        assert_eq!(d.read.cell_size, None);
    }

    #[test]
    fn threads_and_cell_size_parse() {
        assert_eq!(parse_threads("1"), Ok(1));
        assert_eq!(parse_threads("512"), Ok(512));
        assert!(parse_threads("0").is_err() && parse_threads("513").is_err());
        assert_eq!(parse_cell_size("auto"), Ok(CellSizeArg::Auto));
        assert_eq!(parse_cell_size("0.5"), Ok(CellSizeArg::Units(0.5)));
        for bad in ["0", "-1", "nan", "inf", "x"] {
            assert!(parse_cell_size(bad).is_err(), "{bad}");
        }
    }
}
