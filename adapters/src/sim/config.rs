//! The settings of a simulation run and the thresholds its report is judged against.

use super::guidance::L1Guidance;
use super::hold::HoldPattern;
use super::timekeeping::TimeKeeping;
use super::wind::WindConfig;
use crate::error::AdapterError;
use serde::{Deserialize, Serialize};

/// Default step, seconds: 50 Hz, the rate of a small autopilot's guidance loop; with RK4 the
/// integration error is far below the metre scale of the figures (the bank lag is 0.3 s, 15
/// steps).
pub const DEFAULT_STEP_S: f64 = 0.02;

/// Default time the formation is held after the formation time, seconds: one lap of the
/// paper's 200 m circle at 20 m/s takes 63 s, so 60 s shows almost a lap.
pub const DEFAULT_HOLD_S: f64 = 60.0;

/// Default capture band, metres: error statistics start when a vehicle is first this close to
/// its path. Vehicles start on their paths, so in calm air capture is at t = 0; the band only
/// matters when a start is off the path.
pub const DEFAULT_CAPTURE_CROSS_TRACK_M: f64 = 5.0;

/// Default cross-track threshold, metres: the paper's bound for its path-following check.
pub const DEFAULT_CROSS_TRACK_MAX_M: f64 = 2.0;

/// Default arrival-spread threshold, seconds (the paper's simulated arrivals agree to well
/// under a second; its flight test to under 5 s).
pub const DEFAULT_ARRIVAL_SPREAD_MAX_S: f64 = 1.0;

/// What success means for a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Thresholds {
    /// Largest allowed cross-track error after capture, metres.
    pub cross_track_max_m: f64,
    /// Largest allowed difference between the earliest and latest arrival, seconds.
    pub arrival_spread_max_s: f64,
    /// Smallest allowed distance between two vehicles, metres (docs/model.md (5)).
    pub d_min_m: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            cross_track_max_m: DEFAULT_CROSS_TRACK_MAX_M,
            arrival_spread_max_s: DEFAULT_ARRIVAL_SPREAD_MAX_S,
            d_min_m: reform_core::problem::DEFAULT_D_MIN_M,
        }
    }
}

/// The settings of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimConfig {
    /// Fixed time step, seconds.
    pub step_s: f64,
    /// Time the formation is held after the formation time, seconds.
    pub hold_s: f64,
    /// Total simulated time, seconds; `None`: formation time plus `hold_s`.
    pub duration_s: Option<f64>,
    /// Seed of every random choice (the gusts).
    pub seed: u64,
    /// The wind.
    pub wind: WindConfig,
    /// Success thresholds.
    pub thresholds: Thresholds,
    /// Lateral guidance law.
    pub guidance: L1Guidance,
    /// Time-keeping law.
    pub time_keeping: TimeKeeping,
    /// Pattern flown after arrival; `None`: inferred from the slot poses.
    pub hold: Option<HoldPattern>,
    /// Formation speed during the hold, m/s; `None`: the mean planned final speed, clamped to
    /// every vehicle's envelope.
    pub hold_speed_mps: Option<f64>,
    /// Capture band, metres.
    pub capture_cross_track_m: f64,
    /// Fleet size from which the vehicle updates of a step run in parallel.
    pub parallel_min_vehicles: usize,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            step_s: DEFAULT_STEP_S,
            hold_s: DEFAULT_HOLD_S,
            duration_s: None,
            seed: 0,
            wind: WindConfig::calm(),
            thresholds: Thresholds::default(),
            guidance: L1Guidance::default(),
            time_keeping: TimeKeeping::default(),
            hold: None,
            hold_speed_mps: None,
            capture_cross_track_m: DEFAULT_CAPTURE_CROSS_TRACK_M,
            parallel_min_vehicles: super::runner::PARALLEL_MIN_VEHICLES,
        }
    }
}

impl SimConfig {
    /// Checks every number.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] naming the field (`sim.*`) and value.
    pub fn validate(&self) -> Result<(), AdapterError> {
        AdapterError::check_positive("sim.step_s", self.step_s)?;
        AdapterError::check_non_negative("sim.hold_s", self.hold_s)?;
        if let Some(d) = self.duration_s {
            AdapterError::check_positive("sim.duration_s", d)?;
        }
        self.wind.validate("sim.wind")?;
        AdapterError::check_non_negative(
            "sim.thresholds.cross_track_max_m",
            self.thresholds.cross_track_max_m,
        )?;
        AdapterError::check_non_negative(
            "sim.thresholds.arrival_spread_max_s",
            self.thresholds.arrival_spread_max_s,
        )?;
        AdapterError::check_non_negative("sim.thresholds.d_min_m", self.thresholds.d_min_m)?;
        AdapterError::check_positive("sim.guidance.l1_m", self.guidance.l1_m)?;
        AdapterError::check_non_negative("sim.time_keeping.gain_per_s", self.time_keeping.gain_per_s)?;
        if let Some(v) = self.hold_speed_mps {
            AdapterError::check_positive("sim.hold_speed_mps", v)?;
        }
        if let Some(HoldPattern::Orbit {
            centre_x_m,
            centre_y_m,
            radius_m,
            ..
        }) = self.hold
        {
            if !(centre_x_m.is_finite() && centre_y_m.is_finite()) {
                return Err(AdapterError::invalid(
                    "sim.hold.centre",
                    format!("({centre_x_m}, {centre_y_m})"),
                    "is not finite",
                ));
            }
            AdapterError::check_positive("sim.hold.radius_m", radius_m)?;
        }
        AdapterError::check_positive("sim.capture_cross_track_m", self.capture_cross_track_m)?;
        Ok(())
    }
}
