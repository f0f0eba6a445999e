//! The seam to search methods: the optimiser traits, the one run loop (solver, executor, observers) and the evaluation counter.

pub mod counted;
pub mod executor;
pub mod observer;
pub mod optimizer;
