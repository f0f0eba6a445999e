//! A scenario as a planner run with the defaults filled in: the one place where they are
//! chosen (the hybrid of the placement search and the PSO when the file names no optimiser, [`DEFAULT_BUDGET`] when it names no
//! budget).

use crate::error::ScenarioError;
use crate::scenario_file::{Scenario, SimulationSection};
use reform_core::optimizer::{Budget, Optimizer};
use reform_core::plan::Plan;
use reform_core::planner::{Planner, DEFAULT_BUDGET};
use reform_core::problem::Problem;
use reform_core::CoreError;
use reform_optimizers::Hybrid;
use std::sync::LazyLock;

/// The optimiser of a scenario that names none: the hybrid with its default settings (the
/// placement search, three independent runs of the paper's PSO, then a PSO seeded with the
/// best of them all: the winner of `reform bench`, docs/bench.md). `type = "pso"` selects the paper's PSO alone.
static DEFAULT_OPTIMIZER: LazyLock<Hybrid> = LazyLock::new(Hybrid::default);

/// A validated scenario ready to plan: the planner (its problem checked), the optimiser and the
/// budget with the defaults filled in, the seed and the simulation thresholds.
#[derive(Debug)]
pub struct PlanRun {
    /// The planner of the scenario's problem.
    pub planner: Planner,
    /// The scenario's optimiser, or the hybrid with its default settings.
    pub optimizer: Box<dyn Optimizer>,
    /// The scenario's budget, or [`DEFAULT_BUDGET`].
    pub budget: Budget,
    /// The seed of every random choice.
    pub seed: u64,
    /// Pass thresholds of a simulated flight of the plan.
    pub simulation: SimulationSection,
}

impl PlanRun {
    /// Plans the scenario.
    ///
    /// # Errors
    /// [`CoreError`] when the optimiser rejects its settings or the budget (an infeasible
    /// problem is a plan with `success = false`, not an error).
    pub fn plan(&self) -> Result<Plan, CoreError> {
        self.planner.plan(self.optimizer.as_ref(), self.budget, self.seed)
    }
}

impl Scenario {
    /// A problem built in code as a scenario with every default: no optimiser or budget named
    /// (the hybrid and [`DEFAULT_BUDGET`] in [`Scenario::into_run`]), [`crate::DEFAULT_SEED`], the
    /// simulator's thresholds. The problem is validated by [`Scenario::into_run`].
    pub fn from_problem(problem: Problem) -> Scenario {
        Scenario {
            problem,
            optimizer: None,
            budget: None,
            seed: crate::DEFAULT_SEED,
            simulation: SimulationSection::default(),
        }
    }

    /// The optimiser and the budget a run of this scenario uses: the file's, or the hybrid
    /// with its default settings and [`DEFAULT_BUDGET`].
    pub fn optimizer_and_budget(&self) -> (&dyn Optimizer, Budget) {
        (
            self.optimizer.as_deref().unwrap_or(&*DEFAULT_OPTIMIZER),
            self.budget.unwrap_or(DEFAULT_BUDGET),
        )
    }

    /// The planner run of this scenario, with the defaults filled in: the hybrid with its
    /// default settings when the file names no optimiser, [`DEFAULT_BUDGET`] when it names no budget.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] when the planner refuses the problem.
    pub fn into_run(self) -> Result<PlanRun, ScenarioError> {
        Ok(PlanRun {
            planner: Planner::new(self.problem)?,
            optimizer: self.optimizer.unwrap_or_else(|| Box::new(Hybrid::default())),
            budget: self.budget.unwrap_or(DEFAULT_BUDGET),
            seed: self.seed,
            simulation: self.simulation,
        })
    }
}
