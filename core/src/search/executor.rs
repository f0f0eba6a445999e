//! One run loop for every optimiser, as argmin's `Executor`: a [`Solver`] says how to start
//! ([`Solver::init`]) and how to do one iteration ([`Solver::next_iter`]); the [`Executor`]
//! owns everything else: the check of the space against the objective, the counting of every
//! evaluation ([`Run`], through [`CountedObjective`]), the budget, the history, the time, the
//! seed, the observers (progress, Ctrl-C, logs) and the result.
//!
//! A solver never sees the objective itself, only the [`Run`]: evaluations it does not ask the
//! run for cannot happen, and those beyond the budget are refused, so the reported count is the
//! executor's, not the solver's.
//!
//! ```
//! use reform_core::executor::{Executor, Run, Solver, Step};
//! use reform_core::optimizer::{Budget, Fitness, Objective, SearchSpace};
//! use reform_core::CoreError;
//!
//! /// Walks the first variable from its lower bound in steps of 0.1.
//! #[derive(Debug)]
//! struct Walk;
//! impl Solver for Walk {
//!     type State = f64;
//!     fn name(&self) -> String {
//!         "walk".into()
//!     }
//!     fn init(&self, run: &Run<'_>) -> Result<f64, CoreError> {
//!         Ok(run.space().lower[0])
//!     }
//!     fn next_iter(&self, run: &Run<'_>, x: &mut f64) -> Result<Step, CoreError> {
//!         run.evaluate(&[*x]);
//!         *x += 0.1;
//!         Ok(if *x > run.space().upper[0] { Step::Done } else { Step::Continue })
//!     }
//! }
//!
//! struct Bowl;
//! impl Objective for Bowl {
//!     fn dimension(&self) -> usize {
//!         1
//!     }
//!     fn evaluate(&self, x: &[f64]) -> Fitness {
//!         Fitness::feasible((x[0] - 0.3).powi(2))
//!     }
//! }
//!
//! let space = SearchSpace::new(vec![0.0], vec![1.0], vec![false])?;
//! let r = Executor::new(&Walk, &Bowl, &space, Budget::Evaluations(5), 1).run()?;
//! assert_eq!(r.evaluations, 5); // counted by the executor, stopped by the budget
//! assert!((r.best_x[0] - 0.3).abs() < 1e-9);
//! # Ok::<(), CoreError>(())
//! ```

pub use crate::counted::{CountedObjective, EXHAUSTED};
use crate::error::CoreError;
use crate::observer::{NoObserver, Observer, Progress};
use crate::optimizer::{
    BoundKind, Budget, Fitness, HistoryPoint, LowerBound, Objective, OptimizationResult, SearchSpace,
};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// What one call of [`Solver::next_iter`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// An iteration was done; the solver can do more.
    Continue,
    /// The solver has finished (converged, or nothing left to try); this call did no
    /// iteration.
    Done,
}

/// A search method as the [`Executor`] runs it: a starting state and one iteration at a time.
/// Every `Solver` is a [`Minimizer`](crate::optimizer::Minimizer), so it plans directly.
pub trait Solver: Send + Sync + std::fmt::Debug {
    /// What the method carries from one iteration to the next (a swarm, a simplex, a grid
    /// index).
    type State: Send;

    /// Short name, e.g. `pso`.
    fn name(&self) -> String;

    /// The evaluations the executor allows under `budget`. The default caps
    /// `Budget::Evaluations(n)` at `n` and leaves `Budget::Iterations` uncapped.
    fn evaluation_cap(&self, budget: Budget) -> Option<usize> {
        match budget {
            Budget::Evaluations(n) => Some(n),
            Budget::Iterations(_) => None,
        }
    }

    /// The iterations the executor allows under `budget`. The default allows `k` for
    /// `Budget::Iterations(k)` and leaves `Budget::Evaluations` to the evaluation cap; a method
    /// whose iteration budget means something else (grid points per variable, iterations per
    /// restart) returns `None` and ends itself with [`Step::Done`].
    fn iteration_limit(&self, budget: Budget) -> Option<usize> {
        match budget {
            Budget::Iterations(k) => Some(k),
            Budget::Evaluations(_) => None,
        }
    }

    /// Checks the settings and the budget without running (what [`Solver::init`] would
    /// refuse before its first evaluation); [`crate::optimizer::Minimizer::validate`] of a
    /// solver. The default checks the budget alone (`Budget::validate`).
    ///
    /// # Errors
    /// [`CoreError`] naming the bad setting (`optimizer.<setting>`) or the budget.
    fn validate(&self, budget: Budget) -> Result<(), CoreError> {
        budget.validate()
    }

