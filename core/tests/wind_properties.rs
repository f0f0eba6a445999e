//! Tests of wind-aware planning (`reform_core::wind`, docs/model.md (23)-(25)): in calm air the
//! forming time and the paths are the Dubins ones; in wind the ground track, integrated by RK4
//! from the airspeed along the path's curvature plus the wind (nothing of the planner's air
//! targets), ends on the ground slot at T; the exact air-frame separation is the ground one; the
//! continuous-curvature family plans in wind the same way.

use reform_core::cc_steer::CcSteer;
use reform_core::dubins::{self, Dubins};
use reform_core::path::Path;
use reform_core::separation::{min_separation_until, PreparedTrack};
use reform_core::steering::Steering;
use reform_core::wind::{forming_time_in_wind, ground_pose_at_time, Wind, WindArrival};
use reform_core::Pose;
use std::f64::consts::{FRAC_PI_2, PI};

/// RK4 steps per second of flight. The heading rate is constant (arcs) or linear (clothoids) in
/// time on each segment, so RK4 integrates the heading exactly and the position to about
/// `T (v kappa dt)^4 / 2880`: below 1e-12 m for 100 s at 20 m/s on 150 m arcs.
const RK4_STEPS_PER_S: f64 = 50.0;

/// The paper's triangle-to-circle geometry: starts, and the circle's slots for `theta_1`.
fn paper_case(theta_1: f64) -> (Vec<Pose>, Vec<Pose>) {
    let starts = vec![
        Pose::new(0.0, 0.0, 0.0),
        Pose::new(-100.0, -100.0, 0.0),
        Pose::new(100.0, -100.0, 0.0),
    ];
    let slots = (0..3)
        .map(|i| {
            let th = theta_1 + 2.0 * PI * i as f64 / 3.0;
            Pose::new(300.0 + 200.0 * th.cos(), 300.0 + 200.0 * th.sin(), th + FRAC_PI_2)
        })
        .collect();
    (starts, slots)
}

/// The ground pose at `t_end` of a vehicle that flies the curvature program of `path` at airspeed
/// `v` in `wind`, by RK4 on `x' = v cos psi + W_x, y' = v sin psi + W_y, psi' = v kappa`, each
/// segment's curvature taken from its end curvatures and length only.
fn rk4_ground_end(path: &impl Path, v: f64, wind: Wind, t_end: f64) -> Pose {
    let start = path.pose_at(0.0);
    let (mut x, mut y, mut psi) = (start.x, start.y, start.heading);
    let mut t_now = 0.0;
    for seg in path.segments() {
        let duration = seg.length_m / v;
        if duration <= 0.0 {
            continue;
        }
        let kappa =
            |tau: f64| seg.curvature_start + (seg.curvature_end - seg.curvature_start) * tau / duration;
        let n = (duration * RK4_STEPS_PER_S).ceil().max(1.0) as usize;
        let h = duration / n as f64;
        for k in 0..n {
            let tau = k as f64 * h;
            let f = |tau: f64, psi: f64| {
                (
                    v * psi.cos() + wind.east_mps,
                    v * psi.sin() + wind.north_mps,
                    v * kappa(tau),
                )
            };
            let k1 = f(tau, psi);
            let k2 = f(tau + h / 2.0, psi + h / 2.0 * k1.2);
            let k3 = f(tau + h / 2.0, psi + h / 2.0 * k2.2);
            let k4 = f(tau + h, psi + h * k3.2);
            x += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            y += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            psi += h / 6.0 * (k1.2 + 2.0 * k2.2 + 2.0 * k3.2 + k4.2);
        }
        t_now += duration;
    }
    // Any time left (a rounding of T = l / v) drifts with the wind along the final heading.
    let rest = (t_end - t_now).max(0.0);
    Pose::new(
        x + rest * (v * psi.cos() + wind.east_mps),
        y + rest * (v * psi.sin() + wind.north_mps),
        psi,
    )
}

fn assert_lands_on_slots<P: Path>(arrival: &WindArrival<P>, slots: &[Pose], wind: Wind, what: &str) {
    let t = arrival.formation_time_s;
    for (i, (path, slot)) in arrival.paths.iter().zip(slots).enumerate() {
        let v = arrival.airspeeds_mps[i];
        let end = rk4_ground_end(path, v, wind, t);
        assert!(
            end.distance_to(slot) < 1e-6,
            "{what}: vehicle {i} ends {end:?}, slot {slot:?}"
        );
        assert!(reform_core::angle::signed_difference(end.heading, slot.heading).abs() < 1e-9);
        // The closed-form ground pose agrees.
        assert!(ground_pose_at_time(path, v, wind, t).distance_to(slot) < 1e-6);
    }
}

#[test]
fn calm_air_is_the_dubins_plan() {
    let (starts, slots) = paper_case(1.0);
    let radii = [150.0, 180.0, 210.0];
    let a = forming_time_in_wind(
        &Dubins::default(),
        &starts,
        &slots,
        &radii,
        &[20.0; 3],
        Wind::CALM,
    )
    .unwrap();
    let mut t: f64 = 0.0;
    for i in 0..3 {
        let p = dubins::shortest(starts[i], slots[i], radii[i]).unwrap();
        assert_eq!(a.paths[i], p);
        assert_eq!(a.air_targets[i], slots[i]);
        t = t.max(p.length() / 20.0);
    }
    assert_eq!(a.formation_time_s, t);
    assert_eq!(a.iterations, 1);
}

