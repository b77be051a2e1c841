//! `mtrc compile MAP -o OUT.mtr`: read a map, compile it (progress bar on
//! stderr), write the `.mtr` file atomically, print the statistics (stdout)
//! and a one-line summary (stderr).
use super::{MapArgs, Ui, bad_input, progress, write_output};
use anyhow::Context;
use mtrc::compile::{Diagnostics, compile_detailed};
use mtrc::model::{CompileParams, Compiled};
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The map file (Moving AI .map, PNG/PNM bitmap, GeoJSON, .poly, .json, .obj).
    pub map: PathBuf,
    /// Output .mtr file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Medial-axis pruning parameter λ. [world units]
    #[arg(long, default_value_t = CompileParams::default().lambda, allow_hyphen_values = true)]
    pub lambda: f64,
    /// Worker threads (default: all cores). Never changes the output.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Reader options (cell size, bitmap threshold, format), shared with `render`.
    #[command(flatten)]
    pub read: MapArgs,
}

pub fn run(args: Args, ui: Ui) -> anyhow::Result<()> {
    let start = Instant::now();
    let opts = args.read.read_options();
    if let Some(cs) = opts.cell_size
        && !(cs.is_finite() && cs > 0.0)
    {
        return Err(bad_input(anyhow::anyhow!(
            "--cell-size must be a positive number, got {cs}"
        )));
    }
    if args.threads == Some(0) {
        return Err(bad_input(anyhow::anyhow!("--threads must be at least 1")));
    }
    let map = args.read.read(&args.map)?;
    let params = CompileParams {
        lambda: args.lambda,
        threads: args.threads,
    };
    let bar = Mutex::new((progress(ui, 1, "reading"), String::new()));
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
    let result = compile_detailed(&map, &params, &report);
    if let Ok(b) = bar.lock() {
        b.0.finish_and_clear();
    }
    let (compiled, diag) = result
        .map_err(bad_input)
        .with_context(|| format!("{}: cannot compile", args.map.display()))?;
    let bytes = mtrc::mtrfile::try_to_bytes(&compiled)
        .with_context(|| format!("{}: cannot encode the compiled map", args.map.display()))?;
    write_output(&args.output, &bytes)?;
    if !ui.quiet {
        print!("{}", stats_text(&compiled, &diag));
    }
    ui.summary(format!(
        "compiled {} → {} ({} bytes): {} MTRs, coverage {:.2}%, {:.2} s",
        args.map.display(),
        args.output.display(),
        bytes.len(),
        compiled.mtrs.len(),
        100.0 * compiled.stats.coverage(),
        start.elapsed().as_secs_f64()
    ));
    Ok(())
}

/// The statistics block of issue 3 §9, one `name: value` per line.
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
