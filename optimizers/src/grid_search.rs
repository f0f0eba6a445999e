//! Full-factorial grid search: a reference that needs no tuning, and the "best known" value
//! for small cases given a large budget.
//!
//! With `m` points per variable the grid has `m^d` points; `Budget::Evaluations(n)` takes the
//! largest `m` with `m^d <= n` (so it may spend less than `n`), `Budget::Iterations(m)` takes
//! `m` directly. A bounded variable gets `m` points from `lower` to `upper` inclusive (its
//! midpoint when `m = 1`); a periodic one gets `m` points spaced by `range / m` from `lower`,
//! `upper` being the same point as `lower`.

use crate::counted::CountedObjective;
use crate::run::check_space;
use reform_core::optimizer::{Budget, Objective, OptimizationResult, Optimizer, SearchSpace};
use reform_core::CoreError;
use serde::{Deserialize, Serialize};
use std::time::Instant;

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

#[typetag::serde(name = "grid_search")]
impl Optimizer for GridSearch {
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
        let started = Instant::now();
        let d = space.dimension();
        let (m, cap) = match budget {
            Budget::Evaluations(n) => (points_per_variable(n, d), Some(n)),
            Budget::Iterations(m) => (m.max(1), None),
        };
        let counted = CountedObjective::new(objective, cap);
        let mut index = vec![0usize; d];
        let mut x = vec![0.0; d];
        'grid: loop {
            for i in 0..d {
                x[i] = grid_value(space, i, index[i], m);
            }
            let best = counted.best().map(|(_, f)| f);
            if counted.try_evaluate_against(&x, best.as_ref()).is_none() {
                break;
            }
            // Odometer step over the m^d grid.
            for digit in index.iter_mut() {
                *digit += 1;
                if *digit < m {
                    continue 'grid;
                }
                *digit = 0;
            }
            break;
        }
        let fallback = space.lower.clone();
        Ok(counted.finish(NAME, counted.evaluations(), seed, started, fallback))
    }
}
