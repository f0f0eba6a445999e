//! The default optimiser (typetag name `hybrid`): the placement search first, then the paper's
//! particle swarm seeded with its best placements.
//!
//! 1. [`PlacementSearch`] with [`PLACEMENT_SHARE`] of the budget: a deterministic global search
//!    over the placement only (Lipschitz branch and bound with the trisection of DIRECT, Jones,
//!    Perttunen and Stuckman 1993), each vehicle's radius fitted exactly inside; it ends on
//!    its own when every cell's lower bound is within [`crate::placement_search::BOUND_TOLERANCE`]
//!    of its best plan, and the swarm gets what it leaves.
//! 2. [`Pso`] (Chen et al. 2018, docs/model.md (14), (15)) with the rest of the budget, its
//!    initial swarm holding the [`SEEDS`] best candidates of step 1 whose placements lie in
//!    distinct screening cells (their fitted radii included), the other particles started as
//!    the paper's (slot angles spread, radii at `R_min`). This is the multi-start idea of
//!    seeding a swarm from a global sampling of the placement: the swarm starts in every basin
//!    that step 1 found good, and searches the radii freely there, which the placement search
//!    does only along a few fit aims.
//!
//! The result is the best candidate of either step (the executor keeps it), and the lower
//! bound of T is step 1's (proven for a circle target under constant speeds with every word
//! and the fixed assignment, heuristic otherwise: [`reform_core::optimizer::BoundKind`]).
//!
//! **Where it can still fail.** A basin that neither the placement search's cells nor the
//! swarm's particles enter (a feasible band of the placement narrower than the cells the
//! budget allows, whose fitted radii are infeasible, and which no particle flies into) is
//! missed; the swarm is seeded, not exhaustive, so runs of the same problem with different
//! seeds can still differ in the swarm's part. A formation with two or three free placement
//! variables gets a coarse grid (8 to 22 cells per variable) and only a heuristic bound.
//!
//! Budget: `Budget::Evaluations(e)` caps the whole run at `e` counted evaluations (the
//! placement search's Dubins queries charged as [`reform_core::counted`] says), half of them
//! for each step; `Budget::Iterations(q)` gives the swarm what the paper's PSO gets for `q`
//! iterations, `30 (q + 1)` evaluations, and the placement search as much again before it:
//! `60 (q + 1)` in all. The planner's default budget (100 iterations) is thus 6,060
//! evaluations, and the run takes about the wall time of the PSO's 3,030, because most of the
//! placement search's evaluations are cut short by their forming time (docs/bench.md).

use crate::placement_search::{PlacementSearch, Search};
use crate::pso::{Pso, Swarm};
use reform_core::executor::{Run, Solver, Step};
use reform_core::optimizer::{BoundKind, Budget, Optimizer};
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// The optimiser's typetag name.
pub const NAME: &str = "hybrid";

/// Share of the budget the placement search may take before the swarm starts: half, so that
/// the swarm keeps the 50 iterations of its 30 particles that the paper's cases need to
/// converge from a seeded start, while the placement search at 1,500 evaluations still
/// screens 512 placements, fits 128 of them uniformly and refines the best.
pub const PLACEMENT_SHARE: f64 = 0.5;

/// Candidates of the placement search seeded into the swarm: a third of the default 30
/// particles, so that two thirds still start as the paper's swarm does (its stratified slot
/// angles are what finds a basin the placement search missed).
pub const SEEDS: usize = 10;

/// The hybrid's settings: those of its two parts.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Hybrid {
    /// The placement search of step 1.
    pub placement: PlacementSearch,
    /// The swarm of step 2.
    pub pso: Pso,
}

/// Where the hybrid is.
#[derive(Debug)]
pub enum HybridState {
    /// Step 1, with the evaluations it may use.
    Placement {
        /// The placement search's state.
        search: Box<Search>,
        /// Its share of the run's evaluations.
        share: usize,
    },
    /// Step 2, with step 1's lower bound.
    Swarm {
        /// The swarm.
        swarm: Swarm,
        /// Step 1's lower bound of T.
        bound: Option<(f64, BoundKind)>,
    },
    /// Finished (the budget left no room for the swarm), with step 1's bound.
    Finished(Option<(f64, BoundKind)>),
}

