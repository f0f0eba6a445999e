//! Particle swarm optimisation as in Chen et al. 2018: docs/model.md (14) velocity and position
//! update with `c1 = c2 = 2`, (15) inertia decreasing linearly from `w_max = 0.9` to
//! `w_min = 0.4`, periodic variables (slot angles) initialised spread uniformly over their
//! period (the paper's initialisation), bounded ones (turning radii) at their lower bound by
//! default ([`BoundedInit`]), velocity clamping, wrapping of periodic variables and
//! clamping of bounded ones.
//!
//! The swarm is synchronous: each iteration moves and evaluates every particle in parallel
//! (rayon) against the global best of the previous iteration, then reduces the global best in
//! particle order. Each particle draws from its own ChaCha8 stream derived from the seed
//! (`set_stream(k)`), so the result is the same for the same seed whatever the number of
//! threads. The whole run executes on a worker of the current rayon pool (`rayon::scope`), so
//! that an iteration's parallel step does not hand its work from outside the pool to sleeping
//! workers and back (two thread wake-ups per iteration).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use reform_core::executor::{Run, Solver, Step, EXHAUSTED};
use reform_core::limits::{self, MAX_PARTICLES};
use reform_core::optimizer::{Budget, Fitness, Optimizer, SearchSpace};
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// Default swarm size: 30 particles, the usual size for problems of a few to a dozen
/// variables (Kennedy and Eberhart; the paper does not state its own).
pub const DEFAULT_PARTICLES: usize = 30;

/// Default velocity limit per variable, as a fraction of the variable's range. A fifth of the
/// range keeps particles from jumping across the whole box in one step (which turns the swarm
/// into random search) while letting them cross it in a few iterations.
pub const DEFAULT_VELOCITY_CLAMP: f64 = 0.2;

/// The particle swarm optimiser (typetag name `pso`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Pso {
    /// Number of particles.
    pub particles: usize,
    /// Cognitive coefficient `c1` of (14).
    pub c1: f64,
    /// Social coefficient `c2` of (14).
    pub c2: f64,
    /// Inertia at the first iteration, (15).
    pub w_max: f64,
    /// Inertia at the last iteration, (15).
    pub w_min: f64,
    /// Largest velocity per variable, as a fraction of the variable's range.
    pub velocity_clamp: f64,
    /// Where the non-periodic variables start.
    pub bounded_init: BoundedInit,
}

/// Initial position of the non-periodic variables (periodic ones are always spread over their
/// period).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundedInit {
    /// The variables the space marks ([`SearchSpace::starts_at_lower`]) at their lower bound,
    /// with random initial velocities; the other bounded variables uniform in their interval.
    /// The planner marks the turning radii: at the minimum radii the paths are the shortest,
    /// from which the objective's repair stretches the short ones, so every particle starts at
    /// the forming time its placement allows. With uniform radii a placement's time is mostly
    /// set by a needlessly long path, and on the paper's case the swarm settles on a 66.0 s
    /// basin instead of the 59.4 s optimum, whose slot angles span only 11 degrees. Placement
    /// variables such as a formation's position are spread over their box.
    /// When the swarm has found nothing feasible a tenth into the run, half of it starts again
    /// once anywhere in the box ([`Pso`]'s feasibility restart).
    #[default]
    Lower,
    /// Uniform in the interval (the textbook initialisation).
    Uniform,
}

impl Default for Pso {
    fn default() -> Self {
        Pso {
            particles: DEFAULT_PARTICLES,
            c1: 2.0,
            c2: 2.0,
            w_max: 0.9,
            w_min: 0.4,
            velocity_clamp: DEFAULT_VELOCITY_CLAMP,
            bounded_init: BoundedInit::Lower,
        }
    }
}

/// The feasibility restart comes after `1 / RESTART_FRACTION` of the iterations (a tenth:
/// on the paper's cases a swarm that becomes feasible at all does so within its first few
/// iterations, while one stuck in an infeasible basin still has nine tenths of its budget to
/// use the restarted particles).
const RESTART_FRACTION: usize = 10;

/// One particle: position, velocity, personal best and its own random stream.
struct Particle {
    x: Vec<f64>,
    v: Vec<f64>,
    best_x: Vec<f64>,
    best: Fitness,
    rng: ChaCha8Rng,
}

