//! The names a host program needs to plan, in one `use`:
//!
//! ```
//! use reform_core::prelude::*;
//!
//! let start = Pose::new(0.0, 0.0, 0.0);
//! let v = Vehicle::builder("uav1", start).speed_range_mps(15.0, 20.0).r_min_m(150.0).build()?;
//! assert_eq!(v.id, "uav1");
//! let options = PlannerOptions::default();
//! assert_eq!(options.d_min_m, reform_core::problem::DEFAULT_D_MIN_M);
//! # Ok::<(), CoreError>(())
//! ```
//!
//! With a formation (`reform_formations`) and an optimiser (`reform_optimizers::Pso`) this is
//! all of `examples/embed_planner.rs`.

pub use crate::error::CoreError;
pub use crate::executor::{Executor, Run, Solver, Step};
pub use crate::formation::Formation;
pub use crate::observer::{Observer, Progress, StopFlag};
pub use crate::optimizer::{
    Budget, Fitness, Minimizer, Objective, OptimizationResult, Optimizer, SearchSpace,
};
pub use crate::plan::{Plan, VehiclePlan};
pub use crate::planner::{Planner, DEFAULT_BUDGET, DEFAULT_SEED};
pub use crate::pose::Pose;
pub use crate::problem::{PlannerOptions, Problem, SlotAssignment, SpeedModel};
pub use crate::vehicle::Vehicle;
