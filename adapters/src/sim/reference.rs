//! The reference path a vehicle follows: its planned path (the segments of a path of any
//! family: the straights and arcs of a Dubins path, docs/model.md (11)-(12), and the clothoid
//! transitions of a continuous-curvature path, docs/model.md (19)) continued by the hold
//! pattern, with exact poses (closed forms on straights and arcs, the Fresnel integral on
//! clothoids) and a local projection of a position onto it (arc length of the foot point and
//! signed cross-track error; on a clothoid by Newton's method, [`FOOT_ITERATIONS`]).

use super::hold::HoldPattern;
use crate::error::AdapterError;
use reform_core::angle::signed_difference;
use reform_core::fresnel::{advance, segment_sharpness};
use reform_core::path::Path;
use reform_core::Pose;

/// Newton steps of the foot point on a clothoid piece: the foot condition
/// `f(u) = (p(u) - q) . t(u) = 0` has `f'(u) = 1 - kappa(u) (q - p(u)) . n(u)`, close to 1 for a
/// vehicle metres from a path whose radius is at least tens of metres, so from the anchor (the
/// previous foot, centimetres away at 50 Hz) the step converges quadratically to rounding in
/// 2-3 steps; 8 bounds the cost.
pub const FOOT_ITERATIONS: usize = 8;

/// Newton on the foot stops once the step is below this, metres: a micrometre of arc length,
/// far below any cross-track figure the simulator reports (centimetres).
const FOOT_TOLERANCE_M: f64 = 1e-6;

/// One piece: constant curvature, or a clothoid whose curvature changes linearly.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    start: Pose,
    s0_m: f64,
    length_m: f64,
    /// Curvature at the start, 1/m.
    curvature_per_m: f64,
    /// Rate of change of the curvature along the piece, 1/m^2 (0 for straights and arcs).
    sharpness_per_m2: f64,
}

impl Piece {
    fn pose_at_local(&self, u: f64) -> Pose {
        advance(self.start, self.curvature_per_m, self.sharpness_per_m2, u)
    }

    /// Curvature at local arc length `u` (clamped into the piece), 1/m.
    fn curvature_at_local(&self, u: f64) -> f64 {
        self.curvature_per_m + self.sharpness_per_m2 * u.max(0.0).min(self.length_m)
    }

    /// Arc length (global) of the foot of `(x, y)` on this piece's circle or line, taken
    /// nearest to the anchor `s_anchor` (global, clamped into the piece); not clamped.
    fn foot_s(&self, x: f64, y: f64, s_anchor: f64) -> f64 {
        let k = self.curvature_per_m;
        if self.sharpness_per_m2 != 0.0 {
            // A clothoid: Newton from the anchor (module docs), on the clothoid continued
            // beyond the piece's ends so that a foot past an end shows as such.
            let mut u = (s_anchor - self.s0_m).clamp(0.0, self.length_m);
            for _ in 0..FOOT_ITERATIONS {
                let p = self.pose_at_local(u);
                let (sin_h, cos_h) = p.heading.sin_cos();
                let (dx, dy) = (x - p.x, y - p.y);
                let along = dx * cos_h + dy * sin_h;
                let normal = -dx * sin_h + dy * cos_h;
                let kappa = k + self.sharpness_per_m2 * u;
                let slope = 1.0 - kappa * normal;
                let step = if slope > 0.0 { along / slope } else { along };
                u += step;
                if step.is_nan() || step.abs() <= FOOT_TOLERANCE_M {
                    break;
                }
            }
            self.s0_m + u
        } else if k == 0.0 {
            let h = self.start.heading;
            self.s0_m + (x - self.start.x) * h.cos() + (y - self.start.y) * h.sin()
        } else {
            let u_a = (s_anchor - self.s0_m).clamp(0.0, self.length_m);
            let a = self.pose_at_local(u_a);
            // Centre: start + (1/k) * left normal.
            let h = self.start.heading;
            let (cx, cy) = (self.start.x - h.sin() / k, self.start.y + h.cos() / k);
            let ang_a = (a.y - cy).atan2(a.x - cx);
            let ang_p = (y - cy).atan2(x - cx);
            // Left turns (k > 0) move counter-clockwise about the centre: ds = d(angle) / k.
            self.s0_m + u_a + signed_difference(ang_a, ang_p) / k
        }
    }
}

/// Where a position projects onto the reference path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Arc length of the foot point, metres.
    pub s_m: f64,
    /// Signed cross-track error, metres (positive: the vehicle is left of the path).
    pub cross_track_m: f64,
    /// Pose of the foot point.
    pub foot: Pose,
}

/// The planned path followed by the hold pattern.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferencePath {
    pieces: Vec<Piece>,
    planned_length_m: f64,
}

impl ReferencePath {
    /// `planned` continued by `hold_length_m` metres of `hold`.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] for a negative hold length.
    pub fn new(planned: &dyn Path, hold: &HoldPattern, hold_length_m: f64) -> Result<Self, AdapterError> {
        AdapterError::check_non_negative("sim.hold_length_m", hold_length_m)?;
        let mut pieces = Vec::new();
        let mut s0 = 0.0;
        for seg in planned.segments() {
            if seg.length_m > 0.0 {
                pieces.push(Piece {
                    start: seg.start,
                    s0_m: s0,
                    length_m: seg.length_m,
                    curvature_per_m: seg.curvature_start,
                    sharpness_per_m2: segment_sharpness(&seg),
                });
                s0 += seg.length_m;
            }
        }
        let planned_length_m = s0;
        let end = planned.pose_at(planned.length());
        pieces.push(Piece {
            start: end,
            s0_m: planned_length_m,
            length_m: hold_length_m,
            curvature_per_m: hold.curvature_per_m(),
            sharpness_per_m2: 0.0,
        });
        Ok(ReferencePath {
            pieces,
            planned_length_m,
        })
    }

