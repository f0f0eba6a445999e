//! The clothoid family end to end on the paper's case: plans whose end poses an independent
//! integration of their curvature confirms, with continuous, bounded curvature and sharpness;
//! `plan_check` accepting them and refusing them tampered; their certified separation against a
//! dense scan; and flown by the simulator with its roll-rate limit against the Dubins plan of the
//! same case.

#[path = "common/dense_scan.rs"]
mod dense_scan;

use dense_scan::{dense_min_separation, DENSE_DT_S};
use reform_adapters::sim::{simulate, AircraftParams, SimConfig};
use reform_core::path::Path;
use reform_core::path_family::{PathFamily, DEFAULT_ROLL_RATE_DEG_S};
use reform_core::plan::{Plan, PlannedPath};
use reform_core::plan_check::check_plan;
use reform_core::planner::DEFAULT_BUDGET;
use reform_core::Planner;
use reform_core::Pose;
use reform_optimizers::Pso;
use reform_scenario::paper_cases::triangle_to_circle;
use std::sync::OnceLock;

/// Step of the independent RK4 integration of a path's curvature, metres: the curvature is
/// piecewise linear in arc length with kinks at the segment joins, where RK4 drops to second
/// order; 5 cm steps keep the end pose within micrometres over a 1.2 km path (measured below
/// 1e-7 m), far inside the plan's own end tolerance of a millimetre.
const RK4_STEP_M: f64 = 0.05;

/// How far the integrated end may be from the slot, metres: the plan check's own end
/// tolerance (`plan_check::END_POSITION_TOL_M`).
const END_TOL_M: f64 = 1e-3;

/// Sampling step of the curvature checks, metres.
const CURVATURE_SAMPLE_M: f64 = 0.25;

/// Relative slack of the curvature and sharpness bounds: the transitions are `kappa / sigma`
/// long, and dividing back rounds by a few ulps.
const BOUND_REL_TOL: f64 = 1e-9;

/// The ratio of the clothoid plan's largest cross-track error to the Dubins plan's that the
/// family must reach (at most half).
const CROSS_TRACK_RATIO_MAX: f64 = 0.5;

/// How much longer the clothoid plan's forming time may be than the Dubins plan's (2 %).
const T_RATIO_MAX: f64 = 1.02;

/// How far the bank rate flown along a clothoid plan may exceed the planned roll-rate limit,
/// as a fraction of it: the transitions ask for exactly the limit at `v_max` (at zero bank),
/// and the guidance's cross-track and heading corrections add to it (measured 0.8 % on the
/// paper's case); 2 % bounds that, far below the aircraft's own limit (three times the
/// planned one).
const GUIDANCE_RATE_ALLOWANCE: f64 = 0.02;

fn plan_of(family: PathFamily) -> Plan {
    let mut problem = triangle_to_circle();
    problem.options.path_family = family;
    Planner::new(problem)
        .unwrap()
        .plan(&Pso::default(), DEFAULT_BUDGET, 7)
        .unwrap()
}

fn clothoid_plan() -> &'static Plan {
    static PLAN: OnceLock<Plan> = OnceLock::new();
    PLAN.get_or_init(|| plan_of(PathFamily::CLOTHOID))
}

fn dubins_plan() -> &'static Plan {
    static PLAN: OnceLock<Plan> = OnceLock::new();
    PLAN.get_or_init(|| plan_of(PathFamily::Dubins))
}

/// The end pose of `path` by RK4 on `x' = cos psi, y' = sin psi, psi' = kappa(s)` from its start,
/// with the curvature read from `curvature_at` only (not the path's own poses).
fn integrate(path: &PlannedPath) -> Pose {
    let len = path.length();
    let n = (len / RK4_STEP_M).ceil() as usize;
    let h = len / n as f64;
    let start = path.start();
    let (mut x, mut y, mut psi) = (start.x, start.y, start.heading);
    let f = |s: f64, psi: f64| (psi.cos(), psi.sin(), path.curvature_at(s));
    for k in 0..n {
        let s = k as f64 * h;
        let k1 = f(s, psi);
        let k2 = f(s + 0.5 * h, psi + 0.5 * h * k1.2);
        let k3 = f(s + 0.5 * h, psi + 0.5 * h * k2.2);
        let k4 = f(s + h, psi + h * k3.2);
        x += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        y += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        psi += h / 6.0 * (k1.2 + 2.0 * k2.2 + 2.0 * k3.2 + k4.2);
    }
    Pose::new(x, y, psi)
}

