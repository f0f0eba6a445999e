//! A steady uniform wind, and planning in the air-relative frame: docs/model.md (23)-(25).
//!
//! In a uniform wind `W` the air mass moves over the ground at `W`. A vehicle that flies a path
//! at airspeed `v` in the air mass (the frame that moves with the wind, equal to the ground frame
//! at `t = 0`) is at `ground(t) = air(t) + W t` over the ground: a Dubins path at airspeed `v` is
//! a trochoid over the ground. So reform plans in the air frame, where the kinematics are those
//! of calm air (docs/model.md (1)) and the turning limit is the calm-air one, and moves the
//! target instead: the slot that the vehicle must reach over the ground at `T` is, in the air
//! frame, at `G - W T` (the moving-target formulation of McGee and Hedrick, "Optimal path
//! planning with a kinematic airplane model", Journal of Guidance, Control, and Dynamics 30(2),
//! 2007, first presented 2005; Techy and Woolsey, "Minimum-time path planning for unmanned
//! aerial vehicles in steady uniform winds", JGCD 32(6), 2009, for the minimum-time case).
//!
//! The targets depend on `T` and `T` on the path lengths, so they are found together:
//! [`forming_time_search`] iterates `T <- F(T) = max_i l_i(G_i - W T) / v_max,i` (docs/model.md
//! (24)). Where the shortest paths end on a straight, the length changes with the goal's
//! position at most as fast as the goal moves (its gradient is the unit vector of the final
//! straight, Pontryagin's costate), so `|F'| <= |W| / v_max < 1`: the iteration contracts with
//! factor `|W| / v_max` (1/4 for 5 m/s of wind at 20 m/s) and converges geometrically to the
//! unique fixed point, which is also the least `T` with `F(T) <= T`. Where a path is a
//! three-arc word or switches words (a loop appears), `F` can jump and the iteration can
//! cycle; after [`FIXED_POINT_STEPS`] the search bisects `F(T) - T` instead, which always
//! ends on a time at which every vehicle can arrive.
//!
//! Two consequences of uniformity (docs/model.md (25)): both vehicles of a pair drift by the same
//! `W t`, so the distance between them over the ground equals their distance in the air frame,
//! and the separation of a plan is that of its air paths; and speed limits are airspeed limits,
//! so the arrival windows (4) hold in the air frame with airspeeds.

use crate::error::CoreError;
use crate::path::Path;
use crate::pose::Pose;
use crate::steering::Steering;
use serde::{Deserialize, Serialize};

/// Forming times closer than this end the fixed-point iteration, seconds. The targets move by
/// `|W|` times the change of `T`: at 20 m/s of wind, 1e-9 s is 20 nm, far below the 1e-9
/// relative accuracy of the paths, and a contraction of factor 1/2 (10 m/s at 20 m/s) reaches it
/// from a first guess 100 s off in about 37 steps.
pub const ARRIVAL_TOLERANCE_S: f64 = 1e-9;

/// Steps of the fixed-point iteration before [`forming_time_search`] turns to bisection. A
/// contraction of factor 1/2 (10 m/s of wind at 20 m/s) needs about 37 steps from 100 s off to
/// [`ARRIVAL_TOLERANCE_S`]; an iteration still moving after 60 is not contracting there (it
/// jumps between words or loops), and bisection takes about 37 more evaluations.
pub const FIXED_POINT_STEPS: usize = 60;

/// A steady uniform wind: the velocity of the air mass over the ground, m/s, east and north.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Wind {
    /// East component of the air mass's velocity, m/s.
    pub east_mps: f64,
    /// North component, m/s.
    pub north_mps: f64,
}

impl Wind {
    /// No wind.
    pub const CALM: Wind = Wind {
        east_mps: 0.0,
        north_mps: 0.0,
    };

    /// A wind of `speed_mps` coming FROM the direction `from_rad` (radians counter-clockwise from
    /// east, the convention of `reform simulate --wind`): wind from `pi` (the west) blows towards
    /// +x.
    ///
    /// # Errors
    /// [`CoreError::NotFinite`] naming `wind.speed_mps` or `wind.from_deg`, or
    /// [`CoreError::InvalidParameter`] for a negative speed.
    pub fn from_speed_and_direction(speed_mps: f64, from_rad: f64) -> Result<Wind, CoreError> {
        CoreError::check_finite("wind.speed_mps", speed_mps)?;
        CoreError::check_finite("wind.from_deg", from_rad)?;
        if speed_mps < 0.0 {
            return Err(CoreError::invalid("wind.speed_mps", speed_mps, "must be >= 0"));
        }
        if speed_mps == 0.0 {
            return Ok(Wind::CALM);
        }
        let (s, c) = from_rad.sin_cos();
        Ok(Wind {
            east_mps: -speed_mps * c,
            north_mps: -speed_mps * s,
        })
    }

