//! The delay box of the fitted parametrisation (`reform_optimizers::fitted_swarm`): a plan that
//! forms later than twice its placement's earliest `T(p)` lies beyond the default box, and the
//! hybrid's box (`hybrid::fitted_max_delay`, up to the best plan found) and the polish's (up to
//! its start's delay) must reach it.
//!
//! The problem is the wide population's three-vehicle problem 8006 (a line abreast whose slots
//! are about 20 s away, where every plan the searches find forms at 45-51 s: the vehicles fly
//! loops to keep their separation). Its plan here is the paper's PSO's with its radii started
//! uniformly, a search independent of the fitted one.

#[path = "../../optimizers/tests/common/polish_only.rs"]
mod polish_only;
#[path = "common/wide_problem.rs"]
mod wide_problem;

use polish_only::polish_alone;
use reform_core::objective::ReconfigurationObjective;
use reform_core::optimizer::{Budget, Minimizer, Objective};
use reform_core::placement_fit::PlacementFit;
use reform_core::problem::Problem;
use reform_optimizers::fitted_swarm::{FittedObjective, FIT_TOLERANCE, MAX_DELAY};
use reform_optimizers::hybrid::{fitted_max_delay, MIN_FITTED_MAX_DELAY, UNPLANNED_MAX_DELAY};
use reform_optimizers::{BoundedInit, Pso};
use wide_problem::wide_problem;

/// The wide three-vehicle sweep's problem 8006 (base seed 8000, index 6).
const LATE_PROBLEM: u64 = 8006;

/// Seed and evaluations of the independent search of its plan.
const PLAN_SEED: u64 = 8008;
const PLAN_EVALUATIONS: usize = 30_000;

fn late_problem() -> Problem {
    wide_problem(3, LATE_PROBLEM)
}

/// The independent search's plan of `objective`.
fn plan_of(objective: &ReconfigurationObjective) -> Vec<f64> {
    let space = objective.search_space().clone();
    let pso = Pso {
        bounded_init: BoundedInit::Uniform,
        ..Pso::default()
    };
    let r = pso
        .minimize(
            objective,
            &space,
            Budget::Evaluations(PLAN_EVALUATIONS),
            PLAN_SEED,
        )
        .unwrap();
    assert!(
        r.best.is_feasible(),
        "the independent search found no plan: {:?}",
        r.best
    );
    r.best_x
}

#[test]
fn a_plan_later_than_twice_its_earliest_round_trips_through_a_wider_box() {
    let problem = late_problem();
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let x = plan_of(&objective);
    let k = objective.placement_dimension();
    let t = objective.evaluation(&x).unwrap().formation_time_s;
    let earliest = objective.earliest(&x[..k]).unwrap().latest_s;
    let fitted = FittedObjective::new(&objective).unwrap();
    let delay = fitted.delay(&x).unwrap();
    assert!(
        (delay - (t / earliest - 1.0)).abs() < 1e-9,
        "delay {delay} against T {t} s over T(p) {earliest} s"
    );
    assert!(
        delay > MAX_DELAY,
        "the plan's delay {delay} is inside the default box"
    );

    // The default box clamps it: its point forms near 2 T(p), not at the plan's T.
    let z = fitted.coordinates(&x).unwrap();
    assert_eq!(z[k], MAX_DELAY);
    let clamped = objective
        .evaluation(&fitted.decision(&z).unwrap())
        .unwrap()
        .formation_time_s;
    assert!(
        clamped < t * 0.95,
        "clamped T {clamped} s against the plan's {t} s"
    );

    // The hybrid's box for this plan as the best found (its placement's T(p) as the lowest)
    // holds it, and its point is the plan's forming time within the fit's tolerance.
    let s_max = fitted_max_delay(Some(t), Some(earliest));
    assert!((s_max - delay).abs() < 1e-9, "box {s_max}, delay {delay}");
    let wide = FittedObjective::new(&objective)
        .unwrap()
        .with_max_delay(s_max)
        .unwrap();
    assert_eq!(wide.max_delay(), s_max);
    assert_eq!(
        wide.search_space(objective.search_space()).unwrap().upper[k],
        s_max
    );
    let z = wide.coordinates(&x).unwrap();
    let back = objective
        .evaluation(&wide.decision(&z).unwrap())
        .unwrap()
        .formation_time_s;
    assert!(
        (back - t).abs() <= FIT_TOLERANCE * t,
        "back through the fit {back} s, the plan {t} s"
    );
}

#[test]
fn the_delay_box_is_checked_and_follows_the_best_plan() {
    let problem = late_problem();
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    for bad in [0.0, -0.5, f64::NAN, f64::INFINITY] {
        let err = FittedObjective::new(&objective)
            .unwrap()
            .with_max_delay(bad)
            .err()
            .unwrap_or_else(|| panic!("max delay {bad} accepted"));
        assert!(err.to_string().contains("max_delay"), "{err}");
    }
    // No plan known: the wide default; a plan at the lowest T(p): the floor; otherwise the
    // delay that reaches the best plan from the lowest T(p).
    assert_eq!(fitted_max_delay(None, Some(20.0)), UNPLANNED_MAX_DELAY);
    assert_eq!(fitted_max_delay(Some(50.0), None), UNPLANNED_MAX_DELAY);
    assert_eq!(fitted_max_delay(Some(50.0), Some(0.0)), UNPLANNED_MAX_DELAY);
    assert_eq!(fitted_max_delay(Some(20.1), Some(20.0)), MIN_FITTED_MAX_DELAY);
    assert!((fitted_max_delay(Some(50.0), Some(20.0)) - 1.5).abs() < 1e-12);
}

#[test]
fn the_polish_of_a_late_plan_starts_from_the_plan_itself() {
    let problem = late_problem();
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let x = plan_of(&objective);
    let start = objective.evaluate(&x);
    let (result, found) = polish_alone(&objective, &x, 3000, 2_000);
    if let Some((_, f)) = found {
        // The polish returns a plan only when it beats its start: the start itself, not the
        // point of a box that cuts its delay.
        assert!(f.better_than(&start), "polished {f:?} from {start:?}");
    }
    assert!(result.best.is_feasible());
    assert!(
        result.best.value <= start.value,
        "{:?} from {start:?}",
        result.best
    );
}
