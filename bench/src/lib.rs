//! # reform-bench
//!
//! The optimiser comparison behind `reform bench`: seeded random reconfiguration problems and
//! the paper's cases (Chen et al. 2018) ([`generator`], [`paper_cases`]), every method with the
//! same evaluation budget counted by the bench itself ([`method`], [`runner`]), per-method
//! success rate, median and 95th-percentile gap of T to the best any method found, evaluations
//! and wall time ([`stats`]), and the files of a sweep with the merge of shards ([`output`],
//! [`convergence`], [`shard`]).
#![warn(missing_docs)]

pub mod convergence;
pub mod error;
pub mod generator;
pub mod method;
pub mod output;
pub mod paper_cases;
pub mod record;
pub mod runner;
pub mod shard;
pub mod stats;
pub mod swarm;

pub use error::BenchError;
