//! What the solvers share: the check of a count setting, the seeded random generator and
//! uniform sampling in the box. (The check of the space against the objective is the
//! executor's: [`check_space`].)

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
pub use reform_core::executor::check_space;
use reform_core::optimizer::SearchSpace;
use reform_core::CoreError;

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
