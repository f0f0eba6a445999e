//! An optimiser written for code alone, outside the optimizers crate: no serde, no typetag, no
//! run loop of its own. It implements `reform_core::executor::Solver` (a starting state and one
//! iteration), and the executor does the rest: it counts every evaluation, stops at the
//! budget, keeps the history and the time, tells the observers and builds the result. Every
//! `Solver` is a `Minimizer`, so the planner takes it as it takes the paper's PSO.
//!
//! The method is the (1+1) evolution strategy with Rechenberg's 1/5 success rule: one parent,
//! one Gaussian child per iteration, the step widened after a success and narrowed after a
//! failure so that about one child in five succeeds.
//!
//! Run: `cargo run --release --example custom_optimizer` (plans the paper's
//! triangle-to-circle case with it and with the PSO, and prints both).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_core::executor::{Run, Solver, Step};
use reform_core::optimizer::{Budget, Fitness};
use reform_core::planner::{Planner, DEFAULT_SEED};
use reform_core::CoreError;
use reform_scenario::paper_cases::triangle_to_circle;

/// Step factor of the 1/5 rule: widen by this after a success, narrow by its fourth root
/// after a failure, which balances at one success in five (Rechenberg 1973).
const STEP_FACTOR: f64 = 1.5;

/// The (1+1) evolution strategy; `initial_step` is a fraction of each variable's range.
#[derive(Debug, Clone, Copy)]
struct OnePlusOne {
    initial_step: f64,
}

/// The parent, its fitness, the step and the generator.
struct Parent {
    x: Vec<f64>,
    f: Fitness,
    step: f64,
    rng: ChaCha8Rng,
}

impl Solver for OnePlusOne {
    type State = Parent;

    fn name(&self) -> String {
        "one_plus_one".into()
    }

    fn init(&self, run: &Run<'_>) -> Result<Parent, CoreError> {
        CoreError::check_positive("optimizer.initial_step", self.initial_step)?;
        let mut rng = ChaCha8Rng::seed_from_u64(run.seed());
        let space = run.space();
        let x: Vec<f64> = (0..space.dimension())
            .map(|i| rng.random_range(space.lower[i]..=space.upper[i]))
            .collect();
        // `None` only when the budget is 0: the executor then reports nothing evaluated.
        let f = run.evaluate(&x).unwrap_or(reform_core::executor::EXHAUSTED);
        Ok(Parent {
            x,
            f,
            step: self.initial_step,
            rng,
        })
    }

    fn next_iter(&self, run: &Run<'_>, p: &mut Parent) -> Result<Step, CoreError> {
        let space = run.space();
        let mut child = p.x.clone();
        for (i, c) in child.iter_mut().enumerate() {
            // Standard normal by Box-Muller from the seeded generator.
            let (u1, u2): (f64, f64) = (p.rng.random_range(f64::EPSILON..1.0), p.rng.random());
            let z = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            *c += z * p.step * (space.upper[i] - space.lower[i]);
        }
        space.project(&mut child);
        let Some(f) = run.evaluate(&child) else {
            return Ok(Step::Done);
        };
        if f.better_than(&p.f) {
            (p.x, p.f) = (child, f);
            p.step *= STEP_FACTOR;
        } else {
            p.step /= STEP_FACTOR.powf(0.25);
        }
        Ok(Step::Continue)
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let planner = Planner::new(triangle_to_circle())?;
    let budget = Budget::Evaluations(3000);
    let mine = planner.plan(&OnePlusOne { initial_step: 0.1 }, budget, DEFAULT_SEED)?;
    let pso = planner.plan(&reform_optimizers::Pso::default(), budget, DEFAULT_SEED)?;
    for plan in [&mine, &pso] {
        println!(
            "{:>13}: success {}, T = {:.2} s, {} evaluations",
            plan.optimizer.optimizer,
            plan.success(),
            plan.formation_time_s,
            plan.optimizer.evaluations
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    //! `cargo test` runs these (`test = true` in the root manifest).
    use super::*;
    use reform_core::executor::Executor;
    use reform_core::optimizer::{Objective, SearchSpace};

    /// A shifted sphere, minimum 0 at (1.3, -2.1).
    struct Sphere;
    impl Objective for Sphere {
        fn dimension(&self) -> usize {
            2
        }
        fn evaluate(&self, x: &[f64]) -> Fitness {
            Fitness::feasible((x[0] - 1.3).powi(2) + (x[1] + 2.1).powi(2))
        }
    }

    #[test]
    fn the_executor_counts_and_bounds_it_and_it_converges_on_a_sphere() {
        let space = SearchSpace::new(vec![-5.0; 2], vec![5.0; 2], vec![false; 2]).unwrap();
        let solver = OnePlusOne { initial_step: 0.1 };
        let r = Executor::new(&solver, &Sphere, &space, Budget::Evaluations(400), 3)
            .run()
            .unwrap();
        assert_eq!(r.evaluations, 400, "stopped by the executor at the budget");
        assert_eq!(r.iterations, 399, "one evaluation to start, one per iteration");
        // 1e-6: the 1/5 rule converges linearly on a sphere; 400 evaluations in 2-d reach far
        // below it, while a method that did not search would stay near the start (f ~ 10).
        assert!(r.best.value < 1e-6, "{:?} at {:?}", r.best, r.best_x);
        assert_eq!(r.history.last().unwrap().best, r.best);
        let again = Executor::new(&solver, &Sphere, &space, Budget::Evaluations(400), 3)
            .run()
            .unwrap();
        assert_eq!(again.best_x, r.best_x, "same seed, same result");
    }

    #[test]
    fn the_planner_takes_it_like_any_optimiser() {
        let planner = Planner::new(triangle_to_circle()).unwrap();
        let plan = planner
            .plan(
                &OnePlusOne { initial_step: 0.1 },
                Budget::Evaluations(600),
                DEFAULT_SEED,
            )
            .unwrap();
        assert_eq!(plan.optimizer.optimizer, "one_plus_one");
        assert_eq!(plan.optimizer.evaluations, 600);
        // The plan is the objective's at the reported point: feasible means every vehicle on
        // its slot at T (the planner's own checks).
        assert!(plan.success(), "{:?}", plan.violations());
        // Independently: no vehicle flies its path faster than its v_max.
        for (v, limits) in plan.vehicles.iter().zip(&planner.problem().vehicles) {
            assert!(
                plan.formation_time_s >= v.length_m() / limits.v_max_mps - 1e-9,
                "{}",
                v.id
            );
        }
    }
}
