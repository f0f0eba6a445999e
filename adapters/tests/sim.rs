//! The simulator against independent truths: the paper's case in calm air meets the paper's
//! path-following figures, a straight line is followed exactly, wind shows larger errors and
//! runs are deterministic for a seed.

#[path = "support/paper_case.rs"]
mod paper_case;

use reform_adapters::sim::guidance::L1Guidance;
use reform_adapters::sim::hand_plan::constant_speed_plan;
use reform_adapters::sim::{simulate, AircraftParams, HoldPattern, SimConfig, WindConfig};
use reform_core::vehicle::Vehicle;
use reform_core::Pose;

/// How far a flown distance between two vehicles may be from the planned one, metres: each
/// follows its path to under 2 m (the paper's figure, asserted below), so a distance moves by
/// under 4 m; 5 m leaves a margin for the 50 Hz sampling.
const FOLLOWING_SEPARATION_TOLERANCE_M: f64 = 5.0;

fn paper_aircraft() -> Vec<AircraftParams> {
    paper_case::vehicles()
        .iter()
        .map(AircraftParams::from_vehicle)
        .collect()
}

#[test]
fn paper_case_in_calm_air_meets_the_paper_figures() {
    let plan = paper_case::plan();
    assert!(plan.success(), "{:?}", plan.violations());
    let out = simulate(&plan, &paper_aircraft(), &SimConfig::default()).unwrap();
    let r = &out.report;
    assert!(r.max_cross_track_m < 2.0, "cross-track {}", r.max_cross_track_m);
    assert!(
        r.arrival_spread_s.unwrap() < 1.0,
        "spread {:?}",
        r.arrival_spread_s
    );
    let sep = r.min_separation.unwrap();
    assert!(sep.distance_m >= 40.0, "{sep:?}");
    // Each phase against its own truth. Re-forming (t <= T): the flown minimum is within a
    // few metres of the planned one (the paths are followed to under 2 m each, so a distance
    // moves by under 4 m). Holding (t > T): the vehicles circle rigidly on their slots, so
    // the distances are those between the slot poses, again within the following error.
    let trace = &out.trace;
    let phase_min = |hold: bool| {
        trace
            .time_s
            .iter()
            .zip(&trace.min_separation_m)
            .filter(|(t, _)| (**t > plan.formation_time_s) == hold)
            .map(|(_, d)| *d)
            .fold(f64::INFINITY, f64::min)
    };
    let (forming, holding) = (phase_min(false), phase_min(true));
    assert!(
        (forming - plan.min_separation_m()).abs() < FOLLOWING_SEPARATION_TOLERANCE_M,
        "flown {forming} planned {}",
        plan.min_separation_m()
    );
    let slots: Vec<_> = plan.vehicles.iter().map(|v| v.slot_pose).collect();
    let slot_min = (0..slots.len())
        .flat_map(|i| (i + 1..slots.len()).map(move |j| (i, j)))
        .map(|(i, j)| slots[i].distance_to(&slots[j]))
        .fold(f64::INFINITY, f64::min);
    assert!(
        (holding - slot_min).abs() < FOLLOWING_SEPARATION_TOLERANCE_M,
        "holding {holding} slots {slot_min}"
    );
    assert!(holding >= 40.0, "{holding}");
    assert!(r.success, "{:?}", r.failures);
    for v in &r.vehicles {
        assert_eq!(v.capture_time_s, Some(0.0));
        assert!(v.arrival_error_s.unwrap().abs() < 0.5, "{v:?}");
        assert!(v.slot_error_at_arrival_m < 5.0, "{v:?}");
        // The formation holds: after a minute on the circle every vehicle is at its slot.
        assert!(v.final_slot_error_m < 2.0, "{v:?}");
        assert!(v.airspeed_range_mps[0] >= 15.0 - 1e-9 && v.airspeed_range_mps[1] <= 20.0 + 1e-9);
    }
    // The run covers the formation time plus the default hold, one sample per step.
    let steps = ((plan.formation_time_s + 60.0) / 0.02).round() as usize;
    assert_eq!(out.trace.len(), steps + 1);
    assert_eq!(out.trace.min_separation_m.len(), steps + 1);
}

