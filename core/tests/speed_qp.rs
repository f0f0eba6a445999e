//! Speed profiles and arrival windows (core/src/speed/speed_envelope.rs, core/src/speed/speed_qp.rs)
//! checked against closed forms of constant-acceleration kinematics and against the limits at
//! every node.

use reform_core::dubins;
use reform_core::math::GRAVITY_MPS2;
use reform_core::path::{Path, Segment};
use reform_core::speed_envelope::{arrival_window, SpeedLimits};
use reform_core::speed_profile::SpeedProfile;
use reform_core::speed_qp::{smooth_profile, SpeedQp, ARRIVAL_TOLERANCE_S, DEFAULT_INTERVALS};
use reform_core::{CoreError, Pose};

/// Slack on speeds, accelerations and squared speeds read back from a solved profile: the
/// profile is clipped into the envelope, so only rounding (far below 1e-9) remains.
const LIMIT_SLACK: f64 = 1e-7;

/// A path of straights and arcs given by `(length_m, curvature)`; poses are not needed here.
struct Pieces(Vec<(f64, f64)>);

impl Path for Pieces {
    fn length(&self) -> f64 {
        self.0.iter().map(|p| p.0).sum()
    }
    fn pose_at(&self, _s: f64) -> Pose {
        Pose::new(0.0, 0.0, 0.0)
    }
    fn curvature_at(&self, s: f64) -> f64 {
        let mut acc = 0.0;
        for &(len, k) in &self.0 {
            acc += len;
            if s <= acc {
                return k;
            }
        }
        0.0
    }
    fn segments(&self) -> Vec<Segment> {
        self.0
            .iter()
            .map(|&(length_m, k)| Segment {
                start: Pose::new(0.0, 0.0, 0.0),
                length_m,
                curvature_start: k,
                curvature_end: k,
            })
            .collect()
    }
}

fn limits(v_min: f64, v_max: f64, a_max: f64, bank_deg: Option<f64>) -> SpeedLimits {
    SpeedLimits {
        v_min_mps: v_min,
        v_max_mps: v_max,
        accel_max_mps2: a_max,
        bank_max_rad: bank_deg.map(f64::to_radians),
    }
}

/// Checks every limit at every node and the arrival time; returns the largest |acceleration|.
fn assert_flyable<P: Path>(path: &P, lim: &SpeedLimits, p: &SpeedProfile, v0: f64, v1: f64, t: f64) {
    let n = p.s_m.len();
    assert_eq!(p.speed_mps.len(), n);
    assert_eq!(p.time_s.len(), n);
    assert!((p.s_m[0]).abs() < 1e-12);
    assert!((p.s_m[n - 1] - path.length()).abs() < 1e-9);
    assert!(
        (p.speed_mps[0] - v0).abs() < 1e-9,
        "start speed {}",
        p.speed_mps[0]
    );
    assert!(
        (p.speed_mps[n - 1] - v1).abs() < 1e-9,
        "end speed {}",
        p.speed_mps[n - 1]
    );
    assert!(
        (p.arrival_time_s() - t).abs() <= 1e-3,
        "arrival {} vs {t}",
        p.arrival_time_s()
    );
    let mut t_acc = 0.0;
    for k in 0..n {
        let v = p.speed_mps[k];
        assert!(
            v >= lim.v_min_mps - LIMIT_SLACK && v <= lim.v_max_mps + LIMIT_SLACK,
            "v[{k}] = {v}"
        );
        if k + 1 < n {
            let ds = p.s_m[k + 1] - p.s_m[k];
            assert!(ds > 0.0);
            let (v0, v1) = (p.speed_mps[k], p.speed_mps[k + 1]);
            let accel = (v1 * v1 - v0 * v0) / (2.0 * ds);
            assert!(
                accel.abs() <= lim.accel_max_mps2 + LIMIT_SLACK,
                "a[{k}] = {accel}"
            );
            // Time at every node from the constant-acceleration kinematics of the interval.
            t_acc += 2.0 * ds / (v0 + v1);
            assert!((p.time_s[k + 1] - t_acc).abs() < 1e-9, "t[{}]", k + 1);
            // Bank limit on arcs, docs/model.md (2): v^2 <= g tan(phi) / kappa on both ends.
            let kappa = path.curvature_at(0.5 * (p.s_m[k] + p.s_m[k + 1])).abs();
            if let (Some(phi), true) = (lim.bank_max_rad, kappa > 0.0) {
                let cap = GRAVITY_MPS2 * phi.tan() / kappa;
                assert!(
                    v0 * v0 <= cap + LIMIT_SLACK && v1 * v1 <= cap + LIMIT_SLACK,
                    "bank at {k}"
                );
            }
        }
    }
}

