//! Path elongation to an exact length: a Dubins path made longer by any amount, continuously
//! from zero up, still flyable at the minimum turning radius and still ending exactly on the
//! goal pose. With it every vehicle can arrive at any time past its earliest, so fixed-speed
//! aircraft (`v_min = v_max`) can be planned.
//!
//! Two extensions, both made of arcs of radius `r` (the vehicle's `R_min`) and straights:
//! - **Trombone** on the straight of a CSC path (an S-turn pair, after the S-turns of
//!   Shanmugavel et al. 2010): at a point of the straight the vehicle turns by `alpha` to one
//!   side, flies a leg `sigma`, turns by `2 alpha` the other way, flies `sigma` back and turns
//!   by `alpha` onto the line again. The figure is symmetric, so it ends on the straight with
//!   the straight's heading, `E = 4 r sin(alpha) + 2 sigma cos(alpha)` further along, after
//!   `4 r alpha + 2 sigma` of flight: it adds `4 r (alpha - sin alpha)` for `sigma = 0`
//!   (growing continuously from 0 at `alpha = 0` to `(2 pi - 4) r` at `alpha = pi / 2`), and
//!   `(2 pi - 4) r + 2 sigma` at `alpha = pi / 2`, where it spans `E = 4 r` of the straight
//!   whatever `sigma`. On a straight of length `l >= 4 r` every extra length is reached; on a
//!   shorter one the extra lengths up to `4 r (alpha_max - sin alpha_max)`, with
//!   `sin alpha_max = l / (4 r)`. The figure is centred on the straight.
//! - **Loiter**: a full circle of radius `rho >= r`, tangent at the start pose, flown before
//!   the path: it adds `2 pi rho`, every extra length from `2 pi r` up.
//!
//! [`elongate`] takes the trombone where it reaches the length and the loiter otherwise; an
//! extra length that neither reaches (below `2 pi r` on a path whose straight is shorter than
//! `4 r`, or on a CCC path) has no elongation here (`None`): the planner's radius repair is
//! the other way to lengthen a path.

use crate::dubins::DubinsPath;
use crate::path::{Path, Segment};
use crate::pose::Pose;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, TAU};

/// A requested length this far below the base path's (rounding of a length computed as
/// `T v`) is the base length, metres: a micrometre, far below any length that matters and
/// far above the rounding of kilometre lengths (about 1e-12 m).
pub const LENGTH_TOLERANCE_M: f64 = 1e-6;

/// Bisection steps of the trombone's turn angle: the bracket `[0, pi / 2]` shrinks to
/// `pi / 2^61`, a few ulps of the angle, so the added length is exact to rounding.
const TURN_BISECTIONS: usize = 60;

/// How a path is lengthened.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Extension {
    /// A trombone on the straight (module docs).
    Trombone {
        /// Turning radius of its arcs, metres.
        radius_m: f64,
        /// Turn `alpha` of its first and last arcs, radians, in `[0, pi / 2]`.
        turn_rad: f64,
        /// Length `sigma` of each of its two legs, metres.
        leg_m: f64,
        /// Side of its first turn: +1 left, -1 right.
        side: f64,
    },
    /// A full circle at the start (module docs).
    Loiter {
        /// Radius of the circle, metres.
        radius_m: f64,
        /// Side: +1 left (anticlockwise), -1 right.
        side: f64,
    },
}

