//! argmin's simulated annealing (`argmin::solver::simulatedannealing::SimulatedAnnealing`,
//! Ingber's fast schedule `t_k = t_0 / k`) behind our [`Optimizer`] trait.
//!
//! The move (argmin's `Anneal`) perturbs every variable by a normal step whose width is a
//! fraction of the variable's range times `sqrt(t / t_0)`, the temperature shrinking the
//! neighbourhood as the run cools; the moved point is projected into the box, periodic
//! variables wrapping (see [`ArgminCost`]). One iteration costs one evaluation.

use crate::argmin_cost::ArgminCost;
use crate::argmin_step::ArgminStep;
use crate::run::{random_point, rng_of};
use argmin::core::{CostFunction, Error, IterState, State};
use argmin::solver::simulatedannealing::{Anneal, SimulatedAnnealing as ArgminSa};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use reform_core::executor::{Run, Solver, Step};
use reform_core::optimizer::{Budget, Objective, Optimizer};
use reform_core::CoreError;
use serde::{Deserialize, Serialize};
use std::sync::Mutex;

/// Default initial temperature, in units of the objective (seconds of forming time for the
/// planner): a few seconds of worse T are accepted early, none late.
pub const DEFAULT_INITIAL_TEMPERATURE: f64 = 5.0;

/// Default largest step, as a fraction of each variable's range (at `t = t_0`).
pub const DEFAULT_STEP_FRACTION: f64 = 0.2;

/// Smallest step factor: the fast schedule cools as `1/k`, which would freeze the move
/// entirely; a floor of 1e-3 of the largest step keeps refining near the end.
pub const MIN_STEP_FACTOR: f64 = 1e-3;

/// Settings of the simulated annealing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimulatedAnnealing {
    /// Initial temperature `t_0`, in units of the objective.
    pub initial_temperature: f64,
    /// Largest step as a fraction of each variable's range.
    pub step_fraction: f64,
}

impl Default for SimulatedAnnealing {
    fn default() -> Self {
        SimulatedAnnealing {
            initial_temperature: DEFAULT_INITIAL_TEMPERATURE,
            step_fraction: DEFAULT_STEP_FRACTION,
        }
    }
}

/// The name under which this optimiser is registered.
pub const NAME: &str = "simulated_annealing";

/// The argmin problem of simulated annealing: our cost plus the seeded move.
struct Annealed<'c, 'o, O: Objective + ?Sized> {
    cost: ArgminCost<'c, 'o, O>,
    rng: &'c Mutex<ChaCha8Rng>,
    initial_temperature: f64,
    step_fraction: f64,
}

impl<O: Objective + ?Sized> CostFunction for Annealed<'_, '_, O> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<Self::Output, Error> {
        self.cost.cost(x)
    }
}

impl<O: Objective + ?Sized> Anneal for Annealed<'_, '_, O> {
    type Param = Vec<f64>;
    type Output = Vec<f64>;
    type Float = f64;

    fn anneal(&self, x: &Self::Param, temperature: f64) -> Result<Self::Output, Error> {
        // sqrt: the fast schedule cools as 1/k; the step then shrinks as 1/sqrt(k), which keeps
        // exploring through a few thousand iterations instead of freezing after a hundred.
        let factor = (temperature / self.initial_temperature)
            .sqrt()
            .clamp(MIN_STEP_FACTOR, 1.0);
        let space = self.cost.space();
        let mut rng = self.rng.lock().unwrap_or_else(|e| e.into_inner());
        let mut y = x.clone();
        for (i, yi) in y.iter_mut().enumerate() {
            let width = space.upper[i] - space.lower[i];
            // Standard normal by Box-Muller from two uniforms of the seeded generator.
            let u1: f64 = rng.random_range(f64::EPSILON..1.0);
            let u2: f64 = rng.random();
            let z = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            *yi += z * self.step_fraction * width * factor;
        }
        Ok(self.cost.projected(&y))
    }
}

/// argmin's annealing state: the point, no gradient, Hessian or Jacobian, a cost.
type SaState = IterState<Vec<f64>, (), (), (), (), f64>;

/// The annealing between iterations: argmin's solver and state, and the move generator.
#[derive(Debug)]
pub struct Annealing {
    step: ArgminStep<ArgminSa<f64, ChaCha8Rng>, SaState>,
    rng: Mutex<ChaCha8Rng>,
}

impl SimulatedAnnealing {
    fn problem<'c, 'o>(
        &self,
        run: &'c Run<'o>,
        rng: &'c Mutex<ChaCha8Rng>,
    ) -> Annealed<'c, 'o, dyn Objective + 'o> {
        Annealed {
            cost: ArgminCost::new(run.objective(), run.space()),
            rng,
            initial_temperature: self.initial_temperature,
            step_fraction: self.step_fraction,
        }
    }
}

#[typetag::serde(name = "simulated_annealing")]
impl Optimizer for SimulatedAnnealing {}

impl Solver for SimulatedAnnealing {
    type State = Annealing;

    fn name(&self) -> String {
        NAME.into()
    }

    fn validate(&self, budget: Budget) -> Result<(), CoreError> {
        budget.validate()?;
        for (field, v) in [
            ("optimizer.initial_temperature", self.initial_temperature),
            ("optimizer.step_fraction", self.step_fraction),
        ] {
            CoreError::check_positive(field, v)?;
        }
        Ok(())
    }

    fn init(&self, run: &Run<'_>) -> Result<Annealing, CoreError> {
        Solver::validate(self, run.budget())?;
        let max_iters = match run.budget() {
            Budget::Evaluations(n) => n.saturating_sub(1) as u64,
            Budget::Iterations(k) => k as u64,
        };
        let mut rng = rng_of(run.seed());
        let x0 = random_point(run.space(), &mut rng);
        let solver = ArgminSa::new_with_rng(self.initial_temperature, rng_of(run.seed() ^ SOLVER_STREAM))
            .map_err(|e| {
                CoreError::invalid(
                    "optimizer.initial_temperature",
                    self.initial_temperature,
                    e.to_string(),
                )
            })?;
        let rng = Mutex::new(rng);
        let state = IterState::new().param(x0).max_iters(max_iters);
        let step = ArgminStep::init(NAME, solver, state, self.problem(run, &rng))?;
        Ok(Annealing { step, rng })
    }

    fn next_iter(&self, run: &Run<'_>, a: &mut Annealing) -> Result<Step, CoreError> {
        let problem = self.problem(run, &a.rng);
        a.step.step(NAME, problem)
    }
}

/// Mixed into the seed for argmin's acceptance generator, so that it draws a stream
/// independent of the move generator's.
const SOLVER_STREAM: u64 = 0x5A5A_1234_9E37_79B9;
