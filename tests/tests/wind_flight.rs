//! The paper's triangle-to-circle case planned for a steady wind (docs/model.md (23)-(25)) and
//! flown by the simulator in that wind: arrival spread below 1 s, cross-track error below 2 m
//! and separation at least d_min with the gusts off, spread below 2 s with them; the ground
//! poses of the plan end on the slots at T; calm air plans exactly as without a wind.

use reform_adapters::sim::{simulate, AircraftParams, SimConfig, WindConfig};
use reform_core::plan::Plan;
use reform_core::plan_check::check_plan;
use reform_core::planner::DEFAULT_BUDGET;
use reform_core::wind::Wind;
use reform_core::Planner;
use reform_optimizers::Pso;
use reform_scenario::paper_cases::triangle_to_circle;

/// The paper's d_min, metres.
const D_MIN_M: f64 = 40.0;

fn plan_in(wind: Wind) -> (Plan, Vec<AircraftParams>) {
    plan_with(wind, 0.0)
}

/// The paper's case planned for `wind` with `reserve_mps` of airspeed in reserve, and its
/// aircraft.
fn plan_with(wind: Wind, reserve_mps: f64) -> (Plan, Vec<AircraftParams>) {
    let mut problem = triangle_to_circle();
    problem.options.wind = wind;
    problem.options.speed_reserve_mps = reserve_mps;
    let aircraft = problem
        .vehicles
        .iter()
        .map(AircraftParams::from_vehicle)
        .collect();
    let plan = Planner::new(problem)
        .unwrap()
        .plan(&Pso::default(), DEFAULT_BUDGET, 7)
        .unwrap();
    (plan, aircraft)
}

#[test]
fn calm_air_plans_as_without_a_wind() {
    let (mut calm, _) = plan_in(Wind::from_speed_and_direction(0.0, 1.0).unwrap());
    let plain = Planner::new(triangle_to_circle())
        .unwrap()
        .plan(&Pso::default(), DEFAULT_BUDGET, 7)
        .unwrap();
    // Equal but for the wall time of the search.
    calm.optimizer.wall_time_s = plain.optimizer.wall_time_s;
    assert_eq!(calm, plain);
    // A calm plan's file has no wind key.
    assert!(serde_json::to_value(&calm).unwrap()["problem"]
        .get("wind")
        .is_none());
}