impl Extension {
    /// The extension's name in tables: `trombone` or `loiter`.
    pub fn name(&self) -> &'static str {
        match self {
            Extension::Trombone { .. } => "trombone",
            Extension::Loiter { .. } => "loiter",
        }
    }

    /// Whether the extension can be flown on `base`: a loiter always, a trombone when `base`
    /// has a straight middle segment at least as long as the trombone's span (within
    /// [`LENGTH_TOLERANCE_M`]).
    pub fn fits_on(&self, base: &DubinsPath) -> bool {
        match *self {
            Extension::Loiter { .. } => true,
            Extension::Trombone {
                radius_m,
                turn_rad,
                leg_m,
                ..
            } => {
                base.word.directions()[1] == 0.0
                    && trombone_span_m(radius_m, turn_rad, leg_m)
                        <= base.segment_lengths_m[1] + LENGTH_TOLERANCE_M
            }
        }
    }

    /// Turning radius of the extension's arcs, metres.
    pub fn radius_m(&self) -> f64 {
        match *self {
            Extension::Trombone { radius_m, .. } | Extension::Loiter { radius_m, .. } => radius_m,
        }
    }

    /// Length the extension adds to the path, metres.
    pub fn added_length_m(&self) -> f64 {
        match *self {
            Extension::Trombone {
                radius_m,
                turn_rad,
                leg_m,
                ..
            } => 4.0 * radius_m * turn_rad + 2.0 * leg_m - trombone_span_m(radius_m, turn_rad, leg_m),
            Extension::Loiter { radius_m, .. } => TAU * radius_m,
        }
    }
}

/// Length of straight a trombone spans, `E = 4 r sin(alpha) + 2 sigma cos(alpha)`, metres.
fn trombone_span_m(radius_m: f64, turn_rad: f64, leg_m: f64) -> f64 {
    if turn_rad == FRAC_PI_2 {
        // cos(pi / 2) is 6e-17, not 0: the legs are perpendicular and span nothing.
        4.0 * radius_m
    } else {
        4.0 * radius_m * turn_rad.sin() + 2.0 * leg_m * turn_rad.cos()
    }
}

/// A Dubins path with an optional [`Extension`]: a path of the family `elongated_dubins`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ElongatedPath {
    /// The Dubins path it lengthens.
    pub base: DubinsPath,
    /// The extension, or `None` for the base path itself.
    pub extension: Option<Extension>,
}

impl ElongatedPath {
    /// The base path without extension.
    pub fn plain(base: DubinsPath) -> Self {
        ElongatedPath {
            base,
            extension: None,
        }
    }

    /// The smallest turning radius along the path, metres.
    pub fn min_radius_m(&self) -> f64 {
        self.extension
            .map_or(self.base.radius_m, |e| e.radius_m().min(self.base.radius_m))
    }
}

/// The elongation of `base` to exactly `length_m` with arcs of radius `r_min_m` (module
/// docs), or `None` when no extension here reaches that length (or the numbers are not
/// finite and positive). A length within [`LENGTH_TOLERANCE_M`] of the base's gives the
/// base path.
pub fn elongate(base: &DubinsPath, r_min_m: f64, length_m: f64) -> Option<ElongatedPath> {
    let extra_m = length_m - base.length();
    if !(extra_m.is_finite() && r_min_m.is_finite() && r_min_m > 0.0) || extra_m < -LENGTH_TOLERANCE_M {
        return None;
    }
    if extra_m <= LENGTH_TOLERANCE_M {
        return Some(ElongatedPath::plain(*base));
    }
    let dirs = base.word.directions();
    let straight_m = if dirs[1] == 0.0 {
        base.segment_lengths_m[1]
    } else {
        0.0
    };
    if let Some(extension) = trombone(straight_m, r_min_m, extra_m) {
        return Some(ElongatedPath {
            base: *base,
            extension: Some(extension),
        });
    }
    if extra_m >= TAU * r_min_m {
        let side = if dirs[0] == 0.0 { 1.0 } else { dirs[0] };
        return Some(ElongatedPath {
            base: *base,
            extension: Some(Extension::Loiter {
                radius_m: extra_m / TAU,
                side,
            }),
        });
    }
    None
}

