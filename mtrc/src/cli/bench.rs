//! `mtrc bench [MAPS...] [--threads N] [--repeat K] [--speedup] [--scale]`:
//! time the compiler per phase (medians) and print Markdown tables.
//!
//! Without MAPS: every map file in `maps/` and `maps/external/`.
//! `--speedup` also times 1 thread and prints t(1)/t(N). `--scale` resamples
//! the first map to 128², 256², 512² and 1024² cells (nearest neighbour) and
//! fits the exponent of time against free cells.
use super::{Ui, bad_input};
use anyhow::Context;
use mtrc::bench::{BenchResult, bench_map, fit_exponent, scale_grid};
use mtrc::map::Map;
use mtrc::model::CompileParams;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
#[command(after_help = "\
Examples:
  mtrc bench maps/bars.geojson                          median of 3 compiles, 2 threads
  mtrc bench maps/*.geojson --threads 2 --repeat 5 --speedup
  mtrc bench maps/external/arena.map --scale --threads 1
  mtrc bench maps/rss.geojson --lambda 2 --cell-size 0.5")]
pub struct Args {
    /// Map files (default: everything in maps/ and maps/external/).
    pub maps: Vec<PathBuf>,
    /// Worker threads for the timed compiles, 1-512.
    #[arg(long, default_value_t = 2, value_parser = super::parse_threads)]
    pub threads: usize,
    /// Compiles per map (1-1000); medians are reported.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u16).range(1..=1000))]
    pub repeat: u16,
    /// Also time 1 thread and report the speed-up.
    #[arg(long)]
    pub speedup: bool,
    /// Scale the first map to 128², 256², 512², 1024² and fit the exponent.
    #[arg(long)]
    pub scale: bool,
    /// Compile options (λ, cell size, bitmap threshold, format), the same
    /// as `mtrc compile`'s.
    #[command(flatten)]
    pub compile: super::CompileArgs,
}

fn default_maps() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in ["maps", "maps/external"] {
        if let Ok(rd) = std::fs::read_dir(dir) {
            let mut v: Vec<PathBuf> = rd
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.is_file()
                        && p.extension().and_then(|e| e.to_str()).is_some_and(|e| {
                            [
                                "map", "png", "pgm", "ppm", "pbm", "geojson", "poly", "json", "obj",
                            ]
                            .contains(&e)
                        })
                })
                .collect();
            v.sort();
            out.extend(v);
        }
    }
    out
}

fn row(r: &BenchResult, extra: &str) -> String {
    let phases: Vec<String> = r
        .phases
        .iter()
        .map(|(n, t)| format!("{n} {t:.3}"))
        .collect();
    format!(
        "| {} | {}×{} | {} | {} | {:.3} | {} | {:.2}% | {} | {}{} |",
        r.name,
        r.width,
        r.height,
        r.free_cells,
        r.threads.map_or("default".to_string(), |t| t.to_string()),
        r.total,
        r.cpu.map_or("-".to_string(), |c| format!("{c:.2}")),
        100.0 * r.stats.coverage(),
        r.stats.entries,
        phases.join(", "),
        extra
    )
}

pub fn run(args: Args, ui: Ui) -> anyhow::Result<()> {
    let paths = if args.maps.is_empty() {
        default_maps()
    } else {
        args.maps.clone()
    };
    if paths.is_empty() {
        return Err(bad_input(anyhow::anyhow!(
            "no maps given and none found in maps/ or maps/external/"
        )));
    }
    let load = |p: &Path| -> anyhow::Result<Map> { args.compile.read.read(p, ui) };
    let params = |t: usize| CompileParams {
        lambda: args.compile.lambda,
        threads: Some(t),
    };
    // Every map read before the table starts, so a bad one is an error
    // with nothing printed (`--scale` uses the first).
    let maps: Vec<Map> = if args.scale {
        vec![load(&paths[0])?]
    } else {
        paths
            .iter()
            .map(|p| load(p))
            .collect::<anyhow::Result<_>>()?
    };
    println!(
        "median of {} compile(s) per map; seconds; {} thread(s){}",
        args.repeat,
        args.threads,
        if args.speedup {
            "; speed-up = t(1 thread) / t(N threads)"
        } else {
            ""
        }
    );
    println!();
    println!(
        "| map | grid | free cells | threads | wall s | cpu s | coverage | entries | phases (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    if !args.scale {
        for (p, map) in paths.iter().zip(maps) {
            ui.note(format!("timing {}", p.display()));
            let r = bench_map(&map, &params(args.threads), usize::from(args.repeat))
                .map_err(bad_input)
                .with_context(|| format!("{}: cannot compile", p.display()))?;
            let mut extra = String::new();
            if args.speedup && args.threads != 1 {
                let r1 = bench_map(&map, &params(1), usize::from(args.repeat))?;
                extra = format!(
                    " ; 1 thread {:.3} s (cpu {}), speed-up {:.2}×",
                    r1.total,
                    r1.cpu.map_or("-".to_string(), |c| format!("{c:.2}")),
                    r1.total / r.total.max(1e-12)
                );
            }
            println!("{}", row(&r, &extra));
        }
        return Ok(());
    }
    let Some(base) = maps.into_iter().next() else {
        return Ok(());
    };
    let mut pts = Vec::new();
    let mut cpu_pts = Vec::new();
    for side in [128u32, 256, 512, 1024] {
        let mut m = base.clone();
        m.grid = scale_grid(&base.grid, side, side);
        m.polygons = None;
        m.name = format!("{}@{side}", base.name);
        let r = bench_map(&m, &params(args.threads), usize::from(args.repeat))?;
        println!("{}", row(&r, ""));
        pts.push((r.free_cells as f64, r.total));
        cpu_pts.push((r.free_cells as f64, r.cpu.unwrap_or(0.0)));
    }
    println!();
    match fit_exponent(&pts) {
        Some(k) => println!("fitted exponent of wall time vs free cells: {k:.2}"),
        None => println!("fitted exponent: not enough data"),
    }
    if let Some(k) = fit_exponent(&cpu_pts) {
        println!("fitted exponent of cpu time vs free cells: {k:.2}");
    }
    Ok(())
}
