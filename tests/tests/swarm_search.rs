//! The swarm search behind the default optimiser for swarms (optimizers/src/swarm_search.rs),
//! at CI size: the circle-to-circle swarm and seeded random swarms (random starts, line and
//! grid targets placed freely) succeed under the optimal assignment, checked by the
//! independent dense separation scan; fixed-speed swarms plan with elongated paths at exactly
//! their speed; the per-vehicle fits put every path's length in its window at T, checked by
//! fresh Dubins queries; and the plan is the same for any thread count.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_bench::swarm::{circle_to_circle, SwarmSpec};
#[path = "common/dense_scan.rs"]
mod dense_scan;
use dense_scan::dense_min_separation;

use reform_core::dubins;
use reform_core::formation::Formation;
use reform_core::objective::ReconfigurationObjective;
use reform_core::optimizer::{Budget, Objective};
use reform_core::path::Path as _;
use reform_core::placement_fit::{FitAim, PlacementFit};
use reform_core::plan::Plan;
use reform_core::planner::Planner;
use reform_core::problem::{PlannerOptions, Problem, SlotAssignment};
use reform_core::vehicle::Vehicle;
use reform_core::Pose;
use reform_formations::grid::Grid;
use reform_formations::line::{Line, LineArrangement};
use reform_formations::placement::Placement;
use reform_optimizers::Hybrid;

/// The budget of the scenarios (the swarm search spends a small part of it).
const BUDGET: Budget = Budget::Iterations(200);

/// A plan's independent checks: a permutation of slots, every vehicle on its slot at T,
/// speeds within limits, and the dense scan at least `d_min` and at least the reported
/// minimum less the scan's sampling error.
fn check(plan: &Plan, problem: &Problem) {
    assert!(plan.success(), "{:?}", plan.violations());
    let n = problem.vehicles.len();
    let mut slots: Vec<usize> = plan.vehicles.iter().map(|v| v.slot).collect();
    slots.sort_unstable();
    assert_eq!(slots, (0..n).collect::<Vec<_>>(), "a permutation");
    let t = plan.formation_time_s;
    for (v, veh) in plan.vehicles.iter().zip(&problem.vehicles) {
        assert!(
            v.pose_at_time(t).distance_to(&v.slot_pose) < 1e-6,
            "{} on its slot at T",
            v.id
        );
        assert!(v.speed_mps >= veh.v_min_mps - 1e-9 && v.speed_mps <= veh.v_max_mps + 1e-9);
    }
    let dense = dense_min_separation(plan);
    assert!(dense >= problem.options.d_min_m, "dense minimum {dense} m");
    let reported = plan.min_separation_m();
    assert!(
        reported <= dense + 1e-6 && reported >= dense - 0.25,
        "{reported} vs {dense}"
    );
}

fn plan(problem: Problem) -> Plan {
    Planner::new(problem)
        .unwrap()
        .plan(&Hybrid::default(), BUDGET, 7)
        .unwrap()
}

#[test]
fn forty_vehicles_circle_to_circle_succeed_under_the_optimal_assignment() {
    let spec = SwarmSpec {
        vehicles: 40,
        ..SwarmSpec::default()
    };
    let p = plan(circle_to_circle(&spec));
    check(&p, &circle_to_circle(&spec));
    // The swarm search, not the PSO: a few hundred evaluations of the 12,060 allowed.
    assert!(
        p.optimizer.evaluations < 2000,
        "{} evaluations",
        p.optimizer.evaluations
    );
}

/// A random swarm: `n` vehicles on a jittered grid 300 m apart in a square about the origin,
/// heading east within 60 degrees, v in [15, 20] m/s, R_min 150 m; the target (a line abreast
/// 200 m apart, or a grid of 200 m) is free in a box 5 to 7 km east, its heading free.
fn random_swarm(n: usize, grid: bool, seed: u64) -> Problem {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let side = (n as f64).sqrt().ceil() as usize;
    let vehicles = (0..n)
        .map(|i| {
            let (row, col) = ((i / side) as f64, (i % side) as f64);
            let x = col * 300.0 + rng.random_range(-60.0..60.0);
            let y = row * 300.0 + rng.random_range(-60.0..60.0);
            let heading = rng.random_range(-1.0..1.0_f64) * 60f64.to_radians();
            Vehicle::new(
                format!("uav{}", i + 1),
                Pose::new(x, y, heading),
                15.0,
                20.0,
                150.0,
            )
        })
        .collect();
    let placement = Placement::in_box([5000.0, 7000.0], [-1000.0, 1000.0], None);
    let target: Box<dyn Formation> = if grid {
        Box::new(Grid {
            columns: side,
            rows: None,
            spacing_along_m: 200.0,
            spacing_lateral_m: 200.0,
            placement,
        })
    } else {
        Box::new(Line {
            arrangement: LineArrangement::Abreast,
            spacing_m: 200.0,
            placement,
        })
    };
    Problem {
        vehicles,
        target,
        options: PlannerOptions {
            d_min_m: 40.0,
            assignment: SlotAssignment::Optimal,
            ..PlannerOptions::default()
        },
    }
}

