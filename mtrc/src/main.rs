//! The `mtrc` command line. Each subcommand lives in `cli/<name>.rs`.
mod cli;

fn main() {
    std::process::exit(cli::main());
}
