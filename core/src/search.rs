//! The seam to search methods: the optimiser traits, the one run loop (solver, executor, observers), the evaluation counter, and the placement-level view of an objective for searches over the placement alone.

pub mod counted;
pub mod executor;
pub mod observer;
pub mod optimizer;
pub mod placement_fit;
