//! Lateral guidance: the nonlinear L1 law of Park, Deyst and How, "A new nonlinear guidance
//! logic for trajectory tracking", AIAA GNC 2004.
//!
//! A reference point is chosen on the path ahead of the vehicle at distance `L1`; with `V` the
//! ground speed and `eta` the angle from the ground velocity to the line of sight to that point,
//! the commanded lateral acceleration is
//! ```text
//! a_cmd = 2 V^2 sin(eta) / L1,      bank_cmd = atan(a_cmd / g)   (docs/model.md (1), (2))
//! ```
//! Two forms are implemented. Park's original puts the reference point on the path. The
//! default adds the curvature feed-forward the paper's arcs call for: the reference point is
//! taken on the tangent line at the foot point (so the L1 term is a pure cross-track and
//! heading correction, exactly Park's law for a straight line), and the centripetal
//! acceleration `V^2 kappa` of the path is added, read `lead_s` ahead to centre the bank
//! response on each curvature jump. Park's original starts each turn `L1 / 2` early, which
//! cuts the corner of every straight-to-arc junction by a few metres (measured: 2.6 m on the
//! paper's case at `L1` = 60 m, see `docs/sim.md`); the feed-forward form does not.
//!
//! Why L1 rather than a vector field: Dubins paths are straights and arcs, and L1 needs only
//! the path's pose and curvature at a point, the same law on every segment; a vector field
//! needs a field per segment type and switching logic at every junction. Park et al. also
//! show the law's exactness on circles (a vehicle on a circle of radius `R` with the reference
//! point on it gets `sin(eta) = L1 / (2 R)`, hence `a_cmd = V^2 / R`), and the law uses the
//! ground velocity, so it rejects a steady wind.

use super::aircraft::AircraftState;
use super::reference::{Projection, ReferencePath};
use reform_core::angle::signed_difference;
use reform_core::math::{Vector2, GRAVITY_MPS2};
use serde::{Deserialize, Serialize};

/// Default L1 distance, metres. Park et al.: on a straight, L1 guidance is a second-order loop
/// with damping 0.707 and natural frequency `sqrt(2) V / L1`; 60 m at 15-20 m/s gives
/// 0.35-0.47 rad/s, a period of 13-18 s (PX4's default is 20 s), slow enough for the 0.3 s bank
/// lag to leave the loop well damped, fast enough to hold the paper's 2 m cross-track bound.
pub const DEFAULT_L1_M: f64 = 60.0;

/// Newton iterations for the reference point: the start `s* + sqrt(L1^2 - e^2)` is exact on a
/// straight and within a few centimetres on the paper's 150 m arcs, so the quadratic
/// convergence reaches rounding in 2-3 steps; 6 bounds the cost.
const REFERENCE_POINT_ITERATIONS: usize = 6;

/// Convergence tolerance on the distance to the reference point, metres: a millimetre moves
/// `eta` by under 2e-5 rad at `L1` = 60 m, far below what the aircraft can follow.
const REFERENCE_POINT_TOLERANCE_M: f64 = 1e-3;

/// Ground speeds below this (m/s) give no direction of flight; guidance then commands
/// wings level. Far below any fixed-wing airspeed.
const MIN_GROUND_SPEED_MPS: f64 = 0.5;

/// Smallest `cos(psi - chi)` used in the bank command: a crab angle up to about 60 degrees
/// (wind half the airspeed at right angles gives 30); beyond it the correction would ask for
/// far more bank than any limit allows.
const MIN_CRAB_COS: f64 = 0.5;

/// The L1 guidance law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct L1Guidance {
    /// Distance to the reference point, metres.
    pub l1_m: f64,
    /// `true`: curvature feed-forward plus L1 on the local tangent (the default); `false`:
    /// Park's original law with the reference point on the path.
    pub feed_forward: bool,
    /// How far ahead the feed-forward reads the path's curvature, in seconds of flight:
    /// the bank time constant, so that the first-order bank response is centred on each
    /// curvature jump.
    pub lead_s: f64,
}

