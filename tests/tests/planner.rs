//! End-to-end tests of the planner on the paper's cases (Chen et al. 2018, docs/model.md): success,
//! paths ending on their slots, simultaneous arrival within the speed limits, separation
//! checked by dense sampling, optimality against a brute-force reference, the ten-vehicle case
//! with optimal assignment, and determinism across seeds and thread counts.

use reform_core::dubins;
#[path = "common/dense_scan.rs"]
mod dense_scan;
use dense_scan::dense_min_separation;

use reform_core::optimizer::Budget;
use reform_core::path::Path as _;
use reform_core::plan::{Plan, PlannedPath, Violation};
use reform_core::planner::{Planner, DEFAULT_BUDGET};
use reform_core::problem::Problem;
use reform_core::Pose;
use reform_optimizers::Pso;
use reform_scenario::paper_cases::{ten_circle_to_circle, triangle_to_circle};
use std::f64::consts::{FRAC_PI_2, TAU};

fn plan(problem: Problem, budget: Budget, seed: u64) -> Plan {
    Planner::new(problem)
        .unwrap()
        .plan(&Pso::default(), budget, seed)
        .unwrap()
}

/// The checks every successful plan must pass, independently of the planner's code.
fn check_plan(plan: &Plan, problem: &Problem) {
    assert!(plan.success(), "{:?}", plan.violations());
    let t = plan.formation_time_s;
    let mut slots: Vec<usize> = plan.vehicles.iter().map(|v| v.slot).collect();
    slots.sort_unstable();
    assert_eq!(
        slots,
        (0..problem.vehicles.len()).collect::<Vec<_>>(),
        "a permutation"
    );
    for (v, veh) in plan.vehicles.iter().zip(&problem.vehicles) {
        // The path starts at the vehicle and ends on its slot pose.
        assert_eq!(v.path.start(), veh.start);
        let end = v.path.end();
        assert!(
            end.distance_to(&v.slot_pose) < 1e-6,
            "{} ends at {end:?}, slot {:?}",
            v.id,
            v.slot_pose
        );
        assert!(reform_core::angle::signed_difference(end.heading, v.slot_pose.heading).abs() < 1e-9);
        // Arrival at T exactly, at a speed inside the envelope.
        assert!((v.length_m() / v.speed_mps - t).abs() < 1e-9 * t);
        assert!(
            v.speed_mps >= veh.v_min_mps - 1e-9 && v.speed_mps <= veh.v_max_mps + 1e-9,
            "{}",
            v.speed_mps
        );
        assert!(v.path.min_radius_m() >= veh.r_min_m - 1e-12);
        // At T on the slot: exactly at constant speed; a speed profile arrives within its
        // solver's ARRIVAL_TOLERANCE_S, so within that time at v_max.
        let arrival_tol_m = match &v.profile {
            Some(_) => veh.v_max_mps * reform_core::speed_qp::ARRIVAL_TOLERANCE_S,
            None => 1e-6,
        };
        let miss = v.pose_at_time(t).distance_to(&v.slot_pose);
        assert!(miss < arrival_tol_m, "{} misses its slot at T by {miss} m", v.id);
    }
    let dense = dense_min_separation(plan);
    assert!(dense >= problem.options.d_min_m, "dense minimum {dense}");
    // The reported minimum is attained (so not below the truth) and not above the sampled one.
    assert!(
        plan.min_separation_m() <= dense + 1e-6,
        "{} vs {dense}",
        plan.min_separation_m()
    );
    assert!(
        plan.min_separation_m() >= dense - 0.25,
        "{} vs {dense}",
        plan.min_separation_m()
    );
}

/// Slot pose i of the paper's circle (centre (300, 300), R_o 200, anticlockwise), docs/model.md (8),
/// (9), written out here so that the reference does not use the formation's code.
fn paper_slot(theta_o1: f64, i: usize) -> Pose {
    let theta = theta_o1 + TAU * i as f64 / 3.0;
    Pose::new(
        300.0 + 200.0 * theta.cos(),
        300.0 + 200.0 * theta.sin(),
        theta + FRAC_PI_2,
    )
}

#[test]
fn triangle_to_circle_succeeds_and_checks_out() {
    let problem = triangle_to_circle();
    let p = plan(triangle_to_circle(), DEFAULT_BUDGET, 7);
    check_plan(&p, &problem);
    // The slots are the paper's circle: on it, tangent, anticlockwise, 120 degrees apart.
    let theta_o1 = (p.vehicles[0].slot_pose.y - 300.0).atan2(p.vehicles[0].slot_pose.x - 300.0);
    for (i, v) in p.vehicles.iter().enumerate() {
        assert!(v.slot_pose.distance_to(&paper_slot(theta_o1, i)) < 1e-6);
    }
}

