//! Command-line parsing and dispatch. Exit status: 0 success, 2 bad input or
//! usage, 1 internal failure.
use clap::{Parser, Subcommand};

pub mod bench;
pub mod compile;
pub mod demo;
pub mod experiment;
pub mod inspect;
pub mod render;
pub mod replay;

/// The MTR compiler: monotonic tracking regions for group-following cameras.
#[derive(Parser, Debug)]
#[command(name = "mtrc", version, about, long_about = None)]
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
    pub quiet: bool,
    pub verbose: bool,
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
            eprintln!("error: {e:#}");
            exit_code(&e)
        }
    }
}

/// Marks an error as bad input or usage (exit status 2).
#[derive(Debug)]
pub struct BadInput;

impl std::fmt::Display for BadInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("bad input")
    }
}
impl std::error::Error for BadInput {}

/// 2 when the error chain says bad input, else 1.
pub fn exit_code(e: &anyhow::Error) -> i32 {
    if e.chain().any(|c| c.is::<BadInput>()) {
        2
    } else {
        1
    }
}
