//! The optimiser trait and what it works on: an objective over a box with periodic dimensions.
//!
//! The split follows argmin: the problem ([`Objective`]), the method ([`Minimizer`], for most
//! methods a [`Solver`] run by the one
//! [`Executor`]), its budget ([`Budget`]) and what a run returns
//! ([`OptimizationResult`]). A method used from code needs nothing more; one that scenario files
//! name by `type = "pso"` with its settings also implements [`Optimizer`], the typetag registry
//! (which needs serde). Implementations live in `reform-optimizers`.

use crate::error::CoreError;
use crate::executor::{Executor, Solver};
use crate::limits::{self, MAX_EVALUATIONS, MAX_ITERATIONS};
use crate::observer::{NoObserver, Observer};
use crate::placement_fit::PlacementFit;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// The value of one candidate: what to minimise, and how far it is from feasible.
///
/// Ordering follows Deb's feasibility rules (Deb 2000): a feasible candidate
/// (`violation == 0`) beats every infeasible one; two feasible ones compare by `value`, then by
/// `tie_break`; two infeasible ones compare by `violation`. No penalty weight is involved, so a
/// feasible candidate provably always beats an infeasible one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fitness {
    /// The objective (for the planner, the forming time T in seconds).
    pub value: f64,
    /// Total constraint violation, `>= 0`; `0` means feasible.
    pub violation: f64,
    /// Secondary key among candidates of equal `value` (lower is better); for the planner, the
    /// documented tie-breaks (larger separation margin, then shorter total path).
    pub tie_break: f64,
}

impl Fitness {
    /// A feasible fitness with no tie-break.
    pub fn feasible(value: f64) -> Self {
        Fitness {
            value,
            violation: 0.0,
            tie_break: 0.0,
        }
    }

    /// Whether the candidate is feasible.
    pub fn is_feasible(&self) -> bool {
        self.violation == 0.0
    }

    /// Total order by the feasibility rules; NaN values sort last.
    pub fn compare(&self, other: &Fitness) -> Ordering {
        let key = |f: &Fitness| -> (u8, f64, f64) {
            if f.value.is_nan() || f.violation.is_nan() {
                (2, 0.0, 0.0)
            } else if f.is_feasible() {
                (0, f.value, f.tie_break)
            } else {
                (1, f.violation, f.value)
            }
        };
        let (ka, kb) = (key(self), key(other));
        ka.0.cmp(&kb.0)
            .then(ka.1.total_cmp(&kb.1))
            .then(ka.2.total_cmp(&kb.2))
    }

    /// Whether `self` is strictly better than `other`.
    pub fn better_than(&self, other: &Fitness) -> bool {
        self.compare(other) == Ordering::Less
    }

    /// A single number that preserves the feasibility order, for methods that need a scalar
    /// cost (argmin's solvers): feasible candidates map to `value`, infeasible ones to
    /// `infeasible_offset + violation`, where `infeasible_offset` must exceed every feasible
    /// value the caller can meet (see [`Objective::infeasible_offset`]).
    pub fn scalar(&self, infeasible_offset: f64) -> f64 {
        if self.value.is_nan() || self.violation.is_nan() {
            f64::INFINITY
        } else if self.is_feasible() {
            self.value
        } else {
            infeasible_offset + self.violation
        }
    }
}

/// The function an optimiser minimises. `Sync`, so that a population can be evaluated in
/// parallel.
pub trait Objective: Sync {
    /// Number of decision variables.
    fn dimension(&self) -> usize;

    /// Evaluates one candidate (already inside the search space).
    fn evaluate(&self, x: &[f64]) -> Fitness;

    /// Evaluates one candidate that matters only if it beats `bound`. Returns `None` when the
    /// objective can prove cheaply that it does not (for the planner: its forming time is
    /// already worse, so the separation check is skipped). The default evaluates fully.
    fn evaluate_against(&self, x: &[f64], bound: Option<&Fitness>) -> Option<Fitness> {
        let f = self.evaluate(x);
        match bound {
            Some(b) if !f.better_than(b) => None,
            _ => Some(f),
        }
    }

    /// An upper bound of every feasible value, used by [`Fitness::scalar`]. The default is
    /// `1e12`; objectives with a known bound should return it.
    fn infeasible_offset(&self) -> f64 {
        1e12
    }

