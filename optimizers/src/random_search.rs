//! Seeded uniform random search: a reference that needs no tuning. Every evaluation is a point
//! drawn uniformly in the box; one iteration is one evaluation.

use crate::counted::CountedObjective;
use crate::run::{check_space, random_point, rng_of};
use reform_core::optimizer::{Budget, Objective, OptimizationResult, Optimizer, SearchSpace};
use reform_core::CoreError;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Uniform random search (no settings).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomSearch {}

/// The name under which this optimiser is registered.
pub const NAME: &str = "random_search";

#[typetag::serde(name = "random_search")]
impl Optimizer for RandomSearch {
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
        let n = match budget {
            Budget::Evaluations(n) | Budget::Iterations(n) => n,
        };
        let counted = CountedObjective::new(objective, Some(n));
        let mut rng = rng_of(seed);
        for _ in 0..n {
            let x = random_point(space, &mut rng);
            let best = counted.best().map(|(_, f)| f);
            // Only a point that beats the best matters: the objective may skip the rest of its
            // work once it proves it does not (still one counted evaluation).
            if counted.try_evaluate_against(&x, best.as_ref()).is_none() {
                break;
            }
        }
        let fallback = space.lower.clone();
        Ok(counted.finish(NAME, counted.evaluations(), seed, started, fallback))
    }
}