    /// Checks that both components are finite.
    ///
    /// # Errors
    /// [`CoreError::NotFinite`] naming `{field}.east_mps` or `{field}.north_mps`.
    pub fn validated(self, field: &str) -> Result<Wind, CoreError> {
        CoreError::check_finite(format!("{field}.east_mps"), self.east_mps)?;
        CoreError::check_finite(format!("{field}.north_mps"), self.north_mps)?;
        Ok(self)
    }

    /// Wind speed, m/s.
    pub fn speed_mps(&self) -> f64 {
        self.east_mps.hypot(self.north_mps)
    }

    /// The direction the wind comes from, radians counter-clockwise from east, in `[0, 2 pi)`
    /// (0 for calm air).
    pub fn from_rad(&self) -> f64 {
        if self.is_calm() {
            0.0
        } else {
            crate::angle::normalize((-self.north_mps).atan2(-self.east_mps))
        }
    }

    /// Whether there is no wind.
    pub fn is_calm(&self) -> bool {
        self.east_mps == 0.0 && self.north_mps == 0.0
    }

    /// How far the air mass has moved after `t` seconds, metres (east, north).
    pub fn drift_m(&self, t: f64) -> (f64, f64) {
        (self.east_mps * t, self.north_mps * t)
    }

    /// Where a ground slot lies in the air frame at time `t`: `G - W t`, same heading
    /// (docs/model.md (23)). The heading of a slot is the vehicle's heading in the air, the
    /// direction it points; the formation it joins flies in the air mass like the vehicles.
    pub fn air_target(&self, slot: Pose, t: f64) -> Pose {
        let (dx, dy) = self.drift_m(t);
        Pose {
            x: slot.x - dx,
            y: slot.y - dy,
            heading: slot.heading,
        }
    }

    /// Where an air-frame pose at time `t` is over the ground: `air + W t`, same heading (the
    /// heading is where the vehicle points; its course over the ground is
    /// [`Wind::ground_course_rad`]).
    pub fn ground_pose(&self, air: Pose, t: f64) -> Pose {
        let (dx, dy) = self.drift_m(t);
        Pose {
            x: air.x + dx,
            y: air.y + dy,
            heading: air.heading,
        }
    }

    /// Ground velocity of a vehicle heading `heading_rad` at airspeed `airspeed_mps`, m/s
    /// (east, north): the wind triangle.
    pub fn ground_velocity_mps(&self, heading_rad: f64, airspeed_mps: f64) -> (f64, f64) {
        let (s, c) = heading_rad.sin_cos();
        (
            airspeed_mps * c + self.east_mps,
            airspeed_mps * s + self.north_mps,
        )
    }

    /// Course over the ground (direction of the ground velocity), radians in `[0, 2 pi)`.
    pub fn ground_course_rad(&self, heading_rad: f64, airspeed_mps: f64) -> f64 {
        let (vx, vy) = self.ground_velocity_mps(heading_rad, airspeed_mps);
        crate::angle::normalize(vy.atan2(vx))
    }
}

/// The ground pose at time `t` of a vehicle that flies `path` (in the air frame) at the constant
/// airspeed `airspeed_mps` from `t = 0`, in `wind`: the path's pose at `v t` (clamped to its
/// end) plus the drift `W t` (docs/model.md (23)).
pub fn ground_pose_at_time(path: &impl Path, airspeed_mps: f64, wind: Wind, t: f64) -> Pose {
    let s = (airspeed_mps * t.max(0.0)).min(path.length());
    wind.ground_pose(path.pose_at(s), t)
}

