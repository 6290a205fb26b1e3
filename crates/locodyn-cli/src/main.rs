//! The `locodyn` command line: arguments, files, plots and reports over the `locodyn` library.

mod cmd_bearing;
mod cmd_gear;
mod cmd_track;
mod exit;
mod plot;

use clap::{Parser, Subcommand};

/// Locomotive–track dynamics with traction drive and motor-bearing fatigue life.
#[derive(Debug, Parser)]
#[command(name = "locodyn", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Rolling-bearing calculators: ISO 281 / ISO 76 ratings, Lundberg–Palmgren, ISO/TS 16281.
    Bearing(cmd_bearing::BearingArgs),
    /// Gear calculators: time-varying mesh stiffness, contact ratio.
    Gear(cmd_gear::GearArgs),
    /// Track tools: irregularity samples and spectra.
    Track(cmd_track::TrackArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Bearing(args) => cmd_bearing::run(args),
        Command::Gear(args) => cmd_gear::run(args),
        Command::Track(args) => cmd_track::run(args),
    };
    if let Err(err) = result {
        eprintln!("error: {err:#}");
        std::process::exit(exit::code_for(&err));
    }
}
