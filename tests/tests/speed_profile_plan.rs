//! The planner under `speed_model = "profile"` on the paper's triangle -> circle
//! case: windows from the speed envelope, one on-time profile per vehicle, and the separation
//! of the vehicles flying their profiles checked against a brute-force scan.

use reform_core::arrival::constant_speed_window_s;
use reform_core::optimizer::Budget;
use reform_core::optimizer::Minimizer;
use reform_core::plan::Violation;
use reform_core::planner::Planner;
use reform_core::problem::SpeedModel;
use reform_core::problem::{PlannerOptions, Problem};
use reform_core::profile_plan::formation_speed_mps;
use reform_core::vehicle::Vehicle;
use reform_core::Pose;
use reform_formations::circle::{Circle, CircleDirection};
use reform_optimizers::Pso;
use reform_scenario::paper_cases;

/// Sampling step of the brute-force separation scan, seconds. Two vehicles close at most at
/// 2 v_max = 40 m/s, but near a minimum the distance is flat (second order), so the sampled
/// minimum is within a few millimetres of the true one.
const BRUTE_STEP_S: f64 = 0.005;

#[test]
fn profile_plan_flies_on_time_profiles_and_checks_their_separation() {
    let mut problem = paper_cases::triangle_to_circle();
    problem.options.speed_model = SpeedModel::Profile;
    let starts = [16.0, 19.0, 18.0];
    for (v, s) in problem.vehicles.iter_mut().zip(starts) {
        v.speed_mps = Some(s);
    }
    let v_f = formation_speed_mps(&problem.vehicles).unwrap();
    assert_eq!(v_f, 17.5); // the paper's [15, 20] m/s, midpoint
    let planner = Planner::new(problem).unwrap();
    let plan = planner.plan(&Pso::default(), Budget::Iterations(40), 7).unwrap();
    assert!(plan.success(), "{:?}", plan.violations());
    let t = plan.formation_time_s;
    let mut latest_earliest: f64 = 0.0;
    for (vp, (veh, s0)) in plan
        .vehicles
        .iter()
        .zip(planner.problem().vehicles.iter().zip(starts))
    {
        let p = vp.profile.as_ref().expect("a profile per vehicle");
        let n = p.s_m.len();
        assert!(n > 100 && p.speed_mps.len() == n && p.time_s.len() == n);
        assert!(
            (p.arrival_time_s() - t).abs() < 1e-3,
            "{} arrives at {}",
            vp.id,
            p.arrival_time_s()
        );
        assert!((p.speed_mps[0] - s0).abs() < 1e-9);
        assert!((p.speed_mps[n - 1] - v_f).abs() < 1e-9);
        assert!((p.s_m[n - 1] - vp.length_m()).abs() < 1e-6);
        // The profile window lies inside the constant-speed window [l / v_max, l / v_min] and
        // holds T.
        let [e, l] = vp.arrival_window_s;
        let [ce, cl] = constant_speed_window_s(veh, vp.length_m());
        assert!(
            e >= ce - 1e-9 && l <= cl + 1e-9,
            "{:?} vs {:?}",
            vp.arrival_window_s,
            [ce, cl]
        );
        assert!(e <= t + 1e-9 && t <= l + 1e-9);
        latest_earliest = latest_earliest.max(e);
    }
    // T is the latest of the earliest arrivals (docs/model.md (13) with the profile windows).
    assert!((t - latest_earliest).abs() < 1e-9);
    assert_separation_matches_the_profiles(&plan);
    assert!(plan.min_separation_m() >= planner.problem().options.d_min_m);
}

/// The reported separation against a brute-force scan of the profile positions in time:
/// never above the sampled minimum, and within 5 cm of it.
fn assert_separation_matches_the_profiles(plan: &reform_core::plan::Plan) {
    let t = plan.formation_time_s;
    let mut brute = f64::INFINITY;
    let steps = (t / BRUTE_STEP_S).ceil() as usize;
    for k in 0..=steps {
        let time = (k as f64 * BRUTE_STEP_S).min(t);
        let poses: Vec<_> = plan.vehicles.iter().map(|v| v.pose_at_time(time)).collect();
        for i in 0..poses.len() {
            for j in i + 1..poses.len() {
                brute = brute.min((poses[i].x - poses[j].x).hypot(poses[i].y - poses[j].y));
            }
        }
    }
    let reported = plan.min_separation_m();
    assert!(
        reported <= brute + 1e-6,
        "reported {reported} above the sampled {brute}"
    );
    assert!(brute - reported < 0.05, "reported {reported} vs sampled {brute}");
}

#[test]
fn an_unreachable_start_speed_is_an_answer_not_a_crash() {
    let mut problem = paper_cases::triangle_to_circle();
    problem.options.speed_model = SpeedModel::Profile;
    problem.vehicles[1].speed_mps = Some(25.0); // above v_max 20
    let planner = Planner::new(problem).unwrap();
    let plan = planner.plan(&Pso::default(), Budget::Iterations(5), 7).unwrap();
    assert!(!plan.success());
    assert!(
        plan.violations().iter().any(|v| matches!(v,
            Violation::SpeedProfile { vehicle, reason } if vehicle == "uav2" && reason.contains("v_start_mps"))),
        "{:?}",
        plan.violations()
    );
}

