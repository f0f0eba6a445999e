//! The fixed-wing model: docs/model.md (1) planar kinematics in a wind field, a first-order bank
//! response limited to `±bank_max` and to the roll rate `±roll_rate_max` (the bank angle cannot
//! jump), and airspeed tracking with a first-order lag and bounded
//! acceleration, integrated with a fixed-step fourth-order Runge-Kutta scheme (commands held
//! over the step).
//!
//! State `(x, y, psi, phi, v)`, air-relative heading `psi` and airspeed `v`, wind `w`:
//! ```text
//! x'   = v cos psi + w_x           y' = v sin psi + w_y
//! psi' = g tan(phi) / v            (coordinated turn: lateral acceleration a = g tan phi, docs/model.md (1))
//! phi' = clamp((phi_c - phi) / tau_phi, -p_max, p_max)   (phi_c clamped to ±bank_max)
//! v'   = clamp((v_c - v) / tau_v, -a_max, a_max)   (v_c clamped to [v_min, v_max])
//! ```
//! Defaults resemble the paper's aircraft (Chen et al. 2018, flight test: 6.4 kg, 2.4 m span,
//! 15-20 m/s).

use crate::error::AdapterError;
use reform_core::angle::normalize;
use reform_core::math::{Vector2, GRAVITY_MPS2};
use reform_core::vehicle::Vehicle;
use serde::{Deserialize, Serialize};

/// Default bank limit, radians (30 degrees): a usual autopilot limit for a small fixed-wing;
/// above the 15.2 degrees that the paper's `R_min = 150 m` needs at 20 m/s (docs/model.md (2)), which
/// leaves the path follower room to correct.
pub const DEFAULT_BANK_MAX_RAD: f64 = 30.0 * std::f64::consts::PI / 180.0;

/// Default bank time constant, seconds: the closed roll loop of a 2.4 m span, 6.4 kg aircraft
/// settles in about a second (roll-mode time constants of such airframes are 0.1-0.3 s, the
/// autopilot's roll loop is slower), so 0.3 s.
pub const DEFAULT_BANK_TIME_CONSTANT_S: f64 = 0.3;

/// Default roll-rate limit of the simulated aircraft, radians per second (30 degrees per
/// second): a small fixed-wing rolls at tens of degrees per second, and 30 deg/s is a moderate
/// figure for one flown by an autopilot tuned for smooth flight. Three times the planner's
/// default roll rate of the clothoid family
/// (`reform_core::path_family::DEFAULT_ROLL_RATE_DEG_S`, 10 deg/s), which leaves the guidance
/// room for its corrections. A Dubins path asks for a jump of the bank at every arc end; at
/// this rate the 15 degrees of a 150 m turn at 20 m/s take half a second, and the aircraft
/// falls behind the path there (docs/sim.md).
pub const DEFAULT_ROLL_RATE_MAX_RAD_S: f64 = 30.0 * std::f64::consts::PI / 180.0;

/// The serde default of [`AircraftParams::roll_rate_max_rad_s`].
fn default_roll_rate() -> f64 {
    DEFAULT_ROLL_RATE_MAX_RAD_S
}

/// Default airspeed time constant, seconds: the throttle/pitch loop of a small electric
/// aircraft tracks airspeed steps within a few seconds; the acceleration bound usually binds
/// first.
pub const DEFAULT_SPEED_TIME_CONSTANT_S: f64 = 1.0;

/// Smallest airspeed used in `psi' = g tan(phi) / v`, m/s: guards the division; far below any
/// fixed-wing stall speed, so it never changes a real trajectory.
const MIN_AIRSPEED_MPS: f64 = 1.0;

/// Parameters of one aircraft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AircraftParams {
    /// Bank-angle limit, radians.
    pub bank_max_rad: f64,
    /// Time constant of the first-order bank response, seconds.
    pub bank_time_constant_s: f64,
    /// Largest roll rate `|phi'|`, radians per second ([`DEFAULT_ROLL_RATE_MAX_RAD_S`]).
    #[serde(default = "default_roll_rate")]
    pub roll_rate_max_rad_s: f64,
    /// Time constant of the airspeed response, seconds.
    pub speed_time_constant_s: f64,
    /// Bound on the airspeed rate, m/s^2.
    pub accel_max_mps2: f64,
    /// Lowest commanded airspeed, m/s.
    pub v_min_mps: f64,
    /// Highest commanded airspeed, m/s.
    pub v_max_mps: f64,
}