#[test]
fn clothoid_plans_end_on_their_slots_with_continuous_bounded_curvature() {
    let plan = clothoid_plan();
    assert!(plan.success(), "{:?}", plan.violations());
    assert_eq!(
        plan.problem.path_family,
        PathFamily::Clothoid {
            roll_rate_deg_s: DEFAULT_ROLL_RATE_DEG_S
        }
    );
    for (v, veh) in plan.vehicles.iter().zip(&plan.problem.vehicles) {
        let PlannedPath::Clothoid(c) = &v.path else {
            panic!("{}: not a clothoid path: {:?}", v.id, v.path);
        };
        let end = integrate(&v.path);
        assert!(
            end.distance_to(&v.slot_pose) < END_TOL_M,
            "{}: integrated end {end:?}, slot {:?}",
            v.id,
            v.slot_pose
        );
        let dh = reform_core::angle::signed_difference(end.heading, v.slot_pose.heading).abs();
        assert!(dh < 1e-6, "{}: heading off by {dh}", v.id);
        // The largest sharpness: the roll rate at v_max, docs/model.md (20).
        let sigma_max = 9.80665 * DEFAULT_ROLL_RATE_DEG_S.to_radians() / veh.v_max_mps.powi(3);
        assert!(c.sharpness_max_per_m2 <= sigma_max * (1.0 + BOUND_REL_TOL));
        let kappa_max = 1.0 / c.radius_m;
        let len = v.path.length();
        let n = (len / CURVATURE_SAMPLE_M).ceil() as usize;
        let mut prev = v.path.curvature_at(0.0);
        assert_eq!(prev, 0.0, "{}: starts banked", v.id);
        for k in 1..=n {
            let s = len * k as f64 / n as f64;
            let kappa = v.path.curvature_at(s);
            assert!(
                kappa.abs() <= kappa_max * (1.0 + BOUND_REL_TOL),
                "{}: {kappa} at {s}",
                v.id
            );
            // Continuous with bounded sharpness: no change faster than sigma_max per metre.
            let ds = len / n as f64;
            assert!(
                (kappa - prev).abs() <= sigma_max * ds * (1.0 + 1e-6) + 1e-15,
                "{}: curvature jumps from {prev} to {kappa} at {s} m",
                v.id
            );
            prev = kappa;
        }
        assert!(prev.abs() < 1e-12, "{}: ends banked ({prev})", v.id);
    }
}

#[test]
fn plan_check_accepts_honest_and_refuses_tampered_clothoid_plans() {
    let plan = clothoid_plan();
    let report = check_plan(plan).unwrap();
    assert!(report.min_separation.is_some());
    let tamper = |edit: &dyn Fn(&mut serde_json::Value)| -> String {
        let mut v = serde_json::to_value(plan).unwrap();
        edit(&mut v);
        let p: Plan = serde_json::from_value(v).unwrap();
        check_plan(&p).unwrap_err().to_string()
    };
    let seg = |v: &mut serde_json::Value, j: usize| -> serde_json::Value {
        v["vehicles"][0]["path"]["segments"][j].clone()
    };
    // A segment moved off the end of the one before it.
    let e = tamper(&|v| {
        let x = seg(v, 1)["start"]["x"].as_f64().unwrap();
        v["vehicles"][0]["path"]["segments"][1]["start"]["x"] = (x + 0.5).into();
    });
    assert!(
        e.contains("path continuity") && e.contains("segments[1].start"),
        "{e}"
    );
    // A jump of the curvature (a bank-angle jump) where the first transition meets the arc:
    // the arc made to start at less than the transition's end curvature.
    let e = tamper(&|v| {
        let k = seg(v, 0)["curvature_end"].as_f64().unwrap();
        v["vehicles"][0]["path"]["segments"][1]["curvature_start"] = (0.9 * k).into();
    });
    assert!(
        e.contains("continuous curvature") && e.contains("segments[1].curvature_start"),
        "{e}"
    );
    // A transition's end curvature changed: its end moves, so the next segment no longer
    // starts there.
    let e = tamper(&|v| {
        v["vehicles"][0]["path"]["segments"][0]["curvature_end"] = 0.001.into();
    });
    assert!(e.contains("path continuity"), "{e}");
    // A sharper path than the roll-rate limit allows.
    let e = tamper(&|v| {
        let s = v["vehicles"][0]["path"]["sharpness_max_per_m2"].as_f64().unwrap();
        v["vehicles"][0]["path"]["sharpness_max_per_m2"] = (2.0 * s).into();
    });
    assert!(e.contains("sharpness_max_per_m2"), "{e}");
    // A curvature beyond 1 / radius.
    let e = tamper(&|v| {
        v["vehicles"][0]["path"]["radius_m"] = 1000.0.into();
    });
    assert!(e.contains("path curvature") || e.contains("radius"), "{e}");
    // A segment made longer: the path no longer ends on its slot.
    let e = tamper(&|v| {
        let n = v["vehicles"][0]["path"]["segments"].as_array().unwrap().len();
        let l = seg(v, n - 1)["length_m"].as_f64().unwrap();
        v["vehicles"][0]["path"]["segments"][n - 1]["length_m"] = (l + 3.0).into();
    });
    assert!(e.contains("path end") || e.contains("arrival"), "{e}");
    // A clothoid path in a plan that says it is made of Dubins paths.
    let e = tamper(&|v| {
        v["problem"].as_object_mut().unwrap().remove("path_family");
    });
    assert!(
        e.contains("path family") && e.contains("vehicles[0].path.family"),
        "{e}"
    );
    // A slower roll-rate limit in the echo than the paths were planned for.
    let e = tamper(&|v| {
        v["problem"]["path_family"]["roll_rate_deg_s"] = 5.0.into();
    });
    assert!(e.contains("sharpness_max_per_m2"), "{e}");
}

