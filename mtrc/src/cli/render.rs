//! `mtrc render INPUT -o OUT.png|svg [--layer L] [--mtr ID]`: draws a map
//! or a compiled `.mtr` file (see `mtrc::render` for what each layer shows).
//!
//! A `.mtr` input is decoded with `mtrc::mtrfile::decode`; it holds the grid
//! and the MTRs but no medial-axis graph or polygons, so it draws the
//! `map`, `grid`, `mtr` and `overview` layers. A map input draws `map` and
//! `grid` directly and, for `ma`, `mtr` and `overview`, is first compiled in
//! memory with the same compile options and defaults as `mtrc compile`
//! (so the picture shows the file `compile` would write), with a progress
//! bar. The output format follows the extension of `-o` (or
//! `--output-format`; `-o -` writes to standard output); the file is
//! written atomically.
use super::{CompileArgs, Ui, bad_input, write_output};
use anyhow::Context as _;
use mtrc::render::{Layer, RenderOptions, Scene, render};
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
#[command(after_help = "\
Examples:
  mtrc render maps/islands.geojson -o islands.png
  mtrc render maps/external/arena.map --layer grid -o arena.svg
  mtrc render maps/rss.geojson --layer ma -o rss-ma.png
  mtrc render rss.mtr --layer overview -o rss-overview.png
  mtrc render rss.mtr --layer mtr --mtr 4 -o rss-mtr4.svg
  mtrc render maps/bars.geojson --layer overview --lambda 2 -o - --output-format svg > bars.svg")]
pub struct Args {
    /// A map file (.map .png .pgm .ppm .pbm .geojson .json .poly .obj .mesh .tmx .tmj) or a compiled .mtr file.
    pub input: PathBuf,
    /// Output picture; .png or .svg (`-`: standard output, with --output-format).
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// Picture format when the extension of -o does not say it.
    #[arg(long, value_enum, value_name = "png|svg")]
    pub output_format: Option<PictureFormat>,
    /// What to draw.
    #[arg(long, value_enum, default_value_t = LayerArg::Map)]
    pub layer: LayerArg,
    /// The MTR to draw with `--layer mtr` [default: 0].
    #[arg(long, value_name = "ID")]
    pub mtr: Option<u32>,
    /// Longer side of the map area in pixels, 16-4096 (cells are at most 32 px).
    #[arg(long, default_value_t = 900, value_name = "PX")]
    pub size: u32,
    /// Compile options (λ, cell size, bitmap threshold, format) for reading
    /// a map file and compiling it in memory (layers ma, mtr, overview); the
    /// same options and defaults as `mtrc compile`.
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// `--output-format` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PictureFormat {
    /// PNG.
    Png,
    /// SVG.
    Svg,
}

/// `--layer` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LayerArg {
    /// Free and blocked cells, polygon outlines.
    Map,
    /// The map with grid lines and cell numbers.
    Grid,
    /// The medial-axis graph.
    Ma,
    /// One MTR (--mtr) with its supporting path, cells coloured by (s, t).
    Mtr,
    /// All MTRs: cells shaded by coverage, uncovered cells highlighted.
    Overview,
}

impl From<LayerArg> for Layer {
    fn from(l: LayerArg) -> Layer {
        match l {
            LayerArg::Map => Layer::Map,
            LayerArg::Grid => Layer::Grid,
            LayerArg::Ma => Layer::Ma,
            LayerArg::Mtr => Layer::Mtr,
            LayerArg::Overview => Layer::Overview,
        }
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Out {
    Png,
    Svg,
}

pub fn run(args: Args, ui: Ui) -> anyhow::Result<()> {
    let start = Instant::now();
    super::refuse_same_file(&[&args.input], &args.output)?;
    let ext = args
        .output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let out = match (args.output_format, ext.as_deref()) {
        (Some(PictureFormat::Png), _) | (None, Some("png")) => Out::Png,
        (Some(PictureFormat::Svg), _) | (None, Some("svg")) => Out::Svg,
        _ => {
            return Err(bad_input(anyhow::anyhow!(
                "{}: expected an output file ending in .png or .svg (or --output-format png|svg)",
                args.output.display()
            )));
        }
    };
    if args.size < 16 || args.size > 4096 {
        return Err(bad_input(anyhow::anyhow!(
            "--size: expected 16..4096 pixels, found {}",
            args.size
        )));
    }
    let layer: Layer = args.layer.into();
    let opts = RenderOptions {
        layer,
        mtr: args.mtr,
        max_px: args.size,
    };
    let is_mtr = args
        .input
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mtr"));
    let canvas = if is_mtr {
        let bytes = std::fs::read(&args.input)
            .with_context(|| format!("{}: cannot read", args.input.display()))
            .map_err(bad_input)?;
        let c = mtrc::mtrfile::decode(&bytes)
            .with_context(|| format!("{}", args.input.display()))
            .map_err(bad_input)?;
        let scene = Scene {
            name: &c.name,
            grid: &c.grid,
            polygons: None,
            graph: Some(&c.graph),
            mtrs: &c.mtrs,
        };
        render(&scene, &opts)
            .with_context(|| format!("{}", args.input.display()))
            .map_err(bad_input)?
    } else {
        let (map, compiled) = match layer {
            Layer::Map | Layer::Grid => {
                let map = args.compile.read.read(&args.input, ui)?;
                ui.note(format_args!(
                    "read {}: {}x{} cells, {} free",
                    args.input.display(),
                    map.grid.width,
                    map.grid.height,
                    map.grid.free_count()
                ));
                (map, None)
            }
            Layer::Ma | Layer::Mtr | Layer::Overview => {
                let b = super::compile_map(&args.input, &args.compile, None, ui)?;
                super::warn_doubtful(
                    &b,
                    &args.input,
                    Some(mtrc::quality::DEFAULT_MIN_COVERAGE),
                    ui,
                );
                let c = b.compiled;
                ui.note(format_args!(
                    "compiled in memory: {}, {}, coverage {:.2}%",
                    mtrc::error::count(c.graph.edges.len(), "MA edge"),
                    mtrc::error::count(c.mtrs.len(), "MTR"),
                    100.0 * c.stats.coverage()
                ));
                (b.map, Some(c))
            }
        };
        let (graph, mtrs) = match &compiled {
            Some(c) => (Some(&c.graph), c.mtrs.as_slice()),
            None => (None, &[][..]),
        };
        let scene = Scene {
            name: &map.name,
            grid: &map.grid,
            polygons: map.polygons.as_ref(),
            graph,
            mtrs,
        };
        render(&scene, &opts)
            .with_context(|| format!("{}", args.input.display()))
            .map_err(bad_input)?
    };
    let bytes = match out {
        Out::Png => canvas.to_png(),
        Out::Svg => canvas.to_svg().into_bytes(),
    };
    write_output(&args.output, &bytes)?;
    ui.summary(format_args!(
        "Rendered {} ({} layer) to {} ({}x{} px) in {:.2}s",
        args.input.display(),
        layer.name(),
        if super::is_stdout(&args.output) {
            "standard output".to_string()
        } else {
            args.output.display().to_string()
        },
        canvas.width,
        canvas.height,
        start.elapsed().as_secs_f64()
    ));
    Ok(())
}
