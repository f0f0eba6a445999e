//! The subcommands of `reform`, one module each.

/// `println!` that returns the write error instead of panicking, so that a closed pipe
/// (`reform plan | head -1`) ends the command quietly (see `main`).
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*)
    }};
}

pub mod bench;
pub mod check;
pub mod dubins;
pub mod export;
pub mod mavlink;
pub mod plan;
pub mod simulate;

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
    /// Plan a reconfiguration (the paper's triangle-to-circle case without a scenario file).
    Plan(plan::PlanArgs),
    /// Validate a scenario file and print what it holds.
    Check(check::CheckArgs),
    /// Compare optimisers on seeded random problems and the paper's cases.
    Bench(bench::BenchArgs),
    /// Fly a plan with the fixed-wing simulator and report cross-track, arrival and separation.
    Simulate(simulate::SimulateArgs),
    /// A plan's missions as QGC WPL 110, QGroundControl .plan, GeoJSON or CSV files.
    Export(export::ExportArgs),
    /// MAVLink: upload missions to vehicles, or serve simulated vehicles.
    Mavlink(mavlink::MavlinkArgs),
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Some(Command::Dubins(a)) => dubins::run(a),
        Some(Command::Plan(a)) => plan::run(a),
        None => plan::run_default(),
        Some(Command::Check(a)) => check::run(a),
        Some(Command::Bench(a)) => bench::run(a),
        Some(Command::Simulate(a)) => simulate::run(a),
        Some(Command::Export(a)) => export::run(a),
        Some(Command::Mavlink(a)) => mavlink::run(a),
    }
}
