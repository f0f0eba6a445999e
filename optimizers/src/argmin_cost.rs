//! The bridge to argmin: an argmin `CostFunction` that *is* our [`Objective`] (through the
//! evaluation counter), not a copy of it.
//!
//! argmin's solvers see an unconstrained (Nelder-Mead, simulated annealing) or clamped
//! (particle swarm) vector; [`ArgminCost`] projects it into the [`SearchSpace`] first (periodic
//! variables wrap, the others clamp), so a periodic angle is the same point on either side of
//! its wrap, and maps the [`Fitness`](reform_core::optimizer::Fitness) to argmin's scalar by
//! [`Fitness::scalar`](reform_core::optimizer::Fitness::scalar), which keeps Deb's feasibility
//! order. When the budget is spent the cost returns [`BudgetExhausted`], which stops argmin's
//! executor; the counter holds the best point seen, so nothing is lost.

use argmin::core::{CostFunction, Error};
use reform_core::executor::CountedObjective;
use reform_core::optimizer::{Objective, SearchSpace};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The error an [`ArgminCost`] returns once its evaluation allowance is spent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("evaluation budget exhausted")]
pub struct BudgetExhausted;

/// Whether an argmin error is the end of the budget (a normal stop) rather than a failure.
pub fn is_budget_stop(e: &Error) -> bool {
    e.downcast_ref::<BudgetExhausted>().is_some()
}

/// An argmin cost function over a counted objective and its search space.
#[derive(Debug)]
pub struct ArgminCost<'c, 'o, O: Objective + ?Sized> {
    counted: &'c CountedObjective<'o, O>,
    space: &'c SearchSpace,
    offset: f64,
    /// This solver run may spend evaluations until the counter's `requested()` reaches this
    /// value (a share of the budget, e.g. for one of several Nelder-Mead starts).
    stop_at: AtomicUsize,
}

impl<'c, 'o, O: Objective + ?Sized> ArgminCost<'c, 'o, O> {
    /// A cost function over `counted`, projecting into `space`.
    pub fn new(counted: &'c CountedObjective<'o, O>, space: &'c SearchSpace) -> Self {
        ArgminCost {
            counted,
            space,
            offset: counted.infeasible_offset(),
            stop_at: AtomicUsize::new(usize::MAX),
        }
    }

    /// Limits this run to evaluations until the counter's `requested()` reaches `stop_at`
    /// (the end of one start's share of the budget).
    pub fn with_stop_at(self, stop_at: usize) -> Self {
        self.stop_at.store(stop_at, Ordering::SeqCst);
        self
    }

    /// The search space.
    pub fn space(&self) -> &SearchSpace {
        self.space
    }

    /// The point `x` projected into the search space.
    pub fn projected(&self, x: &[f64]) -> Vec<f64> {
        let mut p = x.to_vec();
        self.space.project(&mut p);
        p
    }
}

impl<O: Objective + ?Sized> CostFunction for ArgminCost<'_, '_, O> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<Self::Output, Error> {
        if self.counted.requested() >= self.stop_at.load(Ordering::SeqCst) {
            return Err(BudgetExhausted.into());
        }
        let p = self.projected(x);
        match self.counted.try_evaluate(&p) {
            Some(f) => Ok(f.scalar(self.offset)),
            None => Err(BudgetExhausted.into()),
        }
    }
}
