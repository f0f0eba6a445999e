//! Fits that move T no later than a loiter needs (`FitAim::loiter`, the vertex ladder's): a
//! vehicle whose path is too short for T on every radius below a jump of its length, and
//! whose path just short of the jump no elongation reaches (a trombone adds only up to a bound
//! on a short straight, a loiter of `R_min` at least `2 pi R_min`), is elongated at `R_min`
//! where a loiter reaches, and otherwise moves T to the loiter's least time, not past the jump.

#[path = "common/wide_problem.rs"]
mod wide_problem;

use reform_core::dubins;
use reform_core::objective::{ReconfigurationObjective, T_TIE_RESOLUTION_S};
use reform_core::optimizer::Objective;
use reform_core::placement_fit::PlacementFit;
use reform_optimizers::fitted_swarm::FittedObjective;
use std::f64::consts::TAU;
use wide_problem::wide_problem;

/// The wide three-vehicle problem 8032, its corner of the placement box and the bench
/// reference's point there: delay 0.718, fractions `(0, 0, 1)`; the reference's plan forms at
/// 83.607 s (`reform bench --vehicles 3 --seed 8000 --no-paper --wide --target all
/// --optimizers reference`, docs/bench.md).
const PROBLEM: u64 = 8032;
const CORNER: [f64; 2] = [-392.04079179392295, -219.5618826148293];
const DELAY: f64 = 0.718;
const FRACTIONS: [f64; 3] = [0.0, 0.0, 1.0];
const REFERENCE_S: f64 = 83.607;

#[test]
fn a_vehicle_short_of_its_window_below_a_jump_loiters_instead_of_moving_t_past_it() {
    let problem = wide_problem(3, PROBLEM);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let mut z = CORNER.to_vec();
    z.push(DELAY);
    z.extend(FRACTIONS);
    // Vehicle 0's path is short of T on every radius up to a jump past which it is far too
    // long: the closed form of its loiter at R_min is the least T at which it can arrive.
    let earliest = objective.earliest(&CORNER).unwrap();
    let vehicle = &problem.vehicles[0];
    let slot = earliest.slots[earliest.assignment[0]];
    let at_r_min = dubins::shortest_in(vehicle.start, slot, vehicle.r_min_m, problem.options.words).unwrap();
    let loiter_s = (at_r_min.length() + TAU * vehicle.r_min_m) / vehicle.v_min_mps;
    let aimed_s = earliest.latest_s * (1.0 + DELAY);
    assert!(at_r_min.length() / vehicle.v_min_mps < aimed_s && aimed_s < loiter_s);
    // Without the rule the fit moves T past the jump: half as late again, infeasible.
    let plain = FittedObjective::new(&objective).unwrap().evaluate(&z);
    assert!(
        plain.value > 1.5 * REFERENCE_S && !plain.is_feasible(),
        "{plain:?}"
    );
    // With it: vehicle 0 at R_min, T just past the loiter's least time, a feasible plan within
    // 0.1 % of the reference's.
    let fitted = FittedObjective::new(&objective).unwrap().with_loiter(true);
    let x = fitted.decision(&z).unwrap();
    assert_eq!(x[2], vehicle.r_min_m);
    let f = objective.evaluate(&x);
    assert!(f.is_feasible(), "{f:?}");
    assert!(
        // T is kept to the tie resolution (rounded), the loiter's time exact.
        f.value >= loiter_s - T_TIE_RESOLUTION_S,
        "{} before the loiter's {loiter_s}",
        f.value
    );
    assert!(f.value <= REFERENCE_S * 1.001, "{f:?}");
    println!(
        "plain {:.3} s, with the loiter {:.3} s (least {loiter_s:.3} s)",
        plain.value, f.value
    );
}
