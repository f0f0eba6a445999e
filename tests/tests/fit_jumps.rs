//! A radius fit whose vehicle's shortest length jumps over its window (a loop gained where a
//! word stops existing): the fit brackets the jump at the radius where the word stops
//! existing (`reform_core::dubins_existence`), so that it costs a few dozen Dubins queries,
//! and puts the vehicle past the jump, as a brute force of the length on either side shows.

#[path = "common/wide_problem.rs"]
mod wide_problem;

use reform_core::dubins::{self, WordSet};
use reform_core::dubins_existence::existence_radii_m;
use reform_core::objective::{ReconfigurationObjective, JUMP_SIDE_M};
use reform_core::placement_fit::{FitAim, PlacementFit};
use reform_optimizers::fitted_swarm::FIT_TOLERANCE;
use wide_problem::wide_problem;

/// The wide four-vehicle problem 31 (base seed 9000).
const JUMP_PROBLEM: u64 = 9031;

/// A plan the default found (58.975 s; placement, then the four radii)...
const PLAN: [f64; 6] = [
    319.904_118_983_446_84,
    178.153_019_272_326_9,
    266.363_215_297_800_1,
    154.763_319_092_371_2,
    204.584_045_771_512_5,
    188.435_260_610_272_2,
];

/// ...and a step of the polish from it: the placement moved by 3.125 m (a sixty-fourth of its
/// box) along x, the delay over the placement's earliest T and the window fractions kept.
/// There vehicle 0's shortest path is an RSR up to a radius of about 290.7 m, where it gains
/// a loop, and an LRL of some 1,485 m past it; the step's T needs a length in between.
const PLACEMENT: [f64; 2] = [323.029_118_983_446_84, 178.153_019_272_326_9];
const DELAY: f64 = 0.122_485_200_430_121_79;
const FRACTIONS: [f64; 4] = [
    0.996_796_028_215_229,
    0.195_093_561_817_674_07,
    1.0,
    0.714_692_387_388_242_3,
];

/// Most Dubins queries of the whole fit (four vehicles, two rounds: T moves past the jump
/// once, and vehicle 0 meets the jump in both). Measured: 101, 31 and 29 of them vehicle 0's;
/// bisecting every bracket to a nanometre, without the word changes, took 351, some 150 per
/// round vehicle 0's.
const MOST_QUERIES: usize = 150;

#[test]
fn a_fit_across_a_jump_of_the_length_is_bracketed_at_the_word_change() {
    let problem = wide_problem(4, JUMP_PROBLEM);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let earliest = objective.earliest(&PLACEMENT).unwrap();
    let aim = FitAim {
        vehicle_fractions: Some(&FRACTIONS),
        near_radii_m: Some(&PLAN[PLACEMENT.len()..]),
        tolerance: FIT_TOLERANCE,
        ..FitAim::common(earliest.latest_s * (1.0 + DELAY), 0.5)
    };
    let fit = objective.fit(&PLACEMENT, &earliest, aim).unwrap();
    let x = fit.x.expect("a fit past the jump");
    assert!(
        fit.dubins_queries <= MOST_QUERIES,
        "{} queries",
        fit.dubins_queries
    );
    // Vehicle 0's shortest length jumps over the window of T at a radius where a word of its
    // set stops existing (a brute force of the length on either side of it): the fit puts it
    // past the jump, its length inside the window, where the path just short of the jump
    // cannot arrive as late as T.
    let vehicle = &problem.vehicles[0];
    let slot = earliest.slots[earliest.assignment[0]];
    let length = |r: f64| {
        dubins::shortest_in(vehicle.start, slot, r, problem.options.words)
            .unwrap()
            .length()
    };
    let rho = x[PLACEMENT.len()];
    let changes = existence_radii_m(vehicle.start, slot, WordSet::ALL, vehicle.r_min_m, rho);
    let jump = *changes.last().expect("a word change below the radius");
    let t = fit.formation_time_s;
    let before = length(jump - JUMP_SIDE_M);
    assert!(
        before < t * vehicle.v_min_mps,
        "{before} m before the jump at {jump} m, T {t} s"
    );
    let l = length(rho);
    assert!(
        // Up to the rounding of T = l / v_max where this vehicle sets T.
        rho > jump && l >= t * vehicle.v_min_mps && l <= t * vehicle.v_max_mps * (1.0 + 1e-12),
        "{rho} m: {l} m at T {t} s"
    );
}
