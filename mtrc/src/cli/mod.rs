//! Command-line parsing and dispatch. Exit status: 0 success, 2 bad input or
//! usage, 1 internal failure.
//!
//! Conventions (after Cargo and ripgrep): results go to files or stdout;
//! progress bars, notes and the one-line summary go to stderr; `--quiet`
//! silences everything but errors; errors print as `error: <what>` with the
//! file, line and column first. Helpers every subcommand uses:
//! [`progress`] (a bar hidden when quiet or when stderr is not a terminal),
//! [`Ui::note`], [`Ui::summary`], [`bad_input`] (marks an error as exit
//! status 2) and [`write_output`] (atomic write, see [`mtrc::fsutil`]).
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
    #[arg(long, short, global = true)]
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
    /// character / pixel of grid and bitmap maps [default: 1].
    #[arg(long, value_name = "UNITS")]
    pub cell_size: Option<f64>,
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
    /// The reader options these flags ask for.
    pub fn read_options(&self) -> mtrc::read::ReadOptions {
        mtrc::read::ReadOptions {
            cell_size: self.cell_size,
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
    /// Reads a map; errors are bad input (exit status 2). A GeoJSON map
    /// bounded by `--boundary bbox` gets a `warning:` line on stderr.
    pub fn read(&self, path: &std::path::Path) -> anyhow::Result<mtrc::map::Map> {
        let map = mtrc::read::read_map(path, &self.read_options()).map_err(bad_input)?;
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
}

/// Marks an error as bad input (exit status 2). The marker is not printed.
/// Use as `read_map(p, &o).map_err(bad_input)?`.
pub fn bad_input(e: impl Into<anyhow::Error>) -> anyhow::Error {
    e.into().context(BadInput)
}

/// Writes an output file atomically; a failure names the file. A path that
/// cannot be written (missing directory, no permission, a directory in the
/// way) is a usage error (exit status 2); anything else (disk full, I/O
/// error) is exit status 1.
pub fn write_output(path: &std::path::Path, bytes: &[u8]) -> anyhow::Result<()> {
    use std::io::ErrorKind as K;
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
