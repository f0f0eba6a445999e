//! The hybrid's step 4 (`reform_optimizers::fitted_polish`) and the inverse of the fit it
//! starts from (`PlacementFit::window_fractions`, `FittedObjective::coordinates`).

#[path = "common/polish_only.rs"]
mod polish_only;

use polish_only::polish_alone;
use reform_core::objective::ReconfigurationObjective;
use reform_core::optimizer::Objective;
use reform_core::placement_fit::PlacementFit;
use reform_optimizers::fitted_polish::householder_directions;
use reform_optimizers::fitted_swarm::{FittedObjective, FIT_TOLERANCE, MAX_DELAY};
use reform_scenario::paper_cases::triangle_to_circle;

/// The paper's triangle-to-circle optimum, seconds (docs/bench.md, the paper's cases).
const PAPER_OPTIMUM_S: f64 = 59.2815;

/// Rounding of the fractions recomputed from path lengths instead of windows: a few ulps of
/// the divisions.
const ROUNDING: f64 = 1e-9;

#[test]
fn window_fractions_are_the_speeds_within_the_range() {
    let problem = triangle_to_circle();
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let space = objective.search_space().clone();
    let k = objective.placement_dimension();
    let (mut checked, mut round_trips) = (0, 0);
    for (angle, radii) in [
        (4.2, [150.0, 250.0, 150.0]),
        (4.36, [150.0, 300.0, 150.0]),
        (4.4, [150.0, 350.0, 150.0]),
        (4.25, [200.0, 420.0, 200.0]),
        (4.3, [150.0, 300.0, 150.0]),
        (4.38, [150.0, 320.0, 150.0]),
        (4.45, [160.0, 300.0, 150.0]),
        (1.0, [200.0, 300.0, 450.0]),
    ] {
        let mut x = vec![angle];
        x.extend(radii);
        space.project(&mut x);
        let e = objective.evaluation(&x).unwrap();
        let Some(w) = objective.window_fractions(&x) else {
            assert!(
                !e.formation_time_s.is_finite(),
                "x {x:?}: a finite T has fractions"
            );
            continue;
        };
        assert_eq!(w.formation_time_s, e.formation_time_s);
        for (i, v) in problem.vehicles.iter().enumerate() {
            // Under constant speeds the fraction is the speed's place in [v_min, v_max].
            let speed = e.length_m(i) / e.formation_time_s;
            let f = ((speed - v.v_min_mps) / (v.v_max_mps - v.v_min_mps)).clamp(0.0, 1.0);
            assert!(
                (w.fractions[i] - f).abs() <= ROUNDING,
                "x {x:?}, vehicle {i}: {} against {f}",
                w.fractions[i]
            );
        }
        checked += 1;
        let fitted = FittedObjective::new(&objective).unwrap();
        let z = fitted.coordinates(&x).unwrap();
        assert_eq!(z.len(), k + 1 + problem.vehicles.len());
        if !objective.evaluate(&x).is_feasible() || z[k] >= MAX_DELAY {
            // A vehicle outside its window, or a T beyond the delays searched: no point of the
            // fitted parametrisation is `x`.
            continue;
        }
        round_trips += 1;
        // Back through the fit: the same forming time, within the fit's tolerance.
        let back = fitted.decision(&z).unwrap();
        let b = objective.evaluation(&back).unwrap();
        let t = e.formation_time_s;
        assert!(
            (b.formation_time_s - t).abs() <= FIT_TOLERANCE * t,
            "x {x:?}: T {t} s, back {} s",
            b.formation_time_s
        );
    }
    assert!(checked >= 3, "only {checked} of the points had a finite T");
    assert!(round_trips >= 3, "only {round_trips} of the points were feasible");
}

#[test]
fn the_polish_climbs_back_to_the_paper_optimum() {
    let problem = triangle_to_circle();
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    // The paper's optimum (slot angle 4.3337 rad, radii 150 / 398.0 / 150 m) moved off it.
    let start = vec![4.40, 150.0, 350.0, 150.0];
    let f0 = objective.evaluate(&start);
    assert!(
        f0.is_feasible() && f0.value > PAPER_OPTIMUM_S * 1.01,
        "start {f0:?}"
    );
    let (result, _) = polish_alone(&objective, &start, 3000, 3000);
    assert!(result.best.is_feasible());
    let t = result.best.value;
    assert!(
        t <= PAPER_OPTIMUM_S * 1.005,
        "polished to {t} s from {} s (optimum {PAPER_OPTIMUM_S} s)",
        f0.value
    );
    // It is the planner's own plan: feasible and of that forming time when evaluated afresh.
    let again = objective.evaluation(&result.best_x).unwrap();
    assert!((again.formation_time_s - t).abs() < 1e-2);
}

#[test]
fn the_turned_poll_directions_are_an_orthonormal_basis_and_its_negatives() {
    for d in [3, 6, 8] {
        let mut previous: Option<Vec<Vec<f64>>> = None;
        for level in 0..6 {
            let dirs = householder_directions(d, level);
            assert_eq!(dirs.len(), 2 * d);
            let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
            // Pairs (-h_j, h_j): the columns h_j of a Householder matrix, orthonormal.
            for j in 0..d {
                let (minus, plus) = (&dirs[2 * j], &dirs[2 * j + 1]);
                assert!(minus.iter().zip(plus).all(|(a, b)| a == &-b));
                for k in 0..d {
                    let expected = if j == k { 1.0 } else { 0.0 };
                    assert!(
                        (dot(plus, &dirs[2 * k + 1]) - expected).abs() < 1e-12,
                        "d {d} level {level}"
                    );
                }
            }
            // Not the coordinate directions, which the compass poll has tried already.
            assert!(dirs
                .iter()
                .all(|v| v.iter().filter(|x| x.abs() > 1e-12).count() > 1));
            // Turned from one level to the next.
            if let Some(p) = &previous {
                assert_ne!(p, &dirs);
            }
            previous = Some(dirs);
        }
    }
}