#[test]
fn in_wind_the_ground_tracks_end_on_the_slots_at_t() {
    let (starts, slots) = paper_case(1.0);
    let radii = [150.0, 180.0, 210.0];
    let mut jumps = 0;
    for speed in [5.0, 10.0] {
        for from_deg in [0.0f64, 90.0, 180.0, 225.0, 300.0] {
            let wind = Wind::from_speed_and_direction(speed, from_deg.to_radians()).unwrap();
            let a =
                forming_time_in_wind(&Dubins::default(), &starts, &slots, &radii, &[20.0; 3], wind).unwrap();
            let what = format!("{speed} m/s from {from_deg} deg");
            assert_lands_on_slots(&a, &slots, wind, &what);
            // Every vehicle flies at most the top airspeed, and T is the earliest such time:
            // 2 ns earlier (targets then where they are at that time) some vehicle would need
            // more. The slowest flies at the top airspeed, unless T is where a path jumps shorter.
            let fastest = a.airspeeds_mps.iter().copied().fold(0.0, f64::max);
            assert!(fastest <= 20.0 + 1e-6, "{what}: {fastest}");
            let t_before = a.formation_time_s - 2e-9;
            let latest_before = (0..3)
                .map(|i| {
                    dubins::shortest_length(starts[i], wind.air_target(slots[i], t_before), radii[i]).unwrap()
                        / 20.0
                })
                .fold(0.0, f64::max);
            assert!(
                latest_before > t_before - 1e-9,
                "{what}: all could arrive by {t_before}"
            );
            if (fastest - 20.0).abs() > 1e-6 {
                jumps += 1;
            }
            // A contraction of factor |W| / v_max, or the bisection after it: bounded work.
            assert!(a.iterations <= 150, "{what}: {} steps", a.iterations);
            // The wind changes T: the calm-air plan would not arrive.
            let calm = forming_time_in_wind(
                &Dubins::default(),
                &starts,
                &slots,
                &radii,
                &[20.0; 3],
                Wind::CALM,
            )
            .unwrap();
            assert!((a.formation_time_s - calm.formation_time_s).abs() > 0.1, "{what}");
        }
    }
    assert!(jumps <= 2, "{jumps} of 10 winds ended on a jump");
}

#[test]
fn ground_separation_equals_the_exact_air_frame_separation() {
    let (starts, slots) = paper_case(0.4);
    let radii = [150.0, 160.0, 240.0];
    let wind = Wind::from_speed_and_direction(10.0, 0.7).unwrap();
    let a = forming_time_in_wind(&Dubins::default(), &starts, &slots, &radii, &[20.0; 3], wind).unwrap();
    let t_end = a.formation_time_s;
    let tracks: Vec<PreparedTrack> = a
        .paths
        .iter()
        .zip(&a.airspeeds_mps)
        .map(|(p, v)| PreparedTrack::new(p, *v))
        .collect();
    let exact = min_separation_until(&tracks, t_end, 0.0).unwrap().distance_m;
    // Ground positions every 10 ms (the drift added to each air pose).
    let steps = (t_end * 100.0).ceil() as usize;
    let mut sampled = f64::INFINITY;
    for k in 0..=steps {
        let t = t_end * k as f64 / steps as f64;
        let g: Vec<Pose> = (0..3)
            .map(|i| ground_pose_at_time(&a.paths[i], a.airspeeds_mps[i], wind, t))
            .collect();
        for i in 0..3 {
            for j in i + 1..3 {
                sampled = sampled.min(g[i].distance_to(&g[j]));
            }
        }
    }
    // The exact minimum is at most the sampled one, and within the 10 ms of relative motion
    // (two vehicles at 20 m/s close at most 0.4 m per 10 ms, the error is quadratic near a
    // minimum) above it.
    assert!(exact <= sampled + 1e-9, "{exact} > {sampled}");
    assert!(sampled - exact < 0.05, "{exact} vs {sampled}");
}

#[test]
fn the_continuous_curvature_family_plans_in_wind_too() {
    let (starts, slots) = paper_case(1.0);
    let radii = [150.0, 180.0, 210.0];
    let family = CcSteer::from_roll_rate(10f64.to_radians(), 20.0).unwrap();
    for speed in [5.0, 10.0] {
        let wind = Wind::from_speed_and_direction(speed, PI).unwrap();
        let a = forming_time_in_wind(&family, &starts, &slots, &radii, &[20.0; 3], wind).unwrap();
        assert_lands_on_slots(&a, &slots, wind, &format!("clothoid, {speed} m/s"));
        let dubins =
            forming_time_in_wind(&Dubins::default(), &starts, &slots, &radii, &[20.0; 3], wind).unwrap();
        assert!(a.formation_time_s >= dubins.formation_time_s - 1e-6);
        assert!(a.formation_time_s < 1.05 * dubins.formation_time_s);
        for p in &a.paths {
            assert!(family.shortest_length(p.start, p.end(), p.radius_m).unwrap() <= p.length() + 1e-9);
        }
    }
}

#[test]
fn bad_inputs_name_the_field() {
    let (starts, slots) = paper_case(1.0);
    let d = Dubins::default();
    let nan_wind = Wind {
        east_mps: f64::NAN,
        north_mps: 0.0,
    };
    let e = forming_time_in_wind(&d, &starts, &slots, &[150.0; 3], &[20.0; 3], nan_wind).unwrap_err();
    assert!(e.to_string().contains("wind.east_mps"), "{e}");
    let e = forming_time_in_wind(&d, &starts, &slots, &[150.0; 2], &[20.0; 3], Wind::CALM).unwrap_err();
    assert!(e.to_string().contains("radii_m"), "{e}");
    let e =
        forming_time_in_wind(&d, &starts, &slots, &[150.0; 3], &[20.0, 0.0, 20.0], Wind::CALM).unwrap_err();
    assert!(e.to_string().contains("v_max_mps[1]"), "{e}");
}