    /// Checks the settings against the run and builds the starting state; may evaluate (an
    /// initial population).
    ///
    /// # Errors
    /// [`CoreError`] naming a setting that is invalid, or the budget when it cannot be used.
    fn init(&self, run: &Run<'_>) -> Result<Self::State, CoreError>;

    /// One iteration from `state`.
    ///
    /// # Errors
    /// [`CoreError`] when the method fails (not when the budget ends: evaluations are then
    /// refused, and the solver returns [`Step::Done`] or carries on with what it has).
    fn next_iter(&self, run: &Run<'_>, state: &mut Self::State) -> Result<Step, CoreError>;

    /// A lower bound of the objective over the whole space from the final `state`, and
    /// whether it is proven ([`BoundKind`]), when the method gives one; the executor puts it
    /// into the result with its gap to the best value ([`LowerBound`]). The default: none.
    fn lower_bound(&self, _state: &Self::State) -> Option<(f64, BoundKind)> {
        None
    }

    /// Runs the whole loop `f`; the default calls it in place. A method that evaluates in
    /// parallel may run it inside its thread pool (the particle swarm runs it on a rayon
    /// worker, so that each iteration's parallel step does not wake the pool from outside).
    fn within<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        f()
    }
}

/// Checks that `space` is valid and matches the objective's dimension.
///
/// # Errors
/// [`CoreError::Dimension`] when the dimensions differ, or the error of
/// [`SearchSpace::validate`].
pub fn check_space(objective: &(impl Objective + ?Sized), space: &SearchSpace) -> Result<(), CoreError> {
    space.validate()?;
    if space.dimension() != objective.dimension() {
        return Err(CoreError::Dimension {
            field: "search_space".into(),
            expected: objective.dimension(),
            got: space.dimension(),
        });
    }
    Ok(())
}

/// What a solver works with during a run: the counted objective, the space, the budget and
/// the seed. `Sync`, so that a population can be evaluated in parallel.
pub struct Run<'a> {
    counted: CountedObjective<'a, dyn Objective + 'a>,
    space: &'a SearchSpace,
    budget: Budget,
    seed: u64,
    cap: Option<usize>,
    /// Partial evaluations charged by [`Run::charge_partial`], and how many make one.
    partial: AtomicUsize,
    per_evaluation: AtomicUsize,
}

impl std::fmt::Debug for Run<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Run")
            .field("budget", &self.budget)
            .field("seed", &self.seed)
            .field("evaluations", &self.evaluations())
            .finish_non_exhaustive()
    }
}

impl<'a> Run<'a> {
    fn new(
        objective: &'a dyn Objective,
        space: &'a SearchSpace,
        budget: Budget,
        seed: u64,
        cap: Option<usize>,
    ) -> Self {
        Run {
            counted: CountedObjective::new(objective, cap),
            space,
            budget,
            seed,
            cap,
            partial: AtomicUsize::new(0),
            per_evaluation: AtomicUsize::new(1),
        }
    }

    /// The search space.
    pub fn space(&self) -> &SearchSpace {
        self.space
    }

    /// The run's budget.
    pub fn budget(&self) -> Budget {
        self.budget
    }

    /// The run's seed: every random choice of the solver derives from it.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Number of decision variables.
    pub fn dimension(&self) -> usize {
        self.space.dimension()
    }

    /// Evaluates `x` (inside the space) if the budget allows; `None` once it is spent.
    pub fn evaluate(&self, x: &[f64]) -> Option<Fitness> {
        if self.partial_exhausted() {
            return None;
        }
        self.counted.try_evaluate(x)
    }

    /// Evaluates `x` where only a result better than `bound` matters (see
    /// [`Objective::evaluate_against`]): `None` once the budget is spent, `Some(None)` when the
    /// objective proved `x` no better (still one counted evaluation).
    pub fn evaluate_against(&self, x: &[f64], bound: Option<&Fitness>) -> Option<Option<Fitness>> {
        if self.partial_exhausted() {
            return None;
        }
        self.counted.try_evaluate_against(x, bound)
    }

    /// The counted objective itself, for a method that needs an [`Objective`] (an argmin cost
    /// function): its evaluations are counted like those of [`Run::evaluate`], and beyond the
    /// budget it returns [`EXHAUSTED`].
    pub fn objective(&self) -> &CountedObjective<'a, dyn Objective + 'a> {
        &self.counted
    }

    /// Charges one part of an evaluation, `per_evaluation` parts making one, for inner work
    /// the executor cannot see (the structured solver's single-vehicle Dubins computations,
    /// `n` of which make one evaluation of `n` vehicles).
    pub fn charge_partial(&self, per_evaluation: usize) {
        self.per_evaluation.store(per_evaluation.max(1), Ordering::SeqCst);
        self.partial.fetch_add(1, Ordering::SeqCst);
    }

    /// Evaluations counted so far: full ones, plus the charged parts rounded up.
    pub fn evaluations(&self) -> usize {
        let per = self.per_evaluation.load(Ordering::SeqCst);
        self.counted.evaluations() + self.partial.load(Ordering::SeqCst).div_ceil(per)
    }

    fn partial_exhausted(&self) -> bool {
        self.partial.load(Ordering::SeqCst) > 0 && self.exhausted()
    }