impl AircraftParams {
    /// The paper's aircraft: 15-20 m/s, 30 degrees bank, 30 degrees per second of roll rate,
    /// 1 m/s^2.
    pub fn paper() -> Self {
        AircraftParams {
            bank_max_rad: DEFAULT_BANK_MAX_RAD,
            bank_time_constant_s: DEFAULT_BANK_TIME_CONSTANT_S,
            roll_rate_max_rad_s: DEFAULT_ROLL_RATE_MAX_RAD_S,
            speed_time_constant_s: DEFAULT_SPEED_TIME_CONSTANT_S,
            accel_max_mps2: reform_core::vehicle::DEFAULT_ACCEL_MAX_MPS2,
            v_min_mps: 15.0,
            v_max_mps: 20.0,
        }
    }

    /// The parameters of `vehicle`: its speed envelope, acceleration bound and bank limit
    /// (the default when it has none), with the default time constants.
    pub fn from_vehicle(vehicle: &Vehicle) -> Self {
        AircraftParams {
            bank_max_rad: vehicle.bank_max_rad.unwrap_or(DEFAULT_BANK_MAX_RAD),
            bank_time_constant_s: DEFAULT_BANK_TIME_CONSTANT_S,
            roll_rate_max_rad_s: DEFAULT_ROLL_RATE_MAX_RAD_S,
            speed_time_constant_s: DEFAULT_SPEED_TIME_CONSTANT_S,
            accel_max_mps2: vehicle.accel_max_mps2,
            v_min_mps: vehicle.v_min_mps,
            v_max_mps: vehicle.v_max_mps,
        }
    }

    /// Checks every number; `field` prefixes error paths.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] naming the field and value.
    pub fn validate(&self, field: &str) -> Result<(), AdapterError> {
        AdapterError::check_positive(format!("{field}.bank_max_rad"), self.bank_max_rad)?;
        if self.bank_max_rad >= std::f64::consts::FRAC_PI_2 {
            return Err(AdapterError::invalid(
                format!("{field}.bank_max_rad"),
                self.bank_max_rad,
                "must be below pi/2",
            ));
        }
        AdapterError::check_positive(format!("{field}.bank_time_constant_s"), self.bank_time_constant_s)?;
        AdapterError::check_positive(format!("{field}.roll_rate_max_rad_s"), self.roll_rate_max_rad_s)?;
        AdapterError::check_positive(
            format!("{field}.speed_time_constant_s"),
            self.speed_time_constant_s,
        )?;
        AdapterError::check_positive(format!("{field}.accel_max_mps2"), self.accel_max_mps2)?;
        AdapterError::check_positive(format!("{field}.v_min_mps"), self.v_min_mps)?;
        AdapterError::check_positive(format!("{field}.v_max_mps"), self.v_max_mps)?;
        if self.v_min_mps > self.v_max_mps {
            return Err(AdapterError::invalid(
                format!("{field}.v_min_mps"),
                self.v_min_mps,
                format!("is above v_max_mps {}", self.v_max_mps),
            ));
        }
        Ok(())
    }
}

/// What the autopilot asks of the aircraft over one step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Command {
    /// Commanded bank angle, radians (positive = left turn).
    pub bank_rad: f64,
    /// Commanded airspeed, m/s.
    pub airspeed_mps: f64,
}

/// The state of one aircraft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AircraftState {
    /// East, metres.
    pub x_m: f64,
    /// North, metres.
    pub y_m: f64,
    /// Air-relative heading, radians CCW from +x, in `[0, 2 pi)`.
    pub heading_rad: f64,
    /// Bank angle, radians (positive = left turn).
    pub bank_rad: f64,
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
}

