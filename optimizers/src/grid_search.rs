//! Full-factorial grid search: a reference that needs no tuning, and the "best known" value
//! for small cases given a large budget.
//!
//! With `m` points per variable the grid has `m^d` points; `Budget::Evaluations(n)` takes the
//! largest `m` with `m^d <= n` (so it may spend less than `n`), `Budget::Iterations(m)` takes
//! `m` directly. A bounded variable gets `m` points from `lower` to `upper` inclusive (its
//! midpoint when `m = 1`); a periodic one gets `m` points spaced by `range / m` from `lower`,
//! `upper` being the same point as `lower`.

use reform_core::executor::{Run, Solver, Step};
use reform_core::optimizer::{Budget, Optimizer, SearchSpace};
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// Grid search (no settings).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSearch {}

/// The name under which this optimiser is registered.
pub const NAME: &str = "grid_search";

/// The largest `m >= 1` with `m^d <= n` (1 when `n < 1`).
pub fn points_per_variable(n: usize, d: usize) -> usize {
    if d == 0 {
        return 1;
    }
    let mut m = ((n.max(1) as f64).powf(1.0 / d as f64).floor() as usize).max(1);
    // Correct the floating-point root in both directions.
    while m > 1 && (m as u128).checked_pow(d as u32).is_none_or(|p| p > n as u128) {
        m -= 1;
    }
    while ((m + 1) as u128)
        .checked_pow(d as u32)
        .is_some_and(|p| p <= n as u128)
    {
        m += 1;
    }
    m
}

/// The `j`-th of `m` grid values of variable `i`.
pub fn grid_value(space: &SearchSpace, i: usize, j: usize, m: usize) -> f64 {
    let (lo, hi) = (space.lower[i], space.upper[i]);
    if space.periodic[i] {
        lo + (hi - lo) * j as f64 / m as f64
    } else if m == 1 {
        0.5 * (lo + hi)
    } else {
        lo + (hi - lo) * j as f64 / (m - 1) as f64
    }
}

/// Where the sweep is: points per variable and the odometer of the next point (`None` once
/// the whole grid is done).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Sweep {
    points: usize,
    index: Option<Vec<usize>>,
}

#[typetag::serde(name = "grid_search")]
impl Optimizer for GridSearch {}

impl Solver for GridSearch {
    type State = Sweep;

    fn name(&self) -> String {
        NAME.into()
    }

    /// `Budget::Iterations(m)` is `m` points per variable: the sweep ends itself.
    fn iteration_limit(&self, _budget: Budget) -> Option<usize> {
        None
    }

    fn init(&self, run: &Run<'_>) -> Result<Sweep, CoreError> {
        let d = run.dimension();
        let points = match run.budget() {
            Budget::Evaluations(n) => points_per_variable(n, d),
            Budget::Iterations(m) => m.max(1),
        };
        Ok(Sweep {
            points,
            index: Some(vec![0; d]),
        })
    }

    /// Evaluates one grid point, then moves the odometer to the next.
    fn next_iter(&self, run: &Run<'_>, sweep: &mut Sweep) -> Result<Step, CoreError> {
        let m = sweep.points;
        let Some(index) = &mut sweep.index else {
            return Ok(Step::Done);
        };
        let space = run.space();
        let x: Vec<f64> = (0..index.len())
            .map(|i| grid_value(space, i, index[i], m))
            .collect();
        let best = run.best().map(|(_, f)| f);
        if run.evaluate_against(&x, best.as_ref()).is_none() {
            return Ok(Step::Done);
        }
        // Odometer step over the m^d grid.
        for digit in index.iter_mut() {
            *digit += 1;
            if *digit < m {
                return Ok(Step::Continue);
            }
            *digit = 0;
        }
        sweep.index = None;
        Ok(Step::Continue)
    }
}
