//! The speed-profile model of the planner (`speed_model = "profile"`): arrival windows
//! from the exact speed envelope, one smooth on-time profile per vehicle, and the separation of
//! vehicles flying their profiles.
//!
//! Each vehicle starts at its current speed (`Vehicle::speed_mps`, or the formation speed when
//! not given) and joins at the formation speed: the planner option `formation_speed_mps`, or
//! by default the midpoint of the speed range common to all vehicles,
//! `[max_i v_min_i, min_i v_max_i]`, so that every vehicle can hold it with margin on both
//! sides. The window of a path is [`crate::speed_envelope::arrival_window`] (Lipp and Boyd
//! 2014), the profile [`crate::speed_qp::SpeedQp`], and the separation (docs/model.md (5)) is scanned
//! with [`crate::separation`] on [`ProfileTrack`]s.

use crate::error::CoreError;
use crate::path::Path;
use crate::plan::{MinSeparation, Plan, PlannedPath, Violation};
use crate::problem::Problem;
use crate::separation::{min_separation, Track};
use crate::speed_envelope::{arrival_window, SpeedLimits};
use crate::speed_profile::SpeedProfile;
use crate::speed_qp::{SpeedQp, DEFAULT_INTERVALS};
use crate::vehicle::Vehicle;

/// The speed range common to all vehicles, `[max_i v_min_i, min_i v_max_i]`, m/s (empty,
/// `lo > hi`, when their ranges do not overlap).
pub fn common_speed_range_mps(vehicles: &[Vehicle]) -> [f64; 2] {
    let lo = vehicles.iter().map(|v| v.v_min_mps).fold(0.0, f64::max);
    let hi = vehicles.iter().map(|v| v.v_max_mps).fold(f64::INFINITY, f64::min);
    [lo, hi]
}

/// The formation speed of a problem: the midpoint of the speed range common to all vehicles.
///
/// # Errors
/// [`CoreError::Infeasible`] when the vehicles' speed ranges do not overlap.
pub fn formation_speed_mps(vehicles: &[Vehicle]) -> Result<f64, CoreError> {
    let [lo, hi] = common_speed_range_mps(vehicles);
    if vehicles.is_empty() || lo > hi {
        return Err(CoreError::Infeasible(format!(
            "the vehicles have no common speed for the formation (largest v_min {lo} m/s is \
             above smallest v_max {hi} m/s)"
        )));
    }
    Ok(0.5 * (lo + hi))
}

/// The formation speed of `problem`: its `formation_speed_mps` option, or
/// [`formation_speed_mps`] of its vehicles.
///
/// # Errors
/// As [`formation_speed_mps`] when the option is not set.
pub fn problem_formation_speed_mps(problem: &Problem) -> Result<f64, CoreError> {
    match problem.options.formation_speed_mps {
        Some(v) => Ok(v),
        None => formation_speed_mps(&problem.vehicles),
    }
}

/// Start speed of `vehicle` under the profile model: its current speed, or the formation speed.
pub fn start_speed_mps(vehicle: &Vehicle, formation_speed_mps: f64) -> f64 {
    vehicle.speed_mps.unwrap_or(formation_speed_mps)
}

/// The arrival window `[earliest, latest]`, seconds, of `vehicle` on `path` from its start
/// speed to `formation_speed_mps` within its limits. When no profile exists (start speed outside
/// the range, an end speed out of reach, an arc too tight), the window is
/// `[l / v_max, 0]`: empty, so that every forming time violates it by `T` seconds.
pub fn profile_window_s<P: Path + ?Sized>(vehicle: &Vehicle, path: &P, formation_speed_mps: f64) -> [f64; 2] {
    let limits = SpeedLimits::of_vehicle(vehicle);
    let v0 = start_speed_mps(vehicle, formation_speed_mps);
    match arrival_window(path, &limits, v0, formation_speed_mps) {
        Ok(w) => [w.earliest_s, w.latest_s],
        Err(_) => [path.length() / vehicle.v_max_mps, 0.0],
    }
}

/// The smooth on-time profile of `vehicle` on `path` arriving at `formation_time_s` (within
/// [`crate::speed_qp::ARRIVAL_TOLERANCE_S`]): the profile of [`SpeedQp`].
///
/// # Errors
/// As [`SpeedQp::new`] and [`SpeedQp::solve`] (notably [`CoreError::ArrivalOutsideWindow`]).
pub fn vehicle_profile<P: Path + ?Sized>(
    vehicle: &Vehicle,
    path: &P,
    formation_speed_mps: f64,
    formation_time_s: f64,
) -> Result<SpeedProfile, CoreError> {
    let limits = SpeedLimits::of_vehicle(vehicle);
    let v0 = start_speed_mps(vehicle, formation_speed_mps);
    SpeedQp::new(path, &limits, v0, formation_speed_mps, DEFAULT_INTERVALS)?.solve(formation_time_s)
}

/// A planned path (of any family) flown along a speed profile.
#[derive(Debug, Clone, Copy)]
pub struct ProfileTrack<'a> {
    /// The path.
    pub path: &'a PlannedPath,
    /// The profile along it.
    pub profile: &'a SpeedProfile,
    /// Longitudinal acceleration limit of the vehicle, m/s^2 (bounds the profile's).
    pub accel_max_mps2: f64,
}