    /// The placement-level view of the objective, for optimisers that search the placement
    /// only and fit the radii exactly ([`crate::placement_fit`]); `None` (the default) for
    /// objectives without that structure.
    fn placement_fit(&self) -> Option<&dyn PlacementFit> {
        None
    }
}

/// The box the optimiser searches: one interval per variable, some of them periodic.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchSpace {
    /// Lower bounds.
    pub lower: Vec<f64>,
    /// Upper bounds.
    pub upper: Vec<f64>,
    /// Whether each variable wraps from `upper` back to `lower` (an angle).
    pub periodic: Vec<bool>,
    /// Variables whose lower bound is their natural start, for optimisers that start from a
    /// point rather than spread over the box ([`SearchSpace::starts_at_lower`]); empty means
    /// none. The planner marks the turning radii: at their lower bound, R_min, the paths are
    /// the shortest, and the objective's repair stretches the short ones as needed.
    #[serde(default)]
    pub start_at_lower: Vec<bool>,
}

impl SearchSpace {
    /// A checked search space.
    ///
    /// # Errors
    /// [`CoreError`] when the lengths differ, a bound is not finite or `lower > upper`.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>, periodic: Vec<bool>) -> Result<Self, CoreError> {
        let s = SearchSpace {
            lower,
            upper,
            periodic,
            start_at_lower: Vec::new(),
        };
        s.validate()?;
        Ok(s)
    }

    /// The same space with the variables of `mask` marked as starting at their lower bound.
    ///
    /// # Errors
    /// [`CoreError::Dimension`] when `mask` does not have one entry per variable.
    pub fn with_start_at_lower(mut self, mask: Vec<bool>) -> Result<Self, CoreError> {
        self.start_at_lower = mask;
        self.validate()?;
        Ok(self)
    }

    /// Whether variable `i` starts at its lower bound (see [`SearchSpace::start_at_lower`]).
    pub fn starts_at_lower(&self, i: usize) -> bool {
        self.start_at_lower.get(i).copied().unwrap_or(false)
    }

    /// Checks the space.
    ///
    /// # Errors
    /// As [`SearchSpace::new`].
    pub fn validate(&self) -> Result<(), CoreError> {
        let n = self.lower.len();
        let marks = if self.start_at_lower.is_empty() {
            n
        } else {
            self.start_at_lower.len()
        };
        for (name, len) in [
            ("upper", self.upper.len()),
            ("periodic", self.periodic.len()),
            ("start_at_lower", marks),
        ] {
            if len != n {
                return Err(CoreError::Dimension {
                    field: format!("search_space.{name}"),
                    expected: n,
                    got: len,
                });
            }
        }
        for i in 0..n {
            CoreError::check_finite(format!("search_space.lower[{i}]"), self.lower[i])?;
            CoreError::check_finite(format!("search_space.upper[{i}]"), self.upper[i])?;
            if self.lower[i] > self.upper[i] {
                return Err(CoreError::invalid(
                    format!("search_space.lower[{i}]"),
                    self.lower[i],
                    format!("is above upper {}", self.upper[i]),
                ));
            }
        }
        Ok(())
    }

    /// Number of variables.
    pub fn dimension(&self) -> usize {
        self.lower.len()
    }

    /// Brings a point into the box: periodic variables wrap, the others are clamped.
    pub fn project(&self, x: &mut [f64]) {
        for i in 0..x.len().min(self.lower.len()) {
            let (lo, hi) = (self.lower[i], self.upper[i]);
            if self.periodic[i] && hi > lo {
                let w = hi - lo;
                let mut r = (x[i] - lo).rem_euclid(w);
                if r >= w {
                    r = 0.0;
                }
                x[i] = lo + r;
            } else {
                x[i] = x[i].clamp(lo, hi);
            }
        }
    }

    /// Shortest signed displacement from `a` to `b` along variable `i` (across the wrap for a
    /// periodic one).
    pub fn displacement(&self, i: usize, a: f64, b: f64) -> f64 {
        let d = b - a;
        if self.periodic[i] {
            let w = self.upper[i] - self.lower[i];
            if w > 0.0 {
                return d - w * (d / w).round();
            }
        }
        d
    }
}

/// How much work an optimiser may do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Budget {
    /// At most this many objective evaluations.
    Evaluations(usize),
    /// At most this many iterations (generations, sweeps).
    Iterations(usize),
}

