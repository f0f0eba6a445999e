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
//! The modules are grouped by what they hold: [`geometry`] (poses, paths, the Dubins and
//! continuous-curvature families, wind), [`planning`] (vehicles, problem, formations,
//! assignment, objective, separation, planner, plan), [`search`] (the optimiser traits and the
//! one run loop) and [`speed`] (envelopes, profiles, the QP). Every module is also reachable at
//! the crate root (`reform_core::dubins` is `reform_core::geometry::dubins`).
//!
//! Conventions (docs/model.md): x east, y north, metres; heading in radians counter-clockwise from
//! +x, normalised to `[0, 2 pi)`; time in seconds, speed in m/s; slots and vehicles are
//! numbered from 0 in code ([`plan::VehiclePlan::slot`]; the command line prints them from 1).
#![warn(missing_docs)]

pub mod geometry;
pub mod planning;
pub mod search;
pub mod speed;

// The flat paths (`reform_core::dubins`, `reform_core::plan`, ...) of every module.
use geometry::trig;
pub use geometry::{
    angle, cc_steer, dubins, dubins_existence, elongation, fresnel, math, path, pose, steering, wind,
};
pub use planning::{
    arrival, assignment, formation, objective, path_family, plan, plan_check, planner, problem, separation,
    separation_broad_phase, vehicle,
};
pub use search::{counted, executor, observer, optimizer, placement_fit};
pub use speed::{profile_plan, speed_envelope, speed_profile, speed_qp};
pub mod error;
pub mod limits;
pub mod prelude;

pub use error::CoreError;
pub use planner::Planner;
pub use pose::Pose;
