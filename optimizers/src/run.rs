//! What every optimiser run shares: the checks of the objective against its search space, the
//! seeded random generator, uniform sampling in the box, and the mapping of argmin's stop.

use crate::argmin_cost::is_budget_stop;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_core::optimizer::{Objective, SearchSpace};
use reform_core::CoreError;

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

/// Checks that a count setting is at least `min`.
///
/// # Errors
/// [`CoreError::InvalidParameter`] naming `field` when `value < min`.
pub fn check_at_least(field: &str, value: usize, min: usize) -> Result<usize, CoreError> {
    if value < min {
        Err(CoreError::invalid(field, value, format!("must be >= {min}")))
    } else {
        Ok(value)
    }
}

/// The random generator of a run: ChaCha8 seeded with `seed`.
pub fn rng_of(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A point drawn uniformly in the box.
pub fn random_point(space: &SearchSpace, rng: &mut impl Rng) -> Vec<f64> {
    space
        .lower
        .iter()
        .zip(&space.upper)
        .map(|(&lo, &hi)| if hi > lo { rng.random_range(lo..hi) } else { lo })
        .collect()
}

/// Maps the end of an argmin run: `Ok(Some(iterations))` when the solver stopped by itself,
/// `Ok(None)` when the evaluation budget stopped it (a normal end), an error otherwise.
///
/// # Errors
/// [`CoreError::InvalidParameter`] naming the optimiser when argmin failed for another reason
/// (for example a setting argmin rejects).
pub fn argmin_outcome(
    name: &str,
    outcome: Result<u64, argmin::core::Error>,
) -> Result<Option<u64>, CoreError> {
    match outcome {
        Ok(iterations) => Ok(Some(iterations)),
        Err(e) if is_budget_stop(&e) => Ok(None),
        Err(e) => Err(CoreError::invalid(
            format!("optimizer.{name}"),
            name,
            e.to_string(),
        )),
    }
}