#[test]
fn park_original_form_cuts_the_corners_by_more() {
    // Without the curvature feed-forward the reference point on the path starts each turn
    // L1 / 2 early: the cross-track error at the junctions grows, the run stays stable.
    let plan = paper_case::plan();
    let base = simulate(&plan, &paper_aircraft(), &SimConfig::default()).unwrap();
    let cfg = SimConfig {
        guidance: L1Guidance {
            feed_forward: false,
            ..L1Guidance::default()
        },
        ..SimConfig::default()
    };
    let park = simulate(&plan, &paper_aircraft(), &cfg).unwrap();
    assert!(park.report.max_cross_track_m > base.report.max_cross_track_m);
    assert!(park.report.max_cross_track_m < 10.0);
}

fn straight_plan() -> (reform_core::plan::Plan, Vec<AircraftParams>) {
    let v = Vehicle::new("solo", Pose::new(0.0, 0.0, 0.0), 15.0, 20.0, 150.0);
    let plan = constant_speed_plan(
        std::slice::from_ref(&v),
        &[Pose::new(1000.0, 0.0, 0.0)],
        &[150.0],
        40.0,
        1,
    )
    .unwrap();
    (plan, vec![AircraftParams::from_vehicle(&v)])
}

#[test]
fn a_straight_line_is_followed_with_zero_error() {
    let (plan, aircraft) = straight_plan();
    assert_eq!(plan.formation_time_s, 50.0);
    let out = simulate(&plan, &aircraft, &SimConfig::default()).unwrap();
    let r = &out.report;
    assert!(r.max_cross_track_m < 1e-9, "{}", r.max_cross_track_m);
    let v = &r.vehicles[0];
    // Flown at the planned 20 m/s from the start: arrival at 1000 / 20 = 50 s.
    assert!(v.arrival_error_s.unwrap().abs() < 1e-6, "{v:?}");
    assert!(v.slot_error_at_arrival_m < 1e-6, "{v:?}");
    assert_eq!(r.min_separation, None);
    assert_eq!(r.arrival_spread_s, Some(0.0));
    assert!(r.success, "{:?}", r.failures);
}

#[test]
fn a_steady_crosswind_on_a_straight_is_flown_crabbed_without_error() {
    // Established on course, the aircraft crabs into a 5 m/s crosswind at 20 m/s airspeed by
    // asin(5 / 20) and flies the line exactly (L1 steers the ground velocity).
    let (plan, aircraft) = straight_plan();
    let cfg = SimConfig {
        wind: WindConfig::constant(5.0, std::f64::consts::FRAC_PI_2),
        hold: Some(HoldPattern::Straight),
        ..SimConfig::default()
    };
    let out = simulate(&plan, &aircraft, &cfg).unwrap();
    let v = &out.trace.vehicles[0];
    let peak = v.cross_track_m.iter().fold(0.0_f64, |m, e| m.max(e.abs()));
    assert!(peak < 1e-6, "{peak}");
    // Wind from the north (pi/2) blows south: the nose points north of east.
    let crab = (5.0_f64 / 20.0).asin();
    let last = *v.heading_rad.last().unwrap();
    assert!((last - crab).abs() < 1e-6, "{last} vs {crab}");
    // Ground speed along the line is sqrt(20^2 - 5^2) at the start; time keeping then asks
    // for more airspeed, within v_max = 20: the vehicle arrives late, and says so.
    assert!((v.ground_speed_mps[0] - (400.0_f64 - 25.0).sqrt()).abs() < 1e-9);
    assert!(out.report.vehicles[0].arrival_error_s.unwrap() > 0.0);
}

#[test]
fn a_gust_blows_the_vehicle_off_and_guidance_brings_it_back() {
    let (plan, aircraft) = straight_plan();
    let cfg = SimConfig {
        wind: WindConfig::gusty(5.0, std::f64::consts::FRAC_PI_2),
        seed: 5,
        hold: Some(HoldPattern::Straight),
        ..SimConfig::default()
    };
    let out = simulate(&plan, &aircraft, &cfg).unwrap();
    let ct = &out.trace.vehicles[0].cross_track_m;
    let peak = ct.iter().fold(0.0_f64, |m, e| m.max(e.abs()));
    assert!(peak > 0.05 && peak < 10.0, "{peak}");
    assert!(out.report.vehicles[0].rms_cross_track_m < peak);
}