/// The trombone adding `extra_m` on a straight of `straight_m` with arcs of `radius_m`, when
/// the straight is long enough (module docs). Left first.
fn trombone(straight_m: f64, radius_m: f64, extra_m: f64) -> Option<Extension> {
    let r = radius_m;
    // The extra length at alpha = pi / 2 with no legs: 4 r (pi / 2 - 1) = (2 pi - 4) r.
    let quarter_m = (TAU - 4.0) * r;
    if extra_m > quarter_m {
        // Legs at alpha = pi / 2: the figure spans 4 r.
        if straight_m < 4.0 * r {
            return None;
        }
        return Some(Extension::Trombone {
            radius_m: r,
            turn_rad: FRAC_PI_2,
            leg_m: 0.5 * (extra_m - quarter_m),
            side: 1.0,
        });
    }
    // No legs: 4 r (alpha - sin alpha) = extra, increasing in alpha on [0, pi / 2].
    let target = extra_m / (4.0 * r);
    let (mut lo, mut hi) = (0.0f64, FRAC_PI_2);
    for _ in 0..TURN_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if mid - mid.sin() < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let alpha = 0.5 * (lo + hi);
    if trombone_span_m(r, alpha, 0.0) > straight_m {
        return None;
    }
    Some(Extension::Trombone {
        radius_m: r,
        turn_rad: alpha,
        leg_m: 0.0,
        side: 1.0,
    })
}

/// Moves `pose` by arc length `s` along a segment of constant curvature `kappa` (1/m).
fn advance(pose: Pose, kappa: f64, s: f64) -> Pose {
    let h = pose.heading;
    if kappa == 0.0 {
        Pose::new(pose.x + s * h.cos(), pose.y + s * h.sin(), h)
    } else {
        let h1 = h + kappa * s;
        Pose::new(
            pose.x + (h1.sin() - h.sin()) / kappa,
            pose.y - (h1.cos() - h.cos()) / kappa,
            h1,
        )
    }
}

/// A constant-curvature segment from `start`.
fn piece(start: Pose, length_m: f64, curvature: f64) -> Segment {
    Segment {
        start,
        length_m,
        curvature_start: curvature,
        curvature_end: curvature,
    }
}

impl ElongatedPath {
    /// The segments, each with its start pose. The base path's own segments keep the start
    /// poses of the base (so the path ends exactly where the base ends), and the straight
    /// after a trombone starts on the base straight's line at its exact distance.
    fn pieces(&self) -> Vec<Segment> {
        let base = self.base.segments();
        match self.extension {
            None => base,
            Some(Extension::Loiter { radius_m, side }) => {
                let mut out = vec![piece(self.base.start, TAU * radius_m, side / radius_m)];
                out.extend(base);
                out
            }
            Some(Extension::Trombone {
                radius_m,
                turn_rad,
                leg_m,
                side,
            }) => {
                let straight = base[1];
                let span = trombone_span_m(radius_m, turn_rad, leg_m);
                let before = 0.5 * (straight.length_m - span);
                let after = straight.length_m - span - before;
                let h = straight.start.heading;
                let kappa = side / radius_m;
                let mut out = vec![base[0], piece(straight.start, before, 0.0)];
                let mut pose = advance(straight.start, 0.0, before);
                for (length, curvature) in [
                    (radius_m * turn_rad, kappa),
                    (leg_m, 0.0),
                    (2.0 * radius_m * turn_rad, -kappa),
                    (leg_m, 0.0),
                    (radius_m * turn_rad, kappa),
                ] {
                    out.push(piece(pose, length, curvature));
                    pose = advance(pose, curvature, length);
                }
                // Back on the line, exactly `before + span` along it, with its heading.
                let resume = Pose::new(
                    straight.start.x + (before + span) * h.cos(),
                    straight.start.y + (before + span) * h.sin(),
                    h,
                );
                out.push(piece(resume, after, 0.0));
                out.push(base[2]);
                out
            }
        }
    }
}

impl Path for ElongatedPath {
    fn length(&self) -> f64 {
        self.pieces().iter().map(|p| p.length_m).sum()
    }

    fn pose_at(&self, s: f64) -> Pose {
        let pieces = self.pieces();
        let mut remaining = s.max(0.0);
        for (k, p) in pieces.iter().enumerate() {
            if remaining <= p.length_m || k + 1 == pieces.len() {
                return advance(p.start, p.curvature_start, remaining.min(p.length_m));
            }
            remaining -= p.length_m;
        }
        self.base.start
    }