    /// Whether the budget is spent: the next evaluation would be refused.
    pub fn exhausted(&self) -> bool {
        self.counted.exhausted() || self.cap.is_some_and(|c| self.evaluations() >= c)
    }

    /// Evaluations still allowed (`usize::MAX` without a cap).
    pub fn remaining(&self) -> usize {
        if self.partial.load(Ordering::SeqCst) == 0 {
            return self.counted.remaining();
        }
        self.cap
            .map_or(usize::MAX, |c| c.saturating_sub(self.evaluations()))
    }

    /// The best point and fitness evaluated so far (ties broken towards the lexicographically
    /// smaller point, so the answer does not depend on the order of parallel evaluations).
    pub fn best(&self) -> Option<(Vec<f64>, Fitness)> {
        self.counted.best()
    }
}

/// Runs a [`Solver`] on an objective over a space within a budget, seeded, observed.
pub struct Executor<'a, S: Solver> {
    solver: &'a S,
    objective: &'a dyn Objective,
    space: &'a SearchSpace,
    budget: Budget,
    seed: u64,
    observer: Option<&'a mut dyn Observer>,
}

impl<S: Solver> std::fmt::Debug for Executor<'_, S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Executor")
            .field("solver", self.solver)
            .field("budget", &self.budget)
            .field("seed", &self.seed)
            .finish_non_exhaustive()
    }
}

impl<'a, S: Solver> Executor<'a, S> {
    /// A run of `solver` minimising `objective` over `space` within `budget`, seeded by
    /// `seed`, with no observer.
    pub fn new(
        solver: &'a S,
        objective: &'a dyn Objective,
        space: &'a SearchSpace,
        budget: Budget,
        seed: u64,
    ) -> Self {
        Executor {
            solver,
            objective,
            space,
            budget,
            seed,
            observer: None,
        }
    }

    /// The same run told `observer` after the initialisation and after each iteration.
    pub fn observer(mut self, observer: &'a mut dyn Observer) -> Self {
        self.observer = Some(observer);
        self
    }

    /// Runs: checks the space, initialises the solver, then iterates until the solver is done,
    /// the budget is spent or an observer stops the run; returns the best point evaluated,
    /// with the executor's counts, the history of improvements and the wall time.
    ///
    /// # Errors
    /// [`CoreError`] when the space does not match the objective, or the solver's error.
    pub fn run(self) -> Result<OptimizationResult, CoreError> {
        let Executor {
            solver,
            objective,
            space,
            budget,
            seed,
            observer,
        } = self;
        check_space(objective, space)?;
        let started = Instant::now();
        let mut none = NoObserver;
        let observer: &mut dyn Observer = match observer {
            Some(o) => o,
            None => &mut none,
        };
        solver.within(move || {
            let name = solver.name();
            let run = Run::new(objective, space, budget, seed, solver.evaluation_cap(budget));
            let limit = solver.iteration_limit(budget);
            let mut state = solver.init(&run)?;
            let mut history: Vec<HistoryPoint> = Vec::new();
            let mut iterations = 0;
            let mut interrupted = false;
            // One history point each time the best improved, at iteration granularity: the
            // same for the same seed whatever the order of parallel evaluations.
            let record = |history: &mut Vec<HistoryPoint>, iteration: usize| {
                let best = run.best().map(|(_, f)| f);
                if let Some(f) = best {
                    if history.last().is_none_or(|h| f.better_than(&h.best)) {
                        history.push(HistoryPoint {
                            iteration,
                            evaluations: run.evaluations(),
                            best: f,
                        });
                    }
                }
                best
            };
            loop {
                let best = record(&mut history, iterations);
                let progress = Progress {
                    optimizer: &name,
                    iteration: iterations,
                    evaluations: run.evaluations(),
                    budget,
                    best,
                    elapsed_s: started.elapsed().as_secs_f64(),
                };
                if observer.observe(&progress).is_break() {
                    interrupted = true;
                    break;
                }
                if run.exhausted() || limit.is_some_and(|k| iterations >= k) {
                    break;
                }
                match solver.next_iter(&run, &mut state)? {
                    Step::Continue => iterations += 1,
                    Step::Done => break,
                }
            }
            // What a last, partial iteration (cut by the budget) found.
            record(&mut history, iterations);
            let (best_x, best) = run.best().unwrap_or_else(|| (space.lower.clone(), EXHAUSTED));
            // The solver's bound, never above the best feasible value found (to rounding).
            let best_value = (best.is_feasible() && best.value.is_finite()).then_some(best.value);
            let lower_bound = solver
                .lower_bound(&state)
                .filter(|(b, _)| b.is_finite())
                .map(|(b, kind)| LowerBound::new(best_value.map_or(b, |t| b.min(t)), kind, best_value));
            Ok(OptimizationResult::new(name, best_x, best)
                .with_counts(run.evaluations(), iterations)
                .with_history(history)
                .with_seed(seed)
                .with_wall_time_s(started.elapsed().as_secs_f64())
                .with_interrupted(interrupted)
                .with_lower_bound(lower_bound))
        })
    }
}
