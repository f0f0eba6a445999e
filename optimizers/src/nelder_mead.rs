//! argmin's Nelder-Mead simplex (`argmin::solver::neldermead::NelderMead`) behind our
//! [`Optimizer`] trait, restarted from several seeded random starts (a local method needs
//! them on the planner's multimodal objective).
//!
//! The budget is shared among the starts: each start gets an equal share of what is left, so
//! a start that converges early leaves its rest to the later ones. Periodic variables wrap in
//! the cost (see [`ArgminCost`]), so the simplex may cross the wrap.

use crate::argmin_cost::ArgminCost;
use crate::counted::CountedObjective;
use crate::run::{argmin_outcome, check_at_least, check_space, random_point, rng_of};
use argmin::core::{Executor, State};
use argmin::solver::neldermead::NelderMead as ArgminNelderMead;
use reform_core::optimizer::{Budget, Objective, OptimizationResult, Optimizer, SearchSpace};
use reform_core::CoreError;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Default number of starts: enough to cover a few basins of the placement angle on the
/// default budget, while leaving each start several hundred evaluations to converge.
pub const DEFAULT_STARTS: usize = 8;

/// Default initial simplex edge, as a fraction of each variable's range: a tenth spans a basin
/// of the planner's objective without jumping over it.
pub const DEFAULT_SIMPLEX_FRACTION: f64 = 0.1;

/// Default convergence threshold on the standard deviation of the simplex's costs (seconds of
/// forming time for the planner): far below any difference a user can notice, above rounding.
pub const DEFAULT_SD_TOLERANCE: f64 = 1e-9;

/// Settings of the multi-start Nelder-Mead. With `Budget::Iterations(k)` each start runs at
/// most `k` simplex iterations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NelderMead {
    /// Number of seeded random starts.
    pub starts: usize,
    /// Initial simplex edge as a fraction of each variable's range.
    pub simplex_fraction: f64,
    /// Stop a start when the simplex's cost standard deviation falls below this.
    pub sd_tolerance: f64,
}

impl Default for NelderMead {
    fn default() -> Self {
        NelderMead {
            starts: DEFAULT_STARTS,
            simplex_fraction: DEFAULT_SIMPLEX_FRACTION,
            sd_tolerance: DEFAULT_SD_TOLERANCE,
        }
    }
}

/// The name under which this optimiser is registered.
pub const NAME: &str = "nelder_mead";

#[typetag::serde(name = "nelder_mead")]
impl Optimizer for NelderMead {
    fn name(&self) -> String {
        NAME.into()
    }

    fn minimize(
        &self,
        objective: &dyn Objective,
        space: &SearchSpace,
        budget: Budget,
        seed: u64,
    ) -> Result<OptimizationResult, CoreError> {
        check_space(objective, space)?;
        let starts = check_at_least("optimizer.starts", self.starts, 1)?;
        if !(self.simplex_fraction > 0.0 && self.simplex_fraction.is_finite()) {
            return Err(CoreError::invalid(
                "optimizer.simplex_fraction",
                self.simplex_fraction,
                "must be finite and > 0",
            ));
        }
        if self.sd_tolerance.is_nan() || self.sd_tolerance < 0.0 {
            return Err(CoreError::invalid(
                "optimizer.sd_tolerance",
                self.sd_tolerance,
                "must be >= 0",
            ));
        }
        let started = Instant::now();
        let cap = CountedObjective::<dyn Objective>::cap_of(budget);
        let counted = CountedObjective::new(objective, cap);
        let max_iters = match budget {
            Budget::Evaluations(_) => u64::MAX,
            Budget::Iterations(k) => k as u64,
        };
        let mut rng = rng_of(seed);
        let mut iterations = 0u64;
        let mut start = 0;
        // Further starts while the budget lasts (the first `starts` share it; a start that
        // converges early leaves its rest to the next ones).
        while !counted.exhausted() && (start < starts || cap.is_some()) {
            let x0 = random_point(space, &mut rng);
            let mut simplex = vec![x0.clone()];
            for i in 0..space.dimension() {
                let mut v = x0.clone();
                let step = self.simplex_fraction * (space.upper[i] - space.lower[i]);
                // Step inwards so the vertex stays in the box for a bounded variable.
                v[i] += if v[i] + step <= space.upper[i] || space.periodic[i] {
                    step
                } else {
                    -step
                };
                simplex.push(v);
            }
            let share = counted.remaining() / starts.saturating_sub(start).max(1);
            start += 1;
            if share <= space.dimension() {
                // argmin's Nelder-Mead unwraps the costs of its initial simplex, so a start
                // that cannot afford them evaluates its vertices directly instead.
                for v in simplex.iter().take(share.max(1)) {
                    let _ = counted.try_evaluate(v);
                }
                continue;
            }
            let cost = ArgminCost::new(&counted, space).with_share(share);
            let solver = ArgminNelderMead::new(simplex)
                .with_sd_tolerance(self.sd_tolerance)
                .map_err(|e| {
                    CoreError::invalid("optimizer.sd_tolerance", self.sd_tolerance, e.to_string())
                })?;
            let outcome = Executor::new(cost, solver)
                .configure(|state| state.max_iters(max_iters))
                .timer(false)
                .run()
                .map(|r| r.state().get_iter());
            iterations += argmin_outcome(NAME, outcome)?.unwrap_or(0);
        }
        let fallback = space.lower.clone();
        Ok(counted.finish(NAME, iterations as usize, seed, started, fallback))
    }
}
