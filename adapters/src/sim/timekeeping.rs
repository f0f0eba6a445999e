//! Time keeping: the airspeed command that makes a vehicle arrive on time, as the paper's
//! aircraft adjusted their speed online to arrive together (Chen et al. 2018, section 5).
//!
//! With `s_ref(t)` the planned arc length at time `t` (the plan's speed profile, then the
//! hold at the formation speed), `s` the flown one and `v_ref(t)` the planned speed, the
//! wanted speed along the path is
//! ```text
//! v_along = v_ref(t) + k (s_ref(t) - s)
//! ```
//! (a late vehicle speeds up, an early one slows down; the along-track error decays as
//! `exp(-k t)` while the command is inside the envelope). The plan's speeds are ground speeds;
//! the airspeed that gives `v_along` along the path tangent `t` in the estimated wind `w` is
//! `|v_along t - w|`, clamped to `[v_min, v_max]`.

use reform_core::math::Vector2;
use serde::{Deserialize, Serialize};

/// Default gain on the along-track error, 1/s: 0.2 closes a 1 s (about 20 m) lag with a 4 m/s
/// correction, inside the paper's 15-20 m/s envelope, and a time constant of 5 s, slower than
/// the aircraft's airspeed response (1 s, 1 m/s^2) so the loop does not oscillate.
pub const DEFAULT_TIME_GAIN_PER_S: f64 = 0.2;

/// The time-keeping law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TimeKeeping {
    /// Gain on the along-track error, 1/s.
    pub gain_per_s: f64,
}

impl Default for TimeKeeping {
    fn default() -> Self {
        TimeKeeping {
            gain_per_s: DEFAULT_TIME_GAIN_PER_S,
        }
    }
}

impl TimeKeeping {
    /// Commanded airspeed, m/s: planned speed `planned_speed_mps` corrected by the along-track
    /// lag `lag_m = s_ref - s` (positive when late), flown along heading `tangent_rad` in the
    /// estimated wind `wind_mps`, clamped to `[v_min_mps, v_max_mps]`.
    pub fn airspeed_command(
        &self,
        planned_speed_mps: f64,
        lag_m: f64,
        tangent_rad: f64,
        wind_mps: Vector2,
        v_min_mps: f64,
        v_max_mps: f64,
    ) -> f64 {
        let along = planned_speed_mps + self.gain_per_s * lag_m;
        let air = along * Vector2::new(tangent_rad.cos(), tangent_rad.sin()) - wind_mps;
        air.norm().clamp(v_min_mps, v_max_mps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn on_time_in_calm_air_the_command_is_the_plan() {
        let t = TimeKeeping::default();
        assert_eq!(
            t.airspeed_command(17.0, 0.0, 1.0, Vector2::zeros(), 15.0, 20.0),
            17.0
        );
    }

    #[test]
    fn late_speeds_up_early_slows_down_within_the_envelope() {
        let t = TimeKeeping::default();
        let w = Vector2::zeros();
        assert!((t.airspeed_command(17.0, 10.0, 0.0, w, 15.0, 20.0) - 19.0).abs() < 1e-12);
        assert!((t.airspeed_command(17.0, -5.0, 0.0, w, 15.0, 20.0) - 16.0).abs() < 1e-12);
        assert_eq!(t.airspeed_command(17.0, 100.0, 0.0, w, 15.0, 20.0), 20.0);
        assert_eq!(t.airspeed_command(17.0, -100.0, 0.0, w, 15.0, 20.0), 15.0);
    }

    #[test]
    fn a_head_wind_asks_for_more_airspeed() {
        // Flying east into 3 m/s from the east: 16 m/s over ground needs 19 m/s airspeed.
        let t = TimeKeeping::default();
        let v = t.airspeed_command(16.0, 0.0, 0.0, Vector2::new(-3.0, 0.0), 15.0, 20.0);
        assert!((v - 19.0).abs() < 1e-12);
    }
}
