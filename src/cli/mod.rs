//! The subcommands of `reform`, one module each.
//!
//! Every command writes to stdout through `outln!` and `out!` and to stderr through
//! `errln!`, never through `print!` or `eprintln!`, which panic (exit 101) when the stream is
//! a closed pipe or a full disk: a closed pipe then ends the command quietly and a full disk
//! with an error (see `main`).

/// `println!` that returns the write error instead of panicking, so that a closed pipe
/// (`reform plan | head -1`) ends the command quietly and a full disk (`> /dev/full`) with an
/// error (see `main`).
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*)
    }};
}

/// `print!` that returns the write error instead of panicking, as `outln!`.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout(), $($arg)*)
    }};
}

/// `eprintln!` that cannot panic: a warning or an error report that cannot be written (stderr
/// closed or full) is dropped, since there is nowhere left to report it.
macro_rules! errln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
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

/// Parses a seed: a whole number in `[0, u64::MAX]`; a negative number is read as a value
/// (not an option) and refused with the allowed range.
///
/// # Errors
/// The message clap prints after `invalid value '-1' for '--seed <SEED>'`.
pub fn seed_value(s: &str) -> Result<u64, String> {
    s.trim()
        .parse::<u64>()
        .map_err(|_| format!("a seed is a whole number in [0, {}], got {s:?}", u64::MAX))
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