/// The forming time `T` with `f(T) <= T` (every vehicle arrives by `T`) that docs/model.md (24)
/// defines, from the first guess `first_s` (the calm-air time), with the number of evaluations
/// of `f` taken. `f(t)` is the latest arrival at top speed when the targets are those of time
/// `t`.
///
/// First the fixed-point iteration `T <- f(T)`, which contracts where the paths end on
/// straights (module notes) and stops when a step is below [`ARRIVAL_TOLERANCE_S`]. Where it
/// does not settle within [`FIXED_POINT_STEPS`] (a path switches words or gains a loop as its
/// target moves, and `f` jumps), bisection on `h(T) = f(T) - T` between the largest time seen
/// with `h > 0` (a vehicle cannot make it) and the smallest with `h <= 0` (all can): the
/// answer is the end with `h <= 0`, within [`ARRIVAL_TOLERANCE_S`] of a time at which a vehicle
/// could not arrive. Either way every vehicle can arrive at the answer at its top speed or
/// below, with its target taken at the answer itself.
///
/// # Errors
/// [`CoreError::Infeasible`] when `f` is not finite, or when no time with `f(T) <= T` is found
/// below `2^40` times the first guess (a wind faster than the vehicles).
pub fn forming_time_search(mut f: impl FnMut(f64) -> f64, first_s: f64) -> Result<(f64, usize), CoreError> {
    let mut calls = 0;
    let mut eval = |t: f64, calls: &mut usize| -> Result<f64, CoreError> {
        *calls += 1;
        let v = f(t);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(CoreError::Infeasible(format!(
                "the forming time in wind at {t} s is not finite"
            )))
        }
    };
    if !(first_s.is_finite() && first_s > 0.0) {
        return Ok((first_s.max(0.0), calls));
    }
    // lo: the largest time seen with f > t; hi: the smallest with f <= t.
    let (mut lo, mut hi) = (0.0_f64, f64::INFINITY);
    let mut t = first_s;
    for _ in 0..FIXED_POINT_STEPS {
        let next = eval(t, &mut calls)?;
        if next <= t {
            hi = hi.min(t);
        } else if t < hi {
            lo = lo.max(t);
        }
        if (next - t).abs() <= ARRIVAL_TOLERANCE_S {
            // Settled: `next` is within the tolerance of `t` and of the fixed point.
            return Ok((t.max(next), calls));
        }
        t = next;
    }
    if hi == f64::INFINITY {
        let mut probe = first_s.max(lo);
        for _ in 0..40 {
            probe *= 2.0;
            if eval(probe, &mut calls)? <= probe {
                hi = probe;
                break;
            }
            lo = probe;
        }
        if hi == f64::INFINITY {
            return Err(CoreError::Infeasible(format!(
                "no forming time in wind up to {probe} s: the wind moves the slots faster than the vehicles fly"
            )));
        }
    }
    while hi - lo > ARRIVAL_TOLERANCE_S {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if eval(mid, &mut calls)? <= mid {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok((hi, calls))
}

/// The forming time in wind of vehicles with fixed radii, and their air-frame paths.
#[derive(Debug, Clone, PartialEq)]
pub struct WindArrival<P> {
    /// The forming time `T`, seconds: the fixed point of docs/model.md (24).
    pub formation_time_s: f64,
    /// Each vehicle's target in the air frame, `G_i - W T`.
    pub air_targets: Vec<Pose>,
    /// Each vehicle's air-frame path to its target.
    pub paths: Vec<P>,
    /// Each vehicle's airspeed `l_i / T`, m/s.
    pub airspeeds_mps: Vec<f64>,
    /// Evaluations of the latest arrival that the search took.
    pub iterations: usize,
}

/// Solves docs/model.md (24) for vehicles starting at `starts` that must reach the ground slots
/// `slots` (same order) at one time `T`, each with turning radius `radii_m[i]` and top airspeed
/// `v_max_mps[i]`, in `wind`, along the shortest paths of `steering`. In calm air this is the
/// calm-air forming time `max_i l_i / v_max,i` in one step.
///
/// # Errors
/// [`CoreError::Dimension`] when the lists differ in length, [`CoreError`] from the steering
/// family for a bad pose or radius, [`CoreError::InvalidParameter`] for a top speed that is not
/// finite and positive, and [`forming_time_search`]'s errors.
pub fn forming_time_in_wind<S: Steering>(
    steering: &S,
    starts: &[Pose],
    slots: &[Pose],
    radii_m: &[f64],
    v_max_mps: &[f64],
    wind: Wind,
) -> Result<WindArrival<S::Path>, CoreError> {
    let n = starts.len();
    for (field, got) in [
        ("slots", slots.len()),
        ("radii_m", radii_m.len()),
        ("v_max_mps", v_max_mps.len()),
    ] {
        if got != n {
            return Err(CoreError::Dimension {
                field: field.into(),
                expected: n,
                got,
            });
        }
    }
    wind.validated("wind")?;
    for (i, v) in v_max_mps.iter().enumerate() {
        CoreError::check_positive(format!("v_max_mps[{i}]"), *v)?;
    }
    let time_of = |t: f64| -> Result<f64, CoreError> {
        let mut worst: f64 = 0.0;
        for i in 0..n {
            let l = steering.shortest_length(starts[i], wind.air_target(slots[i], t), radii_m[i])?;
            worst = worst.max(l / v_max_mps[i]);
        }
        Ok(worst)
    };
    let first = time_of(0.0)?;
    let (t, iterations) = if wind.is_calm() {
        (first, 1)
    } else {
        let mut error = None;
        let solved = forming_time_search(
            |t| match time_of(t) {
                Ok(v) => v,
                Err(e) => {
                    error = Some(e);
                    f64::NAN
                }
            },
            first,
        );
        if let Some(e) = error {
            return Err(e);
        }
        solved?
    };
    let air_targets: Vec<Pose> = slots.iter().map(|g| wind.air_target(*g, t)).collect();
    let mut paths = Vec::with_capacity(n);
    let mut airspeeds_mps = Vec::with_capacity(n);
    for i in 0..n {
        let p = steering.steer(starts[i], air_targets[i], radii_m[i])?;
        airspeeds_mps.push(if t > 0.0 { p.length() / t } else { 0.0 });
        paths.push(p);
    }
    Ok(WindArrival {
        formation_time_s: t,
        air_targets,
        paths,
        airspeeds_mps,
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn direction_convention_matches_the_simulator() {
        // From the west (180 deg) blows towards +x; from the north (90 deg) towards -y.
        let w = Wind::from_speed_and_direction(5.0, PI).unwrap();
        assert!(
            (w.east_mps - 5.0).abs() < 1e-15 && w.north_mps.abs() < 1e-15,
            "{w:?}"
        );
        let w = Wind::from_speed_and_direction(3.0, PI / 2.0).unwrap();
        assert!(
            w.east_mps.abs() < 1e-15 && (w.north_mps + 3.0).abs() < 1e-15,
            "{w:?}"
        );
        assert!((w.speed_mps() - 3.0).abs() < 1e-15 && (w.from_rad() - PI / 2.0).abs() < 1e-15);
        assert!(Wind::from_speed_and_direction(-1.0, 0.0)
            .unwrap_err()
            .to_string()
            .contains("wind.speed_mps"));
        assert!(Wind::from_speed_and_direction(1.0, f64::NAN)
            .unwrap_err()
            .to_string()
            .contains("wind.from_deg"));
    }

    #[test]
    fn air_target_and_ground_pose_are_inverse() {
        let w = Wind::from_speed_and_direction(7.0, 1.0).unwrap();
        let g = Pose::new(100.0, -20.0, 2.0);
        let back = w.ground_pose(w.air_target(g, 33.0), 33.0);
        assert!(back.distance_to(&g) < 1e-12 && back.heading == g.heading);
    }

    #[test]
    fn the_search_settles_on_a_fixed_point_or_a_jump() {
        // T <- T / 2 + 1 contracts to 2.
        let (t, k) = forming_time_search(|t| 0.5 * t + 1.0, 1.0).unwrap();
        assert!((t - 2.0).abs() < 2e-9 && k < 40, "{t} after {k}");
        // A jump down across T = 10 (a loop lost): f(T) = 12 below 10, 5 from 10 on. The
        // iteration cycles between 12 and 5; the search ends at 10, the first time all arrive.
        let f = |t: f64| if t < 10.0 { 12.0 } else { 5.0 };
        let (t, _) = forming_time_search(f, 1.0).unwrap();
        assert!((10.0..10.0 + 2e-9).contains(&t), "{t}");
        assert!(f(t) <= t);
        // f(T) = 2 T + 1 runs away from every time: no answer.
        assert!(forming_time_search(|t| 2.0 * t + 1.0, 1.0).is_err());
        // A non-finite arrival is an error.
        assert!(forming_time_search(|_| f64::NAN, 1.0).is_err());
    }
}
