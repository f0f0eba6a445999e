//! # reform-core
//!
//! Entry points: [`Planner`] (a [`problem::Problem`] in, a [`plan::Plan`] out, with
//! [`Planner::plan`] or, observed and interruptible, [`Planner::plan_observed`]); the
//! [`prelude`] (every name a host program needs, one `use`); [`vehicle::Vehicle::builder`];
//! [`executor::Solver`] and [`executor::Executor`] to write an optimiser (the one run loop
//! that counts, bounds and observes every optimiser); [`dubins::shortest`] for a single
//! Dubins path. `examples/embed_planner.rs` and `examples/custom_optimizer.rs` show them whole.
//!
//! The fixed model of reform, the planner of formation reconfiguration for fixed-wing UAVs
//! (Chen et al. 2018, rebuilt in `docs/model.md`): planar poses and angles ([`pose`], [`angle`]),
//! path primitives and the steering families that join two poses under a turning limit
//! ([`path`], [`steering`], with the Dubins family in [`dubins`]), the vehicles and the problem
//! ([`vehicle`], [`problem`]), and the small traits through which the other crates plug in:
//! [`formation::Formation`] for target formations and [`optimizer::Minimizer`] (registered
//! for scenario files as [`optimizer::Optimizer`]) for search methods. Core depends on no other
//! crate of the workspace.
//!
//! Conventions (docs/model.md): x east, y north, metres; heading in radians counter-clockwise from
//! +x, normalised to `[0, 2 pi)`; time in seconds, speed in m/s; slots and vehicles are
//! numbered from 0 in code ([`plan::VehiclePlan::slot`]; the command line prints them from 1).
#![warn(missing_docs)]

pub mod angle;
pub mod arrival;
pub mod assignment;
pub mod cc_steer;
pub mod counted;
pub mod dubins;
pub mod error;
pub mod executor;
pub mod formation;
pub mod fresnel;
pub mod limits;
pub mod math;
pub mod objective;
pub mod observer;
pub mod optimizer;
pub mod path;
pub mod plan;
pub mod plan_check;
pub mod planner;
pub mod pose;
pub mod prelude;
pub mod problem;
pub mod profile_plan;
pub mod separation;
pub mod speed_envelope;
pub mod speed_profile;
pub mod speed_qp;
pub mod steering;
mod trig;
pub mod vehicle;
pub mod wind;

pub use error::CoreError;
pub use planner::Planner;
pub use pose::Pose;