#[test]
fn random_swarms_to_lines_and_grids_succeed_under_the_optimal_assignment() {
    // A smaller budget than the scenarios': the planner's floor search under `fixed` can fail
    // on a random swarm (paths cross) and then runs the PSO with what is left of it.
    for (k, (n, grid)) in [(20, false), (16, true)].into_iter().enumerate() {
        let seed = 40 + k as u64;
        let p = Planner::new(random_swarm(n, grid, seed))
            .unwrap()
            .plan(&Hybrid::default(), Budget::Iterations(20), 7)
            .unwrap();
        check(&p, &random_swarm(n, grid, seed));
    }
}

#[test]
fn fixed_speed_swarms_plan_at_exactly_their_speed() {
    let spec = SwarmSpec {
        vehicles: 30,
        speed_range_mps: [20.0, 20.0],
        ..SwarmSpec::default()
    };
    let p = plan(circle_to_circle(&spec));
    check(&p, &circle_to_circle(&spec));
    for v in &p.vehicles {
        assert!((v.speed_mps - 20.0).abs() < 1e-9, "{}: {} m/s", v.id, v.speed_mps);
        let total: f64 = v.path.segments().iter().map(|s| s.length_m).sum();
        assert!(
            (total - 20.0 * p.formation_time_s).abs() < 1e-6,
            "{}: {total} m",
            v.id
        );
    }
}

#[test]
fn the_per_vehicle_fits_are_exact() {
    let problem = random_swarm(30, true, 3);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let k = objective.placement_dimension();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut fitted = 0;
    for _ in 0..12 {
        let space = objective.search_space();
        let p: Vec<f64> = (0..k)
            .map(|j| rng.random_range(space.lower[j]..=space.upper[j]))
            .collect();
        let e = objective.earliest(&p).unwrap();
        let aim = FitAim::common(0.0, rng.random_range(0.0..1.0));
        let Some(x) = objective.fit(&p, &e, aim).unwrap().x else {
            continue;
        };
        let t = objective.fit(&p, &e, aim).unwrap().formation_time_s;
        fitted += 1;
        let full = problem.target.variables();
        let mut placement: Vec<f64> = full.iter().map(|v| v.pinned.unwrap_or(0.0)).collect();
        let free: Vec<usize> = (0..full.len()).filter(|&j| full[j].pinned.is_none()).collect();
        for (a, &j) in free.iter().enumerate() {
            placement[j] = x[a];
        }
        let slots = problem.target.slots(&placement, problem.vehicles.len()).unwrap();
        for (i, v) in problem.vehicles.iter().enumerate() {
            let rho = x[k + i];
            assert!(rho >= v.r_min_m && rho <= 4.0 * v.r_min_m, "radius {rho}");
            // A fresh Dubins query, independent of the fit: the length arrives at T within
            // the speed range (to the objective's 0.5 ms tie resolution at full speed).
            let l = dubins::shortest(v.start, slots[e.assignment[i]], rho)
                .unwrap()
                .length();
            assert!(
                l >= t * v.v_min_mps - 1e-6,
                "vehicle {i}: {l} m too short for T = {t} s"
            );
            assert!(
                l <= (t + 5e-4) * v.v_max_mps,
                "vehicle {i}: {l} m too long for T = {t} s"
            );
        }
        // The objective's evaluation of the fitted vector has no window violation.
        let ev = objective.evaluation(&x).unwrap();
        assert_eq!(ev.speed_violation_s, 0.0, "{:?}", ev.windows_s);
        assert_eq!(objective.dimension(), x.len());
    }
    assert!(fitted >= 6, "only {fitted} of 12 placements fitted");
}

#[test]
fn the_swarm_search_plans_the_same_for_any_thread_count() {
    let run = |threads: usize| {
        let spec = SwarmSpec {
            vehicles: 30,
            ..SwarmSpec::default()
        };
        let mut p = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| plan(circle_to_circle(&spec)));
        p.optimizer.wall_time_s = 0.0;
        p
    };
    let a = run(1);
    assert_eq!(a, run(2));
    assert_eq!(a, run(3));
}
