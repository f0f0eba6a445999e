//! The certified separation (core/src/planning/separation.rs, "Certificate") against an independent
//! brute force: on seeded random pairs of Dubins tracks, at constant speeds and along random
//! speed profiles, and of continuous-curvature (clothoid) tracks at constant speeds, the certified lower bound is never above the densely sampled minimum (also
//! sampled finely around the reported closest approach), and the reported minimum is within
//! the certificate's error bound of the sampled one.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_core::cc_steer::{CcPath, CcSteer};
use reform_core::dubins::{self, DubinsPath};
use reform_core::plan::MinSeparation;
use reform_core::plan::PlannedPath;
use reform_core::profile_plan::{profile_tracks_separation, ProfileTrack};
use reform_core::separation::{
    min_separation, PreparedTrack, SegmentTrack, Track, SEPARATION_CERTIFICATE_TOL_M,
};
use reform_core::speed_profile::SpeedProfile;
use reform_core::steering::Steering;
use reform_core::Pose;

/// Sampling step of the global brute force, seconds: at closing speeds below 45 m/s the true
/// minimum lies at most 45 * 1e-3 / 2 = 2.3 cm below the sampled one.
const COARSE_DT_S: f64 = 1e-3;

/// Sampling step around the reported closest approach, seconds (within +-50 ms of it): there
/// the sampled minimum is within 45 * 1e-6 / 2 = 23 um of the truth.
const FINE_DT_S: f64 = 1e-6;

/// Allowance for floating-point rounding of distances of hundreds of metres, metres.
const ROUNDING_M: f64 = 1e-9;

fn distance<T: Track>(a: &T, b: &T, t: f64) -> f64 {
    let (pa, _) = a.state_at(t);
    let (pb, _) = b.state_at(t);
    (pa[0] - pb[0]).hypot(pa[1] - pb[1])
}

/// The least sampled distance of the pair over `[lo, hi]` every `dt`, both ends included.
fn sampled_min<T: Track>(a: &T, b: &T, lo: f64, hi: f64, dt: f64) -> f64 {
    let lo = lo.max(0.0);
    let n = ((hi - lo) / dt).ceil() as usize;
    (0..=n)
        .map(|k| distance(a, b, (lo + k as f64 * dt).min(hi)))
        .fold(f64::INFINITY, f64::min)
}

/// The certificate of `m` against brute force over `[0, horizon]`.
fn assert_certified<T: Track>(a: &T, b: &T, horizon: f64, m: MinSeparation, case: &str) {
    let coarse = sampled_min(a, b, 0.0, horizon, COARSE_DT_S);
    let fine = sampled_min(a, b, m.time_s - 0.05, (m.time_s + 0.05).min(horizon), FINE_DT_S);
    let sampled = coarse.min(fine);
    let bound = m.distance_m - m.lower_bound_m;
    // The arithmetic is floating point: a nanometre covers its rounding at these distances.
    assert!(
        m.lower_bound_m <= sampled + ROUNDING_M,
        "{case}: certified {} above sampled {sampled}",
        m.lower_bound_m
    );
    assert!(
        m.distance_m <= sampled + bound + ROUNDING_M,
        "{case}: reported {} not within {bound} of sampled {sampled}",
        m.distance_m
    );
    assert!(
        (0.0..=SEPARATION_CERTIFICATE_TOL_M + 1e-9).contains(&bound),
        "{case}: error bound {bound}"
    );
}

fn random_pose(rng: &mut ChaCha8Rng, half_m: f64) -> Pose {
    Pose::new(
        rng.random_range(-half_m..half_m),
        rng.random_range(-half_m..half_m),
        rng.random_range(0.0..std::f64::consts::TAU),
    )
}

fn random_path(rng: &mut ChaCha8Rng) -> DubinsPath {
    // A 400 m square: the pairs come close, often within metres.
    let (from, to) = (random_pose(rng, 200.0), random_pose(rng, 200.0));
    dubins::shortest(from, to, rng.random_range(40.0..150.0)).unwrap()
}

#[test]
fn constant_speed_pairs_are_certified_against_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    for case in 0..40 {
        let (p, q) = (random_path(&mut rng), random_path(&mut rng));
        let horizon = p.length().max(q.length()) / 20.0;
        let a = PreparedTrack::new(&p, p.length() / horizon);
        let b = PreparedTrack::new(&q, q.length() / horizon);
        let m = min_separation(&[a, b], horizon).unwrap();
        assert_certified(&a, &b, horizon, m, &format!("constant case {case}"));
    }
}

/// A random continuous-curvature path in the same square: radius 40-150 m, sharpness from a
/// roll rate of 5-40 deg/s at 15-25 m/s (transitions from a few metres to a few hundred).
fn random_cc_path(rng: &mut ChaCha8Rng) -> CcPath {
    let (from, to) = (random_pose(rng, 200.0), random_pose(rng, 200.0));
    let radius = rng.random_range(40.0..150.0);
    let family = loop {
        let rate = rng.random_range(5.0f64..40.0).to_radians();
        let f = CcSteer::from_roll_rate(rate, rng.random_range(15.0..25.0)).unwrap();
        // Transitions that turn by less than pi at this radius (the family's own limit).
        if 1.0 / (radius * radius * f.sharpness_max_per_m2) < 3.0 {
            break f;
        }
    };
    family.steer(from, to, radius).unwrap()
}

