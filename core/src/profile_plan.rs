//! The speed-profile model of the planner (`speed_model = "profile"`, issue 6): arrival windows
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

use crate::dubins::DubinsPath;
use crate::error::CoreError;
use crate::plan::MinSeparation;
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
pub fn profile_window_s(vehicle: &Vehicle, path: &DubinsPath, formation_speed_mps: f64) -> [f64; 2] {
    let limits = SpeedLimits::of_vehicle(vehicle);
    let v0 = start_speed_mps(vehicle, formation_speed_mps);
    match arrival_window(path, &limits, v0, formation_speed_mps) {
        Ok(w) => [w.earliest_s, w.latest_s],
        Err(_) => [path.length() / vehicle.v_max_mps, 0.0],
    }
}

/// The smooth on-time profile of `vehicle` on `path` arriving at `formation_time_s`.
///
/// # Errors
/// As [`SpeedQp::new`] and [`SpeedQp::solve`] (notably [`CoreError::ArrivalOutsideWindow`]).
pub fn vehicle_profile(
    vehicle: &Vehicle,
    path: &DubinsPath,
    formation_speed_mps: f64,
    formation_time_s: f64,
) -> Result<SpeedProfile, CoreError> {
    let limits = SpeedLimits::of_vehicle(vehicle);
    let v0 = start_speed_mps(vehicle, formation_speed_mps);
    SpeedQp::new(path, &limits, v0, formation_speed_mps, DEFAULT_INTERVALS)?.solve(formation_time_s)
}

/// A Dubins path flown along a speed profile.
#[derive(Debug, Clone, Copy)]
pub struct ProfileTrack<'a> {
    /// The path.
    pub path: &'a DubinsPath,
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

    /// Longitudinal `a_max` and centripetal `v_max^2 / rho` together.
    fn accel_bound_mps2(&self) -> f64 {
        let v = self.speed_bound_mps();
        self.accel_max_mps2.hypot(v * v / self.path.radius_m)
    }
}

/// The minimum separation over `[0, horizon_s]` of vehicles flying `paths` along `profiles`.
pub fn profile_separation(
    problem: &Problem,
    paths: &[DubinsPath],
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
    min_separation(&tracks, horizon_s)
}

/// Gives each vehicle of `plan` its smooth on-time profile at the plan's forming time, and
/// replaces the plan's minimum separation by the one of the vehicles flying their profiles
/// (docs/model.md (5)). A vehicle without a profile (forming time outside its window), or a
/// separation below `d_min`, makes the plan unsuccessful with the reason.
pub fn apply_profiles(problem: &Problem, plan: &mut crate::plan::Plan) {
    let t = plan.formation_time_s;
    let mut reasons: Vec<String> = plan
        .reason
        .take()
        .map(|r| r.split("; ").map(String::from).collect())
        .unwrap_or_default();
    let v_f = match problem_formation_speed_mps(problem) {
        Ok(v) => v,
        Err(e) => {
            reasons.push(e.to_string());
            plan.success = false;
            plan.reason = Some(reasons.join("; "));
            return;
        }
    };
    let mut profiles = Vec::with_capacity(plan.vehicles.len());
    for (vp, vehicle) in plan.vehicles.iter_mut().zip(&problem.vehicles) {
        match vehicle_profile(vehicle, &vp.path, v_f, t) {
            Ok(p) => {
                profiles.push(p.clone());
                vp.profile = Some(p);
            }
            Err(e) => reasons.push(format!("{}: no speed profile: {e}", vp.id)),
        }
    }
    if profiles.len() == plan.vehicles.len() && profiles.len() > 1 {
        let paths: Vec<DubinsPath> = plan.vehicles.iter().map(|v| v.path).collect();
        // Drop the constant-speed separation reason: the profiles' separation replaces it.
        reasons.retain(|r| !r.starts_with("separation "));
        if let Some(s) = profile_separation(problem, &paths, &profiles, t) {
            plan.min_separation = s;
            plan.min_separation_m = s.distance_m;
            let d_min = problem.options.d_min_m;
            if s.distance_m < d_min {
                reasons.push(format!(
                    "separation {:.2} m < d_min {d_min} m between {} and {} at t = {:.2} s \
                     (flying the speed profiles)",
                    s.distance_m, plan.vehicles[s.pair[0]].id, plan.vehicles[s.pair[1]].id, s.time_s
                ));
            }
        }
    }
    plan.success = reasons.is_empty();
    plan.reason = (!reasons.is_empty()).then(|| reasons.join("; "));
}