impl Pso {
    fn check(&self) -> Result<(), CoreError> {
        limits::check_count("optimizer.particles", self.particles, 1, MAX_PARTICLES)?;
        for (name, value) in [
            ("optimizer.c1", self.c1),
            ("optimizer.c2", self.c2),
            ("optimizer.w_max", self.w_max),
            ("optimizer.w_min", self.w_min),
        ] {
            CoreError::check_finite(name, value)?;
            if value < 0.0 {
                return Err(CoreError::invalid(name, value, "must be >= 0"));
            }
        }
        CoreError::check_positive("optimizer.velocity_clamp", self.velocity_clamp)?;
        Ok(())
    }

    /// Number of iterations after the initial evaluation that `budget` allows.
    pub(crate) fn iterations(&self, budget: Budget) -> Result<usize, CoreError> {
        match budget {
            Budget::Iterations(q) => Ok(q),
            Budget::Evaluations(e) if e < self.particles => Err(CoreError::invalid(
                "budget.evaluations",
                e,
                format!("is below one evaluation per particle ({})", self.particles),
            )),
            Budget::Evaluations(e) => Ok(e / self.particles - 1),
        }
    }

    /// The initial particle `k`: periodic variables stratified over their period (particle
    /// `k` in the `k`-th of `N` equal sectors, the paper's uniform spread of slot angles),
    /// the others as [`BoundedInit`] says; velocities uniform within the clamp.
    fn initial(&self, k: usize, space: &SearchSpace, clamp: &[f64], seed: u64) -> Particle {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(k as u64);
        let n = space.dimension();
        let mut x = Vec::with_capacity(n);
        let mut v = Vec::with_capacity(n);
        for (d, &c) in clamp.iter().enumerate().take(n) {
            let (lo, hi) = (space.lower[d], space.upper[d]);
            let u: f64 = rng.random();
            x.push(if space.periodic[d] {
                lo + (hi - lo) * (k as f64 + u) / self.particles as f64
            } else {
                if self.bounded_init == BoundedInit::Lower && space.starts_at_lower(d) {
                    lo
                } else {
                    lo + (hi - lo) * u
                }
            });
            v.push(c * (2.0 * rng.random::<f64>() - 1.0));
        }
        space.project(&mut x);
        Particle {
            best_x: x.clone(),
            x,
            v,
            best: Fitness {
                value: f64::NAN,
                violation: f64::NAN,
                tie_break: 0.0,
            },
            rng,
        }
    }

    /// The initial swarm of a run of `q_max` iterations with `seeds` (decision vectors, at most
    /// one per particle) in place of some initial particles, every particle evaluated: how
    /// another solver hands its best points to the swarm (the hybrid of
    /// [`crate::hybrid`]).
    ///
    /// # Errors
    /// [`CoreError`] naming a setting that is invalid, or [`CoreError::Dimension`] when a seed
    /// does not have the space's dimension.
    pub fn init_seeded(&self, run: &Run<'_>, seeds: &[Vec<f64>], q_max: usize) -> Result<Swarm, CoreError> {
        self.init_seeded_with(run, seeds, q_max, run.seed())
    }

    /// [`Pso::init_seeded`] with the particles' random streams derived from `seed` instead of
    /// the run's: a second swarm of the same run that starts elsewhere.
    ///
    /// # Errors
    /// As [`Pso::init_seeded`].
    pub fn init_seeded_with(
        &self,
        run: &Run<'_>,
        seeds: &[Vec<f64>],
        q_max: usize,
        seed: u64,
    ) -> Result<Swarm, CoreError> {
        self.check()?;
        if let Some(s) = seeds.iter().find(|s| s.len() != run.dimension()) {
            return Err(CoreError::Dimension {
                field: "seeds".into(),
                expected: run.dimension(),
                got: s.len(),
            });
        }
        Ok(self.swarm(run, seeds, q_max, seed))
    }

