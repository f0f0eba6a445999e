//! `reform`: the command-line tool of the reform planner.
//!
//! With no arguments it runs the built-in default; each subcommand lives in its own module
//! under `src/cli/`.

mod cli;

use clap::Parser;

fn main() -> std::process::ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::from(2)
        }
    }
}
