//! The subcommands of `reform`, one module each.

pub mod dubins;
pub mod export;
pub mod mavlink;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Plan the re-forming of a group of fixed-wing UAVs.
#[derive(Debug, Parser)]
#[command(name = "reform", version, about)]
pub struct Cli {
    /// What to do; with none, the built-in default runs.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Shortest Dubins path between two poses, or a batch of them from CSV.
    Dubins(dubins::DubinsArgs),
    /// A plan's missions as QGC WPL 110, QGroundControl .plan, GeoJSON or CSV files.
    Export(export::ExportArgs),
    /// MAVLink: upload missions to vehicles, or serve simulated vehicles.
    Mavlink(mavlink::MavlinkArgs),
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Some(Command::Dubins(a)) => dubins::run(a),
        Some(Command::Export(a)) => export::run(a),
        Some(Command::Mavlink(a)) => mavlink::run(a),
        None => dubins::run_default(),
    }
}
