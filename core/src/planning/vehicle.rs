//! A vehicle: its start pose and its flight envelope.

use crate::error::CoreError;
use crate::limits::{
    self, MAX_ACCEL_MPS2, MAX_ANGLE_DEG, MAX_ID_LEN, MAX_LENGTH_M, MAX_SPEED_MPS, MIN_ACCEL_MPS2,
    MIN_SPEED_MPS, MIN_TURN_RADIUS_M,
};
use crate::math::GRAVITY_MPS2;
use crate::pose::Pose;
use serde::{Deserialize, Serialize};

/// Default longitudinal acceleration limit, m/s^2, when none is given (a small electric
/// fixed-wing such as the paper's 6.4 kg aircraft changes airspeed by about 1 m/s per second).
pub const DEFAULT_ACCEL_MAX_MPS2: f64 = 1.0;

/// One fixed-wing vehicle of the group.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    /// Identifier, unique in a problem.
    pub id: String,
    /// Start pose (heading in radians in code; degrees in scenario files).
    pub start: Pose,
    /// Current airspeed at the start, m/s (`None`: not given; speed models that need it take
    /// the constant speed of the plan).
    pub speed_mps: Option<f64>,
    /// Minimum speed, m/s.
    pub v_min_mps: f64,
    /// Maximum speed, m/s.
    pub v_max_mps: f64,
    /// Minimum turning radius, metres.
    pub r_min_m: f64,
    /// Bank-angle limit, radians, if known (docs/model.md (2) links it to `r_min_m`).
    pub bank_max_rad: Option<f64>,
    /// Longitudinal acceleration limit, m/s^2.
    pub accel_max_mps2: f64,
}

impl Vehicle {
    /// A vehicle with the given envelope and no bank or start-speed data.
    pub fn new(id: impl Into<String>, start: Pose, v_min_mps: f64, v_max_mps: f64, r_min_m: f64) -> Self {
        Vehicle {
            id: id.into(),
            start,
            speed_mps: None,
            v_min_mps,
            v_max_mps,
            r_min_m,
            bank_max_rad: None,
            accel_max_mps2: DEFAULT_ACCEL_MAX_MPS2,
        }
    }

    /// A builder with every limit named, for code that would otherwise pass
    /// [`Vehicle::new`] three bare floats in an order that is easy to swap:
    ///
    /// ```
    /// use reform_core::vehicle::Vehicle;
    /// use reform_core::Pose;
    ///
    /// let v = Vehicle::builder("uav1", Pose::new(0.0, 0.0, 0.0))
    ///     .speed_range_mps(15.0, 20.0)
    ///     .r_min_m(150.0)
    ///     .build()?;
    /// assert_eq!((v.v_min_mps, v.v_max_mps, v.r_min_m), (15.0, 20.0, 150.0));
    /// // A missing limit is an error naming it, not a default.
    /// let e = Vehicle::builder("uav2", Pose::new(0.0, 0.0, 0.0)).r_min_m(150.0).build();
    /// assert!(e.unwrap_err().to_string().contains("uav2.v_min"));
    /// # Ok::<(), reform_core::CoreError>(())
    /// ```
    pub fn builder(id: impl Into<String>, start: Pose) -> VehicleBuilder {
        VehicleBuilder {
            id: id.into(),
            start,
            speed_range_mps: None,
            r_min_m: None,
            speed_mps: None,
            bank_max_rad: None,
            accel_max_mps2: DEFAULT_ACCEL_MAX_MPS2,
        }
    }

    /// Minimum turning radius at speed `v` for bank limit `phi_max`, docs/model.md (2).
    pub fn r_min_from_bank(speed_mps: f64, bank_max_rad: f64) -> f64 {
        speed_mps * speed_mps / (GRAVITY_MPS2 * bank_max_rad.tan())
    }