#[test]
fn in_a_5_mps_gusty_wind_the_run_completes_and_shows_larger_errors() {
    let plan = paper_case::plan();
    let calm = simulate(&plan, &paper_aircraft(), &SimConfig::default()).unwrap();
    let cfg = SimConfig {
        wind: WindConfig::gusty(5.0, 45f64.to_radians()),
        seed: 3,
        ..SimConfig::default()
    };
    let windy = simulate(&plan, &paper_aircraft(), &cfg).unwrap();
    let (c, w) = (&calm.report, &windy.report);
    assert!(
        w.max_cross_track_m > c.max_cross_track_m,
        "{} vs {}",
        w.max_cross_track_m,
        c.max_cross_track_m
    );
    assert!(w.max_cross_track_m.is_finite() && w.max_cross_track_m < 50.0);
    assert!(w.arrival_spread_s.is_some());
    let rms =
        |r: &reform_adapters::sim::SimReport| r.vehicles.iter().map(|v| v.rms_cross_track_m).sum::<f64>();
    assert!(rms(w) > rms(c));
    // Honest report: success is exactly the thresholds' verdict.
    let meets = w.max_cross_track_m <= 2.0
        && w.arrival_spread_s.unwrap() <= 1.0
        && w.min_separation_m.unwrap() >= 40.0;
    assert_eq!(w.success, meets, "{:?}", w.failures);
    assert_eq!(w.failures.is_empty(), meets);
}

#[test]
fn same_seed_same_run_other_seed_other_gusts() {
    let plan = paper_case::plan();
    let cfg = |seed| SimConfig {
        wind: WindConfig::gusty(4.0, 1.0),
        seed,
        duration_s: Some(30.0),
        ..SimConfig::default()
    };
    let a = simulate(&plan, &paper_aircraft(), &cfg(11)).unwrap();
    let b = simulate(&plan, &paper_aircraft(), &cfg(11)).unwrap();
    let c = simulate(&plan, &paper_aircraft(), &cfg(12)).unwrap();
    assert_eq!(a.trace, b.trace);
    assert_eq!(a.report, b.report);
    assert_ne!(a.trace.vehicles[0].x_m, c.trace.vehicles[0].x_m);
}

#[test]
fn bad_settings_are_errors_naming_the_field() {
    let (plan, aircraft) = straight_plan();
    let cfg = SimConfig {
        step_s: 0.0,
        ..SimConfig::default()
    };
    let e = simulate(&plan, &aircraft, &cfg).unwrap_err().to_string();
    assert!(e.contains("sim.step_s") && e.contains('0'), "{e}");
    let e = simulate(&plan, &[], &SimConfig::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("sim.aircraft"), "{e}");
    let cfg = SimConfig {
        wind: WindConfig::constant(f64::NAN, 0.0),
        ..SimConfig::default()
    };
    let e = simulate(&plan, &aircraft, &cfg).unwrap_err().to_string();
    assert!(e.contains("sim.wind.speed_mps"), "{e}");
}

#[test]
fn the_svg_draws_every_path_and_both_time_series() {
    let plan = paper_case::plan();
    let cfg = SimConfig {
        duration_s: Some(40.0),
        ..SimConfig::default()
    };
    let out = simulate(&plan, &paper_aircraft(), &cfg).unwrap();
    let svg = reform_adapters::sim::plot::svg(&plan, &out.trace, &out.report).unwrap();
    assert!(svg.starts_with("<svg"));
    // 3 planned + 3 flown paths, 3 cross-track lines, 1 separation line, the d_min dashes.
    assert!(
        svg.matches("<polyline").count() >= 10,
        "{}",
        svg.matches("<polyline").count()
    );
    for text in [
        "planned (grey) and flown paths",
        "cross-track error",
        "closest pair distance",
        "uav3",
    ] {
        assert!(svg.contains(text), "missing {text}");
    }
}

