//! Property and closed-form tests of the Dubins primitive (`reform_core::dubins`), docs/model.md
//! (10)-(12): end pose checked by independent numerical integration, optimality against every
//! word and against the `dubins_paths` crate, invariances (translation, rotation, mirror,
//! reversal), closed forms, the robustness cases (needless loops, near-degenerate words), and
//! the branch-free selection against the word-by-word one. Proptest runs with a fixed seed.

use dubins_paths::f64::{DubinsPath as Their, PosRot};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_core::angle::signed_difference;
use reform_core::dubins::{
    path_of_word, shortest, shortest_in, shortest_in_exhaustive, shortest_length, shortest_length_in, Dubins,
    DubinsPath, DubinsWord, WordSet,
};
use reform_core::path::{Path, SegmentKind};
use reform_core::steering::Steering;
use reform_core::Pose;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Accuracy demanded of end poses and lengths, relative to the path's scale.
const REL_TOL: f64 = 1e-9;

/// Simpson intervals per radian turned. In the turn angle the integrand `cos(psi0 + u)` has
/// fourth derivative at most 1, so the composite Simpson error is below `h^4 / 180` per radian
/// (times rho): with h = 1/400, about 2e-13 rho, far inside [`REL_TOL`].
const SIMPSON_PER_UNIT: f64 = 400.0;

/// A proptest runner with a fixed seed, so every run draws the same cases.
fn runner(cases: u32) -> TestRunner {
    let seed = [7u8; 32];
    TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &seed),
    )
}

/// Scale of a path for relative tolerances: radius plus length.
fn scale(p: &DubinsPath) -> f64 {
    p.radius_m + p.length()
}

/// End pose found by integrating `x' = cos psi, y' = sin psi, psi' = kappa` (docs/model.md (1))
/// over the segments with composite Simpson quadrature: independent of the closed-form
/// `pose_at`. Uses only the word's turn directions, the radius and the segment lengths.
fn integrated_end(p: &DubinsPath) -> (f64, f64, f64) {
    let (mut x, mut y, mut psi) = (p.start.x, p.start.y, p.start.heading);
    let dirs = match p.word {
        DubinsWord::Lsl => [1.0, 0.0, 1.0],
        DubinsWord::Rsr => [-1.0, 0.0, -1.0],
        DubinsWord::Lsr => [1.0, 0.0, -1.0],
        DubinsWord::Rsl => [-1.0, 0.0, 1.0],
        DubinsWord::Rlr => [-1.0, 1.0, -1.0],
        DubinsWord::Lrl => [1.0, -1.0, 1.0],
    };
    for (k, &len) in p.segment_lengths_m.iter().enumerate() {
        let kappa = dirs[k] / p.radius_m;
        // Intervals by the angle turned: a straight's integrand is constant (exact with 2).
        let turned = (kappa * len).abs();
        let n = 2 * ((turned * SIMPSON_PER_UNIT / 2.0).ceil() as usize).max(1);
        let h = len / n as f64;
        let (mut sx, mut sy) = (0.0, 0.0);
        for i in 0..=n {
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let a = psi + kappa * h * i as f64;
            sx += w * a.cos();
            sy += w * a.sin();
        }
        x += sx * h / 3.0;
        y += sy * h / 3.0;
        psi += kappa * len;
    }
    (x, y, psi)
}

/// Asserts that `p` ends at `goal` (position within `REL_TOL * scale`, heading within
/// `REL_TOL` rad), by the closed form and by integration.
fn assert_reaches(p: &DubinsPath, goal: &Pose) {
    let tol = REL_TOL * scale(p);
    let (x, y, psi) = integrated_end(p);
    assert!(
        (x - goal.x).abs() < tol && (y - goal.y).abs() < tol,
        "integrated end ({x}, {y}) misses {goal:?} by more than {tol}: {p:?}"
    );
    assert!(
        signed_difference(psi, goal.heading).abs() < REL_TOL,
        "heading {psi} vs {goal:?}: {p:?}"
    );
    let e = p.end();
    assert!(
        (e.x - goal.x).abs() < tol && (e.y - goal.y).abs() < tol,
        "end {e:?} vs {goal:?}"
    );
    assert!(signed_difference(e.heading, goal.heading).abs() < REL_TOL);
}

