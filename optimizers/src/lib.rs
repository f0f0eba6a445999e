//! # reform-optimizers
//!
//! Search methods behind [`reform_core::optimizer::Optimizer`]: the paper's particle swarm
//! (MODEL.md (14), (15)), comparators over argmin's solvers, and untuned references.
#![warn(missing_docs)]

pub mod pso;

pub use pso::Pso;