impl Budget {
    /// Checks the budget: at least one and at most [`MAX_EVALUATIONS`] evaluations, or at
    /// least one and at most [`MAX_ITERATIONS`] iterations.
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] naming `budget.evaluations` or `budget.iterations`, the
    /// value and the allowed range.
    pub fn validate(&self) -> Result<(), CoreError> {
        match *self {
            Budget::Evaluations(n) => {
                limits::check_count("budget.evaluations", n, 1, MAX_EVALUATIONS)?;
            }
            Budget::Iterations(n) => {
                limits::check_count("budget.iterations", n, 1, MAX_ITERATIONS)?;
            }
        }
        Ok(())
    }
}

/// One entry of the convergence history.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HistoryPoint {
    /// Iteration index (0 = initialisation).
    pub iteration: usize,
    /// Evaluations spent so far.
    pub evaluations: usize,
    /// Best fitness so far.
    pub best: Fitness,
}

/// How far a reported lower bound can be trusted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundKind {
    /// Proven: no candidate of the search box has a smaller value.
    Proven,
    /// An estimate from samples (for example the sampled minimum of a relaxation less an
    /// estimated slope times the sample spacing): not a proof.
    Heuristic,
}

/// A lower bound of the objective over the whole search box, and the gap of the best value
/// found to it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LowerBound {
    /// The bound (for the planner, of the forming time T), seconds.
    pub lower_bound_s: f64,
    /// Proven or heuristic.
    pub kind: BoundKind,
    /// `(best - bound) / best`, the relative gap of the best value found to the bound;
    /// `None` when no feasible value was found.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gap: Option<f64>,
}

impl LowerBound {
    /// The bound `lower_bound_s` of `kind`, with its gap to the feasible value `best_s`
    /// (`None`, not finite or not positive: no gap).
    pub fn new(lower_bound_s: f64, kind: BoundKind, best_s: Option<f64>) -> Self {
        LowerBound {
            lower_bound_s,
            kind,
            gap: best_s
                .filter(|b| b.is_finite() && *b > 0.0)
                .map(|b| (b - lower_bound_s) / b),
        }
    }
}

/// What an optimiser run returns. Built with [`OptimizationResult::new`] and the `with_*`
/// methods (the fields stay readable; a struct literal outside this crate is refused, so a field
/// can be added without breaking callers).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct OptimizationResult {
    /// Name of the optimiser.
    pub optimizer: String,
    /// Best point found.
    pub best_x: Vec<f64>,
    /// Its fitness.
    pub best: Fitness,
    /// Objective evaluations spent, as the executor counted them.
    pub evaluations: usize,
    /// Iterations done.
    pub iterations: usize,
    /// The best fitness each time it improved (after the initialisation, iteration 0, and
    /// after each iteration that improved it).
    pub history: Vec<HistoryPoint>,
    /// The seed used.
    pub seed: u64,
    /// Wall time of the run, seconds.
    pub wall_time_s: f64,
    /// Whether an observer stopped the run early (Ctrl-C): the result is the best so far.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub interrupted: bool,
    /// A lower bound of the best value over the box, when the method gives one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower_bound: Option<LowerBound>,
}

impl OptimizationResult {
    /// The result of `optimizer` with best point `best_x` of fitness `best`; no evaluations,
    /// iterations or history, seed 0 and no wall time until the `with_*` methods set them.
    pub fn new(optimizer: impl Into<String>, best_x: Vec<f64>, best: Fitness) -> Self {
        OptimizationResult {
            optimizer: optimizer.into(),
            best_x,
            best,
            evaluations: 0,
            iterations: 0,
            history: Vec::new(),
            seed: 0,
            wall_time_s: 0.0,
            interrupted: false,
            lower_bound: None,
        }
    }

    /// The same result with `evaluations` evaluations spent in `iterations` iterations.
    pub fn with_counts(mut self, evaluations: usize, iterations: usize) -> Self {
        self.evaluations = evaluations;
        self.iterations = iterations;
        self
    }

    /// The same result with its convergence history.
    pub fn with_history(mut self, history: Vec<HistoryPoint>) -> Self {
        self.history = history;
        self
    }

    /// The same result with its seed.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The same result with its wall time, seconds.
    pub fn with_wall_time_s(mut self, wall_time_s: f64) -> Self {
        self.wall_time_s = wall_time_s;
        self
    }

