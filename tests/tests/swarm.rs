//! Swarm-scale planning at CI size: a 30-vehicle circle-to-circle swarm succeeds
//! under the optimal assignment, checked by an independent dense-sampled separation scan; the
//! optimal assignment is never worse than the fixed one on a seeded sweep; the shipped swarm
//! scenarios are the generator's cases.

use reform_bench::generator::{random_problem, ProblemSpec, TargetKind};
use reform_bench::swarm::{circle_to_circle, SwarmSpec};
#[path = "common/dense_scan.rs"]
mod dense_scan;
use dense_scan::dense_min_separation;

use reform_core::optimizer::Budget;
use reform_core::plan::Plan;
use reform_core::planner::Planner;
use reform_core::problem::SlotAssignment;
use reform_optimizers::Pso;

#[test]
fn thirty_vehicles_succeed_under_the_optimal_assignment() {
    let spec = SwarmSpec {
        vehicles: 30,
        ..SwarmSpec::default()
    };
    let problem = circle_to_circle(&spec);
    let d_min = problem.options.d_min_m;
    let planner = Planner::new(problem).unwrap();
    let plan = planner.plan(&Pso::default(), Budget::Iterations(60), 7).unwrap();
    assert!(plan.success(), "{:?}", plan.violations());
    let t = plan.formation_time_s;
    let mut slots: Vec<usize> = plan.vehicles.iter().map(|v| v.slot).collect();
    slots.sort_unstable();
    assert_eq!(slots, (0..30).collect::<Vec<_>>(), "a permutation");
    for (v, veh) in plan.vehicles.iter().zip(&planner.problem().vehicles) {
        assert!(
            v.pose_at_time(t).distance_to(&v.slot_pose) < 1e-6,
            "{} on its slot at T",
            v.id
        );
        assert!(v.speed_mps >= veh.v_min_mps - 1e-9 && v.speed_mps <= veh.v_max_mps + 1e-9);
    }
    let dense = dense_min_separation(&plan);
    assert!(dense >= d_min, "dense minimum {dense} m");
    let reported = plan.min_separation_m();
    assert!(
        reported <= dense + 1e-6 && reported >= dense - 0.25,
        "{reported} vs {dense}"
    );
}

/// Whether plan `a` is worse than plan `b`: it fails where `b` succeeds, or both succeed and
/// it forms later (beyond the objective's millisecond tie resolution).
fn worse(a: &Plan, b: &Plan) -> bool {
    b.success()
        && (!a.success()
            || a.formation_time_s > b.formation_time_s + reform_core::objective::T_TIE_RESOLUTION_S)
}

#[test]
fn optimal_is_never_worse_than_fixed_on_a_seeded_sweep() {
    let (mut compared, mut better) = (0, 0);
    for i in 0..24_u64 {
        let spec = ProblemSpec {
            vehicles: 3 + (i % 6) as usize,
            target: [TargetKind::Circle, TargetKind::Triangle][(i % 2) as usize],
            ..ProblemSpec::default()
        };
        let Ok(mut problem) = random_problem(&spec, 11, i) else {
            continue;
        };
        problem.options.assignment = SlotAssignment::Fixed;
        let fixed = Planner::new(problem)
            .unwrap()
            .plan(&Pso::default(), Budget::Iterations(25), 3)
            .unwrap();
        let mut problem = random_problem(&spec, 11, i).unwrap();
        problem.options.assignment = SlotAssignment::Optimal;
        let optimal = Planner::new(problem)
            .unwrap()
            .plan(&Pso::default(), Budget::Iterations(25), 3)
            .unwrap();
        assert!(
            !worse(&optimal, &fixed),
            "problem {i}: optimal {:?} {} s vs fixed {:?} {} s",
            optimal.violations(),
            optimal.formation_time_s,
            fixed.violations(),
            fixed.formation_time_s
        );
        compared += 1;
        if worse(&fixed, &optimal) {
            better += 1;
        }
    }
    assert!(compared >= 20, "{compared} problems compared");
    // The sweep must contain problems where the choice of slots matters.
    assert!(better > 0, "optimal beat fixed on none of {compared}");
}

#[test]
fn the_shipped_swarm_scenarios_are_the_generator_cases() {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/swarm");
    for n in [50, 100] {
        let path = dir.join(format!("circle_to_circle_{n}.toml"));
        let s = reform_scenario::Scenario::from_path(&path).unwrap();
        let want = circle_to_circle(&SwarmSpec {
            vehicles: n,
            ..SwarmSpec::default()
        });
        assert_eq!(s.problem.vehicles.len(), n);
        assert_eq!(s.problem.options.assignment, SlotAssignment::Optimal);
        assert_eq!(s.problem.options.d_min_m, want.options.d_min_m);
        for (a, b) in s.problem.vehicles.iter().zip(&want.vehicles) {
            assert_eq!(a.id, b.id);
            assert!(a.start.distance_to(&b.start) < 1e-5, "{}", a.id);
            assert!(reform_core::angle::signed_difference(a.start.heading, b.start.heading).abs() < 1e-7);
            assert_eq!(
                (a.v_min_mps, a.v_max_mps, a.r_min_m),
                (b.v_min_mps, b.v_max_mps, b.r_min_m)
            );
        }
        let theta = [0.3];
        for (p, q) in s
            .problem
            .target
            .slots(&theta, n)
            .unwrap()
            .iter()
            .zip(&want.target.slots(&theta, n).unwrap())
        {
            assert!(p.distance_to(q) < 1e-5);
        }
    }
}
