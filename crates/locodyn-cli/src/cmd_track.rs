//! `locodyn track` subcommands (being written).

/// Arguments of `locodyn track`.
#[derive(Debug, clap::Args)]
pub struct TrackArgs {}

/// Runs `locodyn track`.
pub fn run(_args: TrackArgs) -> anyhow::Result<()> {
    Err(crate::exit::user_error("not yet available"))
}
