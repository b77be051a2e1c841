//! `mtrc inspect FILE [--json]`: prints what a `.mtr` file holds (header,
//! sections with sizes, statistics, per-MTR summary), or with `--json` the
//! machine-readable dump of issue 3 §6 (`mtrc::mtrfile::inspect_json`).
//! A file that cannot be read or does not validate is bad input (exit 2),
//! and the message names the failed check and its byte offset.
use super::{BadInput, Ui};
use anyhow::Context as _;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The .mtr file.
    pub file: PathBuf,
    /// Print the JSON dump instead of the text report.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args, _ui: Ui) -> anyhow::Result<()> {
    let bytes = std::fs::read(&args.file)
        .with_context(|| format!("cannot read {}", args.file.display()))
        .context(BadInput)?;
    let out = if args.json {
        let v = mtrc::mtrfile::inspect_json(&bytes)
            .with_context(|| format!("{}", args.file.display()))
            .context(BadInput)?;
        let mut s = serde_json::to_string_pretty(&v)?;
        s.push('\n');
        s
    } else {
        mtrc::mtrfile::inspect_text(&bytes)
            .with_context(|| format!("{}", args.file.display()))
            .context(BadInput)?
    };
    use std::io::Write as _;
    std::io::stdout().write_all(out.as_bytes())?;
    Ok(())
}
