//! # reform-optimizers
//!
//! Search methods behind [`reform_core::optimizer::Optimizer`]: the paper's particle swarm
//! ([`pso`], docs/model.md (14), (15)), comparators over argmin's solvers ([`argmin_pso`], [`nelder_mead`],
//! [`simulated_annealing`]), and untuned references ([`random_search`], [`grid_search`]).
//! Every run goes through [`counted::CountedObjective`], which counts evaluations, enforces the
//! evaluation budget and records the best value per evaluation in the same form for all.
#![warn(missing_docs)]

pub mod argmin_cost;
pub mod argmin_pso;
pub mod counted;
pub mod grid_search;
pub mod nelder_mead;
pub mod pso;
pub mod random_search;
pub mod run;
pub mod simulated_annealing;
pub mod structured;

pub use argmin_pso::ArgminPso;
pub use grid_search::GridSearch;
pub use nelder_mead::NelderMead;
pub use pso::{BoundedInit, Pso};
pub use random_search::RandomSearch;
pub use simulated_annealing::SimulatedAnnealing;
