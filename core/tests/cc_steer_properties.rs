//! Property tests of the continuous-curvature family (`reform_core::cc_steer`, docs/model.md
//! (19)-(22)): the end pose by an independent RK4 integration of the curvature program, `pose_at`
//! against the same integration inside the path, continuous curvature with bounded curvature and
//! sharpness, never shorter than the Dubins path of the same radius and converging to it as the
//! sharpness limit grows, a closed-form single turn, and invariance under rigid motions. Every
//! random choice is seeded.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_core::angle::signed_difference;
use reform_core::cc_steer::{sharpness_from_roll_rate, CcPath, CcSteer};
use reform_core::dubins::{self, DubinsWord};
use reform_core::path::{Path, Segment};
use reform_core::steering::Steering;
use reform_core::Pose;
use std::f64::consts::{PI, TAU};

/// RK4 step along the arc length, metres. The curvature is linear on each segment, so the heading
/// is quadratic and RK4 integrates it exactly; the position's error is of order
/// `L (h kappa)^4 / 2880` for curvatures up to 1/40 m: about 1e-15 L, far below [`END_TOL`].
const RK4_STEP_M: f64 = 0.1;

/// Accuracy demanded of the end pose, relative to `radius + length`: the construction's snaps
/// are 1e-10 radii, the integrations exact to about 1e-13.
const END_TOL: f64 = 1e-9;

/// A seeded random query: positions in a 2 km square, headings uniform, radius 60-300 m,
/// sharpness from a roll rate of 10-40 deg/s at 15-25 m/s.
fn query(rng: &mut ChaCha8Rng) -> (Pose, Pose, f64, f64) {
    let pose = |rng: &mut ChaCha8Rng| {
        Pose::new(
            rng.random_range(-1000.0..1000.0),
            rng.random_range(-1000.0..1000.0),
            rng.random_range(0.0..TAU),
        )
    };
    let (a, b) = (pose(rng), pose(rng));
    let rho = rng.random_range(60.0..300.0);
    let roll = rng.random_range(10.0f64..40.0).to_radians();
    let v = rng.random_range(15.0..25.0);
    (a, b, rho, sharpness_from_roll_rate(roll, v).unwrap())
}

/// Integrates `x' = cos psi, y' = sin psi, psi' = kappa(s)` (docs/model.md (1)) with the
/// curvature of each segment taken from its two end curvatures and its length only, starting
/// from the path's start pose: independent of the Fresnel quadrature and of the segments'
/// stored start poses. Returns the pose at the middle and at the end of every segment.
fn rk4_program(path: &CcPath) -> Vec<(f64, Pose)> {
    let (mut x, mut y, mut psi) = (path.start.x, path.start.y, path.start.heading);
    let mut s_total = 0.0;
    let mut out = Vec::new();
    for seg in &path.segments {
        let l = seg.length_m;
        let kappa = |t: f64| seg.curvature_start + (seg.curvature_end - seg.curvature_start) * t / l;
        for half in 0..2 {
            let (t0, t1) = (half as f64 * l / 2.0, (half + 1) as f64 * l / 2.0);
            let n = ((t1 - t0) / RK4_STEP_M).ceil().max(1.0) as usize;
            let h = (t1 - t0) / n as f64;
            for k in 0..n {
                let t = t0 + k as f64 * h;
                let f = |t: f64, psi: f64| (psi.cos(), psi.sin(), kappa(t));
                let k1 = f(t, psi);
                let k2 = f(t + h / 2.0, psi + h / 2.0 * k1.2);
                let k3 = f(t + h / 2.0, psi + h / 2.0 * k2.2);
                let k4 = f(t + h, psi + h * k3.2);
                x += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                y += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
                psi += h / 6.0 * (k1.2 + 2.0 * k2.2 + 2.0 * k3.2 + k4.2);
            }
            out.push((s_total + t1, Pose::new(x, y, psi)));
        }
        s_total += l;
    }
    out
}

fn assert_close(a: &Pose, b: &Pose, tol: f64, what: &str) {
    assert!(
        a.distance_to(b) < tol,
        "{what}: {a:?} vs {b:?} ({})",
        a.distance_to(b)
    );
    assert!(
        signed_difference(a.heading, b.heading).abs() < 1e-9,
        "{what}: {a:?} vs {b:?}"
    );
}

/// The chosen path and the path of every word that exists.
fn paths_of(f: &CcSteer, a: Pose, b: Pose, rho: f64) -> Vec<CcPath> {
    let mut out = vec![f.steer(a, b, rho).unwrap()];
    for w in DubinsWord::ALL {
        if let Some(p) = f.path_of_word(a, b, rho, w).unwrap() {
            out.push(p);
        }
    }
    out
}

#[test]
fn the_curvature_program_integrated_by_rk4_ends_on_the_goal_and_pose_at_follows_it() {
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    let mut checked = 0;
    for _ in 0..60 {
        let (a, b, rho, sigma) = query(&mut rng);
        let f = CcSteer::new(sigma).unwrap();
        for p in paths_of(&f, a, b, rho) {
            let tol = END_TOL * (rho + p.length());
            let marks = rk4_program(&p);
            let end = marks.last().map_or(p.start, |m| m.1);
            assert_close(&end, &b, tol, &format!("{} rk4 end", p.word));
            assert_close(&p.end(), &b, tol, &format!("{} pose_at end", p.word));
            for (s, want) in &marks {
                assert_close(&p.pose_at(*s), want, tol, &format!("{} pose_at({s})", p.word));
            }
            checked += 1;
        }
    }
    assert!(checked > 200, "{checked}");
}

