//! The fitted parametrisation of the hybrid's step 2b (`reform_optimizers::fitted_swarm`):
//! its candidates' radii put every vehicle where its window fraction says, checked against the
//! planner's own evaluation of the fitted decision vector.

use reform_core::objective::ReconfigurationObjective;
use reform_core::optimizer::Objective;
use reform_core::placement_fit::{FitAim, PlacementFit};
use reform_optimizers::fitted_swarm::{FittedObjective, FIT_TOLERANCE, MAX_DELAY};
use reform_scenario::paper_cases::triangle_to_circle;

#[test]
fn fitted_candidates_hold_their_fractions() {
    let problem = triangle_to_circle();
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let fitted = FittedObjective::new(&objective).unwrap();
    let space = fitted.search_space(objective.search_space()).unwrap();
    let k = objective.placement_dimension();
    let n = problem.vehicles.len();
    assert_eq!(space.dimension(), k + 1 + n);
    assert_eq!(space.upper[k], MAX_DELAY);
    let (mut checked, mut jumps) = (0, 0);
    for (angle, delay, fractions) in [
        (0.3, 0.2, [1.0, 0.0, 0.5]),
        (2.0, 0.5, [0.2, 1.0, 0.9]),
        (4.0, 0.1, [0.0, 0.7, 1.0]),
        (5.5, 0.9, [0.6, 1.0, 0.0]),
    ] {
        let mut z = vec![angle; k];
        z.push(delay);
        z.extend(fractions);
        // The same fit as the candidate's, for the T it aimed at (a jump may move it later).
        let e = objective.earliest(&z[..k]).unwrap();
        let aim = FitAim {
            not_before_s: e.latest_s * (1.0 + delay),
            window_fraction: 0.5,
            vehicle_fractions: Some(&fractions),
            tolerance: FIT_TOLERANCE,
            elongate: true,
            near_radii_m: None,
            loiter: false,
        };
        let fit = objective.fit(&z[..k], &e, aim).unwrap();
        let Some(x) = fitted.decision(&z) else {
            assert!(fit.x.is_none(), "z {z:?}: the candidate and the fit differ");
            continue;
        };
        assert_eq!(Some(&x), fit.x.as_ref(), "z {z:?}");
        assert!(fit.formation_time_s >= aim.not_before_s);
        assert!(fractions.contains(&1.0), "a vehicle at 1 sets T");
        let t = fit.formation_time_s;
        let evaluation = objective.evaluation(&x).unwrap();
        // The evaluation's T: within the fit's tolerance of the aim when a vehicle is at 1.
        let t_eval = evaluation.formation_time_s;
        for i in 0..n {
            let v = &problem.vehicles[i];
            let length_m = evaluation.length_m(i);
            let window_m = t * (v.v_max_mps - v.v_min_mps);
            let upper_m = objective.search_space().upper[k + i];
            if evaluation.extensions[i].is_some() || x[k + i] == v.r_min_m || x[k + i] == upper_m {
                // Elongated, at R_min because that is long enough already, or at the largest
                // radius because no radius is as long as aimed: it holds T.
                assert!(length_m >= t_eval * v.v_min_mps - 1e-6 && length_m <= t_eval * v.v_max_mps + 1e-6);
                continue;
            }
            let aimed_m = t * (v.v_min_mps + fractions[i] * (v.v_max_mps - v.v_min_mps));
            if (length_m - aimed_m).abs() <= FIT_TOLERANCE * window_m + 1e-6 {
                checked += 1;
            } else {
                // Off its aim only where the length jumps over it (a loop gained): a micrometre
                // less radius gives a path shorter than aimed, and this one still holds T.
                assert!(
                    length_m >= t_eval * v.v_min_mps - 1e-6 && length_m <= t_eval * v.v_max_mps + 1e-6,
                    "vehicle {i} of z {z:?}: {length_m} m, T {t} s, radius {}, aimed {aimed_m} m",
                    x[k + i]
                );
                let mut shorter = x.clone();
                shorter[k + i] -= 1e-6;
                let below_m = objective.evaluation(&shorter).unwrap().paths[i].length();
                assert!(
                    below_m < aimed_m && length_m > aimed_m,
                    "vehicle {i} of z {z:?}: {length_m} m, aimed {aimed_m} m, {below_m} m just below"
                );
                jumps += 1;
            }
        }
        // The objective of the fitted view is the planner's at the fitted decision vector.
        assert_eq!(fitted.evaluate(&z), objective.evaluate(&x));
    }
    assert!(
        checked >= 4,
        "only {checked} stretched vehicles were checked ({jumps} at jumps)"
    );
}