#[test]
fn equal_end_speeds_at_l_over_t_give_a_constant_profile() {
    // Straight 600 m, arc of radius 200 m (bank limit 30 deg allows 33.6 m/s there: not
    // binding), straight 300 m; l = 1214.16 m, T chosen so that l / T = 18 m/s.
    let arc = 200.0 * std::f64::consts::FRAC_PI_3;
    let path = Pieces(vec![(600.0, 0.0), (arc, 1.0 / 200.0), (300.0, 0.0)]);
    let lim = limits(15.0, 20.0, 1.0, Some(30.0));
    let t = path.length() / 18.0;
    let p = smooth_profile(&path, &lim, 18.0, 18.0, t, DEFAULT_INTERVALS).unwrap();
    assert_flyable(&path, &lim, &p, 18.0, 18.0, t);
    for (k, v) in p.speed_mps.iter().enumerate() {
        assert!((v - 18.0).abs() < 1e-4, "v[{k}] = {v}");
    }
}

#[test]
fn constant_profile_on_a_dubins_path() {
    let from = Pose::new(0.0, 0.0, 0.0);
    let to = Pose::new(300.0, 500.0, std::f64::consts::PI);
    let path = dubins::shortest(from, to, 150.0).unwrap();
    // r_min 150 at v_max 20: the derived bank limit is never binding on this path.
    let mut vehicle = reform_core::vehicle::Vehicle::new("a", from, 15.0, 20.0, 150.0);
    vehicle.accel_max_mps2 = 0.5;
    let lim = SpeedLimits::of_vehicle(&vehicle);
    let v = 16.5;
    let t = path.length() / v;
    let p = smooth_profile(&path, &lim, v, v, t, DEFAULT_INTERVALS).unwrap();
    assert_flyable(&path, &lim, &p, v, v, t);
    assert!(p.speed_mps.iter().all(|x| (x - v).abs() < 1e-4));
}

/// Straight `l1`, arc of radius `rho`, straight `l2`, flown from and to `v_max`.
fn straight_arc_straight() -> (Pieces, SpeedLimits, f64) {
    let rho = 60.0;
    let lim = limits(10.0, 22.0, 1.5, Some(30.0));
    let path = Pieces(vec![(500.0, 0.0), (250.0, -1.0 / rho), (400.0, 0.0)]);
    (path, lim, rho)
}

#[test]
fn window_matches_closed_form_with_binding_bank_limit() {
    let (path, lim, rho) = straight_arc_straight();
    let (vmax, vmin, a) = (lim.v_max_mps, lim.v_min_mps, lim.accel_max_mps2);
    let vc = (rho * GRAVITY_MPS2 * lim.bank_max_rad.unwrap().tan()).sqrt(); // 14.57 m/s
    assert!(vc < vmax);
    // Earliest: v_max, brake at a to vc exactly at the arc, hold vc over the arc, accelerate
    // at a back to v_max. Braking distance (vmax^2 - vc^2) / (2a), time (vmax - vc) / a.
    let d = (vmax * vmax - vc * vc) / (2.0 * a);
    let earliest = (500.0 - d) / vmax + (vmax - vc) / a + 250.0 / vc + (vmax - vc) / a + (400.0 - d) / vmax;
    // Latest: brake to v_min as soon as possible, hold, accelerate to v_max at the very end.
    let d_min = (vmax * vmax - vmin * vmin) / (2.0 * a);
    let latest = 2.0 * (vmax - vmin) / a + (path.length() - 2.0 * d_min) / vmin;
    let w = arrival_window(&path, &lim, vmax, vmax).unwrap();
    assert!(
        (w.earliest_s - earliest).abs() < 1e-9,
        "{} vs {earliest}",
        w.earliest_s
    );
    assert!((w.latest_s - latest).abs() < 1e-9, "{} vs {latest}", w.latest_s);
    // The QP grid realises the same window.
    let qp = SpeedQp::new(&path, &lim, vmax, vmax, DEFAULT_INTERVALS).unwrap();
    assert!((qp.window().earliest_s - earliest).abs() < 1e-9);
    assert!((qp.window().latest_s - latest).abs() < 1e-9);
}