/// Time derivative of the state vector `(x, y, psi, phi, v)`.
fn derivative(s: [f64; 5], p: &AircraftParams, c: &Command, wind: Vector2) -> [f64; 5] {
    let [_, _, psi, phi, v] = s;
    let phi_c = c.bank_rad.clamp(-p.bank_max_rad, p.bank_max_rad);
    let v_c = c.airspeed_mps.clamp(p.v_min_mps, p.v_max_mps);
    [
        v * psi.cos() + wind.x,
        v * psi.sin() + wind.y,
        GRAVITY_MPS2 * phi.tan() / v.max(MIN_AIRSPEED_MPS),
        ((phi_c - phi) / p.bank_time_constant_s).clamp(-p.roll_rate_max_rad_s, p.roll_rate_max_rad_s),
        ((v_c - v) / p.speed_time_constant_s).clamp(-p.accel_max_mps2, p.accel_max_mps2),
    ]
}

impl AircraftState {
    /// Ground velocity in wind `wind`, m/s.
    pub fn ground_velocity(&self, wind: Vector2) -> Vector2 {
        Vector2::new(
            self.airspeed_mps * self.heading_rad.cos() + wind.x,
            self.airspeed_mps * self.heading_rad.sin() + wind.y,
        )
    }

    /// The state after `dt_s` seconds under `command` in constant wind `wind` (one RK4 step).
    pub fn step(&self, params: &AircraftParams, command: &Command, wind: Vector2, dt_s: f64) -> Self {
        let s0 = [
            self.x_m,
            self.y_m,
            self.heading_rad,
            self.bank_rad,
            self.airspeed_mps,
        ];
        let add = |a: [f64; 5], k: [f64; 5], h: f64| -> [f64; 5] { std::array::from_fn(|i| a[i] + h * k[i]) };
        let k1 = derivative(s0, params, command, wind);
        let k2 = derivative(add(s0, k1, 0.5 * dt_s), params, command, wind);
        let k3 = derivative(add(s0, k2, 0.5 * dt_s), params, command, wind);
        let k4 = derivative(add(s0, k3, dt_s), params, command, wind);
        let s: [f64; 5] =
            std::array::from_fn(|i| s0[i] + dt_s / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        AircraftState {
            x_m: s[0],
            y_m: s[1],
            heading_rad: normalize(s[2]),
            bank_rad: s[3],
            airspeed_mps: s[4],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(v: f64, bank: f64) -> AircraftState {
        AircraftState {
            x_m: 0.0,
            y_m: 0.0,
            heading_rad: 0.0,
            bank_rad: bank,
            airspeed_mps: v,
        }
    }

    #[test]
    fn level_flight_is_a_straight_line_at_constant_speed() {
        let p = AircraftParams::paper();
        let c = Command {
            bank_rad: 0.0,
            airspeed_mps: 18.0,
        };
        let mut s = state(18.0, 0.0);
        for _ in 0..500 {
            s = s.step(&p, &c, Vector2::zeros(), 0.02);
        }
        assert!((s.x_m - 180.0).abs() < 1e-9, "x = {}", s.x_m);
        assert!(s.y_m.abs() < 1e-12 && s.heading_rad == 0.0);
    }

    #[test]
    fn steady_bank_flies_the_coordinated_turn_radius() {
        // R = v^2 / (g tan phi), docs/model.md (2): a full circle returns to the start.
        let p = AircraftParams::paper();
        let (v, phi) = (20.0_f64, 0.25_f64);
        let radius = v * v / (GRAVITY_MPS2 * phi.tan());
        let c = Command {
            bank_rad: phi,
            airspeed_mps: v,
        };
        let mut s = state(v, phi);
        let dt = 0.02;
        let steps = (std::f64::consts::TAU * radius / v / dt).round() as usize;
        let mut max_r_err: f64 = 0.0;
        for _ in 0..steps {
            s = s.step(&p, &c, Vector2::zeros(), dt);
            let r = (s.x_m.powi(2) + (s.y_m - radius).powi(2)).sqrt();
            max_r_err = max_r_err.max((r - radius).abs());
        }
        assert!(max_r_err < 1e-6, "radius error {max_r_err}");
    }

    #[test]
    fn bank_follows_first_order_lag_and_limit() {
        // A roll rate far above what the lag asks for (1.75 rad/s at the start): the lag alone.
        let p = AircraftParams {
            roll_rate_max_rad_s: 100.0,
            ..AircraftParams::paper()
        };
        let c = Command {
            bank_rad: 1.0, // above the limit: the response heads for bank_max
            airspeed_mps: 18.0,
        };
        let mut s = state(18.0, 0.0);
        let dt = 0.001;
        let t = p.bank_time_constant_s;
        for _ in 0..(t / dt).round() as usize {
            s = s.step(&p, &c, Vector2::zeros(), dt);
        }
        let expected = p.bank_max_rad * (1.0 - (-1.0_f64).exp());
        assert!(
            (s.bank_rad - expected).abs() < 1e-6,
            "{} vs {expected}",
            s.bank_rad
        );
    }

    #[test]
    fn bank_rate_is_limited() {
        // A step command of 15 degrees: the lag asks for 0.87 rad/s at first, the limit
        // (30 deg/s) holds it until (phi_c - phi) / tau falls to the limit, at
        // phi = phi_c - tau p_max; the bank gets there in (phi_c - tau p_max) / p_max seconds.
        let p = AircraftParams::paper();
        let (phi_c, p_max, tau) = (15f64.to_radians(), p.roll_rate_max_rad_s, p.bank_time_constant_s);
        let c = Command {
            bank_rad: phi_c,
            airspeed_mps: 18.0,
        };
        let dt = 0.001;
        let ramp_s = (phi_c - tau * p_max) / p_max;
        let mut s = state(18.0, 0.0);
        let mut largest_rate: f64 = 0.0;
        for _ in 0..(ramp_s / dt).round() as usize {
            let next = s.step(&p, &c, Vector2::zeros(), dt);
            largest_rate = largest_rate.max((next.bank_rad - s.bank_rad).abs() / dt);
            s = next;
        }
        assert!(
            (s.bank_rad - (phi_c - tau * p_max)).abs() < 1e-9,
            "{}",
            s.bank_rad
        );
        assert!(largest_rate <= p_max * (1.0 + 1e-12), "{largest_rate} vs {p_max}");
        let mut bad = AircraftParams::paper();
        bad.roll_rate_max_rad_s = 0.0;
        let e = bad.validate("aircraft").unwrap_err().to_string();
        assert!(e.contains("aircraft.roll_rate_max_rad_s"), "{e}");
    }

    #[test]
    fn airspeed_rate_is_bounded_and_command_clamped() {
        let p = AircraftParams::paper();
        let c = Command {
            bank_rad: 0.0,
            airspeed_mps: 40.0, // clamped to v_max = 20
        };
        let mut s = state(15.0, 0.0);
        for _ in 0..100 {
            s = s.step(&p, &c, Vector2::zeros(), 0.02);
        }
        // 2 s at the 1 m/s^2 bound: 17 m/s (the lag term (20 - v) / 1 s exceeds the bound).
        assert!((s.airspeed_mps - 17.0).abs() < 1e-9, "{}", s.airspeed_mps);
        for _ in 0..2000 {
            s = s.step(&p, &c, Vector2::zeros(), 0.02);
        }
        assert!((s.airspeed_mps - 20.0).abs() < 1e-6);
    }

    #[test]
    fn wind_drifts_the_ground_track() {
        let p = AircraftParams::paper();
        let c = Command {
            bank_rad: 0.0,
            airspeed_mps: 15.0,
        };
        let mut s = state(15.0, 0.0);
        for _ in 0..50 {
            s = s.step(&p, &c, Vector2::new(0.0, 5.0), 0.02);
        }
        assert!((s.x_m - 15.0).abs() < 1e-9 && (s.y_m - 5.0).abs() < 1e-9);
    }

    #[test]
    fn bad_parameters_name_the_field() {
        let mut p = AircraftParams::paper();
        p.v_min_mps = 25.0;
        let e = p.validate("sim.aircraft[1]").unwrap_err().to_string();
        assert!(e.contains("sim.aircraft[1].v_min_mps") && e.contains("25"), "{e}");
    }
}