#[test]
fn planned_and_flown_in_5_and_10_mps_of_wind() {
    let calm_t = plan_in(Wind::CALM).0.formation_time_s;
    for (speed, from_deg) in [(5.0, 180.0f64), (10.0, 180.0), (5.0, 45.0), (10.0, 300.0)] {
        let from = from_deg.to_radians();
        let wind = Wind::from_speed_and_direction(speed, from).unwrap();
        let (plan, aircraft) = plan_in(wind);
        let what = format!("{speed} m/s from {from_deg} deg");
        assert!(plan.success(), "{what}: {:?}", plan.violations());
        assert_eq!(plan.wind(), wind);
        assert!(
            (plan.formation_time_s - calm_t).abs() > 0.05,
            "{what}: T as in calm air"
        );
        // Over the ground each vehicle is on its slot at T (its air path ends at G - W T).
        for (i, v) in plan.vehicles.iter().enumerate() {
            let g = plan.ground_pose_at_time(i, plan.formation_time_s).unwrap();
            assert!(
                g.distance_to(&v.slot_pose) < 1e-6,
                "{what}: {} at {g:?}, slot {:?}",
                v.id,
                v.slot_pose
            );
            assert!(
                v.speed_mps <= 20.0 + 1e-9 && v.speed_mps >= 15.0 - 1e-9,
                "{what}: airspeed {}",
                v.speed_mps
            );
        }
        assert!(plan.min_separation_m() >= D_MIN_M, "{what}");
        // The plan file records the wind in its problem echo, and the re-check of a loaded
        // plan accepts it (each air path ends on G - W T); without its wind it is refused.
        let json = serde_json::to_value(&plan).unwrap();
        assert!(
            (json["problem"]["wind"]["east_mps"].as_f64().unwrap() - wind.east_mps).abs() < 1e-12,
            "{what}: {}",
            json["problem"]["wind"]
        );
        let loaded: Plan = serde_json::from_value(json).unwrap();
        assert_eq!(loaded, plan);
        check_plan(&loaded).unwrap_or_else(|e| panic!("{what}: {e}"));
        let mut calm = loaded.clone();
        calm.problem.wind = Wind::CALM;
        let e = check_plan(&calm).unwrap_err().to_string();
        assert!(e.contains("path end"), "{what}: {e}");
        let config = SimConfig {
            wind: WindConfig::constant(speed, from),
            seed: 7,
            ..SimConfig::default()
        };
        let r = simulate(&plan, &aircraft, &config).unwrap().report;
        let spread = r.arrival_spread_s.unwrap();
        eprintln!(
            "{what}: T {:.2} s, spread {spread:.2} s, cross-track {:.2} m, separation {:.1} m",
            plan.formation_time_s,
            r.max_cross_track_m,
            r.min_separation.unwrap().distance_m
        );
        assert!(spread < 1.0, "{what}: spread {spread} s");
        assert!(
            r.max_cross_track_m < 2.0,
            "{what}: cross-track {} m",
            r.max_cross_track_m
        );
        assert!(
            r.min_separation.unwrap().distance_m >= D_MIN_M,
            "{what}: {:?}",
            r.min_separation
        );
        for v in &r.vehicles {
            assert!(v.slot_error_at_arrival_m < 5.0, "{what}: {v:?}");
        }
        // With the default gusts (20 % of the mean, seeded), the plan above (speeds up to the
        // envelope's ends) is not asserted: a vehicle planned at v_max cannot make up a head
        // gust. Planned with the reserve `reform simulate --wind` keeps (one gust standard
        // deviation, at most 1 m/s), the spread stays below the 2 s for three gust
        // seeds.
        let sigma = WindConfig::gusty(speed, from).planning_reserve_mps(5.0);
        let (reserved, _) = plan_with(wind, sigma);
        assert!(reserved.success(), "{what}: {:?}", reserved.violations());
        assert!(
            reserved.formation_time_s >= plan.formation_time_s - 1e-9,
            "{what}"
        );
        for v in &reserved.vehicles {
            assert!(
                v.speed_mps >= 15.0 + sigma - 1e-9 && v.speed_mps <= 20.0 - sigma + 1e-9,
                "{what}: {} at {} m/s with a reserve of {sigma} m/s",
                v.id,
                v.speed_mps
            );
        }
        for seed in GUST_SEEDS {
            let gusty = SimConfig {
                wind: WindConfig::gusty(speed, from),
                seed,
                ..config
            };
            let spread = simulate(&plan, &aircraft, &gusty)
                .unwrap()
                .report
                .arrival_spread_s
                .unwrap();
            let g = simulate(&reserved, &aircraft, &gusty).unwrap().report;
            let reserved_spread = g.arrival_spread_s.unwrap();
            eprintln!(
                "{what}, gusts seed {seed}: spread {spread:.2} s without reserve; T {:.2} s, spread \
                 {reserved_spread:.2} s, cross-track {:.2} m, separation {:.1} m with {sigma} m/s reserve",
                reserved.formation_time_s,
                g.max_cross_track_m,
                g.min_separation.unwrap().distance_m
            );
            assert!(
                reserved_spread < GUSTY_SPREAD_GOAL_S,
                "{what}, gusts seed {seed}: spread {reserved_spread} s"
            );
            assert!(
                g.min_separation.unwrap().distance_m >= D_MIN_M,
                "{what}, gusts seed {seed}"
            );
        }
    }
}

#[test]
fn a_speed_reserve_is_checked_and_named() {
    for (r, why) in [
        (-1.0, "must be >= 0"),
        (f64::NAN, "speed_reserve_mps"),
        (2.6, "leaves no speed"),
    ] {
        let mut problem = triangle_to_circle();
        problem.options.speed_reserve_mps = r;
        let e = Planner::new(problem).unwrap_err().to_string();
        assert!(e.contains("speed_reserve_mps") && e.contains(why), "{r}: {e}");
    }
    let mut problem = triangle_to_circle();
    problem.options.speed_reserve_mps = 1.0;
    problem.options.speed_model = reform_core::problem::SpeedModel::Profile;
    let e = Planner::new(problem).unwrap_err().to_string();
    assert!(e.contains("constant speed model"), "{e}");
}

#[test]
fn a_calm_air_plan_flown_in_wind_arrives_spread() {
    // The comparison: the calm-air plan in 5 m/s from the west arrives seconds apart.
    let (plan, aircraft) = plan_in(Wind::CALM);
    let config = SimConfig {
        wind: WindConfig::constant(5.0, std::f64::consts::PI),
        seed: 7,
        ..SimConfig::default()
    };
    let r = simulate(&plan, &aircraft, &config).unwrap().report;
    assert!(
        r.arrival_spread_s.unwrap() > 2.0,
        "spread {:?}",
        r.arrival_spread_s
    );
}

/// The goal for the arrival spread with the gusts on, seconds.
const GUSTY_SPREAD_GOAL_S: f64 = 2.0;

/// Gust seeds flown: three independent draws of the seeded gusts.
const GUST_SEEDS: [u64; 3] = [7, 8, 9];