/// The `dubins_paths` crate's shortest length over all six words.
fn theirs(from: &Pose, to: &Pose, rho: f64) -> f64 {
    let q0 = PosRot::from_floats(from.x, from.y, from.heading);
    let q1 = PosRot::from_floats(to.x, to.y, to.heading);
    Their::shortest_from(q0, q1, rho).map(|p| p.length()).unwrap()
}

/// Asserts every property of one query.
fn check_query(from: Pose, to: Pose, rho: f64) {
    let p = shortest(from, to, rho).unwrap();
    assert_reaches(&p, &to);
    let len = p.length();
    assert!(
        len.is_finite() && p.segment_lengths_m.iter().all(|&s| s >= 0.0),
        "{p:?}"
    );
    // Never shorter than the straight line.
    assert!(len >= from.distance_to(&to) * (1.0 - 1e-12) - 1e-9 * rho, "{p:?}");
    // No word is shorter, and every word that exists reaches the goal.
    for w in DubinsWord::ALL {
        if let Some(q) = path_of_word(from, to, rho, w).unwrap() {
            assert_reaches(&q, &to);
            assert!(
                len <= q.length() + 1e-12 * scale(&q),
                "{w} {} shorter than {p:?}",
                q.length()
            );
        }
    }
    // Never longer than the crate's answer (which is a valid path, or one with an extra loop).
    let t = theirs(&from, &to, rho);
    assert!(
        len <= t + REL_TOL * (rho + t),
        "reform {len} > dubins_paths {t} for {from:?} -> {to:?}"
    );
    // Branch-free selection = word by word = fast length, bit for bit.
    assert_eq!(p, shortest_in_exhaustive(from, to, rho, WordSet::ALL).unwrap());
    assert_eq!(len.to_bits(), shortest_length(from, to, rho).unwrap().to_bits());
    let c = shortest_in(from, to, rho, WordSet::CSC).unwrap();
    assert_eq!(c, shortest_in_exhaustive(from, to, rho, WordSet::CSC).unwrap());
    assert!(len <= c.length());
}

fn pose() -> impl Strategy<Value = Pose> {
    (-2000.0..2000.0f64, -2000.0..2000.0f64, 0.0..TAU).prop_map(|(x, y, h)| Pose::new(x, y, h))
}

#[test]
fn random_queries_satisfy_every_property() {
    runner(400)
        .run(&(pose(), pose(), 5.0..500.0f64), |(a, b, rho)| {
            check_query(a, b, rho);
            Ok(())
        })
        .unwrap();
}

#[test]
fn close_queries_satisfy_every_property() {
    // Distances below 4 radii, where the CCC words compete.
    let close = (-3.0..3.0f64, -3.0..3.0f64, 0.0..TAU, 0.0..TAU, 1.0..200.0f64);
    runner(400)
        .run(&close, |(x, y, h0, h1, rho)| {
            check_query(Pose::new(0.0, 0.0, h0), Pose::new(x * rho, y * rho, h1), rho);
            Ok(())
        })
        .unwrap();
}

