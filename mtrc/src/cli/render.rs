//! `mtrc render` (being built).
use super::Ui;

#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: Args, _ui: Ui) -> anyhow::Result<()> {
    anyhow::bail!("`mtrc render` is not built yet")
}