#[test]
fn on_a_binding_bank_limit_the_arc_speed_is_the_bank_speed() {
    let (path, lim, rho) = straight_arc_straight();
    let vc = (rho * GRAVITY_MPS2 * lim.bank_max_rad.unwrap().tan()).sqrt();
    let mut qp = SpeedQp::new(&path, &lim, 22.0, 22.0, DEFAULT_INTERVALS).unwrap();
    // At the earliest arrival the profile flies the whole arc at the bank-limited speed
    // sqrt(rho g tan phi_max); 10 ms later it may not exceed it and stays close on average.
    for extra in [0.0, 0.01] {
        let t = qp.window().earliest_s + extra;
        let p = qp.solve(t).unwrap();
        assert_flyable(&path, &lim, &p, 22.0, 22.0, t);
        let on_arc: Vec<f64> = p
            .s_m
            .iter()
            .zip(&p.speed_mps)
            .filter(|(s, _)| **s >= 500.0 + 1e-6 && **s <= 750.0 - 1e-6)
            .map(|(_, v)| *v)
            .collect();
        assert!(on_arc.len() > 10);
        let fastest_on_arc = on_arc.iter().copied().fold(0.0, f64::max);
        assert!(
            fastest_on_arc <= vc + 1e-9,
            "arc speed {fastest_on_arc} above {vc}"
        );
        if extra == 0.0 {
            let worst = on_arc.iter().map(|v| (v - vc).abs()).fold(0.0, f64::max);
            assert!(worst <= 1e-9, "arc speed off by {worst}");
        } else {
            // The arc can absorb at most the 10 ms of delay: by Jensen (1/v convex), the mean
            // arc speed is at least 250 / (250 / vc + 0.01).
            let mean = on_arc.iter().sum::<f64>() / on_arc.len() as f64;
            let bound = 250.0 / (250.0 / vc + extra);
            assert!(mean >= bound - 1e-4, "mean arc speed {mean} below {bound}");
        }
    }
}

#[test]
fn triangle_window_on_a_short_straight() {
    // 100 m straight from and to 15 m/s, v_max 20, a 1: v_max is out of reach (it needs
    // 87.5 m each way), so the fastest profile accelerates to the apex b = 225 + 2 * 1 * 50
    // at mid-path and brakes: T = 2 (sqrt(325) - 15) / 1. The slowest brakes to v_min 12
    // (needs (225 - 144) / 2 = 40.5 m each way) and flies 19 m at 12 m/s.
    let path = Pieces(vec![(100.0, 0.0)]);
    let lim = limits(12.0, 20.0, 1.0, None);
    let w = arrival_window(&path, &lim, 15.0, 15.0).unwrap();
    let earliest = 2.0 * (325.0_f64.sqrt() - 15.0);
    let latest = 2.0 * 3.0 + 19.0 / 12.0;
    assert!((w.earliest_s - earliest).abs() < 1e-9, "{}", w.earliest_s);
    assert!((w.latest_s - latest).abs() < 1e-9, "{}", w.latest_s);
}

#[test]
fn limits_hold_at_every_node_across_the_window() {
    let from = Pose::new(0.0, 0.0, 0.0);
    let to = Pose::new(-200.0, 400.0, 1.0);
    let path = dubins::shortest(from, to, 120.0).unwrap();
    let lim = limits(15.0, 20.0, 0.4, Some(20.0)); // cap at 120 m: 20.8 m/s, not binding
    let (v0, v1) = (19.5, 16.0);
    let mut qp = SpeedQp::new(&path, &lim, v0, v1, DEFAULT_INTERVALS).unwrap();
    let w = qp.window();
    assert!(w.earliest_s > path.length() / lim.v_max_mps);
    assert!(w.latest_s < path.length() / lim.v_min_mps);
    for frac in [0.02, 0.25, 0.5, 0.75, 0.98] {
        let t = w.earliest_s + frac * (w.latest_s - w.earliest_s);
        let p = qp.solve(t).unwrap();
        assert_flyable(&path, &lim, &p, v0, v1, t);
        assert!((p.arrival_time_s() - t).abs() <= ARRIVAL_TOLERANCE_S);
        // The linearised time row converges in a few solves, without the blend fallback.
        assert!(!qp.last_corrected(), "needed the fallback at {frac}");
        assert!(qp.last_solves() <= 4, "{} solves at {frac}", qp.last_solves());
        // Re-solving the updated solver gives what a fresh build gives.
        let fresh = smooth_profile(&path, &lim, v0, v1, t, DEFAULT_INTERVALS).unwrap();
        let diff = p
            .speed_mps
            .iter()
            .zip(&fresh.speed_mps)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(diff < 1e-3, "re-solve differs by {diff} m/s");
    }
}

