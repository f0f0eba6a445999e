//! The recorded time series of a run: one sample per step for every vehicle, plus the
//! closest pair at each step.

use serde::{Deserialize, Serialize};

/// The time series of one vehicle.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleTrace {
    /// Vehicle id.
    pub id: String,
    /// East, metres.
    pub x_m: Vec<f64>,
    /// North, metres.
    pub y_m: Vec<f64>,
    /// Air-relative heading, radians.
    pub heading_rad: Vec<f64>,
    /// Bank angle, radians.
    pub bank_rad: Vec<f64>,
    /// Airspeed, m/s.
    pub airspeed_mps: Vec<f64>,
    /// Ground speed, m/s.
    pub ground_speed_mps: Vec<f64>,
    /// Signed cross-track error, metres (positive: left of the path).
    pub cross_track_m: Vec<f64>,
    /// Arc length of the foot point on the reference path, metres.
    pub along_track_m: Vec<f64>,
    /// Planned minus flown arc length, metres (positive: late).
    pub lag_m: Vec<f64>,
}

/// The time series of a run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    /// Sample times, seconds.
    pub time_s: Vec<f64>,
    /// Per vehicle, in the plan's order.
    pub vehicles: Vec<VehicleTrace>,
    /// Distance of the closest pair at each sample, metres (empty for a single vehicle).
    pub min_separation_m: Vec<f64>,
    /// The closest pair at each sample (indices into `vehicles`).
    pub min_pair: Vec<[usize; 2]>,
}

impl Trace {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }
}
