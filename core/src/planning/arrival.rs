//! Arrival windows: the earliest and latest time a vehicle can reach its slot along a path,
//! docs/model.md (4) for the constant-speed model, the exact speed envelope for the profile model.
//!
//! Kept as one function per speed model so that the objective and the planner do not depend on
//! which one is in use.

use crate::path::Path;
use crate::problem::{Problem, SpeedModel};
use crate::profile_plan::{problem_formation_speed_mps, profile_window_s};
use crate::vehicle::Vehicle;

/// The arrival window `[l / v_max, l / v_min]`, seconds, of a vehicle flying a path of
/// `length_m` metres at one constant speed within `[v_min, v_max]` (docs/model.md (4)).
pub fn constant_speed_window_s(vehicle: &Vehicle, length_m: f64) -> [f64; 2] {
    [length_m / vehicle.v_max_mps, length_m / vehicle.v_min_mps]
}

/// [`constant_speed_window_s`] with `reserve_mps` of airspeed kept at both ends of the
/// envelope ([`crate::problem::PlannerOptions::speed_reserve_mps`]): `[l / (v_max - r), l /
/// (v_min + r)]`.
pub fn constant_speed_window_with_reserve_s(vehicle: &Vehicle, length_m: f64, reserve_mps: f64) -> [f64; 2] {
    [
        length_m / (vehicle.v_max_mps - reserve_mps),
        length_m / (vehicle.v_min_mps + reserve_mps),
    ]
}

/// The arrival window of vehicle `i` of `problem` along `path` under the problem's speed model,
/// seconds (`SpeedModel::Constant`: within the envelope less the problem's speed reserve).
/// `SpeedModel::Profile`: from the vehicle's current speed to the formation speed
/// within its speed, acceleration and bank limits ([`profile_window_s`]; empty, `[l / v_max,
/// 0]`, when no such profile exists or the vehicles have no common speed).
#[inline]
pub fn arrival_window_s<P: Path + ?Sized>(problem: &Problem, i: usize, path: &P) -> [f64; 2] {
    let vehicle = &problem.vehicles[i];
    match problem.options.speed_model {
        SpeedModel::Constant => {
            constant_speed_window_with_reserve_s(vehicle, path.length(), problem.options.speed_reserve_mps)
        }
        SpeedModel::Profile => match problem_formation_speed_mps(problem) {
            Ok(v_f) => profile_window_s(vehicle, path, v_f),
            Err(_) => [path.length() / vehicle.v_max_mps, 0.0],
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::Pose;

    #[test]
    fn constant_window_is_length_over_speed_limits() {
        let v = Vehicle::new("a", Pose::new(0.0, 0.0, 0.0), 15.0, 20.0, 150.0);
        let w = constant_speed_window_s(&v, 600.0);
        assert_eq!(w, [30.0, 40.0]);
    }
}
