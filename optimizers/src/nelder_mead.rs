//! argmin's Nelder-Mead simplex (`argmin::solver::neldermead::NelderMead`) behind our
//! [`Optimizer`] trait, restarted from several seeded random starts (a local method needs
//! them on the planner's multimodal objective).
//!
//! The budget is shared among the starts: each start gets an equal share of what is left, so
//! a start that converges early leaves its rest to the later ones. Periodic variables wrap in
//! the cost (see [`ArgminCost`]), so the simplex may cross the wrap.

use crate::argmin_cost::ArgminCost;
use crate::argmin_step::ArgminStep;
use crate::run::{check_at_least, random_point, rng_of};
use argmin::core::{IterState, State};
use argmin::solver::neldermead::NelderMead as ArgminNelderMead;
use rand_chacha::ChaCha8Rng;
use reform_core::executor::{Run, Solver, Step};
use reform_core::optimizer::{Budget, Optimizer};
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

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

/// One argmin simplex between iterations.
type Simplex = ArgminStep<ArgminNelderMead<Vec<f64>, f64>, IterState<Vec<f64>, (), (), (), (), f64>>;

/// The multi-start state: the generator of the starts, how many were made, and the simplex of
/// the current one with the evaluation count at which its share of the budget ends.
#[derive(Debug)]
pub struct Starts {
    rng: ChaCha8Rng,
    started: usize,
    current: Option<(Simplex, usize)>,
}

#[typetag::serde(name = "nelder_mead")]
impl Optimizer for NelderMead {}

impl Solver for NelderMead {
    type State = Starts;

    fn name(&self) -> String {
        NAME.into()
    }

    /// Under `Budget::Iterations(k)` each start runs at most `k` simplex iterations and the
    /// solver ends itself after its `starts` starts.
    fn iteration_limit(&self, _budget: Budget) -> Option<usize> {
        None
    }

    fn validate(&self, budget: Budget) -> Result<(), CoreError> {
        budget.validate()?;
        check_at_least("optimizer.starts", self.starts, 1)?;
        if !(self.simplex_fraction > 0.0 && self.simplex_fraction.is_finite()) {
            return Err(CoreError::invalid(
                "optimizer.simplex_fraction",
                self.simplex_fraction,
                "must be finite and > 0",
            ));
        }
        if !(self.sd_tolerance.is_finite() && self.sd_tolerance >= 0.0) {
            return Err(CoreError::invalid(
                "optimizer.sd_tolerance",
                self.sd_tolerance,
                "must be finite and >= 0",
            ));
        }
        Ok(())
    }

    fn init(&self, run: &Run<'_>) -> Result<Starts, CoreError> {
        Solver::validate(self, run.budget())?;
        Ok(Starts {
            rng: rng_of(run.seed()),
            started: 0,
            current: None,
        })
    }

    /// One simplex iteration of the current start, or the next start (its initial simplex)
    /// when the current one has converged or spent its share.
    fn next_iter(&self, run: &Run<'_>, s: &mut Starts) -> Result<Step, CoreError> {
        let space = run.space();
        if let Some((simplex, stop_at)) = &mut s.current {
            let cost = ArgminCost::new(run.objective(), space).with_stop_at(*stop_at);
            if simplex.step(NAME, cost)? == Step::Continue {
                return Ok(Step::Continue);
            }
            s.current = None;
        }
        let capped = matches!(run.budget(), Budget::Evaluations(_));
        // Further starts while the budget lasts (the first `starts` share it; a start that
        // converges early leaves its rest to the next ones).
        if run.exhausted() || !(s.started < self.starts || capped) {
            return Ok(Step::Done);
        }
        let x0 = random_point(space, &mut s.rng);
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
        let share = run.remaining() / self.starts.saturating_sub(s.started).max(1);
        s.started += 1;
        if share <= space.dimension() {
            // argmin's Nelder-Mead unwraps the costs of its initial simplex, so a start that
            // cannot afford them evaluates its vertices directly instead.
            for v in simplex.iter().take(share.max(1)) {
                let _ = run.evaluate(v);
            }
            return Ok(Step::Continue);
        }
        let max_iters = match run.budget() {
            Budget::Evaluations(_) => u64::MAX,
            Budget::Iterations(k) => k as u64,
        };
        let stop_at = run.objective().requested().saturating_add(share);
        let solver = ArgminNelderMead::new(simplex)
            .with_sd_tolerance(self.sd_tolerance)
            .map_err(|e| CoreError::invalid("optimizer.sd_tolerance", self.sd_tolerance, e.to_string()))?;
        let cost = ArgminCost::new(run.objective(), space).with_stop_at(stop_at);
        let simplex = ArgminStep::init(NAME, solver, IterState::new().max_iters(max_iters), cost)?;
        s.current = Some((simplex, stop_at));
        Ok(Step::Continue)
    }
}
