//! `mtrc inspect FILE [--all] [--json [--pretty]]`: prints what a `.mtr`
//! file holds (header, sections with sizes, statistics, one line per MTR;
//! a summary of the MTRs for files with many of them unless `--all`), or
//! with `--json` the machine-readable dump of [`mtrc::inspect::write_json`]
//! (always complete; compact unless `--pretty`; written as it is produced;
//! schema in `formats/INSPECT-JSON.md`).
//! A file that cannot be read or does not validate is bad input (exit 2),
//! and the message names the failed check and its byte offset; a map file
//! is named as such, with the command that compiles it.
use super::{BadInput, Ui, bad_input};
use anyhow::Context as _;
use std::io::Write as _;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(after_help = "\
Examples:
  mtrc inspect bars.mtr                     header, sections, statistics, MTRs
  mtrc inspect big.mtr --all                every MTR, however many
  mtrc inspect bars.mtr --json > bars.json  compact JSON for tools
  mtrc inspect bars.mtr --json --pretty     indented JSON

The JSON schema (with its version field) is formats/INSPECT-JSON.md.")]
pub struct Args {
    /// The .mtr file.
    pub file: PathBuf,
    /// List every MTR (by default files with more than 256 MTRs list the
    /// first 32 and count the rest).
    #[arg(long)]
    pub all: bool,
    /// Print the JSON dump instead of the text report (always complete).
    #[arg(long)]
    pub json: bool,
    /// With --json: indent the JSON.
    #[arg(long, requires = "json")]
    pub pretty: bool,
}

pub fn run(args: Args, _ui: Ui) -> anyhow::Result<()> {
    let bytes = std::fs::read(&args.file)
        .with_context(|| format!("cannot read {}", args.file.display()))
        .context(BadInput)?;
    if !mtrc::inspect::has_mtr_magic(&bytes) {
        let name = args.file.display().to_string();
        if let Ok(f) = mtrc::read::detect_format(&name, &bytes) {
            let stem = args
                .file
                .file_stem()
                .map_or_else(|| "map".into(), |s| s.to_string_lossy().into_owned());
            return Err(bad_input(anyhow::anyhow!(
                "{name}: this is a map file ({f}), not a compiled .mtr file; compile it first: mtrc compile {name} -o {stem}.mtr"
            )));
        }
    }
    let stdout = std::io::stdout();
    if args.json {
        // Validate first (write_json does, before writing anything), then stream.
        let out = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
        return match mtrc::inspect::write_json(&bytes, out, args.pretty) {
            Ok(()) => Ok(()),
            Err(mtrc::inspect::InspectError::File(e)) => {
                Err(bad_input(anyhow::anyhow!("{}: {e}", args.file.display())))
            }
            Err(e) => Err(e.into()),
        };
    }
    let limit = if args.all {
        None
    } else {
        Some(mtrc::mtrfile::SUMMARY_MTRS)
    };
    let m = mtr_runtime::MtrMap::from_bytes(&bytes).map_err(|e| {
        bad_input(anyhow::anyhow!(
            "{}: invalid .mtr file: {e}",
            args.file.display()
        ))
    })?;
    let limit = limit.filter(|_| m.mtr_count() > mtrc::mtrfile::SUMMARY_ABOVE);
    let text = mtrc::mtrfile::inspect_text_limited(&bytes, limit)
        .map_err(|e| bad_input(anyhow::anyhow!("{}: {e}", args.file.display())))?;
    let mut out = stdout.lock();
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .context("cannot write to standard output")?;
    Ok(())
}