#[test]
fn invariant_under_translation_rotation_mirror_and_reversal() {
    let moves = (
        pose(),
        pose(),
        5.0..500.0f64,
        -1e4..1e4f64,
        -1e4..1e4f64,
        0.0..TAU,
    );
    runner(300)
        .run(&moves, |(a, b, rho, tx, ty, rot)| {
            let len = shortest(a, b, rho).unwrap().length();
            let tol = REL_TOL * (rho + len);
            let (c, s) = rot.cos_sin_pair();
            let m = |p: Pose| Pose::new(c * p.x - s * p.y + tx, s * p.x + c * p.y + ty, p.heading + rot);
            let moved = shortest(m(a), m(b), rho).unwrap().length();
            prop_assert!((moved - len).abs() < tol, "rigid motion: {moved} vs {len}");
            let mirror = |p: Pose| Pose::new(p.x, -p.y, -p.heading);
            let mirrored = shortest(mirror(a), mirror(b), rho).unwrap().length();
            prop_assert!((mirrored - len).abs() < tol, "mirror: {mirrored} vs {len}");
            // Flying the path backwards: from the goal turned around to the start turned around.
            let back = |p: Pose| Pose::new(p.x, p.y, p.heading + PI);
            let reversed = shortest(back(b), back(a), rho).unwrap().length();
            prop_assert!((reversed - len).abs() < tol, "reversal: {reversed} vs {len}");
            Ok(())
        })
        .unwrap();
}

/// `(cos, sin)` of an angle.
trait CosSinPair {
    fn cos_sin_pair(self) -> (f64, f64);
}
impl CosSinPair for f64 {
    fn cos_sin_pair(self) -> (f64, f64) {
        (self.cos(), self.sin())
    }
}

#[test]
fn path_trait_curvature_continuity_and_sampling() {
    runner(200)
        .run(
            &(pose(), pose(), 5.0..500.0f64, 1.0..50.0f64),
            |(a, b, rho, step)| {
                let p = shortest(a, b, rho).unwrap();
                let segs = p.segments();
                prop_assert_eq!(segs.len(), 3);
                let mut s0 = 0.0;
                for seg in &segs {
                    // Each segment starts where the path is at that arc length.
                    let at = p.pose_at(s0);
                    prop_assert!((at.x - seg.start.x).abs() < 1e-9 * scale(&p));
                    prop_assert!((at.y - seg.start.y).abs() < 1e-9 * scale(&p));
                    if seg.length_m > 1e-6 {
                        let mid = s0 + seg.length_m / 2.0;
                        let kappa = p.curvature_at(mid);
                        match seg.kind() {
                            SegmentKind::Straight => prop_assert_eq!(kappa, 0.0),
                            SegmentKind::Left => prop_assert!((kappa - 1.0 / rho).abs() < 1e-15),
                            SegmentKind::Right => prop_assert!((kappa + 1.0 / rho).abs() < 1e-15),
                            SegmentKind::Transition => prop_assert!(false, "no transitions in Dubins"),
                        }
                        prop_assert_eq!(kappa, seg.curvature_start);
                    }
                    s0 += seg.length_m;
                }
                // Continuity: moving by h along the path moves the pose by at most h and turns the
                // heading by at most h / rho.
                let len = p.length();
                let h = len / 997.0;
                let mut prev = p.pose_at(0.0);
                for k in 1..=997 {
                    let cur = p.pose_at(k as f64 * h);
                    let moved = prev.distance_to(&cur);
                    prop_assert!(moved <= h * (1.0 + 1e-9) + 1e-9 * rho, "jump {moved} > {h}");
                    let turned = signed_difference(prev.heading, cur.heading).abs();
                    prop_assert!(turned <= h / rho * (1.0 + 1e-9) + 1e-12);
                    prev = cur;
                }
                // Sampling: starts at the start, ends at the end, spaced by the step.
                let pts = p.sample(step);
                prop_assert_eq!(pts[0], p.start);
                prop_assert_eq!(*pts.last().unwrap(), p.end());
                prop_assert_eq!(pts.len(), (len / step).ceil() as usize + 1);
                for w in pts.windows(2) {
                    prop_assert!(w[0].distance_to(&w[1]) <= step * (1.0 + 1e-9));
                }
                Ok(())
            },
        )
        .unwrap();
}