    /// Length of the planned part, metres.
    pub fn planned_length_m(&self) -> f64 {
        self.planned_length_m
    }

    /// Total length (planned plus hold), metres.
    pub fn length_m(&self) -> f64 {
        let last = self.pieces[self.pieces.len() - 1];
        last.s0_m + last.length_m
    }

    fn piece_index(&self, s: f64) -> usize {
        self.pieces
            .partition_point(|p| p.s0_m + p.length_m <= s)
            .min(self.pieces.len() - 1)
    }

    /// Pose at arc length `s`; before the start and past the end it extends the first and
    /// last pieces.
    pub fn pose_at(&self, s: f64) -> Pose {
        let p = &self.pieces[self.piece_index(s)];
        p.pose_at_local(s - p.s0_m)
    }

    /// Signed curvature at arc length `s`, 1/m.
    pub fn curvature_at(&self, s: f64) -> f64 {
        let p = &self.pieces[self.piece_index(s)];
        p.curvature_at_local(s - p.s0_m)
    }

    /// Projects `(x, y)` onto the path near arc length `s_guess` (the previous projection):
    /// starting from the piece at `s_guess`, it moves to the neighbouring piece while the foot
    /// falls beyond the current piece's ends. Local by design: a path that comes back near
    /// itself is not confused with its other passage.
    pub fn project(&self, x: f64, y: f64, s_guess: f64) -> Projection {
        let last = self.pieces.len() - 1;
        let mut i = self.piece_index(s_guess);
        let mut anchor = s_guess;
        let mut s = s_guess;
        // Each move goes one way only (no ping-pong): at most one pass over the pieces.
        let mut dir = 0i8;
        for _ in 0..=last {
            let p = &self.pieces[i];
            s = p.foot_s(x, y, anchor);
            if s > p.s0_m + p.length_m && i < last && dir >= 0 {
                dir = 1;
                i += 1;
                anchor = self.pieces[i].s0_m;
            } else if s < p.s0_m && i > 0 && dir <= 0 {
                dir = -1;
                i -= 1;
                anchor = p.s0_m;
            } else {
                let lo = if i == 0 { f64::NEG_INFINITY } else { p.s0_m };
                let hi = if i == last {
                    f64::INFINITY
                } else {
                    p.s0_m + p.length_m
                };
                s = s.clamp(lo, hi);
                break;
            }
        }
        let p = &self.pieces[i];
        let foot = p.pose_at_local(s - p.s0_m);
        let h = foot.heading;
        let cross_track_m = -(x - foot.x) * h.sin() + (y - foot.y) * h.cos();
        Projection {
            s_m: s,
            cross_track_m,
            foot,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use reform_core::dubins;

    fn paper_like() -> ReferencePath {
        let path = dubins::shortest(
            Pose::new(0.0, 0.0, 0.0),
            Pose::new(300.0, 100.0, std::f64::consts::FRAC_PI_2),
            150.0,
        )
        .unwrap();
        ReferencePath::new(
            &path,
            &HoldPattern::Orbit {
                centre_x_m: 100.0,
                centre_y_m: 100.0,
                radius_m: 200.0,
                anticlockwise: true,
            },
            3000.0,
        )
        .unwrap()
    }

    #[test]
    fn poses_agree_with_the_dubins_path() {
        let path = dubins::shortest(
            Pose::new(0.0, 0.0, 0.0),
            Pose::new(300.0, 100.0, std::f64::consts::FRAC_PI_2),
            150.0,
        )
        .unwrap();
        let r = paper_like();
        assert!((r.planned_length_m() - path.length()).abs() < 1e-12);
        for k in 0..=100 {
            let s = path.length() * k as f64 / 100.0;
            let (a, b) = (r.pose_at(s), path.pose_at(s));
            assert!(a.distance_to(&b) < 1e-9, "s = {s}");
        }
    }

    #[test]
    fn projection_of_offset_points_recovers_s_and_offset() {
        // A point at distance e along the left normal of the pose at s projects back to (s, e)
        // while |e| is below the radius of curvature.
        let r = paper_like();
        let mut guess = 0.0;
        let total = r.length_m();
        for k in 1..400 {
            let s = total * k as f64 / 400.0;
            let p = r.pose_at(s);
            let e = 7.0 * ((k as f64) * 0.37).sin();
            let (x, y) = (p.x - e * p.heading.sin(), p.y + e * p.heading.cos());
            let pr = r.project(x, y, guess);
            assert!((pr.s_m - s).abs() < 1e-6, "s {s} got {}", pr.s_m);
            assert!(
                (pr.cross_track_m - e).abs() < 1e-6,
                "e {e} got {}",
                pr.cross_track_m
            );
            guess = pr.s_m;
        }
    }

    #[test]
    fn orbit_longer_than_a_lap_is_tracked_lap_by_lap() {
        let r = paper_like();
        let lap = std::f64::consts::TAU * 200.0;
        let s = r.planned_length_m() + 1.5 * lap;
        let p = r.pose_at(s);
        let pr = r.project(p.x, p.y, s - 5.0);
        assert!((pr.s_m - s).abs() < 1e-6 && pr.cross_track_m.abs() < 1e-9);
    }
}
