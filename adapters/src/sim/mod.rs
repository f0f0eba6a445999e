//! The simulator: fly a [`Plan`](reform_core::plan::Plan) with a fixed-wing model, a path
//! follower and time keeping, in calm air or wind, and measure how well the plan is flown.
//!
//! This is the check the paper (Chen et al. 2018, section 5) runs on every plan before flight:
//! path-following simulation with cross-track error under 2 m and arrival close to the planned
//! time. The pieces, one file each:
//! - [`aircraft`]: docs/model.md (1) kinematics with a first-order bank response and bounded
//!   airspeed tracking, integrated with a fixed step;
//! - [`wind`]: a constant wind plus seeded first-order Gauss-Markov gusts;
//! - [`reference`](mod@reference): the path to follow (the planned Dubins path, then the hold pattern) and
//!   the projection of a position onto it;
//! - [`hold`]: what the vehicles fly after arrival (orbit the circle, or keep straight);
//! - [`guidance`]: the L1 lateral guidance law of Park, Deyst and How (2004);
//! - [`timekeeping`]: the speed command that follows the planned profile and corrects the
//!   along-track time error;
//! - [`config`]: step, hold time, thresholds, wind and gains;
//! - [`runner`]: the [`Simulation`] that steps all vehicles together;
//! - [`dynamics`]: the interface of other flight dynamics engines, and [`jsbsim`] the 6-DOF
//!   one: JSBSim through a Python bridge process, on a small airframe of its own;
//! - [`trace`]: the recorded time series;
//! - [`report`]: the figures measured from a trace;
//! - [`plot`]: the SVG of planned against flown paths, cross-track and separation;
//! - [`hand_plan`]: a constant-speed plan from given slots and radii, without optimisation.

pub mod aircraft;
pub mod config;
pub mod dynamics;
pub mod guidance;
pub mod hand_plan;
pub mod hold;
pub mod jsbsim;
pub mod plot;
pub mod reference;
pub mod report;
pub mod runner;
pub mod timekeeping;
pub mod trace;
pub mod wind;

pub use aircraft::{AircraftParams, AircraftState};
pub use config::{SimConfig, Thresholds};
pub use hold::HoldPattern;
pub use report::{SimReport, VehicleReport};
pub use runner::{simulate, simulate_with, SimOutcome, Simulation};
pub use trace::Trace;
pub use wind::WindConfig;