#[test]
fn closed_forms() {
    let rho = 150.0;
    let close = |a: f64, b: f64| (a - b).abs() < REL_TOL * (rho + b);
    for h in [0.0, 0.3, FRAC_PI_2, PI, 4.0] {
        let (c, s) = (f64::cos(h), f64::sin(h));
        let from = Pose::new(10.0, -20.0, h);
        let at = |fwd: f64, left: f64, dh: f64| {
            Pose::new(10.0 + fwd * c - left * s, -20.0 + fwd * s + left * c, h + dh)
        };
        for dist in [0.0, 1e-6, 1.0, 300.0, 1e4] {
            // Straight ahead on the same heading: the distance.
            let p = shortest(from, at(dist, 0.0, 0.0), rho).unwrap();
            assert!(close(p.length(), dist), "{dist}: {p:?}");
            // U-turn to a lane w >= 2 rho to the left: L(pi/2) S(w - 2 rho) L(pi/2).
            let w = 2.0 * rho + dist;
            let p = shortest(from, at(0.0, w, PI), rho).unwrap();
            assert!(close(p.length(), PI * rho + dist), "{dist}: {p:?}");
            // Quarter turn then straight: L(pi/2) S(L), and straight then quarter: S(L) L(pi/2).
            let p = shortest(from, at(rho, rho + dist, FRAC_PI_2), rho).unwrap();
            assert!(close(p.length(), FRAC_PI_2 * rho + dist), "{dist}: {p:?}");
            let p = shortest(from, at(rho + dist, -rho, -FRAC_PI_2), rho).unwrap();
            assert!(close(p.length(), FRAC_PI_2 * rho + dist), "{dist}: {p:?}");
        }
        // On the start's left circle with the tangent heading, turned by phi <= pi: the arc
        // rho phi (any other word turns the other way by 2 pi - phi >= phi or goes further).
        for phi in [1e-9, 1e-3, 0.5, FRAC_PI_2, 2.0, PI] {
            let goal = at(rho * phi.sin(), rho * (1.0 - phi.cos()), phi);
            let p = shortest(from, goal, rho).unwrap();
            assert!(close(p.length(), rho * phi), "{phi}: {p:?}");
            assert_reaches(&p, &goal);
        }
        // Centres of the right circles exactly 4 radii apart: RLR exists with a middle half
        // circle and two quarter turns, 2 pi rho in total; a little further it does not exist.
        let goal = at(4.0 * rho, 0.0, 0.0);
        let rlr = path_of_word(from, goal, rho, DubinsWord::Rlr).unwrap().unwrap();
        // Here the length is ill-conditioned: the middle arc is `2 pi - acos(c)` with c = -1, and
        // acos has slope -1/sqrt(1 - c^2) there, so a rounding of 1 ulp in c (from the sin and
        // cos of the headings) moves the arc by sqrt(2 ulp) ~ 3e-8 rad. Allow 1e-7 rho.
        assert!((rlr.length() - TAU * rho).abs() < 1e-7 * rho, "{rlr:?}");
        assert_reaches(&rlr, &goal);
        let far = at(4.0 * rho * (1.0 + 1e-6), 0.0, 0.0);
        assert_eq!(path_of_word(from, far, rho, DubinsWord::Rlr).unwrap(), None);
    }
}