impl Track for ProfileTrack<'_> {
    fn state_at(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let p = self.path.pose_at(self.profile.arc_length_at_time(t));
        let v = self.profile.speed_at_time(t);
        let (s, c) = p.heading.sin_cos();
        ([p.x, p.y], [v * c, v * s])
    }

    fn speed_bound_mps(&self) -> f64 {
        self.profile.speed_mps.iter().copied().fold(0.0, f64::max)
    }

    /// Longitudinal and centripetal `v_max^2 kappa_max` together; the longitudinal part is the
    /// larger of the vehicle's `a_max` and the largest acceleration of the profile itself (so
    /// that the bound holds for any profile, not only for those within the vehicle's limit).
    fn accel_bound_mps2(&self) -> f64 {
        let v = self.speed_bound_mps();
        let p = self.profile;
        let profile_accel = (1..p.time_s.len().min(p.speed_mps.len()))
            .map(|k| {
                let dt = p.time_s[k] - p.time_s[k - 1];
                if dt > 0.0 {
                    (p.speed_mps[k] - p.speed_mps[k - 1]).abs() / dt
                } else {
                    0.0
                }
            })
            .fold(0.0, f64::max);
        self.accel_max_mps2
            .max(profile_accel)
            .hypot(v * v * self.path.max_curvature_per_m())
    }
}

/// The minimum separation over `[0, horizon_s]` of vehicles flying `paths` along `profiles`.
/// The scan runs to the first arrival of a profile (or the horizon, when earlier): there every
/// track moves smoothly. A vehicle whose profile ends before the horizon then waits at its
/// slot, and over that tail (at most [`crate::speed_qp::ARRIVAL_TOLERANCE_S`] for the
/// planner's profiles) no pair closes in faster than the two largest speed bounds, which
/// lowers the certified bound by their sum times the tail (at most 4 mm at 20 m/s).
pub fn profile_separation(
    problem: &Problem,
    paths: &[PlannedPath],
    profiles: &[SpeedProfile],
    horizon_s: f64,
) -> Option<MinSeparation> {
    let tracks: Vec<ProfileTrack<'_>> = paths
        .iter()
        .zip(profiles)
        .zip(&problem.vehicles)
        .map(|((path, profile), v)| ProfileTrack {
            path,
            profile,
            accel_max_mps2: v.accel_max_mps2,
        })
        .collect();
    profile_tracks_separation(&tracks, horizon_s)
}

/// [`profile_separation`] of prepared tracks.
pub fn profile_tracks_separation(tracks: &[ProfileTrack<'_>], horizon_s: f64) -> Option<MinSeparation> {
    let first_arrival_s = tracks
        .iter()
        .map(|t| t.profile.arrival_time_s())
        .fold(f64::INFINITY, f64::min);
    let smooth_until_s = horizon_s.min(first_arrival_s).max(0.0);
    let mut s = min_separation(tracks, smooth_until_s)?;
    let tail_s = horizon_s - smooth_until_s;
    if tail_s > 0.0 {
        let mut speeds: Vec<f64> = tracks.iter().map(Track::speed_bound_mps).collect();
        speeds.sort_by(|a, b| b.total_cmp(a));
        let v_sum = speeds[0] + speeds.get(1).copied().unwrap_or(0.0);
        s.lower_bound_m -= v_sum * tail_s;
    }
    Some(s)
}

/// Gives each vehicle of `plan` its smooth on-time profile at the plan's forming time, and
/// replaces the plan's minimum separation by the one of the vehicles flying their profiles
/// (docs/model.md (5)). A vehicle without a profile (forming time outside its window) is a
/// [`Violation::SpeedProfile`], vehicles without a common formation speed a
/// [`Violation::NoFormationSpeed`]; [`Plan::new`] judges the new separation.
pub fn apply_profiles(problem: &Problem, plan: Plan) -> Plan {
    let mut parts = plan.into_parts();
    let t = parts.formation_time_s;
    let Ok(v_f) = problem_formation_speed_mps(problem) else {
        let [lo, hi] = common_speed_range_mps(&problem.vehicles);
        parts.violations.push(Violation::NoFormationSpeed {
            largest_v_min_mps: lo,
            smallest_v_max_mps: hi,
        });
        return Plan::new(parts);
    };
    let mut profiles = Vec::with_capacity(parts.vehicles.len());
    for (vp, vehicle) in parts.vehicles.iter_mut().zip(&problem.vehicles) {
        if matches!(vp.path, PlannedPath::ElongatedDubins(_)) {
            parts.violations.push(Violation::SpeedProfile {
                vehicle: vp.id.clone(),
                reason: "elongated paths are flown at constant speed only".into(),
            });
            continue;
        }
        match vehicle_profile(vehicle, &vp.path, v_f, t) {
            Ok(p) => {
                profiles.push(p.clone());
                vp.profile = Some(p);
            }
            Err(e) => parts.violations.push(Violation::SpeedProfile {
                vehicle: vp.id.clone(),
                reason: e.to_string(),
            }),
        }
    }
    if profiles.len() == parts.vehicles.len() && profiles.len() > 1 {
        let paths: Vec<PlannedPath> = parts.vehicles.iter().map(|v| v.path.clone()).collect();
        // The profiles' separation replaces the constant-speed one.
        parts.min_separation = profile_separation(problem, &paths, &profiles, t);
    }
    Plan::new(parts)
}