/// Forming time of the relaxed problem (speed windows, no separation) for one slot angle, by a
/// dense scan of each vehicle's radius: `T(theta) = max_i min_rho l_i / v_max` (each l_i
/// depends only on its own rho_i), provided every other vehicle has a radius whose window
/// contains T; `None` otherwise.
fn reference_time(theta_o1: f64, rho_grid: &[f64]) -> Option<f64> {
    let starts = [(0.0, 0.0), (-100.0, -100.0), (100.0, -100.0)];
    let lengths: Vec<Vec<f64>> = starts
        .iter()
        .enumerate()
        .map(|(i, &(x, y))| {
            rho_grid
                .iter()
                .map(|&rho| {
                    dubins::shortest(Pose::new(x, y, 0.0), paper_slot(theta_o1, i), rho)
                        .unwrap()
                        .length()
                })
                .collect()
        })
        .collect();
    let t = lengths
        .iter()
        .map(|l| l.iter().copied().fold(f64::INFINITY, f64::min) / 20.0)
        .fold(0.0, f64::max);
    lengths
        .iter()
        .all(|l| l.iter().any(|&li| li / 20.0 <= t && li / 15.0 >= t))
        .then_some(t)
}

fn best_reference(thetas: impl Iterator<Item = f64>, rho_grid: &[f64]) -> (f64, f64) {
    thetas
        .filter_map(|th| reference_time(th, rho_grid).map(|t| (t, th)))
        .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a })
}

#[test]
fn pso_is_within_half_a_percent_of_brute_force() {
    // Coarse scan: theta every degree, rho every 3 m over [150, 600]; then theta every 0.01
    // degree and rho every metre around the best coarse angle.
    let coarse_rho: Vec<f64> = (0..=150).map(|k| 150.0 + 3.0 * f64::from(k)).collect();
    let (_, th0) = best_reference((0..360).map(|k| f64::from(k).to_radians()), &coarse_rho);
    let fine_rho: Vec<f64> = (0..=450).map(|k| 150.0 + f64::from(k)).collect();
    let (t_ref, _) = best_reference(
        (-100..=100).map(|k| th0 + (f64::from(k) * 0.01).to_radians()),
        &fine_rho,
    );
    let p = plan(triangle_to_circle(), DEFAULT_BUDGET, 7);
    let t = p.formation_time_s;
    assert!(p.success());
    assert!(
        (t - t_ref).abs() <= 0.005 * t_ref,
        "PSO {t} s vs brute force {t_ref} s"
    );
}

#[test]
fn ten_vehicles_circle_to_circle_succeed_with_optimal_assignment() {
    let problem = ten_circle_to_circle();
    let p = plan(ten_circle_to_circle(), DEFAULT_BUDGET, 7);
    check_plan(&p, &problem);
}

#[test]
fn same_seed_same_plan_whatever_the_thread_count() {
    let run = |threads: usize, seed: u64| {
        let mut p = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| plan(triangle_to_circle(), Budget::Iterations(30), seed));
        p.optimizer.wall_time_s = 0.0;
        p
    };
    let a = run(1, 3);
    assert_eq!(a, run(2, 3));
    assert_eq!(a, run(4, 3));
    assert_eq!(a.seed, 3);
    assert_ne!(a.decision_variables, run(1, 4).decision_variables);
}

#[test]
fn an_infeasible_problem_is_an_answer_not_an_error() {
    // A safety distance larger than the vehicles' start spacing (141 m): violated at t = 0.
    let mut problem = triangle_to_circle();
    problem.options.d_min_m = 200.0;
    let p = plan(problem, Budget::Iterations(20), 1);
    assert!(!p.success());
    assert!(
        p.violations()
            .iter()
            .any(|v| matches!(v, Violation::Separation { .. })),
        "{:?}",
        p.violations()
    );
}

/// Fixed-speed aircraft (`v_min = v_max`): every window is a single time, so every vehicle but
/// the latest flies an elongated path of exactly `T v` (crate::elongation). Before elongation
/// no such plan succeeded.
#[test]
fn fixed_speed_vehicles_are_planned_with_elongated_paths() {
    let mut problem = ten_circle_to_circle();
    for v in &mut problem.vehicles {
        v.v_min_mps = 20.0;
        v.v_max_mps = 20.0;
    }
    problem.options.rho_max_m = Some(150.0);
    let mut check = ten_circle_to_circle();
    for v in &mut check.vehicles {
        v.v_min_mps = 20.0;
        v.v_max_mps = 20.0;
    }
    let p = plan(problem, DEFAULT_BUDGET, 7);
    check_plan(&p, &check);
    assert!(
        p.vehicles
            .iter()
            .any(|v| matches!(v.path, PlannedPath::ElongatedDubins(_))),
        "some path is elongated"
    );
    for v in &p.vehicles {
        assert!((v.speed_mps - 20.0).abs() < 1e-9, "{}: {} m/s", v.id, v.speed_mps);
        // The path flown is flyable at R_min and has the planned length.
        let segments = v.path.segments();
        for s in &segments {
            assert!(s.curvature_start.abs() <= 1.0 / 150.0 + 1e-12);
        }
        let total: f64 = segments.iter().map(|s| s.length_m).sum();
        assert!((total - v.length_m()).abs() < 1e-6);
    }
    // The plan file's re-check (run on every plan read from a file) accepts it, after a
    // round trip through JSON.
    let json = serde_json::to_string(&p).unwrap();
    let read: Plan = serde_json::from_str(&json).unwrap();
    assert_eq!(read, p);
    reform_core::plan_check::check_plan(&read).unwrap();
}