impl Hybrid {
    /// The run's evaluation cap (module docs).
    fn cap(&self, budget: Budget) -> usize {
        match budget {
            Budget::Evaluations(e) => e,
            Budget::Iterations(q) => 2 * self.pso.particles.saturating_mul(q.saturating_add(1)),
        }
    }

    /// Step 2 from step 1's `search`: the swarm seeded with its best distinct candidates, with
    /// the iterations the rest of the budget allows.
    fn start_swarm(&self, run: &Run<'_>, search: &Search) -> Result<HybridState, CoreError> {
        let bound = self.placement.lower_bound(search);
        let left = self.cap(run.budget()).saturating_sub(run.evaluations());
        let particles = self.pso.particles.max(1);
        if left < 2 * particles {
            return Ok(HybridState::Finished(bound));
        }
        // Feasible candidates only: an infeasible seed would be the swarm's first global
        // best and pull it into an infeasible basin that the swarm's own start avoids.
        let seeds = search.seeds(SEEDS.min(particles), run.space());
        let swarm = self.pso.init_seeded(run, &seeds, left / particles - 1)?;
        Ok(HybridState::Swarm { swarm, bound })
    }
}

#[typetag::serde(name = "hybrid")]
impl Optimizer for Hybrid {}

impl Solver for Hybrid {
    type State = HybridState;

    fn name(&self) -> String {
        NAME.into()
    }

    /// `Budget::Iterations(q)` is `60 (q + 1)` evaluations, half for each step (module docs).
    fn evaluation_cap(&self, budget: Budget) -> Option<usize> {
        Some(self.cap(budget))
    }

    /// The hybrid ends itself (the swarm's iterations follow from what step 1 left).
    fn iteration_limit(&self, _budget: Budget) -> Option<usize> {
        None
    }

    fn validate(&self, budget: Budget) -> Result<(), CoreError> {
        Solver::validate(&self.placement, budget)?;
        Solver::validate(&self.pso, Budget::Iterations(1))?;
        let cap = self.cap(budget);
        if cap < self.pso.particles {
            return Err(CoreError::invalid(
                "budget.evaluations",
                cap,
                format!("is below one evaluation per particle ({})", self.pso.particles),
            ));
        }
        Ok(())
    }

    fn init(&self, run: &Run<'_>) -> Result<HybridState, CoreError> {
        Solver::validate(self, run.budget())?;
        let share = (self.cap(run.budget()) as f64 * PLACEMENT_SHARE) as usize;
        Ok(HybridState::Placement {
            search: Box::new(self.placement.init_with_cap(run, share.max(1))?),
            share,
        })
    }

    fn next_iter(&self, run: &Run<'_>, state: &mut HybridState) -> Result<Step, CoreError> {
        match state {
            HybridState::Placement { search, share } => {
                let step = self.placement.next_iter(run, search)?;
                if step == Step::Done || run.evaluations() >= *share {
                    *state = self.start_swarm(run, search)?;
                }
                Ok(Step::Continue)
            }
            HybridState::Swarm { swarm, .. } => self.pso.next_iter(run, swarm),
            HybridState::Finished(_) => Ok(Step::Done),
        }
    }

    fn lower_bound(&self, state: &HybridState) -> Option<(f64, BoundKind)> {
        match state {
            HybridState::Placement { search, .. } => self.placement.lower_bound(search),
            HybridState::Swarm { bound, .. } | HybridState::Finished(bound) => *bound,
        }
    }

    /// The whole run on a worker of the current rayon pool, as the swarm's own runs
    /// ([`Pso`]'s `within`).
    fn within<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        rayon::scope(|_| f())
    }
}
