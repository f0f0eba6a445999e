//! Seeded uniform random search: a reference that needs no tuning. Every evaluation is a point
//! drawn uniformly in the box; one iteration is one evaluation.

use crate::run::{random_point, rng_of};
use rand_chacha::ChaCha8Rng;
use reform_core::executor::{Run, Solver, Step};
use reform_core::optimizer::{Budget, Optimizer};
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// Uniform random search (no settings).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomSearch {}

/// The name under which this optimiser is registered.
pub const NAME: &str = "random_search";

#[typetag::serde(name = "random_search")]
impl Optimizer for RandomSearch {}

impl Solver for RandomSearch {
    type State = ChaCha8Rng;

    fn name(&self) -> String {
        NAME.into()
    }

    /// `n` evaluations under either budget.
    fn evaluation_cap(&self, budget: Budget) -> Option<usize> {
        match budget {
            Budget::Evaluations(n) | Budget::Iterations(n) => Some(n),
        }
    }

    fn init(&self, run: &Run<'_>) -> Result<ChaCha8Rng, CoreError> {
        Ok(rng_of(run.seed()))
    }

    fn next_iter(&self, run: &Run<'_>, rng: &mut ChaCha8Rng) -> Result<Step, CoreError> {
        let x = random_point(run.space(), rng);
        let best = run.best().map(|(_, f)| f);
        // Only a point that beats the best matters: the objective may skip the rest of its
        // work once it proves it does not (still one counted evaluation).
        Ok(match run.evaluate_against(&x, best.as_ref()) {
            Some(_) => Step::Continue,
            None => Step::Done,
        })
    }
}