/// The cases where `dubins_paths` and pydubins add a needless loop, many times each.
#[test]
fn robustness_cases_never_add_a_loop() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..2000 {
        let rho = rng.random_range(1.0..500.0);
        let h = rng.random_range(0.0..TAU);
        let from = Pose::new(rng.random_range(-1e3..1e3), rng.random_range(-1e3..1e3), h);
        // Goal straight ahead on the same heading: the distance.
        let d = rng.random_range(0.0..5e3);
        let ahead = Pose::new(from.x + d * h.cos(), from.y + d * h.sin(), h);
        let p = shortest(from, ahead, rho).unwrap();
        assert!((p.length() - d).abs() < REL_TOL * (rho + d), "ahead {d}: {p:?}");
        // Goal equal to the start: zero.
        let p = shortest(from, from, rho).unwrap();
        assert!(p.length() < REL_TOL * rho, "same pose: {p:?}");
        // Goal on the start's turning circle with the tangent heading: at most the arc.
        let phi = rng.random_range(0.0..TAU);
        let side: f64 = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let (cx, cy) = (from.x - side * rho * h.sin(), from.y + side * rho * h.cos());
        let g = h + side * phi;
        let goal = Pose::new(cx + side * rho * g.sin(), cy - side * rho * g.cos(), g);
        let p = shortest(from, goal, rho).unwrap();
        assert!(
            p.length() <= rho * phi * (1.0 + 1e-12) + REL_TOL * rho,
            "circle {phi}: {p:?}"
        );
        assert_reaches(&p, &goal);
        // The pruning must not skip the arc (its bounds are tight exactly here).
        for words in [WordSet::ALL, WordSet::CSC] {
            for g in [goal, ahead, from] {
                assert_eq!(
                    shortest_in(from, g, rho, words),
                    shortest_in_exhaustive(from, g, rho, words)
                );
            }
        }
    }
}

#[test]
fn quadrant_boundary_headings_and_axis_goals() {
    let rho = 100.0;
    let hs: Vec<f64> = (0..8)
        .map(|k| k as f64 * FRAC_PI_2)
        .chain([TAU, -FRAC_PI_2, 1e-17, -1e-17])
        .collect();
    let goals = [0.0, 1e-9, 50.0, 200.0, 400.0, 400.0 - 1e-9, 400.0 + 1e-9, 1e3];
    for &h0 in &hs {
        for &h1 in &hs {
            for &g in &goals {
                for (gx, gy) in [(g, 0.0), (0.0, g), (-g, 0.0), (0.0, -g), (g, g)] {
                    check_query(
                        Pose {
                            x: 0.0,
                            y: 0.0,
                            heading: h0,
                        },
                        Pose {
                            x: gx,
                            y: gy,
                            heading: h1,
                        },
                        rho,
                    );
                }
            }
        }
    }
}

#[test]
fn distances_near_zero_and_near_four_radii() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..1500 {
        let rho = rng.random_range(1.0..300.0);
        let d = if rng.random_bool(0.5) {
            rho * rng.random_range(0.0..1e-6)
        } else {
            rho * (4.0 + rng.random_range(-1e-6..1e-6))
        };
        let bearing = rng.random_range(0.0..TAU);
        let from = Pose::new(0.0, 0.0, rng.random_range(0.0..TAU));
        let to = Pose::new(d * bearing.cos(), d * bearing.sin(), rng.random_range(0.0..TAU));
        check_query(from, to, rho);
    }
}

#[test]
fn coordinates_of_a_million_metres() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..500 {
        let rho = rng.random_range(10.0..300.0);
        let (x0, y0) = (rng.random_range(-1e6..1e6), rng.random_range(-1e6..1e6));
        let (dx, dy) = (rng.random_range(-2e3..2e3), rng.random_range(-2e3..2e3));
        let (h0, h1) = (rng.random_range(0.0..TAU), rng.random_range(0.0..TAU));
        let far = shortest(Pose::new(x0, y0, h0), Pose::new(x0 + dx, y0 + dy, h1), rho).unwrap();
        let near = shortest(Pose::new(0.0, 0.0, h0), Pose::new(dx, dy, h1), rho).unwrap();
        assert!(
            (far.length() - near.length()).abs() < REL_TOL * scale(&near),
            "{far:?} vs {near:?}"
        );
        assert_reaches(&far, &Pose::new(x0 + dx, y0 + dy, h1));
        // And the two poses a million metres apart.
        check_query(Pose::new(x0, y0, h0), Pose::new(-x0, -y0, h1), rho);
    }
}