    fn curvature_at(&self, s: f64) -> f64 {
        let pieces = self.pieces();
        let mut remaining = s.max(0.0);
        for (k, p) in pieces.iter().enumerate() {
            if remaining < p.length_m || k + 1 == pieces.len() {
                return p.curvature_start;
            }
            remaining -= p.length_m;
        }
        0.0
    }

    fn segments(&self) -> Vec<Segment> {
        self.pieces()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dubins;
    use crate::separation::{SegmentTrack, Track};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The pose reached by flying the pieces' lengths at their curvatures from the path's
    /// start, ignoring the start poses stored in the pieces (so independent of them); each
    /// piece's curvature is checked against `curvature_at` at the piece's middle.
    fn integrate(path: &ElongatedPath) -> Pose {
        let mut pose = path.base.start;
        let mut s = 0.0;
        for piece in path.segments() {
            if piece.length_m > 0.0 {
                assert_eq!(path.curvature_at(s + 0.5 * piece.length_m), piece.curvature_start);
            }
            pose = advance(pose, piece.curvature_start, piece.length_m);
            s += piece.length_m;
        }
        pose
    }

    fn random_base(rng: &mut ChaCha8Rng, r: f64) -> DubinsPath {
        let mut pose = || {
            Pose::new(
                rng.random_range(-3000.0..3000.0),
                rng.random_range(-3000.0..3000.0),
                rng.random_range(0.0..TAU),
            )
        };
        dubins::shortest(pose(), pose(), r).unwrap()
    }

    #[test]
    fn elongated_paths_have_the_length_end_and_curvature_asked() {
        let mut rng = ChaCha8Rng::seed_from_u64(61);
        let r = 150.0;
        let mut kinds = [0usize; 3];
        for case in 0..300 {
            let base = random_base(&mut rng, r);
            // Every 25th case asks for the base length itself (no extension).
            let extra = if case % 25 == 0 {
                0.0
            } else if rng.random_bool(0.5) {
                rng.random_range(0.0..(TAU - 4.0) * r)
            } else {
                rng.random_range(0.0..5000.0)
            };
            let Some(p) = elongate(&base, r, base.length() + extra) else {
                // Only short straights (below 4 r) or CCC words leave a gap below 2 pi r.
                assert!(extra < TAU * r, "extra {extra} must be reachable");
                continue;
            };
            kinds[match p.extension {
                None => 0,
                Some(Extension::Trombone { .. }) => 1,
                Some(Extension::Loiter { .. }) => 2,
            }] += 1;
            // Length as asked.
            let want = base.length() + extra;
            assert!((p.length() - want).abs() < 1e-6, "{} vs {want}", p.length());
            if let Some(e) = p.extension {
                assert!((base.length() + e.added_length_m() - want).abs() < 1e-6);
            }
            // Ends exactly on the base's goal pose, by the segments and by integration.
            let goal = base.end();
            let end = p.pose_at(p.length());
            assert!(end.distance_to(&goal) < 1e-6, "{end:?} vs {goal:?}");
            assert!(crate::angle::signed_difference(end.heading, goal.heading).abs() < 1e-9);
            let integrated = integrate(&p);
            assert!(
                integrated.distance_to(&goal) < 1e-6,
                "integrated {integrated:?} vs {goal:?}"
            );
            // Flyable: curvature never above 1 / r_min; continuous poses between pieces.
            let pieces = p.segments();
            for w in pieces.windows(2) {
                let end = advance(w[0].start, w[0].curvature_start, w[0].length_m);
                assert!(end.distance_to(&w[1].start) < 1e-6, "pieces join");
                assert!(crate::angle::signed_difference(end.heading, w[1].start.heading).abs() < 1e-9);
            }
            for piece in &pieces {
                assert!(piece.curvature_start.abs() <= 1.0 / r + 1e-15);
                assert!(piece.length_m >= 0.0);
            }
        }
        assert!(kinds.iter().all(|&k| k > 0), "every kind exercised: {kinds:?}");
    }

    #[test]
    fn the_length_is_continuous_from_zero_extra() {
        // A long straight: every extra length is a trombone, continuous in the extra length
        // (poses at a fixed arc length move little for a small change of the extra).
        let base = dubins::shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(3000.0, 500.0, 0.0), 150.0).unwrap();
        assert!(base.segment_lengths_m[1] > 600.0);
        let mut last: Option<Pose> = None;
        for k in 0..=400 {
            let extra = k as f64 * 5.0;
            let p = elongate(&base, 150.0, base.length() + extra).unwrap();
            assert!(matches!(p.extension, None | Some(Extension::Trombone { .. })));
            assert!((p.length() - base.length() - extra).abs() < 1e-6);
            let mid = p.pose_at(0.5 * base.length());
            if let Some(prev) = last {
                assert!(mid.distance_to(&prev) < 60.0, "jump at extra {extra}");
            }
            last = Some(mid);
        }
        // Zero extra is the base itself.
        assert_eq!(elongate(&base, 150.0, base.length()).unwrap().extension, None);
        assert!(elongate(&base, 150.0, base.length() - 1.0).is_none());
        assert!(elongate(&base, f64::NAN, base.length() + 1.0).is_none());
    }