#[test]
fn a_chosen_formation_speed_is_the_speed_at_every_slot() {
    let mut problem = paper_cases::triangle_to_circle();
    problem.options.speed_model = SpeedModel::Profile;
    problem.options.formation_speed_mps = Some(16.0);
    let planner = Planner::new(problem).unwrap();
    let plan = planner.plan(&Pso::default(), Budget::Iterations(40), 7).unwrap();
    assert!(plan.success(), "{:?}", plan.violations());
    for vp in &plan.vehicles {
        let p = vp.profile.as_ref().expect("a profile per vehicle");
        let n = p.speed_mps.len();
        assert!(
            (p.speed_mps[n - 1] - 16.0).abs() < 1e-9,
            "{} joins at {}",
            vp.id,
            p.speed_mps[n - 1]
        );
        assert!((p.arrival_time_s() - plan.formation_time_s).abs() < 1e-3);
    }
}

/// The paper's vehicles (15-20 m/s, R_min 150 m, d_min 40 m) at `starts` (x, y, heading),
/// starting alternately at v_min and v_max, to the circle `(x, y, radius)`, under the
/// profile speed model: random problems of `reform bench` with five vehicles (seed 1).
fn extreme_start_speeds(
    starts: &[(f64, f64, f64)],
    circle: (f64, f64, f64),
    direction: CircleDirection,
) -> Problem {
    Problem {
        vehicles: starts
            .iter()
            .enumerate()
            .map(|(k, &(x, y, h))| {
                let mut v = Vehicle::new(format!("uav{}", k + 1), Pose::new(x, y, h), 15.0, 20.0, 150.0);
                v.speed_mps = Some(if k % 2 == 0 { 15.0 } else { 20.0 });
                v
            })
            .collect(),
        target: Box::new(Circle {
            centre_x_m: circle.0,
            centre_y_m: circle.1,
            radius_m: circle.2,
            direction,
            theta_o1_rad: None,
        }),
        options: PlannerOptions {
            d_min_m: 40.0,
            speed_model: SpeedModel::Profile,
            ..PlannerOptions::default()
        },
    }
}

/// A regression: starts at v_min and v_max, where the speed envelope pinches, made its two
/// bounds cross by a rounding (400 against 399.99999999999994 m^2/s^2) and clamping into
/// them panicked. Five vehicles of a random problem of `reform bench` (seed 1, problem 0).
#[test]
fn starts_at_the_ends_of_the_speed_range_plan_without_a_panic() {
    let starts = [
        (-39.00573453406082, -167.84651642808726, 3.7482981636982755),
        (-112.27016780648, -86.52376347850499, 4.464895716564741),
        (82.64962883422464, -6.697137464999173, 3.6267119696083197),
        (-160.2161908675562, -94.43297274632147, 2.849171479352147),
        (-87.90850989041505, 196.41294936059836, 5.732495079430494),
    ];
    let problem = extreme_start_speeds(
        &starts,
        (321.37803613602426, -110.89597262193072, 201.55261669057182),
        CircleDirection::Clockwise,
    );
    let plan = Planner::new(problem)
        .unwrap()
        .plan(&Pso::default(), Budget::Iterations(100), 7)
        .unwrap();
    // Whatever the answer, every vehicle has an on-time profile from its start speed.
    for vp in &plan.vehicles {
        let p = vp.profile.as_ref().expect("a profile per vehicle");
        assert!(
            (p.arrival_time_s() - plan.formation_time_s).abs() < 1e-3,
            "{}",
            vp.id
        );
        assert!(p
            .speed_mps
            .iter()
            .all(|&v| (15.0 - 1e-6..=20.0 + 1e-6).contains(&v)));
    }
}

/// The search assumes constant speeds; here the vehicles flying their profiles come within
/// 40 m although the constant-speed plan keeps it (problem 136 of the five-vehicle sweep), and
/// the planner's new search with a separation margin finds a plan that keeps d_min under the
/// profiles.
#[test]
fn a_plan_too_close_under_its_profiles_is_searched_again_with_a_margin() {
    let starts = [
        (154.9987475081952, 69.98501488979969, 0.9371137052256765),
        (67.36242334351397, 46.16159989244082, 0.6178285430724383),
        (-164.60398584680053, -78.68431665850464, 3.9896952236059597),
        (-130.7354949440211, 123.74480100672918, 1.920804915707815),
        (-179.85009335463894, 66.28902691244838, 0.6328666144856377),
    ];
    let circle = (-491.25029408221155, -115.5505790804975, 286.09580791321304);
    let planner = Planner::new(extreme_start_speeds(
        &starts,
        circle,
        CircleDirection::Anticlockwise,
    ))
    .unwrap();
    let budget = reform_core::planner::DEFAULT_BUDGET;
    // The first search alone: feasible at constant speed, too close under the profiles.
    let objective = planner.objective().unwrap();
    let result = Pso::default()
        .minimize(&objective, objective.search_space(), budget, 7)
        .unwrap();
    assert!(result.best.is_feasible());
    let first = planner.plan_of(&objective.evaluation(&result.best_x).unwrap(), result);
    let first = reform_core::profile_plan::apply_profiles(planner.problem(), first);
    assert!(!first.success());
    assert!(
        matches!(first.violations(), [Violation::Separation { .. }]),
        "{:?}",
        first.violations()
    );
    // The planner: a margin, and d_min kept by the profiles (checked by brute force).
    let plan = planner.plan(&Pso::default(), budget, 7).unwrap();
    assert!(plan.success(), "{:?}", plan.violations());
    assert!(plan.separation_margin_m > 0.0);
    assert!(plan.min_separation_m() >= 40.0);
    assert_separation_matches_the_profiles(&plan);
    // The same seed gives the same plan.
    let again = planner.plan(&Pso::default(), budget, 7).unwrap();
    assert_eq!(again.formation_time_s.to_bits(), plan.formation_time_s.to_bits());
}