impl Default for L1Guidance {
    fn default() -> Self {
        L1Guidance {
            l1_m: DEFAULT_L1_M,
            feed_forward: true,
            lead_s: super::aircraft::DEFAULT_BANK_TIME_CONSTANT_S,
        }
    }
}

impl L1Guidance {
    /// Arc length of the reference point: the point of the path ahead of the foot `proj` at
    /// distance `L1` from `(x, y)`; when the vehicle is `L1` or more off the path, the foot
    /// itself (the law then turns the vehicle straight at the path).
    pub fn reference_s(&self, path: &ReferencePath, proj: &Projection, x: f64, y: f64) -> f64 {
        let l1 = self.l1_m;
        let e = proj.cross_track_m;
        if e.abs() >= l1 {
            return proj.s_m;
        }
        let mut s = proj.s_m + (l1 * l1 - e * e).sqrt();
        for _ in 0..REFERENCE_POINT_ITERATIONS {
            let p = path.pose_at(s);
            let (dx, dy) = (p.x - x, p.y - y);
            let d = dx.hypot(dy);
            if (d - l1).abs() < REFERENCE_POINT_TOLERANCE_M {
                break;
            }
            // d(d)/ds = (p - x) . t / d.
            let slope = (dx * p.heading.cos() + dy * p.heading.sin()) / d.max(f64::EPSILON);
            if slope <= 0.0 {
                break;
            }
            s = (s - (d - l1) / slope).max(proj.s_m);
        }
        s
    }

    /// Commanded lateral acceleration, m/s^2 (positive = left), for a vehicle at `(x, y)`
    /// with ground velocity `ground_velocity`, projected onto `path` at `proj`.
    pub fn lateral_acceleration(
        &self,
        path: &ReferencePath,
        proj: &Projection,
        x: f64,
        y: f64,
        ground_velocity: Vector2,
    ) -> f64 {
        let v = ground_velocity.norm();
        if v < MIN_GROUND_SPEED_MPS {
            return 0.0;
        }
        let course = ground_velocity.y.atan2(ground_velocity.x);
        let l1 = self.l1_m;
        let e = proj.cross_track_m;
        let (los, dist, feed_forward) = if self.feed_forward {
            // Reference point on the tangent line at the foot, L1 from the vehicle
            // (the foot itself when the vehicle is L1 or more off the path).
            let h = proj.foot.heading;
            let along = (l1 * l1 - e * e).max(0.0).sqrt();
            let los = signed_difference(0.0, h + (-e).atan2(along));
            let kappa = path.curvature_at(proj.s_m + v * self.lead_s);
            (los, l1.max(e.abs()), v * v * kappa)
        } else {
            let r = path.pose_at(self.reference_s(path, proj, x, y));
            let (dx, dy) = (r.x - x, r.y - y);
            // Park et al. divide by the distance to the reference point: L1 itself, or the
            // cross-track distance when the vehicle is farther off than L1.
            (dy.atan2(dx), dx.hypot(dy).max(REFERENCE_POINT_TOLERANCE_M), 0.0)
        };
        let eta =
            signed_difference(course, los).clamp(-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2);
        feed_forward + 2.0 * v * v * eta.sin() / dist
    }

