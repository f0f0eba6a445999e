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
use reform_optimizers::placement_search::{PlacementSearch, DEFAULT_SCREEN_POINTS};
use reform_optimizers::pso::BoundedInit;
use reform_optimizers::structured::StructuredSearch;
use reform_optimizers::Pso;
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

/// How much denser the reference's placement grid is than the default placement search's.
pub const REFERENCE_GRID_FACTOR: usize = 32;

/// The reference's budget as a multiple of the sweep's, for each of its searches.
pub const REFERENCE_BUDGET_FACTOR: usize = 10;

/// Independent seeds of each of the reference's swarms: a basin that one seed of a swarm
/// misses is found by another often enough that three rarely all miss it.
pub const REFERENCE_SEEDS: u64 = 3;

/// Particles of the reference's large swarm: three times the default 30, fewer iterations
/// each, a swarm that spreads wider and converges later.
pub const REFERENCE_LARGE_SWARM: usize = 90;

/// The reference of the gaps (`gap to reference` in the tables): the best of eight searches
/// on the planner's objective, each with [`REFERENCE_BUDGET_FACTOR`] times the sweep's budget:
/// - the placement search with a [`REFERENCE_GRID_FACTOR`] times denser grid and eight
///   polished starts (a dense, deterministic scan of the placement with exact radius fits);
/// - [`REFERENCE_SEEDS`] runs of the paper's PSO (a swarm over placement and radii together,
///   the radii searched freely from their minimum), seeds `seed`, `seed + 1`, ...;
/// - [`REFERENCE_SEEDS`] runs of the same PSO with the radii started uniformly in their box
///   ([`BoundedInit::Uniform`]);
/// - one PSO of [`REFERENCE_LARGE_SWARM`] particles.
///
/// Methods of different kinds and independent seeds, so that a blind spot of one (the
/// placement search fits the radii along a few aims only, a swarm's basin depends on its
/// seed and start) is covered by the others. None of them is the default optimiser (so that
/// the reference does not move with it). It is not exhaustive: a gap to it of 0 means "as
/// good as the best of a search eighty times larger", not "optimal".
pub struct ReferenceMethod {
    /// How a problem becomes an objective.
    pub formulation: Arc<Formulation>,
}

impl std::fmt::Debug for ReferenceMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ReferenceMethod").finish_non_exhaustive()
    }
}

impl ReferenceMethod {
    /// The reference's searches, each with the seed it runs with.
    fn searches(&self, seed: u64) -> Vec<(Box<dyn Optimizer>, u64)> {
        let mut searches: Vec<(Box<dyn Optimizer>, u64)> = vec![(
            Box::new(PlacementSearch {
                screen_points: DEFAULT_SCREEN_POINTS * REFERENCE_GRID_FACTOR,
                polish_starts: 8,
                // The plain aims only: the default's placement search repairs, the
                // reference's stays a different search.
                repair_evaluations: 0,
            }),
            seed,
        )];
        for k in 0..REFERENCE_SEEDS {
            let s = seed.wrapping_add(k);
            searches.push((Box::new(Pso::default()), s));
            searches.push((
                Box::new(Pso {
                    bounded_init: BoundedInit::Uniform,
                    ..Pso::default()
                }),
                s,
            ));
        }
        searches.push((
            Box::new(Pso {
                particles: REFERENCE_LARGE_SWARM,
                ..Pso::default()
            }),
            seed,
        ));
        searches
    }
}

impl Method for ReferenceMethod {
    fn name(&self) -> String {
        crate::record::REFERENCE.into()
    }

    fn solve(&self, problem: &Problem, budget: usize, seed: u64) -> Result<OptimizationResult, BenchError> {
        let big = budget.saturating_mul(REFERENCE_BUDGET_FACTOR);
        let mut best: Option<OptimizationResult> = None;
        let (mut evaluations, mut wall_time_s) = (0, 0.0);
        for (optimizer, s) in self.searches(seed) {
            let method = OptimizerMethod {
                optimizer,
                formulation: Arc::clone(&self.formulation),
            };
            let r = method.solve(problem, big, s)?;
            evaluations += r.evaluations;
            wall_time_s += r.wall_time_s;
            if best.as_ref().is_none_or(|b| r.best.better_than(&b.best)) {
                best = Some(r);
            }
        }
        let mut best = best.ok_or_else(|| BenchError::invalid("reference", "none", "has no search"))?;
        best.optimizer = crate::record::REFERENCE.into();
        best.evaluations = evaluations;
        best.wall_time_s = wall_time_s;
        Ok(best)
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
