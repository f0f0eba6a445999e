//! Arrival windows: the earliest and latest time a vehicle can reach its slot along a path of a
//! given length, MODEL.md (4).
//!
//! Kept as one function per speed model so that a speed model with a richer envelope (the
//! Clarabel speed profiles of `SpeedModel::Profile`) swaps in here without touching the
//! objective or the planner.

use crate::problem::SpeedModel;
use crate::vehicle::Vehicle;

/// The arrival window `[l / v_max, l / v_min]`, seconds, of a vehicle flying a path of
/// `length_m` metres at one constant speed within `[v_min, v_max]` (MODEL.md (4)).
pub fn constant_speed_window_s(vehicle: &Vehicle, length_m: f64) -> [f64; 2] {
    [length_m / vehicle.v_max_mps, length_m / vehicle.v_min_mps]
}

/// The arrival window of `vehicle` along a path of `length_m` metres under `model`, seconds.
///
/// `SpeedModel::Profile` uses the constant-speed window until the speed-profile model supplies
/// its own (a profile that starts at the current speed and ends at the formation speed has a
/// window inside this one).
pub fn arrival_window_s(vehicle: &Vehicle, length_m: f64, model: SpeedModel) -> [f64; 2] {
    match model {
        SpeedModel::Constant | SpeedModel::Profile => constant_speed_window_s(vehicle, length_m),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::Pose;

    #[test]
    fn constant_window_is_length_over_speed_limits() {
        let v = Vehicle::new("a", Pose::new(0.0, 0.0, 0.0), 15.0, 20.0, 150.0);
        let w = arrival_window_s(&v, 600.0, SpeedModel::Constant);
        assert_eq!(w, [30.0, 40.0]);
    }
}
