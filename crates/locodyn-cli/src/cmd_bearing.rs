//! `locodyn bearing` subcommands (being written).

/// Arguments of `locodyn bearing`.
#[derive(Debug, clap::Args)]
pub struct BearingArgs {}

/// Runs `locodyn bearing`.
pub fn run(_args: BearingArgs) -> anyhow::Result<()> {
    Err(crate::exit::user_error("not yet available"))
}