#[test]
fn clothoid_pairs_are_certified_against_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(2027);
    let mut transitions = 0;
    for case in 0..40 {
        let (p, q) = (random_cc_path(&mut rng), random_cc_path(&mut rng));
        transitions += p
            .segments
            .iter()
            .filter(|s| s.curvature_start != s.curvature_end)
            .count();
        let horizon = p.length().max(q.length()) / 20.0;
        let a = SegmentTrack::new(&p, p.length() / horizon);
        let b = SegmentTrack::new(&q, q.length() / horizon);
        let m = min_separation(&[a.clone(), b.clone()], horizon).unwrap();
        assert_certified(&a, &b, horizon, m, &format!("clothoid case {case}"));
    }
    // The cases do fly clothoids (not only degenerate straights).
    assert!(transitions > 100, "{transitions}");
}

/// A random profile along a path of `length_m`: speeds at 41 nodes in [15, 20] m/s, the times
/// those of constant acceleration between nodes (`dt = 2 ds / (v0 + v1)`), so that position
/// and speed agree.
fn random_profile(rng: &mut ChaCha8Rng, length_m: f64) -> SpeedProfile {
    let n = 41;
    let s_m: Vec<f64> = (0..n).map(|k| length_m * k as f64 / (n - 1) as f64).collect();
    let speed_mps: Vec<f64> = (0..n).map(|_| rng.random_range(15.0..20.0)).collect();
    let mut time_s = vec![0.0];
    for k in 1..n {
        let dt = 2.0 * (s_m[k] - s_m[k - 1]) / (speed_mps[k] + speed_mps[k - 1]);
        time_s.push(time_s[k - 1] + dt);
    }
    SpeedProfile {
        s_m,
        speed_mps,
        time_s,
    }
}

#[test]
fn profile_pairs_are_certified_against_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    for case in 0..30 {
        let (p, q) = (
            PlannedPath::Dubins(random_path(&mut rng)),
            PlannedPath::Dubins(random_path(&mut rng)),
        );
        let (fp, fq) = (
            random_profile(&mut rng, p.length()),
            random_profile(&mut rng, q.length()),
        );
        let horizon = fp.arrival_time_s().min(fq.arrival_time_s());
        let tracks = [
            ProfileTrack {
                path: &p,
                profile: &fp,
                accel_max_mps2: 1.0,
            },
            ProfileTrack {
                path: &q,
                profile: &fq,
                accel_max_mps2: 1.0,
            },
        ];
        let m = profile_tracks_separation(&tracks, horizon).unwrap();
        assert_certified(
            &tracks[0],
            &tracks[1],
            horizon,
            m,
            &format!("profile case {case}"),
        );
    }
}

#[test]
fn a_profile_that_arrives_before_the_horizon_keeps_the_bound_over_the_tail() {
    // Head on along the x axis: a from (0, 0) east to its slot at 1000 m, arriving 0.1 ms
    // before T (the solver's tolerance) and waiting there; b from (2001, 0) west at 20 m/s to
    // its slot at 1001 m at T. In the last 0.1 ms b keeps closing in on the waiting a: the
    // minimum, 1 m, is at T, 2 mm below the distance at a's arrival.
    let a_path = PlannedPath::Dubins(
        dubins::shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(1000.0, 0.0, 0.0), 100.0).unwrap(),
    );
    let west = std::f64::consts::PI;
    let b_path = PlannedPath::Dubins(
        dubins::shortest(Pose::new(2001.0, 0.0, west), Pose::new(1001.0, 0.0, west), 100.0).unwrap(),
    );
    let t_end = 50.0;
    let a_profile = SpeedProfile::constant(1000.0, 1000.0 / (t_end - 1e-4));
    let b_profile = SpeedProfile::constant(1000.0, 1000.0 / t_end);
    let tracks = [
        ProfileTrack {
            path: &a_path,
            profile: &a_profile,
            accel_max_mps2: 1.0,
        },
        ProfileTrack {
            path: &b_path,
            profile: &b_profile,
            accel_max_mps2: 1.0,
        },
    ];
    let m = profile_tracks_separation(&tracks, t_end).unwrap();
    let at_t = distance(&tracks[0], &tracks[1], t_end);
    assert!((at_t - 1.0).abs() < 1e-6, "{at_t}");
    let tail = sampled_min(&tracks[0], &tracks[1], t_end - 2e-4, t_end, 1e-7);
    assert!(
        m.lower_bound_m <= tail,
        "certified {} above the tail's {tail}",
        m.lower_bound_m
    );
    // The bound pays for the tail at the closing speed (40 m/s over 0.1 ms, 4 mm), no more.
    assert!(m.lower_bound_m >= at_t - 5e-3, "{m:?}");
}