    fn swarm(&self, run: &Run<'_>, seeds: &[Vec<f64>], q_max: usize, seed: u64) -> Swarm {
        let space = run.space();
        // A zero-width variable (lower = upper) never moves.
        let clamp: Vec<f64> = (0..space.dimension())
            .map(|d| self.velocity_clamp * (space.upper[d] - space.lower[d]))
            .collect();
        let mut particles: Vec<Particle> = (0..self.particles)
            .map(|k| self.initial(k, space, &clamp, seed))
            .collect();
        // Seeds replace particles spread over the swarm, so that the others keep their
        // sectors of the periodic variables.
        let seeds = &seeds[..seeds.len().min(self.particles)];
        for (i, seed) in seeds.iter().enumerate() {
            let p = &mut particles[i * self.particles / seeds.len()];
            p.x.clone_from(seed);
            space.project(&mut p.x);
            p.best_x.clone_from(&p.x);
        }
        particles.par_iter_mut().for_each(|p| {
            p.best = run.evaluate(&p.x).unwrap_or(EXHAUSTED);
        });
        let g = global_best(&particles);
        Swarm {
            g_x: particles[g].best_x.clone(),
            g_f: particles[g].best,
            particles,
            clamp,
            q: 0,
            q_max,
            // A tenth into the run, so that a swarm that finds its way out of an infeasible
            // start on its own is left alone.
            restart_at: (q_max / RESTART_FRACTION).max(1),
        }
    }

    /// One move of a particle, (14) with inertia `w`, then clamping and wrapping.
    fn step(&self, p: &mut Particle, g: &[f64], w: f64, space: &SearchSpace, clamp: &[f64]) {
        for d in 0..p.x.len() {
            let r1: f64 = p.rng.random();
            let r2: f64 = p.rng.random();
            let to_own = space.displacement(d, p.x[d], p.best_x[d]);
            let to_global = space.displacement(d, p.x[d], g[d]);
            let v = w * p.v[d] + self.c1 * r1 * to_own + self.c2 * r2 * to_global;
            p.v[d] = v.clamp(-clamp[d], clamp[d]);
            p.x[d] += p.v[d];
            if !space.periodic[d] && (p.x[d] < space.lower[d] || p.x[d] > space.upper[d]) {
                // Stop at the wall: the velocity component that left the box is spent.
                p.v[d] = 0.0;
            }
        }
        space.project(&mut p.x);
    }
}

/// Starts a particle again anywhere in the box, every variable uniform and the personal best
/// forgotten (the feasibility restart of [`Pso`]).
fn restart_particle(p: &mut Particle, space: &SearchSpace) {
    for d in 0..p.x.len() {
        let u: f64 = p.rng.random();
        p.x[d] = space.lower[d] + (space.upper[d] - space.lower[d]) * u;
        p.v[d] = 0.0;
    }
    p.best = Fitness {
        value: f64::NAN,
        violation: f64::NAN,
        tie_break: 0.0,
    };
}

/// Index of the best personal best, the lowest index among equals.
fn global_best(swarm: &[Particle]) -> usize {
    let mut g = 0;
    for (k, p) in swarm.iter().enumerate().skip(1) {
        if p.best.better_than(&swarm[g].best) {
            g = k;
        }
    }
    g
}

/// The swarm between iterations.
pub struct Swarm {
    particles: Vec<Particle>,
    /// Global best point and fitness (of the previous iteration, during an iteration).
    g_x: Vec<f64>,
    g_f: Fitness,
    /// Velocity limit per variable.
    clamp: Vec<f64>,
    /// Iterations done, and allowed by the budget.
    q: usize,
    q_max: usize,
    /// The iteration of the feasibility restart.
    restart_at: usize,
}

impl Swarm {
    /// The particles' personal bests (decision vector, fitness), in particle order.
    pub fn personal_bests(&self) -> Vec<(Vec<f64>, Fitness)> {
        self.particles
            .iter()
            .map(|p| (p.best_x.clone(), p.best))
            .collect()
    }

    /// Iterations done and the iterations the swarm runs for.
    pub fn progress(&self) -> (usize, usize) {
        (self.q, self.q_max)
    }
}

impl std::fmt::Debug for Swarm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Swarm")
            .field("particles", &self.particles.len())
            .field("g_f", &self.g_f)
            .field("q", &self.q)
            .field("q_max", &self.q_max)
            .finish_non_exhaustive()
    }
}

