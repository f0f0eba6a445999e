//! # reform-scenario
//!
//! Scenario files of reform: the vehicles, the target formation, the planner options, the
//! optimiser, its budget and the seed of one reconfiguration, in TOML or in the same structure
//! as JSON.
//!
//! Entry points:
//! - [`Scenario::from_path`] (or [`Scenario::from_toml_str`], [`Scenario::from_json_str`])
//!   reads and validates a file; every error is a [`ScenarioError`] naming the field by its
//!   path in the file and the bad value, with the line and column for syntax and type errors.
//! - [`InputFile::from_path`] reads what `simulate`, `export` and `mavlink` take: a plan or a
//!   scenario, told apart by the scenario's `formation` key.
//! - [`Scenario::into_run`] fills in the defaults (the `hybrid` optimiser, the planner's budget) and builds
//!   the [`PlanRun`]: the one place where a scenario becomes a planner run, used by every
//!   command of `reform` and the examples.
//!
//! - [`paper_cases`]: the paper's cases, read from the shipped `scenarios/*.toml` files.
//!
//! This crate links the built-in formations (`reform-formations`) and optimisers
//! (`reform-optimizers`), so that every `type = "..."` they register is known to a program that
//! reads scenarios through it.
#![warn(missing_docs)]

// Links the built-in formations and optimisers (their typetag registrations) into every
// program that reads scenarios through this crate: without it `type = "circle"` is unknown.
use reform_formations as _;
use reform_optimizers as _;

pub mod error;
pub mod input_file;
pub mod paper_cases;
pub mod planner_run;
pub mod scenario_file;

pub use error::ScenarioError;
pub use input_file::InputFile;
pub use planner_run::PlanRun;
pub use scenario_file::{
    PlannerSection, Scenario, ScenarioFile, SimulationSection, VehicleSpec, DEFAULT_SEED,
};