#[test]
fn bad_input_is_a_typed_error() {
    let mut problem = triangle_to_circle();
    problem.options.rho_max_m = Some(100.0);
    let err = Planner::new(problem).unwrap_err().to_string();
    assert!(err.contains("rho_max_m") && err.contains("100"), "{err}");
}

/// A regression found by a seeded sweep of random problems: with the optimal assignment, a
/// (vehicle, slot) pair that the assignment's cutoff rules out (too far to arrive before a
/// feasible bound) gets a stand-in path of NaN length. When the assignment still used such a
/// pair, its NaN window was skipped by the maximum that gives T, the candidate looked
/// feasible, and the separation scan panicked on the NaN length. Now such a pair arrives never
/// (T infinite) and its candidate is never a plan.
#[test]
fn a_pair_ruled_out_by_the_assignment_cutoff_never_makes_a_plan() {
    use reform_core::problem::{PlannerOptions, SlotAssignment};
    use reform_core::vehicle::Vehicle;
    let target = r#"{"type":"triangle","spacing_along_m":100.0,"spacing_lateral_m":100.0,
        "placement":{"x_range_m":[-571.2468673847777,-371.2468673847777],
        "y_range_m":[-76.8768160782569,123.1231839217431],"heading_deg":166.90099417842617}}"#;
    let starts = [
        (44.60215036261869, 167.79047324657927, 4.492992252766072),
        (-22.69855482991474, 22.460761668772903, 3.591388341701391),
    ];
    let problem = Problem {
        vehicles: starts
            .iter()
            .enumerate()
            .map(|(k, &(x, y, h))| {
                Vehicle::new(format!("uav{}", k + 1), Pose::new(x, y, h), 15.0, 20.0, 150.0)
            })
            .collect(),
        target: serde_json::from_str(target).unwrap(),
        options: PlannerOptions {
            d_min_m: 40.0,
            assignment: SlotAssignment::Optimal,
            ..PlannerOptions::default()
        },
    };
    let plan = plan(problem, Budget::Iterations(30), 7);
    assert!(plan.success(), "{:?}", plan.violations());
    for v in &plan.vehicles {
        assert!(
            v.length_m().is_finite() && v.path.segments().iter().map(|s| s.length_m).all(f64::is_finite),
            "{v:?}"
        );
    }
    assert!(dense_min_separation(&plan) >= 40.0 - 0.2);
}

/// A seeded sweep of random problems from the bench's generator, varied by their index: 2 to 7
/// vehicles, circles, triangles and both, fixed and optimal assignment, all six or the four
/// CSC words, constant speeds or speed profiles from starts at v_min and v_max. Every problem is planned without a panic; every successful plan passes
/// [`check_plan`] (paths end on their slots, arrival at T inside the envelope, separation by
/// dense sampling); every failed one says why. A larger sweep of this kind (1,500 problems,
/// also with speed profiles) found the regressions above; this one is cut to a size for CI.
#[test]
fn a_sweep_of_random_problems_plans_each_or_says_why() {
    use reform_bench::generator::{random_problem, ProblemSpec, TargetKind};
    use reform_core::dubins::WordSet;
    use reform_core::problem::{SlotAssignment, SpeedModel};
    let (mut planned, mut succeeded) = (0, 0);
    for i in 0..120_u64 {
        let spec = ProblemSpec {
            vehicles: 2 + (i % 6) as usize,
            target: [TargetKind::Circle, TargetKind::Triangle, TargetKind::Mixed][(i % 3) as usize],
            ..ProblemSpec::default()
        };
        let Ok(mut problem) = random_problem(&spec, 5, i) else {
            continue;
        };
        if (i / 3) % 2 == 1 {
            problem.options.assignment = SlotAssignment::Optimal;
        }
        if i % 4 == 3 {
            problem.options.words = WordSet::CSC;
        }
        if i % 4 == 1 {
            // Speed profiles from starts at the ends of the speed range.
            problem.options.speed_model = SpeedModel::Profile;
            for (k, v) in problem.vehicles.iter_mut().enumerate() {
                v.speed_mps = Some(if k % 2 == 0 { v.v_min_mps } else { v.v_max_mps });
            }
        }
        let planner = Planner::new(problem).unwrap();
        let plan = planner.plan(&Pso::default(), Budget::Iterations(20), 7).unwrap();
        planned += 1;
        if plan.success() {
            succeeded += 1;
            check_plan(&plan, planner.problem());
        } else {
            assert!(!plan.violations().is_empty(), "problem {i}");
        }
    }
    assert!(planned >= 100, "{planned} problems drawn");
    // Most random problems have a plan (the bench: 89 %); a sweep that plans none tests little.
    assert!(succeeded * 2 > planned, "{succeeded} of {planned} planned");
}