#[typetag::serde(name = "pso")]
impl Optimizer for Pso {}

impl Solver for Pso {
    type State = Swarm;

    fn name(&self) -> String {
        "pso".into()
    }

    fn validate(&self, budget: Budget) -> Result<(), CoreError> {
        budget.validate()?;
        self.check()?;
        self.iterations(budget).map(|_| ())
    }

    /// The initial swarm, every particle evaluated (iteration 0 of (15)).
    fn init(&self, run: &Run<'_>) -> Result<Swarm, CoreError> {
        self.check()?;
        let q_max = self.iterations(run.budget())?;
        Ok(self.swarm(run, &[], q_max, run.seed()))
    }

    /// One synchronous iteration: every particle moves by (14) against the global best of the
    /// previous iteration and is evaluated, in parallel; then the global best is reduced in
    /// particle order.
    fn next_iter(&self, run: &Run<'_>, s: &mut Swarm) -> Result<Step, CoreError> {
        if s.q >= s.q_max {
            return Ok(Step::Done);
        }
        s.q += 1;
        let (q, q_max) = (s.q, s.q_max);
        let space = run.space();
        let w = if q_max > 1 {
            self.w_max - (self.w_max - self.w_min) * (q - 1) as f64 / (q_max - 1) as f64
        } else {
            self.w_max
        };
        // Feasibility restart: a swarm that starts at the minimum radii can lie entirely in an
        // infeasible basin (a vehicle that arrives too early even when slowest: the paper's
        // circle-to-triangle case, where every seed ended at an infeasible 55.9 s instead of
        // the feasible 66.5 s). If the swarm is still infeasible at `restart_at`, the odd
        // particles start again, once, anywhere in the box (every variable uniform, personal
        // best forgotten); within the budget, from their own random streams.
        let restart = q == s.restart_at && !s.g_f.is_feasible() && self.bounded_init == BoundedInit::Lower;
        let (g_ref, clamp) = (&s.g_x, &s.clamp);
        s.particles.par_iter_mut().enumerate().for_each(|(k, p)| {
            let restarted = restart && k % 2 == 1;
            if restarted {
                restart_particle(p, space);
            } else {
                self.step(p, g_ref, w, space, clamp);
            }
            let f = if restarted {
                Some(run.evaluate(&p.x).unwrap_or(EXHAUSTED))
            } else {
                run.evaluate_against(&p.x, Some(&p.best))
                    .unwrap_or(Some(EXHAUSTED))
            };
            if let Some(f) = f {
                if f.better_than(&p.best) {
                    p.best = f;
                    p.best_x.clone_from(&p.x);
                }
            }
        });
        let g = global_best(&s.particles);
        if s.particles[g].best.better_than(&s.g_f) {
            s.g_f = s.particles[g].best;
            s.g_x.clone_from(&s.particles[g].best_x);
        }
        Ok(Step::Continue)
    }

    /// The whole run on a worker of the current rayon pool: each iteration's parallel
    /// evaluation then starts from a worker thread (its jobs are picked up by the other workers
    /// while they still look for work) instead of being injected from outside the pool, which
    /// costs two thread wake-ups per iteration (futex; about 4 ms of system time per
    /// three-vehicle plan, more than half of its wall time). The same work in the same order:
    /// the result does not depend on where it runs.
    fn within<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        rayon::scope(|_| f())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use reform_core::optimizer::{Minimizer, Objective};

    /// A shifted sphere with a periodic first variable whose optimum sits across the wrap.
    struct Sphere;
    impl Objective for Sphere {
        fn dimension(&self) -> usize {
            3
        }
        fn evaluate(&self, x: &[f64]) -> Fitness {
            let da = reform_core::angle::signed_difference(6.2, x[0]);
            Fitness::feasible(da * da + (x[1] - 1.0).powi(2) + (x[2] + 2.0).powi(2))
        }
    }

    fn space() -> SearchSpace {
        SearchSpace::new(
            vec![0.0, -5.0, -5.0],
            vec![std::f64::consts::TAU, 5.0, 5.0],
            vec![true, false, false],
        )
        .unwrap()
    }

