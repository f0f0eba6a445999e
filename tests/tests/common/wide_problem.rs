//! The problems of the bench's wide population (`reform bench --wide --target all`): circle,
//! triangle and line targets, R_min, speed range and d_min drawn per problem, and an
//! independent search of them.
#![allow(
    dead_code,
    reason = "each test file that includes this module uses a part of it"
)]

use reform_bench::generator::{random_problem, ProblemSpec, Spread, TargetKind};
use reform_core::objective::ReconfigurationObjective;
use reform_core::optimizer::{Budget, Minimizer};
use reform_core::plan::Plan;
use reform_core::planner::{Planner, DEFAULT_BUDGET};
use reform_core::problem::Problem;
use reform_optimizers::{Hybrid, Pso};

/// Seeds of the independent search ([`independent_best_s`]).
pub const INDEPENDENT_SEEDS: [u64; 4] = [1, 2, 3, 4];

/// Evaluations of each independent run: ten times the paper's PSO under the planner's default
/// budget (30 particles, 101 evaluations each).
pub const INDEPENDENT_EVALUATIONS: usize = 30_300;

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

/// The best feasible T of an independent search of `problem`, seconds (infinite when none is
/// feasible): the paper's PSO with each of [`INDEPENDENT_SEEDS`] and
/// [`INDEPENDENT_EVALUATIONS`], over the planner's objective. Not exhaustive: an upper bound
/// of the optimum.
pub fn independent_best_s(problem: &Problem) -> f64 {
    let objective = ReconfigurationObjective::new(problem).unwrap();
    let space = objective.search_space().clone();
    INDEPENDENT_SEEDS
        .iter()
        .map(|&s| {
            let r = Pso::default()
                .minimize(
                    &objective,
                    &space,
                    Budget::Evaluations(INDEPENDENT_EVALUATIONS),
                    s,
                )
                .unwrap();
            if r.best.is_feasible() {
                r.best.value
            } else {
                f64::INFINITY
            }
        })
        .fold(f64::INFINITY, f64::min)
}

/// The default's plan of `problem` with `seed` under the planner's default budget, which must
/// succeed (the planner takes its own copy of the problem).
pub fn default_plan(problem: &Problem, seed: u64) -> Plan {
    let copy: Problem = serde_json::from_value(serde_json::to_value(problem).unwrap()).unwrap();
    let planner = Planner::new(copy).unwrap();
    let plan = planner.plan(&Hybrid::default(), DEFAULT_BUDGET, seed).unwrap();
    assert!(plan.success(), "seed {seed}: {:?}", plan.violations());
    plan
}

/// The goal for the p95 gap to the bench's reference (docs/bench.md): 0.5 %.
pub const P95_GOAL: f64 = 0.005;

/// Plans `problem` with the default and each of `seeds` ([`default_plan`]) and checks that
/// each plan forms less than `max_gap` (a fraction) above `reference_s`.
pub fn assert_default_within(problem: &Problem, seeds: &[u64], reference_s: f64, max_gap: f64) {
    for &seed in seeds {
        let t = default_plan(problem, seed).formation_time_s;
        let gap = t / reference_s - 1.0;
        println!(
            "seed {seed}: {t:.3} s, {:.2} % above the reference's {reference_s} s",
            100.0 * gap
        );
        assert!(gap < max_gap, "seed {seed}: {t:.3} s against {reference_s} s");
    }
}