    /// The same result marked as stopped early by an observer (or not).
    pub fn with_interrupted(mut self, interrupted: bool) -> Self {
        self.interrupted = interrupted;
        self
    }

    /// The same result with the method's lower bound of the best value (or none).
    pub fn with_lower_bound(mut self, lower_bound: Option<LowerBound>) -> Self {
        self.lower_bound = lower_bound;
        self
    }
}

/// A search method over a [`SearchSpace`], as the planner calls it. Every
/// [`Solver`] is one (run by the [`Executor`]); nothing here needs serde, so a method written for
/// code alone implements [`Solver`] (or this trait) and is passed to
/// [`Planner::plan`](crate::planner::Planner::plan) directly (see
/// `examples/custom_optimizer.rs`).
pub trait Minimizer: Send + Sync + std::fmt::Debug {
    /// Short name, e.g. `pso`.
    fn name(&self) -> String;

    /// Checks the settings and the budget without running: everything a run would refuse
    /// before its first evaluation, so that a scenario is refused when it is read
    /// (`reform check`) exactly as when it is planned. The planner calls it before every run.
    /// The default checks the budget alone ([`Budget::validate`]); a [`Solver`] answers with
    /// [`Solver::validate`].
    ///
    /// # Errors
    /// [`CoreError`] naming the bad setting (`optimizer.<setting>`) or the budget, with the
    /// value.
    fn validate(&self, budget: Budget) -> Result<(), CoreError> {
        budget.validate()
    }

    /// Minimises `objective` over `space` within `budget`, telling `observer` after the
    /// initialisation and after each iteration (it may stop the run: the result is then the
    /// best so far, marked `interrupted`). Every random choice derives from `seed`, so the same
    /// seed gives the same result whatever the number of threads.
    ///
    /// # Errors
    /// [`CoreError`] when the space does not match the objective's dimension or a setting is
    /// invalid.
    fn minimize_observed(
        &self,
        objective: &dyn Objective,
        space: &SearchSpace,
        budget: Budget,
        seed: u64,
        observer: &mut dyn Observer,
    ) -> Result<OptimizationResult, CoreError>;

    /// [`Minimizer::minimize_observed`] with no observer.
    ///
    /// # Errors
    /// As [`Minimizer::minimize_observed`].
    fn minimize(
        &self,
        objective: &dyn Objective,
        space: &SearchSpace,
        budget: Budget,
        seed: u64,
    ) -> Result<OptimizationResult, CoreError> {
        self.minimize_observed(objective, space, budget, seed, &mut NoObserver)
    }
}

impl<S: Solver> Minimizer for S {
    fn name(&self) -> String {
        Solver::name(self)
    }

    fn validate(&self, budget: Budget) -> Result<(), CoreError> {
        Solver::validate(self, budget)
    }

    fn minimize_observed(
        &self,
        objective: &dyn Objective,
        space: &SearchSpace,
        budget: Budget,
        seed: u64,
        observer: &mut dyn Observer,
    ) -> Result<OptimizationResult, CoreError> {
        Executor::new(self, objective, space, budget, seed)
            .observer(observer)
            .run()
    }
}

/// A [`Minimizer`] that scenario files can name: registered with typetag under `type = "..."`,
/// with its settings as the other keys. Registering is one line per method,
/// `#[typetag::serde(name = "pso")] impl Optimizer for Pso {}`; the work is in [`Minimizer`].
#[typetag::serde(tag = "type")]
pub trait Optimizer: Minimizer {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn feasible_beats_infeasible() {
        let f = Fitness::feasible(1e9);
        let g = Fitness {
            value: 1.0,
            violation: 1e-9,
            tie_break: 0.0,
        };
        assert!(f.better_than(&g));
        assert!(!g.better_than(&f));
    }

    #[test]
    fn project_wraps_periodic_and_clamps_others() {
        let s = SearchSpace::new(vec![0.0, 1.0], vec![10.0, 2.0], vec![true, false]).unwrap();
        let mut x = [12.5, 3.0];
        s.project(&mut x);
        assert!((x[0] - 2.5).abs() < 1e-12);
        assert_eq!(x[1], 2.0);
        assert!((s.displacement(0, 9.0, 1.0) - 2.0).abs() < 1e-12);
    }
}