#[test]
fn clothoid_separation_is_a_proven_bound_against_a_dense_scan() {
    let plan = clothoid_plan();
    let s = plan.min_separation.unwrap();
    let dense = dense_min_separation(plan);
    // The bound is below every sampled distance, and the reported distance (attained) is no
    // farther above the sampled minimum than sampling can miss (40 m/s closing for DENSE_DT_S).
    assert!(s.lower_bound_m <= dense + 1e-9, "{s:?} vs dense {dense}");
    assert!(s.distance_m <= dense + 1e-9, "{s:?} vs dense {dense}");
    assert!(
        dense - s.distance_m <= 40.0 * DENSE_DT_S,
        "{s:?} vs dense {dense}"
    );
    assert!(s.distance_m - s.lower_bound_m <= 1e-3, "{s:?}");
}

#[test]
fn clothoid_plan_flies_within_the_roll_rate_and_halves_the_cross_track_error() {
    let (clothoid, dubins) = (clothoid_plan(), dubins_plan());
    let aircraft: Vec<AircraftParams> = triangle_to_circle()
        .vehicles
        .iter()
        .map(AircraftParams::from_vehicle)
        .collect();
    let fly = |plan: &Plan| simulate(plan, &aircraft, &SimConfig::default()).unwrap().report;
    let (rc, rd) = (fly(clothoid), fly(dubins));
    assert!(rc.success && rd.success, "{:?} {:?}", rc.failures, rd.failures);
    let planned_deg_s = DEFAULT_ROLL_RATE_DEG_S;
    let aircraft_deg_s = aircraft[0].roll_rate_max_rad_s.to_degrees();
    for v in &rc.vehicles {
        assert!(
            v.max_bank_rate_deg_s <= planned_deg_s * (1.0 + GUIDANCE_RATE_ALLOWANCE),
            "{}: {} deg/s against the planned {planned_deg_s}",
            v.id,
            v.max_bank_rate_deg_s
        );
    }
    // The Dubins plan asks for bank jumps: some vehicle rolls at the aircraft's own limit.
    let dubins_rate = rd
        .vehicles
        .iter()
        .map(|v| v.max_bank_rate_deg_s)
        .fold(0.0, f64::max);
    assert!(dubins_rate > 0.99 * aircraft_deg_s, "{dubins_rate}");
    assert!(
        rc.max_cross_track_m <= CROSS_TRACK_RATIO_MAX * rd.max_cross_track_m,
        "clothoid {} m, Dubins {} m",
        rc.max_cross_track_m,
        rd.max_cross_track_m
    );
    assert!(
        clothoid.formation_time_s <= T_RATIO_MAX * dubins.formation_time_s
            && clothoid.formation_time_s >= dubins.formation_time_s,
        "clothoid T {} s, Dubins T {} s",
        clothoid.formation_time_s,
        dubins.formation_time_s
    );
}