#[test]
fn curvature_is_continuous_and_curvature_and_sharpness_are_bounded() {
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    let mut small_turns = 0;
    for _ in 0..400 {
        let (a, b, rho, sigma) = query(&mut rng);
        let f = CcSteer::new(sigma).unwrap();
        for p in paths_of(&f, a, b, rho) {
            let segs: &[Segment] = &p.segments;
            if let (Some(first), Some(last)) = (segs.first(), segs.last()) {
                assert_eq!(first.curvature_start, 0.0, "{p:?}");
                assert_eq!(last.curvature_end, 0.0, "{p:?}");
            }
            for w in segs.windows(2) {
                assert_eq!(w[0].curvature_end, w[1].curvature_start, "{p:?}");
            }
            let mut offset = 0.0;
            for s in segs {
                assert!(s.length_m >= 0.0);
                // `curvature_at` follows the segment's line: its middle is the mean of its ends.
                let mid = p.curvature_at(offset + 0.5 * s.length_m);
                let want = 0.5 * (s.curvature_start + s.curvature_end);
                assert!((mid - want).abs() < 1e-9 / rho, "curvature {mid} vs {want}");
                offset += s.length_m;
                for k in [s.curvature_start, s.curvature_end] {
                    assert!(k.abs() <= (1.0 + 1e-12) / rho, "curvature {k} beyond 1/{rho}");
                }
                if s.curvature_start != s.curvature_end {
                    let sharp = (s.curvature_end - s.curvature_start).abs() / s.length_m;
                    assert!(sharp <= sigma * (1.0 + 1e-9), "sharpness {sharp} beyond {sigma}");
                    if s.curvature_start.abs().max(s.curvature_end.abs()) < (1.0 - 1e-9) / rho {
                        small_turns += 1;
                    }
                }
            }
        }
    }
    assert!(
        small_turns > 20,
        "{small_turns}: too few small-deflection turns to test them"
    );
}

#[test]
fn never_shorter_than_dubins_and_converging_to_it_as_the_sharpness_grows() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let qs: Vec<_> = (0..300).map(|_| query(&mut rng)).collect();
    let mut previous = f64::INFINITY;
    for scale in [1.0, 10.0, 100.0, 1e3, 1e4, 1e5] {
        let mut worst: f64 = 0.0;
        for (a, b, rho, sigma) in &qs {
            let f = CcSteer::new(sigma * scale).unwrap();
            let cc = f.shortest_length(*a, *b, *rho).unwrap();
            let du = dubins::shortest_length(*a, *b, *rho).unwrap();
            assert!(
                cc >= du - 1e-9 * (rho + du),
                "{cc} < Dubins {du} at {a:?} -> {b:?}, rho {rho}"
            );
            worst = worst.max((cc - du) / rho);
        }
        assert!(
            worst < previous,
            "gap {worst} radii at x{scale} not below {previous}"
        );
        previous = worst;
    }
    assert!(previous < 1e-3, "gap {previous} radii at 1e5 times the sharpness");
}

#[test]
fn one_cc_turn_has_the_closed_form_length() {
    // The goal where a CC turn of deflection pi from the origin ends, found by RK4 of its
    // curvature program (clothoid 0 -> kappa, arc, clothoid kappa -> 0): the family takes that
    // single turn, of length 2 kappa / sigma + (pi - kappa^2 / sigma) / kappa.
    let (rho, sigma) = (150.0, sharpness_from_roll_rate(10f64.to_radians(), 20.0).unwrap());
    let kappa = 1.0 / rho;
    let lc = kappa / sigma;
    let arc = (PI - kappa * kappa / sigma) / kappa;
    let start = Pose::new(0.0, 0.0, 0.0);
    let program = CcPath {
        start,
        radius_m: rho,
        sharpness_max_per_m2: sigma,
        word: DubinsWord::Lsl,
        segments: [(lc, 0.0, kappa), (arc, kappa, kappa), (lc, kappa, 0.0)]
            .map(|(length_m, curvature_start, curvature_end)| Segment {
                start,
                length_m,
                curvature_start,
                curvature_end,
            })
            .to_vec(),
    };
    let goal = rk4_program(&program).last().unwrap().1;
    let f = CcSteer::new(sigma).unwrap();
    let p = f.steer(start, goal, rho).unwrap();
    assert!(
        (p.length() - (2.0 * lc + arc)).abs() < 1e-6,
        "{} vs {}",
        p.length(),
        2.0 * lc + arc
    );
    assert_close(&p.end(), &goal, 1e-6, "single turn");
    // Straight ahead is the distance.
    let ahead = Pose::new(37.0, 0.0, 0.0);
    assert!((f.shortest_length(start, ahead, rho).unwrap() - 37.0).abs() < 1e-12);
}

#[test]
fn invariant_under_rigid_motions() {
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    for _ in 0..300 {
        let (a, b, rho, sigma) = query(&mut rng);
        let f = CcSteer::new(sigma).unwrap();
        let want = f.shortest_length(a, b, rho).unwrap();
        let (dx, dy, rot) = (
            rng.random_range(-500.0..500.0),
            rng.random_range(-500.0..500.0),
            rng.random_range(0.0..TAU),
        );
        let moved = |p: Pose| {
            let (s, c) = rot.sin_cos();
            Pose::new(c * p.x - s * p.y + dx, s * p.x + c * p.y + dy, p.heading + rot)
        };
        let got = f.shortest_length(moved(a), moved(b), rho).unwrap();
        assert!((got - want).abs() < 1e-8 * (rho + want), "{got} vs {want}");
    }
}
