//! Fits near a plan's own radii (`FittedObjective::decision_near`, the fit's
//! `FitAim::near_radii_m`): a vehicle's window fraction can be met by more than one plan (a
//! radius whose path has the aimed length, or a shorter radius whose path is elongated,
//! docs/model.md (13b)), so the fitted coordinates of a plan must lead back to that plan, not
//! to another one, for the polish to move the plan it was given.

#[path = "../../optimizers/tests/common/polish_only.rs"]
mod polish_only;
#[path = "common/wide_problem.rs"]
mod wide_problem;

use polish_only::polish_alone;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_core::objective::{ReconfigurationObjective, T_TIE_RESOLUTION_S};
use reform_core::optimizer::Objective;
use reform_optimizers::fitted_swarm::{FittedObjective, FIT_TOLERANCE};
use wide_problem::wide_problem;

/// The wide four-vehicle sweep's problem 28 (base seed 9000, index 28).
const BRANCH_PROBLEM: u64 = 9028;

/// The default's plan of it with seed 9028 before the fits stayed near (placement, then the
/// four radii): feasible, 37.400 s.
const BRANCH_PLAN: [f64; 6] = [
    -64.82615193399515,
    -263.34662199931086,
    85.48284640157217,
    99.18018191517454,
    120.48852016928885,
    83.7719273910898,
];

/// The bench reference's plan of the problem forms at 37.133 s (`reform bench --vehicles 4
/// --seed 9000 --no-paper --wide --target all --optimizers reference`, docs/bench.md).
const REFERENCE_S: f64 = 37.133;

#[test]
fn a_plan_comes_back_from_its_fitted_coordinates_near_its_radii() {
    let problem = wide_problem(4, BRANCH_PROBLEM);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let plan = objective.evaluate(&BRANCH_PLAN);
    assert!(plan.is_feasible() && (plan.value - 37.4).abs() < 1e-9, "{plan:?}");
    let fitted = FittedObjective::new(&objective).unwrap();
    let z = fitted.coordinates(&BRANCH_PLAN).unwrap();
    // Fitted over the whole radius interval, the same coordinates give a plan of the same
    // forming time: the vehicle that the plan elongates at R_min meets a jump of its length,
    // where the path just short of the jump has no elongation, and is elongated at R_min
    // (without that fallback the fit moves T past the jump, to 73.8 s, infeasible). The same up
    // to the fit's tolerance: the vehicle at fraction 1, which sets T, lands anywhere within
    // FIT_TOLERANCE of its window's width of its aim (the whole interval's bisection takes
    // another path to it than the plan's own radius).
    let whole = fitted.evaluate(&z);
    let widest = problem
        .vehicles
        .iter()
        .map(|v| v.v_max_mps / v.v_min_mps - 1.0)
        .fold(0.0, f64::max);
    let fit_tolerance_s = FIT_TOLERANCE * plan.value * widest;
    assert!(
        whole.is_feasible() && (whole.value - plan.value).abs() <= fit_tolerance_s,
        "{whole:?} against {plan:?} (tolerance {fit_tolerance_s} s)"
    );
    // Near its own radii, they give the plan back: feasible, at the same forming time.
    let back = fitted.decision_near(&z, Some(&BRANCH_PLAN)).unwrap();
    let f = objective.evaluate(&back);
    assert!(f.is_feasible(), "{back:?}: {f:?}");
    assert!(
        (f.value - plan.value).abs() <= T_TIE_RESOLUTION_S,
        "{f:?} for {plan:?}"
    );
}

#[test]
fn random_plans_come_back_from_their_fitted_coordinates() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let (mut checked, mut moved_plain) = (0, 0);
    for (vehicles, seed) in [(3, 8004), (3, 8063), (4, 9028), (4, 9031), (5, 10006), (5, 10012)] {
        let problem = wide_problem(vehicles, seed);
        let objective = ReconfigurationObjective::new(&problem).unwrap();
        let space = objective.search_space().clone();
        // A box wide enough for any delay of a random plan.
        let fitted = FittedObjective::new(&objective)
            .unwrap()
            .with_max_delay(100.0)
            .unwrap();
        for _ in 0..40 {
            let x: Vec<f64> = space
                .lower
                .iter()
                .zip(&space.upper)
                .map(|(l, u)| rng.random_range(*l..=*u))
                .collect();
            let f = objective.evaluate(&x);
            let Some(z) = fitted.coordinates(&x) else {
                continue;
            };
            if !f.value.is_finite() || fitted.delay(&x).is_none_or(|d| d > 100.0) {
                continue;
            }
            let plain = fitted.decision(&z);
            let Some(back) = fitted.decision_near(&z, Some(&x)) else {
                // A plan that no fit represents (a vehicle that can neither arrive by its
                // forming time nor be elongated to it): no fit over the whole interval either.
                assert!(plain.is_none(), "{vehicles} vehicles, problem {seed}: {x:?}");
                continue;
            };
            checked += 1;
            let g = objective.evaluate(&back);
            assert!(
                (g.value - f.value).abs() <= T_TIE_RESOLUTION_S,
                "{vehicles} vehicles, problem {seed}: {x:?} forms at {} s, back at {} s ({back:?})",
                f.value,
                g.value
            );
            if plain.is_none_or(|y| (objective.evaluate(&y).value - f.value).abs() > T_TIE_RESOLUTION_S) {
                moved_plain += 1;
            }
        }
    }
    assert!(checked >= 150, "{checked} plans checked");
    // The fit over the whole interval does not give every plan back, so the check above can
    // tell the two apart.
    assert!(moved_plain > 0, "{moved_plain} of {checked}");
    eprintln!("{checked} plans, {moved_plain} elsewhere without the near fit");
}

#[test]
fn the_polish_moves_the_plan_it_was_given() {
    let problem = wide_problem(4, BRANCH_PROBLEM);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let (result, found) = polish_alone(&objective, &BRANCH_PLAN, 1_500, 1_500);
    let (_, f) = found.expect("the polish improves its start");
    assert!(f.is_feasible());
    // Within 0.3 % of the reference, from 0.7 % above it.
    assert!(f.value <= REFERENCE_S * 1.003, "{f:?}");
    assert_eq!(result.best.value, f.value);
    eprintln!("polished to {} s", f.value);
}