#[test]
fn branch_free_fast_and_word_by_word_agree_on_many_queries() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let sets = [
        WordSet::ALL,
        WordSet::CSC,
        WordSet::from_words(&[DubinsWord::Lsl, DubinsWord::Rlr]),
        WordSet::from_words(&[DubinsWord::Lrl]),
    ];
    for k in 0..50_000 {
        let rho = rng.random_range(1.0..300.0);
        let span = if k % 2 == 0 { 5.0 * rho } else { 5e3 };
        let from = Pose::new(
            rng.random_range(-span..span),
            rng.random_range(-span..span),
            rng.random_range(0.0..TAU),
        );
        let to = Pose::new(
            rng.random_range(-span..span),
            rng.random_range(-span..span),
            rng.random_range(0.0..TAU),
        );
        let words = sets[k % sets.len()];
        let branch_free = shortest_in(from, to, rho, words);
        let exhaustive = shortest_in_exhaustive(from, to, rho, words);
        assert_eq!(branch_free, exhaustive, "{from:?} -> {to:?} rho {rho}");
        let fast = shortest_length_in(from, to, rho, words);
        assert_eq!(
            fast.clone().ok().map(f64::to_bits),
            exhaustive.ok().map(|p| p.length().to_bits())
        );
        let steer = Dubins { words }.shortest_length(from, to, rho);
        assert_eq!(steer.ok().map(f64::to_bits), fast.ok().map(f64::to_bits));
    }
}

#[test]
fn bad_inputs_are_errors_naming_the_value() {
    let a = Pose::new(0.0, 0.0, 0.0);
    for rho in [0.0, -1.0, f64::NAN, f64::INFINITY, -0.0] {
        let e = shortest(a, a, rho).unwrap_err().to_string();
        assert!(e.contains("radius"), "{e}");
        assert!(shortest_length(a, a, rho).is_err());
    }
    let bad = Pose {
        x: 1.0,
        y: f64::NAN,
        heading: 0.0,
    };
    let e = shortest(a, bad, 1.0).unwrap_err().to_string();
    assert!(e.contains("to.y") && e.contains("NaN"), "{e}");
    let e = shortest(
        Pose {
            x: 0.0,
            y: 0.0,
            heading: f64::INFINITY,
        },
        a,
        1.0,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("from.heading") && e.contains("inf"), "{e}");
    // A radius so small that the distance in radii overflows is an error, not a NaN length.
    let e = shortest(a, Pose::new(1e300, 0.0, 0.0), 1e-300)
        .unwrap_err()
        .to_string();
    assert!(e.contains("radius"), "{e}");
    let e = shortest_in(a, a, 1.0, WordSet::from_words(&[]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("words"), "{e}");
    // A word set that cannot join the poses is an Infeasible answer.
    let lrl = WordSet::from_words(&[DubinsWord::Lrl]);
    assert!(matches!(
        shortest_in(a, Pose::new(1e3, 0.0, 0.0), 1.0, lrl),
        Err(reform_core::CoreError::Infeasible(_))
    ));
}

#[test]
fn agrees_with_dubins_paths_where_it_adds_no_loop() {
    // On generic random queries the crate is right except for rare needless loops (exactly
    // 2 pi rho too long); everywhere else the lengths agree.
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut loops = 0;
    for _ in 0..5000 {
        let rho = rng.random_range(5.0..300.0);
        let from = Pose::new(
            rng.random_range(-1e3..1e3),
            rng.random_range(-1e3..1e3),
            rng.random_range(0.0..TAU),
        );
        let to = Pose::new(
            rng.random_range(-1e3..1e3),
            rng.random_range(-1e3..1e3),
            rng.random_range(0.0..TAU),
        );
        let ours = shortest(from, to, rho).unwrap().length();
        let t = theirs(&from, &to, rho);
        if (t - ours - TAU * rho).abs() < 1e-6 * rho {
            loops += 1;
        } else {
            assert!(
                (t - ours).abs() < 1e-9 * (rho + ours),
                "{from:?} -> {to:?}: {ours} vs {t}"
            );
        }
    }
    assert!(loops < 10, "{loops}");
}