    /// Infeasible below x = 0.5 with the least violation at x = 0, the lower bound where the
    /// swarm starts: a trap that only the feasibility restart leaves.
    struct TrapAtLower;
    impl Objective for TrapAtLower {
        fn dimension(&self) -> usize {
            1
        }
        fn evaluate(&self, x: &[f64]) -> Fitness {
            if x[0] >= 0.5 {
                Fitness::feasible(x[0])
            } else {
                Fitness {
                    value: x[0],
                    violation: 0.1 + x[0],
                    tie_break: 0.0,
                }
            }
        }
    }

    #[test]
    fn a_swarm_trapped_at_its_start_restarts_and_finds_the_feasible_optimum() {
        let space = SearchSpace::new(vec![0.0], vec![1.0], vec![false])
            .unwrap()
            .with_start_at_lower(vec![true])
            .unwrap();
        let pso = Pso::default();
        let r = pso
            .minimize(&TrapAtLower, &space, Budget::Iterations(100), 5)
            .unwrap();
        assert!(r.best.is_feasible(), "{:?}", r.best);
        assert!((r.best_x[0] - 0.5).abs() < 1e-3, "{:?}", r.best_x);
        // Infeasible until the restart a tenth into the run, feasible from it on: the restart,
        // not the swarm's own moves, left the trap.
        let restart_at = 100 / RESTART_FRACTION;
        for h in &r.history {
            assert_eq!(h.best.is_feasible(), h.iteration >= restart_at, "{h:?}");
        }
        assert_eq!(
            r.evaluations,
            101 * pso.particles,
            "the restart stays within the budget"
        );
    }

    #[test]
    fn uniform_start_also_finds_the_minimum() {
        let pso = Pso {
            bounded_init: BoundedInit::Uniform,
            ..Pso::default()
        };
        let r = pso
            .minimize(&Sphere, &space(), Budget::Iterations(150), 3)
            .unwrap();
        assert!(r.best.value < 1e-6, "{:?}", r.best);
    }

    #[test]
    fn finds_the_minimum_of_a_sphere_across_the_wrap() {
        let r = Pso::default()
            .minimize(&Sphere, &space(), Budget::Iterations(150), 3)
            .unwrap();
        assert!(r.best.value < 1e-6, "{:?}", r.best);
        assert!((r.best_x[0] - 6.2).abs() < 1e-3, "{:?}", r.best_x);
        assert_eq!(r.evaluations, 30 * 151);
        assert_eq!(r.iterations, 150);
        // The history starts with the initial swarm and ends at the best.
        assert_eq!((r.history[0].iteration, r.history[0].evaluations), (0, 30));
        assert_eq!(r.history.last().unwrap().best, r.best);
        // The history is monotone: the global best never gets worse.
        for w in r.history.windows(2) {
            assert!(!w[0].best.better_than(&w[1].best));
        }
    }

    #[test]
    fn same_seed_same_result_any_thread_count() {
        let run = |threads: usize, seed: u64| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| {
                    Pso::default()
                        .minimize(&Sphere, &space(), Budget::Evaluations(900), seed)
                        .unwrap()
                })
        };
        let (a, b, c) = (run(1, 9), run(3, 9), run(2, 10));
        assert_eq!(a.best_x, b.best_x);
        assert_eq!(a.history, b.history);
        assert_ne!(a.best_x, c.best_x);
        assert_eq!(a.iterations, 900 / 30 - 1);
    }

    #[test]
    fn bad_settings_are_errors() {
        let bad = Pso {
            particles: 0,
            ..Pso::default()
        };
        assert!(bad.minimize(&Sphere, &space(), Budget::Iterations(1), 1).is_err());
        assert!(Pso::default()
            .minimize(&Sphere, &space(), Budget::Evaluations(10), 1)
            .is_err());
    }

    #[test]
    fn scenario_settings_deserialize_with_defaults() {
        let o: Box<dyn Optimizer> = serde_json::from_str(r#"{"type": "pso", "particles": 12}"#).unwrap();
        assert_eq!(o.name(), "pso");
        let typo: Result<Box<dyn Optimizer>, _> = serde_json::from_str(r#"{"type": "pso", "particle": 12}"#);
        assert!(typo.is_err());
    }
}