    #[test]
    fn the_track_follows_the_path_and_its_scan_matches_dense_sampling() {
        let mut rng = ChaCha8Rng::seed_from_u64(67);
        for _ in 0..10 {
            let paths: Vec<ElongatedPath> = (0..4)
                .map(|_| {
                    let base = random_base(&mut rng, 150.0);
                    elongate(&base, 150.0, base.length() + rng.random_range(0.0..3000.0))
                        .unwrap_or(ElongatedPath::plain(base))
                })
                .collect();
            let horizon = paths.iter().map(Path::length).fold(0.0, f64::max) / 20.0;
            let tracks: Vec<SegmentTrack> = paths
                .iter()
                .map(|p| SegmentTrack::new(p, p.length() / horizon))
                .collect();
            for (p, tr) in paths.iter().zip(&tracks) {
                for k in 0..=50 {
                    let t = horizon * k as f64 / 50.0;
                    let want = p.pose_at(p.length() / horizon * t);
                    let got = tr.state_at(t).0;
                    assert!((got[0] - want.x).hypot(got[1] - want.y) < 1e-6);
                }
            }
            let m = crate::separation::min_separation(&tracks, horizon).unwrap();
            let mut dense = f64::INFINITY;
            for k in 0..=(horizon / 0.01) as usize {
                let t = (k as f64 * 0.01).min(horizon);
                for i in 0..4 {
                    for j in i + 1..4 {
                        let (a, b) = (tracks[i].state_at(t).0, tracks[j].state_at(t).0);
                        dense = dense.min((a[0] - b[0]).hypot(a[1] - b[1]));
                    }
                }
            }
            assert!(
                m.distance_m <= dense + 1e-6 && m.distance_m >= dense - 0.5,
                "{} vs {dense}",
                m.distance_m
            );
        }
    }

    #[test]
    fn a_short_straight_takes_a_loiter_for_long_extensions() {
        let base = dubins::shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(400.0, 0.0, 0.0), 150.0).unwrap();
        assert!(base.segment_lengths_m[1] < 600.0);
        let p = elongate(&base, 150.0, base.length() + 2000.0).unwrap();
        assert!(matches!(p.extension, Some(Extension::Loiter { radius_m, .. }) if radius_m >= 150.0));
        assert!((p.length() - base.length() - 2000.0).abs() < 1e-6);
        // The gap: more than a short trombone reaches, less than a loiter circle.
        assert!(elongate(&base, 150.0, base.length() + 800.0).is_none());
    }
}