    /// Commanded bank angle, radians, clamped to `±bank_max_rad`, for the aircraft `state` in
    /// wind `wind_mps`: the bank whose coordinated turn gives the ground track the lateral
    /// acceleration `a_cmd`. With air heading `psi` and course `chi`, the course rate is
    /// `chi' = v_a psi' cos(psi - chi) / V` and `psi' = g tan(phi) / v_a` (docs/model.md (1)), so
    /// `tan(phi) = a_cmd / (g cos(psi - chi))`; in calm air `psi = chi` and this is
    /// `atan(a_cmd / g)`.
    pub fn bank_command(
        &self,
        path: &ReferencePath,
        proj: &Projection,
        state: &AircraftState,
        wind_mps: Vector2,
        bank_max_rad: f64,
    ) -> f64 {
        let ground_velocity = state.ground_velocity(wind_mps);
        let a = self.lateral_acceleration(path, proj, state.x_m, state.y_m, ground_velocity);
        let course = ground_velocity.y.atan2(ground_velocity.x);
        let crab_cos = signed_difference(course, state.heading_rad)
            .cos()
            .max(MIN_CRAB_COS);
        (a / (GRAVITY_MPS2 * crab_cos))
            .atan()
            .clamp(-bank_max_rad, bank_max_rad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::hold::HoldPattern;
    use reform_core::dubins;
    use reform_core::Pose;

    fn arc_path(radius: f64) -> ReferencePath {
        // A left quarter circle continued by an anticlockwise orbit of the same circle.
        let path = dubins::path_of_word(
            Pose::new(0.0, 0.0, 0.0),
            Pose::new(radius, radius, std::f64::consts::FRAC_PI_2),
            radius,
            reform_core::dubins::DubinsWord::Lsl,
        )
        .unwrap()
        .unwrap();
        ReferencePath::new(
            &path,
            &HoldPattern::Orbit {
                centre_x_m: 0.0,
                centre_y_m: radius,
                radius_m: radius,
                anticlockwise: true,
            },
            2000.0,
        )
        .unwrap()
    }

    #[test]
    fn on_a_circle_l1_commands_the_centripetal_acceleration() {
        // Park et al.: a = 2 V^2 sin(eta) / L1 = V^2 / R on the circle.
        let r = 150.0;
        let path = arc_path(r);
        let g = L1Guidance::default();
        let v = 18.0;
        for s in [10.0, 100.0, 300.0, 900.0] {
            let p = path.pose_at(s);
            let proj = path.project(p.x, p.y, s);
            let vel = Vector2::new(v * p.heading.cos(), v * p.heading.sin());
            let a = g.lateral_acceleration(&path, &proj, p.x, p.y, vel);
            assert!((a - v * v / r).abs() < 1e-3, "s {s}: a {a} vs {}", v * v / r);
        }
    }

    #[test]
    fn park_form_on_a_circle_is_exact_too() {
        let r = 150.0;
        let path = arc_path(r);
        let g = L1Guidance {
            feed_forward: false,
            ..L1Guidance::default()
        };
        let v = 18.0;
        for s in [10.0, 300.0, 900.0] {
            let p = path.pose_at(s);
            let proj = path.project(p.x, p.y, s);
            let vel = Vector2::new(v * p.heading.cos(), v * p.heading.sin());
            let a = g.lateral_acceleration(&path, &proj, p.x, p.y, vel);
            assert!((a - v * v / r).abs() < 1e-3, "s {s}: a {a} vs {}", v * v / r);
        }
    }

    #[test]
    fn on_a_straight_on_track_the_command_is_zero_and_offsets_steer_back() {
        let path = dubins::shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(500.0, 0.0, 0.0), 150.0).unwrap();
        let path = ReferencePath::new(&path, &HoldPattern::Straight, 1000.0).unwrap();
        let vel = Vector2::new(20.0, 0.0);
        for feed_forward in [true, false] {
            let g = L1Guidance {
                feed_forward,
                ..L1Guidance::default()
            };
            let on = path.project(100.0, 0.0, 100.0);
            assert!(g.lateral_acceleration(&path, &on, 100.0, 0.0, vel).abs() < 1e-12);
            // 10 m left of the line: turn right (negative), a = 2 V^2 sin(eta) / L1 with
            // sin(eta) = 10 / L1 exactly on a straight.
            let left = path.project(100.0, 10.0, 100.0);
            let a = g.lateral_acceleration(&path, &left, 100.0, 10.0, vel);
            let expected = -2.0 * 400.0 * 10.0 / (60.0 * 60.0);
            assert!((a - expected).abs() < 1e-9, "{a} vs {expected}");
        }
    }
}