    /// Checks every number against its limit ([`crate::limits`]); `field` prefixes error
    /// paths (e.g. `vehicles[2]`).
    ///
    /// # Errors
    /// [`CoreError`] naming the field and value, e.g. `vehicles[2].v_min: 25 is above v_max 20`
    /// or `vehicles[0].start.x: -1e9 is beyond the limit of +-100000 m`.
    pub fn validate(&self, field: &str) -> Result<(), CoreError> {
        if self.id.len() > MAX_ID_LEN {
            return Err(CoreError::invalid(
                format!("{field}.id"),
                format!("{:?}...", self.id.chars().take(16).collect::<String>()),
                format!("is {} bytes long, above the limit of {MAX_ID_LEN}", self.id.len()),
            ));
        }
        self.start.validated(&format!("{field}.start"))?;
        limits::check_position(format!("{field}.start.x"), self.start.x)?;
        limits::check_position(format!("{field}.start.y"), self.start.y)?;
        limits::check_magnitude(
            format!("{field}.start.heading"),
            self.start.heading,
            MAX_ANGLE_DEG.to_radians(),
            "rad",
        )?;
        limits::check_range(
            format!("{field}.v_min"),
            self.v_min_mps,
            MIN_SPEED_MPS,
            MAX_SPEED_MPS,
            "m/s",
        )?;
        limits::check_range(
            format!("{field}.v_max"),
            self.v_max_mps,
            MIN_SPEED_MPS,
            MAX_SPEED_MPS,
            "m/s",
        )?;
        if self.v_min_mps > self.v_max_mps {
            return Err(CoreError::invalid(
                format!("{field}.v_min"),
                self.v_min_mps,
                format!("is above v_max {}", self.v_max_mps),
            ));
        }
        limits::check_range(
            format!("{field}.r_min"),
            self.r_min_m,
            MIN_TURN_RADIUS_M,
            MAX_LENGTH_M,
            "m",
        )?;
        limits::check_range(
            format!("{field}.accel_max"),
            self.accel_max_mps2,
            MIN_ACCEL_MPS2,
            MAX_ACCEL_MPS2,
            "m/s^2",
        )?;
        if let Some(v) = self.speed_mps {
            limits::check_range(format!("{field}.speed"), v, 0.0, MAX_SPEED_MPS, "m/s")?;
        }
        if let Some(b) = self.bank_max_rad {
            CoreError::check_positive(format!("{field}.bank_max"), b)?;
            if b >= std::f64::consts::FRAC_PI_2 {
                return Err(CoreError::invalid(
                    format!("{field}.bank_max"),
                    b,
                    "must be below 90 degrees",
                ));
            }
        }
        Ok(())
    }
}

/// Builds a [`Vehicle`] with named limits ([`Vehicle::builder`]); [`VehicleBuilder::build`]
/// validates it.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleBuilder {
    id: String,
    start: Pose,
    speed_range_mps: Option<(f64, f64)>,
    r_min_m: Option<f64>,
    speed_mps: Option<f64>,
    bank_max_rad: Option<f64>,
    accel_max_mps2: f64,
}

impl VehicleBuilder {
    /// The speed range, m/s: `v_min_mps` then `v_max_mps` (required).
    pub fn speed_range_mps(mut self, v_min_mps: f64, v_max_mps: f64) -> Self {
        self.speed_range_mps = Some((v_min_mps, v_max_mps));
        self
    }

    /// The minimum turning radius, metres (required).
    pub fn r_min_m(mut self, r_min_m: f64) -> Self {
        self.r_min_m = Some(r_min_m);
        self
    }

    /// The airspeed at the start, m/s (optional).
    pub fn start_speed_mps(mut self, speed_mps: f64) -> Self {
        self.speed_mps = Some(speed_mps);
        self
    }

    /// The bank-angle limit, radians (optional).
    pub fn bank_max_rad(mut self, bank_max_rad: f64) -> Self {
        self.bank_max_rad = Some(bank_max_rad);
        self
    }

    /// The longitudinal acceleration limit, m/s^2 (default [`DEFAULT_ACCEL_MAX_MPS2`]).
    pub fn accel_max_mps2(mut self, accel_max_mps2: f64) -> Self {
        self.accel_max_mps2 = accel_max_mps2;
        self
    }

    /// The vehicle, validated ([`Vehicle::validate`], error paths prefixed by its id).
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] naming a required limit that was not set, or the error
    /// of [`Vehicle::validate`].
    pub fn build(self) -> Result<Vehicle, CoreError> {
        let Some((v_min_mps, v_max_mps)) = self.speed_range_mps else {
            return Err(CoreError::invalid(
                format!("{}.v_min", self.id),
                "none",
                "is required (speed_range_mps)",
            ));
        };
        let Some(r_min_m) = self.r_min_m else {
            return Err(CoreError::invalid(
                format!("{}.r_min", self.id),
                "none",
                "is required (r_min_m)",
            ));
        };
        let v = Vehicle {
            id: self.id,
            start: self.start,
            speed_mps: self.speed_mps,
            v_min_mps,
            v_max_mps,
            r_min_m,
            bank_max_rad: self.bank_max_rad,
            accel_max_mps2: self.accel_max_mps2,
        };
        v.validate(&v.id)?;
        Ok(v)
    }
}
