//! # reform-optimizers
//!
//! Search methods behind [`reform_core::optimizer::Optimizer`]: the paper's particle swarm
//! ([`pso`], docs/model.md (14), (15)), comparators over argmin's solvers ([`argmin_pso`], [`nelder_mead`],
//! [`simulated_annealing`]), and untuned references ([`random_search`], [`grid_search`]).
//! Each is a [`Solver`](reform_core::executor::Solver) (`init` and `next_iter`) run by the one
//! [`Executor`](reform_core::executor::Executor) of reform-core, which counts every
//! evaluation, enforces the budget, keeps the history and the time, tells the observers
//! ([`observers::CsvLog`], a progress bar, Ctrl-C) and builds the result; and each is
//! registered with typetag ([`Optimizer`](reform_core::optimizer::Optimizer)) so that scenario
//! files name it by `type`. The structured solver ([`structured`]) also needs the problem, so
//! it is called directly rather than named in scenario files.
#![warn(missing_docs)]

pub mod argmin_cost;
pub mod argmin_pso;
pub mod argmin_step;
pub mod fitted_ladder;
pub mod fitted_polish;
pub mod fitted_swarm;
pub mod grid_search;
pub mod hybrid;
pub mod nelder_mead;
pub mod observers;
pub mod placement_search;
pub mod pso;
pub mod random_search;
pub mod run;
pub mod simulated_annealing;
pub mod structured;
pub mod swarm_search;

/// The evaluation counter of reform-core's executor, re-exported for the crates that wrap objectives in it.
pub mod counted {
    pub use reform_core::counted::{CountedObjective, EXHAUSTED};
}

pub use argmin_pso::ArgminPso;
pub use grid_search::GridSearch;
pub use hybrid::Hybrid;
pub use nelder_mead::NelderMead;
pub use placement_search::PlacementSearch;
pub use pso::{BoundedInit, Pso};
pub use random_search::RandomSearch;
pub use simulated_annealing::SimulatedAnnealing;
pub use swarm_search::SwarmSearch;
