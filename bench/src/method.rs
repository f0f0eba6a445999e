//! What competes in the bench: a [`Method`] solves a [`Problem`] within an evaluation budget.
//!
//! Most methods are an [`Optimizer`] over the planner's objective ([`OptimizerMethod`]); the
//! objective is built from the problem by a [`Formulation`] and wrapped in the evaluation
//! counter, so every method spends the same budget, counted by the bench itself: whatever an
//! optimiser claims, only the first `budget` evaluations reach the objective and the best of
//! them is what it is credited with.

use crate::error::BenchError;
use reform_core::objective::ReconfigurationObjective;
use reform_core::optimizer::{Budget, Objective, OptimizationResult, Optimizer, SearchSpace};
use reform_core::problem::Problem;
use reform_core::CoreError;
use reform_optimizers::counted::CountedObjective;
use reform_optimizers::structured::StructuredSearch;
use std::sync::Arc;

/// Builds the objective of a problem and its search space (the planner's reduced problem,
/// docs/model.md (13)).
pub type Formulation =
    dyn for<'p> Fn(&'p Problem) -> Result<(Box<dyn Objective + 'p>, SearchSpace), CoreError> + Send + Sync;

/// A competitor of the bench.
pub trait Method: Send + Sync {
    /// Name shown in the tables (for an optimiser, its typetag name).
    fn name(&self) -> String;

    /// Solves `problem` within `budget` evaluations, seeded by `seed`. The result's
    /// `best.value` is the forming time T; `best.is_feasible()` says whether a plan exists.
    ///
    /// # Errors
    /// [`BenchError`] when the problem or a setting is rejected.
    fn solve(&self, problem: &Problem, budget: usize, seed: u64) -> Result<OptimizationResult, BenchError>;
}

/// An optimiser over the planner's objective.
pub struct OptimizerMethod {
    /// The optimiser.
    pub optimizer: Box<dyn Optimizer>,
    /// How a problem becomes an objective.
    pub formulation: Arc<Formulation>,
}

impl std::fmt::Debug for OptimizerMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OptimizerMethod")
            .field("optimizer", &self.optimizer)
            .finish_non_exhaustive()
    }
}

impl Method for OptimizerMethod {
    fn name(&self) -> String {
        self.optimizer.name()
    }

    fn solve(&self, problem: &Problem, budget: usize, seed: u64) -> Result<OptimizationResult, BenchError> {
        let (objective, space) = (self.formulation)(problem)?;
        let counted = CountedObjective::new(objective.as_ref(), Some(budget));
        let started = std::time::Instant::now();
        let claimed = self
            .optimizer
            .minimize(&counted, &space, Budget::Evaluations(budget), seed)?;
        // Credit what the counter saw, not what the optimiser reports.
        let mut result = counted.finish(
            &claimed.optimizer,
            claimed.iterations,
            seed,
            started,
            claimed.best_x,
        );
        result.wall_time_s = started.elapsed().as_secs_f64();
        Ok(result)
    }
}

/// The structure-exploiting solver ([`reform_optimizers::structured`]) over the same
/// objective, counted the same way.
pub struct StructuredMethod {
    /// Its settings.
    pub search: StructuredSearch,
    /// How a problem becomes an objective.
    pub formulation: Arc<Formulation>,
}

impl std::fmt::Debug for StructuredMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StructuredMethod")
            .field("search", &self.search)
            .finish_non_exhaustive()
    }
}

impl Method for StructuredMethod {
    fn name(&self) -> String {
        reform_optimizers::structured::NAME.into()
    }

    fn solve(&self, problem: &Problem, budget: usize, seed: u64) -> Result<OptimizationResult, BenchError> {
        let (objective, space) = (self.formulation)(problem)?;
        let counted = CountedObjective::new(objective.as_ref(), Some(budget));
        let started = std::time::Instant::now();
        let mut result = self.search.solve(problem, &counted, &space, budget, seed)?;
        // Full evaluations are capped by the bench's counter; the inner Dubins work is charged
        // by the solver on top (see its module documentation).
        result.evaluations = result.evaluations.max(counted.evaluations());
        result.wall_time_s = started.elapsed().as_secs_f64();
        Ok(result)
    }
}

/// The planner's formulation: [`ReconfigurationObjective`] (docs/model.md (13)) and its search box.
pub fn reconfiguration() -> Arc<Formulation> {
    Arc::new(|p: &Problem| {
        let objective = ReconfigurationObjective::new(p)?;
        let space = objective.search_space().clone();
        let boxed: Box<dyn Objective + '_> = Box::new(objective);
        Ok((boxed, space))
    })
}