#[test]
fn the_qp_profile_is_smoother_than_the_blend_of_the_extremes() {
    // The blend L + lambda (U - L) on time is feasible; the QP optimum must not be rougher.
    let path = Pieces(vec![(400.0, 0.0), (300.0, 1.0 / 150.0), (500.0, 0.0)]);
    let lim = limits(14.0, 21.0, 0.8, None);
    let mut qp = SpeedQp::new(&path, &lim, 20.0, 15.0, DEFAULT_INTERVALS).unwrap();
    let w = qp.window();
    let t = 0.5 * (w.earliest_s + w.latest_s);
    let p = qp.solve(t).unwrap();
    let (fast, slow) = (qp.fastest(), qp.slowest());
    let roughness = |v: &dyn Fn(usize) -> f64, s: &[f64]| -> f64 {
        let a: Vec<f64> = (0..s.len() - 1)
            .map(|k| (v(k + 1).powi(2) - v(k).powi(2)) / (2.0 * (s[k + 1] - s[k])))
            .collect();
        (0..a.len() - 1)
            .map(|k| (a[k + 1] - a[k]).powi(2) / (0.5 * (s[k + 2] - s[k])))
            .sum()
    };
    let j_qp = roughness(&|k| p.speed_mps[k], &p.s_m);
    // Blend on time by bisection over lambda.
    let (mut lo, mut hi) = (0.0, 1.0);
    let mix =
        |l: f64, k: usize| (slow.speed_mps[k].powi(2) * (1.0 - l) + fast.speed_mps[k].powi(2) * l).sqrt();
    for _ in 0..80 {
        let mid: f64 = 0.5 * (lo + hi);
        let s = &p.s_m;
        let time: f64 = (0..s.len() - 1)
            .map(|k| 2.0 * (s[k + 1] - s[k]) / (mix(mid, k) + mix(mid, k + 1)))
            .sum();
        if time > t {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let j_blend = roughness(&|k| mix(lo, k), &p.s_m);
    assert!(j_qp <= j_blend * (1.0 + 1e-6), "QP {j_qp} vs blend {j_blend}");
    assert!(
        j_qp < 0.5 * j_blend,
        "the QP should be much smoother: {j_qp} vs {j_blend}"
    );
}

#[test]
fn arrival_outside_the_window_is_an_error_carrying_the_window() {
    let (path, lim, _) = straight_arc_straight();
    let mut qp = SpeedQp::new(&path, &lim, 22.0, 22.0, DEFAULT_INTERVALS).unwrap();
    let w = qp.window();
    for t in [w.earliest_s - 0.01, w.latest_s + 0.01, 1.0] {
        match qp.solve(t) {
            Err(CoreError::ArrivalOutsideWindow {
                requested_s,
                earliest_s,
                latest_s,
            }) => {
                assert_eq!(requested_s, t);
                assert_eq!(earliest_s, w.earliest_s);
                assert_eq!(latest_s, w.latest_s);
            }
            other => panic!("expected ArrivalOutsideWindow, got {other:?}"),
        }
    }
    assert!(matches!(qp.solve(f64::NAN), Err(CoreError::NotFinite { .. })));
}

#[test]
fn bad_speeds_and_unreachable_ends_are_typed_errors() {
    let path = Pieces(vec![(100.0, 0.0)]);
    let lim = limits(12.0, 20.0, 1.0, None);
    match arrival_window(&path, &lim, 25.0, 15.0) {
        Err(CoreError::InvalidParameter { field, value, .. }) => {
            assert_eq!(field, "v_start_mps");
            assert_eq!(value, "25");
        }
        other => panic!("{other:?}"),
    }
    // From 12 to 20 m/s needs (400 - 144) / 2 = 128 m > 100 m.
    assert!(matches!(
        arrival_window(&path, &lim, 12.0, 20.0),
        Err(CoreError::Infeasible(_))
    ));
    // An arc too tight for v_min under the bank limit: cap at 10 m radius, 20 deg is 5.97 m/s.
    let tight = Pieces(vec![(200.0, 0.0), (20.0, 0.1), (200.0, 0.0)]);
    let lim = limits(12.0, 20.0, 1.0, Some(20.0));
    assert!(matches!(
        arrival_window(&tight, &lim, 15.0, 15.0),
        Err(CoreError::Infeasible(_))
    ));
    assert!(matches!(
        SpeedQp::new(&path, &limits(12.0, 20.0, 1.0, None), 15.0, 15.0, 1),
        Err(CoreError::InvalidParameter { .. })
    ));
}

#[test]
fn times_just_inside_the_window_ends_give_flyable_profiles() {
    let (path, lim, _) = straight_arc_straight();
    let mut qp = SpeedQp::new(&path, &lim, 22.0, 15.0, DEFAULT_INTERVALS).unwrap();
    let w = qp.window();
    for t in [
        w.earliest_s + 2.0 * ARRIVAL_TOLERANCE_S,
        w.earliest_s + 0.01,
        w.latest_s - 0.01,
        w.latest_s - 2.0 * ARRIVAL_TOLERANCE_S,
    ] {
        let p = qp.solve(t).unwrap();
        assert_flyable(&path, &lim, &p, 22.0, 15.0, t);
        assert!((p.arrival_time_s() - t).abs() <= ARRIVAL_TOLERANCE_S);
        assert!(!qp.last_corrected(), "fallback needed at {t}");
    }
}
