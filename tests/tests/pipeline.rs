//! The whole pipeline across the crates, on the scenario files a user copies: file -> problem
//! -> plan -> JSON -> simulator -> mission files, each step checked against what the step
//! before it promised.

#[path = "common/dense_scan.rs"]
mod dense_scan;
use dense_scan::{dense_min_separation, DENSE_DT_S};

use reform_adapters::geodesy::GeoPoint;
use reform_adapters::mission::{plan_missions, wpl, MissionOptions};
use reform_adapters::sim::{simulate, AircraftParams, SimConfig};
use reform_core::plan::Plan;
use reform_scenario::{PlanRun, Scenario};
use std::path::PathBuf;

/// A path must end on its slot pose; 1e-6 m is far above the rounding of a closed-form Dubins
/// path of a few kilometres (about 1e-12 m) and far below any error that would matter.
const END_TOLERANCE_M: f64 = 1e-6;

/// How far above the true minimum the planner may report the separation, metres: its scan's
/// guard (`docs/planner.md`, the separation check).
const SEPARATION_REPORT_TOLERANCE_M: f64 = 0.5;

fn scenarios_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

fn plan_scenario(path: &std::path::Path) -> (PlanRun, Plan) {
    let run = Scenario::from_path(path)
        .and_then(Scenario::into_run)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let plan = run.plan().unwrap();
    (run, plan)
}

#[test]
fn every_shipped_scenario_plans_to_a_plan_that_checks_out() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(scenarios_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 5, "the paper's cases ship as files: {files:?}");
    for path in files {
        let (run, plan) = plan_scenario(&path);
        let problem = run.planner.problem();
        let name = path.display();
        assert!(plan.success(), "{name}: {:?}", plan.violations());
        assert_eq!(plan.seed, run.seed, "{name}: the seed is reported");
        let t = plan.formation_time_s;
        for (k, (v, veh)) in plan.vehicles.iter().zip(&problem.vehicles).enumerate() {
            assert_eq!(v.id, veh.id);
            // The path ends on the slot's air-frame target (the slot itself in calm air,
            // `G - W T` in a scenario's wind), and the vehicle is on its slot over the ground
            // at T.
            let target = plan.wind().air_target(v.slot_pose, t);
            assert!(
                v.path.end().distance_to(&target) < END_TOLERANCE_M,
                "{name}: {}",
                v.id
            );
            assert!(
                plan.ground_pose_at_time(k, t).unwrap().distance_to(&v.slot_pose) < END_TOLERANCE_M,
                "{name}: {}",
                v.id
            );
            assert!(v.path.min_radius_m() >= veh.r_min_m, "{name}: {}", v.id);
        }
        assert!(
            plan.min_separation_m() >= problem.options.d_min_m,
            "{name}: {}",
            plan.min_separation_m()
        );
        // Independently of the planner's own figure: the vehicles' positions sampled densely
        // over [0, T] (T itself included) never come closer than d_min, and the closest
        // sample agrees with the reported minimum within the scan's and the planner's
        // resolutions.
        let scanned = dense_min_separation(&plan);
        assert!(scanned >= problem.options.d_min_m, "{name}: sampled {scanned} m");
        let v_rel = 2.0 * problem.vehicles.iter().map(|v| v.v_max_mps).fold(0.0, f64::max);
        let resolution_m = SEPARATION_REPORT_TOLERANCE_M + v_rel * DENSE_DT_S / 2.0;
        assert!(
            (scanned - plan.min_separation_m()).abs() <= resolution_m,
            "{name}: sampled {scanned} m, reported {} m",
            plan.min_separation_m()
        );
        // The JSON a ground station or another planner reads gives back the same plan.
        let json = serde_json::to_string(&plan).unwrap();
        let back: Plan = serde_json::from_str(&json).unwrap();
        assert_eq!(back, plan, "{name}");
    }
}

#[test]
fn the_paper_case_is_flown_as_planned_and_exported_to_missions() {
    let (run, plan) = plan_scenario(&scenarios_dir().join("triangle_to_circle.toml"));
    assert!(plan.success());

    let aircraft: Vec<AircraftParams> = run
        .planner
        .problem()
        .vehicles
        .iter()
        .map(AircraftParams::from_vehicle)
        .collect();
    let outcome = simulate(&plan, &aircraft, &SimConfig::default()).unwrap();
    let report = &outcome.report;
    assert!(report.success, "{:?}", report.failures);
    assert!(report.max_cross_track_m < 2.0, "{}", report.max_cross_track_m);
    assert!(report.arrival_spread_s.unwrap() < 1.0);
    assert!(report.min_separation_m.unwrap() >= run.planner.problem().options.d_min_m);

    let home = GeoPoint::new(28.2, 112.9, 50.0, "home").unwrap();
    let missions = plan_missions(&plan, &MissionOptions::new(home)).unwrap();
    assert_eq!(missions.len(), plan.vehicles.len());
    for m in &missions {
        let text = wpl::to_wpl(m);
        let (_, items) = wpl::parse_wpl(&text).unwrap();
        assert_eq!(items.len(), m.items.len());
        for (a, b) in items.iter().zip(&m.items) {
            assert_eq!(a.command_id(), b.command_id());
        }
    }
}
