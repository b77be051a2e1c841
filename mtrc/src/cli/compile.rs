//! `mtrc compile MAP -o OUT.mtr`: read a map, compile it (progress bar on
//! stderr), check the result ([`mtrc::quality`]: below `--min-coverage` or
//! without MTRs it is an error and nothing is written), write the `.mtr`
//! file atomically (or to standard output with `-o -`), print `warning:`
//! lines for doubtful results, the statistics (stdout, or stderr with
//! `-o -`) and a one-line summary (stderr).
use super::{CompileArgs, Ui, bad_input, compile_map, is_stdout, refuse_same_file, write_output};
use anyhow::Context;
use mtrc::compile::Diagnostics;
use mtrc::model::Compiled;
use std::io::IsTerminal as _;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
#[command(after_help = "\
Examples:
  mtrc compile maps/bars.geojson -o bars.mtr
  mtrc compile maps/external/arena.map -o arena.mtr --threads 2
  mtrc compile big-level.geojson -o big.mtr --cell-size auto
  mtrc compile scan.png -o scan.mtr --obstacle light --threshold 100
  mtrc compile maps/rss.geojson -o - | wc -c          the .mtr on standard output

A result below --min-coverage, or with no MTR at all, is an error (exit 2)
and nothing is written; doubtful results print `warning:` lines on stderr.")]
pub struct Args {
    /// The map file: Moving AI .map, PNG/PNM bitmap, GeoJSON, .poly, earcut
    /// .json, .obj, .mesh, or a Tiled level (.tmx, .tmj, Tiled JSON .json).
    pub map: PathBuf,
    /// Output .mtr file; `-` writes it to standard output (the statistics
    /// then go to stderr).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Worker threads, 1-512 (default: all cores). Never changes the output.
    #[arg(long, value_parser = super::parse_threads)]
    pub threads: Option<usize>,
    /// Fail (exit 2, nothing written) when fewer than this share of the free
    /// cells is covered by MTRs. [percent, 0-100]
    #[arg(long, default_value_t = mtrc::quality::DEFAULT_MIN_COVERAGE, value_name = "PCT", value_parser = parse_percent)]
    pub min_coverage: f64,
    /// Compile options (λ, cell size, bitmap threshold, format), the same
    /// for every command that compiles a map.
    #[command(flatten)]
    pub compile: CompileArgs,
}

fn parse_percent(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.0..=100.0).contains(&v) => Ok(v),
        _ => Err("expected a percentage from 0 to 100".into()),
    }
}

pub fn run(args: Args, ui: Ui) -> anyhow::Result<()> {
    let start = Instant::now();
    refuse_same_file(&[&args.map], &args.output)?;
    let to_stdout = is_stdout(&args.output);
    if to_stdout && std::io::stdout().is_terminal() {
        return Err(bad_input(anyhow::anyhow!(
            "-o -: standard output is a terminal; redirect it to a file or a pipe to receive the binary .mtr"
        )));
    }
    let built = compile_map(&args.map, &args.compile, args.threads, ui)?;
    let (compiled, diag) = (&built.compiled, &built.diag);
    mtrc::quality::check_coverage(compiled, args.min_coverage).map_err(|e| {
        let floor = if compiled.mtrs.is_empty() {
            String::new()
        } else {
            format!(
                " (or accept it with --min-coverage {})",
                (100.0 * compiled.stats.coverage()).floor()
            )
        };
        bad_input(anyhow::anyhow!(
            "{}: {e}; nothing written; {}{floor}",
            args.map.display(),
            built.kind.low_coverage_hint()
        ))
    })?;
    let bytes = mtrc::mtrfile::try_to_bytes(compiled)
        .with_context(|| format!("{}: cannot encode the compiled map", args.map.display()))?;
    write_output(&args.output, &bytes)?;
    super::warn_doubtful(&built, &args.map, None, ui);
    if !ui.quiet {
        let text = stats_text(compiled, diag);
        if to_stdout {
            eprint!("{text}");
        } else {
            print!("{text}");
        }
    }
    ui.summary(format!(
        "compiled {} → {} ({} bytes): {}, coverage {:.2}%, {:.2} s",
        args.map.display(),
        if to_stdout {
            "standard output".to_string()
        } else {
            args.output.display().to_string()
        },
        bytes.len(),
        mtrc::error::count(compiled.mtrs.len(), "MTR"),
        100.0 * compiled.stats.coverage(),
        start.elapsed().as_secs_f64()
    ));
    Ok(())
}

/// The statistics block, one `name: value` per line.
pub fn stats_text(c: &Compiled, d: &Diagnostics) -> String {
    let s = &c.stats;
    let mut out = String::new();
    let mut line = |k: &str, v: String| out.push_str(&format!("{k:<28} {v}\n"));
    line("map", c.name.clone());
    line(
        "grid",
        format!(
            "{} × {} cells of {} world units",
            c.grid.width, c.grid.height, c.grid.cell_size
        ),
    );
    line("cells", s.cells.to_string());
    line("free cells", s.free_cells.to_string());
    line("medial-axis nodes", s.ma_nodes.to_string());
    line("medial-axis edges", s.ma_edges.to_string());
    line("MTRs before pruning", s.mtrs_before_pruning.to_string());
    line(
        "dominated removed",
        format!(
            "{} (of which empty: {})",
            s.dominated_removed, d.empty_removed
        ),
    );
    line("MTRs after pruning", c.mtrs.len().to_string());
    line("overlapping MTR pairs", c.overlaps.len().to_string());
    line(
        "coverage",
        format!(
            "{:.2}% ({} of {} free cells)",
            100.0 * s.coverage(),
            s.covered_cells,
            s.free_cells
        ),
    );
    line(
        "uncovered",
        format!(
            "{} no medial-axis edge, {} see paths only in pieces, {} enclosed",
            d.uncovered_no_edge, d.uncovered_pieces, d.uncovered_other
        ),
    );
    line(
        "coverage pass added",
        format!("{} cells in {} rounds", d.coverage_added, d.coverage_rounds),
    );
    line(
        "interval entries",
        format!(
            "{} ({:.2} per free cell)",
            s.entries,
            if s.free_cells > 0 {
                s.entries as f64 / s.free_cells as f64
            } else {
                0.0
            }
        ),
    );
    line("line-of-sight tests", d.los_tests.to_string());
    let total: f64 = s.phases.iter().map(|p| p.1.as_secs_f64()).sum();
    for (name, t) in &s.phases {
        line(&format!("time {name}"), format!("{:.3} s", t.as_secs_f64()));
    }
    line("time total", format!("{total:.3} s"));
    out
}
