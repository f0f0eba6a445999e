//! argmin's particle swarm (`argmin::solver::particleswarm::ParticleSwarm`, Clerc and
//! Kennedy's constriction weights by default) behind our [`Optimizer`] trait: a comparator for
//! the paper's PSO (docs/model.md (14), (15)).
//!
//! argmin clamps particles to its bounds; a periodic variable gets a box one period wider on
//! each side, and the cost wraps it back (see [`ArgminCost`]), so the swarm moves freely
//! across the wrap.

use crate::argmin_cost::ArgminCost;
use crate::argmin_step::ArgminStep;
use crate::run::rng_of;
use argmin::core::{PopulationState, State};
use argmin::solver::particleswarm::{Particle, ParticleSwarm};
use rand_chacha::ChaCha8Rng;
use reform_core::executor::{Run, Solver, Step};
use reform_core::limits::{self, MAX_PARTICLES};
use reform_core::optimizer::{Budget, Optimizer};
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// Default swarm size: the paper's order of magnitude and argmin's examples (30 to 40).
pub const DEFAULT_PARTICLES: usize = 30;

/// Settings of the argmin particle swarm. Each evaluation-budget unit is one particle
/// evaluation; one iteration costs `particles` evaluations, the initial swarm as much.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ArgminPso {
    /// Number of particles.
    pub particles: usize,
    /// Inertia weight; `None` keeps argmin's `1 / (2 ln 2)`.
    pub inertia: Option<f64>,
    /// Cognitive factor; `None` keeps argmin's `0.5 + ln 2`.
    pub cognitive: Option<f64>,
    /// Social factor; `None` keeps argmin's `0.5 + ln 2`.
    pub social: Option<f64>,
}

impl Default for ArgminPso {
    fn default() -> Self {
        ArgminPso {
            particles: DEFAULT_PARTICLES,
            inertia: None,
            cognitive: None,
            social: None,
        }
    }
}

/// The name under which this optimiser is registered.
pub const NAME: &str = "argmin_pso";

/// The argmin swarm between iterations.
type Swarm =
    ArgminStep<ParticleSwarm<Vec<f64>, f64, ChaCha8Rng>, PopulationState<Particle<Vec<f64>, f64>, f64>>;

#[typetag::serde(name = "argmin_pso")]
impl Optimizer for ArgminPso {}

impl Solver for ArgminPso {
    type State = Swarm;

    fn name(&self) -> String {
        NAME.into()
    }

    fn validate(&self, budget: Budget) -> Result<(), CoreError> {
        budget.validate()?;
        limits::check_count("optimizer.particles", self.particles, 1, MAX_PARTICLES)?;
        Ok(())
    }

    fn init(&self, run: &Run<'_>) -> Result<Swarm, CoreError> {
        let particles = limits::check_count("optimizer.particles", self.particles, 1, MAX_PARTICLES)?;
        let space = run.space();
        let max_iters = match run.budget() {
            Budget::Evaluations(n) => (n.saturating_sub(particles) / particles) as u64,
            Budget::Iterations(k) => k as u64,
        };
        let (mut lo, mut hi) = (space.lower.clone(), space.upper.clone());
        for i in 0..space.dimension() {
            if space.periodic[i] {
                let w = space.upper[i] - space.lower[i];
                lo[i] -= w;
                hi[i] += w;
            }
        }
        let mut solver: ParticleSwarm<Vec<f64>, f64, _> =
            ParticleSwarm::new((lo, hi), particles).with_rng_generator(rng_of(run.seed()));
        let bad = |field: &str, v: f64, e: argmin::core::Error| {
            CoreError::invalid(format!("optimizer.{field}"), v, e.to_string())
        };
        if let Some(w) = self.inertia {
            solver = solver.with_inertia_factor(w).map_err(|e| bad("inertia", w, e))?;
        }
        if let Some(c) = self.cognitive {
            solver = solver
                .with_cognitive_factor(c)
                .map_err(|e| bad("cognitive", c, e))?;
        }
        if let Some(c) = self.social {
            solver = solver.with_social_factor(c).map_err(|e| bad("social", c, e))?;
        }
        let state = PopulationState::new().max_iters(max_iters);
        ArgminStep::init(NAME, solver, state, ArgminCost::new(run.objective(), run.space()))
    }

    fn next_iter(&self, run: &Run<'_>, swarm: &mut Swarm) -> Result<Step, CoreError> {
        swarm.step(NAME, ArgminCost::new(run.objective(), run.space()))
    }
}
