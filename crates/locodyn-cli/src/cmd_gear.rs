//! `locodyn gear` subcommands (being written).

/// Arguments of `locodyn gear`.
#[derive(Debug, clap::Args)]
pub struct GearArgs {}

/// Runs `locodyn gear`.
pub fn run(_args: GearArgs) -> anyhow::Result<()> {
    Err(crate::exit::user_error("not yet available"))
}