#[test]
fn a_plan_with_speed_profiles_is_flown_on_time() {
    // Every vehicle starts at 17 m/s and ends at the common 18 m/s (Clarabel profiles of the
    // speed model, core::speed_qp); the simulator follows the profile, not the constant speed.
    use reform_core::speed_envelope::SpeedLimits;
    use reform_core::speed_qp::{smooth_profile, DEFAULT_INTERVALS};
    let mut plan = paper_case::plan();
    // Starting below v_max, the longest path needs a little longer than the constant plan.
    let t = plan.formation_time_s + 5.0;
    plan.formation_time_s = t;
    for (vp, v) in plan.vehicles.iter_mut().zip(paper_case::vehicles()) {
        let limits = SpeedLimits::of_vehicle(&v);
        vp.profile = Some(smooth_profile(&vp.path, &limits, 17.0, 18.0, t, DEFAULT_INTERVALS).unwrap());
    }
    let out = simulate(&plan, &paper_aircraft(), &SimConfig::default()).unwrap();
    let r = &out.report;
    assert!((r.hold_speed_mps - 18.0).abs() < 1e-6, "{}", r.hold_speed_mps);
    assert!((out.trace.vehicles[0].airspeed_mps[0] - 17.0).abs() < 1e-9);
    assert!(r.max_cross_track_m < 2.0, "{}", r.max_cross_track_m);
    assert!(r.arrival_spread_s.unwrap() < 1.0, "{:?}", r.arrival_spread_s);
    for v in &r.vehicles {
        assert!((v.planned_arrival_s - t).abs() < 1e-3, "{v:?}");
        assert!(v.arrival_error_s.unwrap().abs() < 0.5, "{v:?}");
    }
}

/// The kinematic model behind the engine interface: what `step_with` must reproduce.
struct KinematicEngine {
    params: Vec<AircraftParams>,
    started: bool,
    fail_at_step: Option<usize>,
    steps: usize,
}

impl reform_adapters::sim::dynamics::FleetDynamics for KinematicEngine {
    fn name(&self) -> &'static str {
        "kinematic-through-the-interface"
    }

    fn start(
        &mut self,
        states: &[reform_adapters::sim::AircraftState],
        _wind_mps: reform_core::math::Vector2,
        altitude_m: f64,
    ) -> Result<(), reform_adapters::AdapterError> {
        assert_eq!(states.len(), self.params.len());
        assert_eq!(altitude_m, 100.0);
        self.started = true;
        Ok(())
    }

    fn step(
        &mut self,
        states: &mut [reform_adapters::sim::AircraftState],
        commands: &[reform_adapters::sim::aircraft::Command],
        wind_mps: reform_core::math::Vector2,
        dt_s: f64,
    ) -> Result<(), reform_adapters::AdapterError> {
        assert!(self.started);
        self.steps += 1;
        if self.fail_at_step == Some(self.steps) {
            return Err(reform_adapters::AdapterError::Engine {
                engine: "test",
                reason: "stopped answering".into(),
            });
        }
        for ((s, c), p) in states.iter_mut().zip(commands).zip(&self.params) {
            *s = s.step(p, c, wind_mps, dt_s);
        }
        Ok(())
    }
}

#[test]
fn an_engine_behind_the_interface_gets_the_same_commands_and_gives_the_same_run() {
    // The kinematic model as an external engine must give the kinematic run exactly: the
    // runner's guidance, wind and recording are the same for every engine.
    let plan = paper_case::plan();
    let config = SimConfig {
        wind: WindConfig::gusty(4.0, 1.0),
        seed: 5,
        duration_s: Some(40.0),
        ..SimConfig::default()
    };
    let direct = simulate(&plan, &paper_aircraft(), &config).unwrap();
    let mut engine = KinematicEngine {
        params: paper_aircraft(),
        started: false,
        fail_at_step: None,
        steps: 0,
    };
    let through =
        reform_adapters::sim::simulate_with(&plan, &paper_aircraft(), &config, &mut engine, 100.0).unwrap();
    assert_eq!(engine.steps, 2000);
    assert_eq!(direct.trace, through.trace);
    assert_eq!(direct.report, through.report);
    // An engine that fails is an error, not a report.
    let mut failing = KinematicEngine {
        params: paper_aircraft(),
        started: false,
        fail_at_step: Some(10),
        steps: 0,
    };
    let e = reform_adapters::sim::simulate_with(&plan, &paper_aircraft(), &config, &mut failing, 100.0)
        .unwrap_err();
    assert!(e.to_string().contains("test engine: stopped answering"), "{e}");
}
