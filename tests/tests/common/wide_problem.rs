//! The problems of the bench's wide population (`reform bench --wide --target all`): circle,
//! triangle and line targets, R_min, speed range and d_min drawn per problem.

use reform_bench::generator::{random_problem, ProblemSpec, Spread, TargetKind};
use reform_core::problem::Problem;

/// The spec of the wide sweep with `vehicles` vehicles.
pub fn wide_spec(vehicles: usize) -> ProblemSpec {
    ProblemSpec {
        vehicles,
        target: TargetKind::All,
        spread: Some(Spread::wide()),
        ..ProblemSpec::default()
    }
}

/// Problem `seed` of the wide sweep with `vehicles` vehicles: the sweep of base seed `b` has
/// its problem `i` at `seed = b + i` (`reform_bench::generator`).
pub fn wide_problem(vehicles: usize, seed: u64) -> Problem {
    random_problem(&wide_spec(vehicles), seed, 0).unwrap()
}
