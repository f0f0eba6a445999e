//! A run of the polish alone (`reform_optimizers::fitted_polish::polish`): a solver that
//! evaluates one start and polishes it, keeping what the polish returned.
#![allow(
    dead_code,
    reason = "each test file that includes this module uses a part of it"
)]

use reform_core::executor::{Executor, Run, Solver, Step};
use reform_core::objective::ReconfigurationObjective;
use reform_core::optimizer::{Budget, Fitness, OptimizationResult};
use reform_core::CoreError;
use reform_optimizers::fitted_polish::polish;
use std::sync::Mutex;

/// Evaluates `start`, then polishes it until the run has counted `stop_at` evaluations.
#[derive(Debug)]
pub struct PolishOnly {
    /// The decision vector polished.
    pub start: Vec<f64>,
    /// The polish's `stop_at`.
    pub stop_at: usize,
    /// What the polish returned.
    pub found: Mutex<Option<(Vec<f64>, Fitness)>>,
}

impl Solver for PolishOnly {
    type State = ();

    fn name(&self) -> String {
        "polish-only".into()
    }

    fn init(&self, run: &Run<'_>) -> Result<(), CoreError> {
        run.evaluate(&self.start);
        Ok(())
    }

    fn next_iter(&self, run: &Run<'_>, _state: &mut ()) -> Result<Step, CoreError> {
        *self.found.lock().unwrap() = polish(run, &self.start, self.stop_at);
        Ok(Step::Done)
    }
}

/// The run of the polish of `start` on `objective` within `budget` evaluations (the polish
/// stops at `stop_at`), and what the polish returned.
pub fn polish_alone(
    objective: &ReconfigurationObjective<'_>,
    start: &[f64],
    budget: usize,
    stop_at: usize,
) -> (OptimizationResult, Option<(Vec<f64>, Fitness)>) {
    let solver = PolishOnly {
        start: start.to_vec(),
        stop_at,
        found: Mutex::new(None),
    };
    let space = objective.search_space().clone();
    let result = Executor::new(&solver, objective, &space, Budget::Evaluations(budget), 0)
        .run()
        .unwrap();
    let found = solver.found.lock().unwrap().take();
    (result, found)
}
