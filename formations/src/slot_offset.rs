//! One slot of a rigid formation, as an offset in the formation's own frame.
//!
//! The formation frame has its origin at the reference point (the leader, or the first slot),
//! its x axis along the formation heading (forward) and its y axis to the left of it, so that a
//! formation placed at `(x, y)` with heading `psi` puts the slot `(dx, dy, dheading)` at
//! `(x + dx cos psi - dy sin psi, y + dx sin psi + dy cos psi, psi + dheading)`.

use reform_core::limits::{self, MAX_ANGLE_DEG, MAX_LENGTH_M};
use reform_core::{CoreError, Pose};
use serde::{Deserialize, Serialize};

/// A slot offset in the formation frame: `dx_m` forward, `dy_m` to the left, `dheading_deg`
/// the slot's heading relative to the formation heading (degrees in files, as every heading).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlotOffset {
    /// Forward offset, metres.
    pub dx_m: f64,
    /// Leftward offset, metres.
    pub dy_m: f64,
    /// Heading relative to the formation heading, degrees counter-clockwise.
    #[serde(default)]
    pub dheading_deg: f64,
}

impl SlotOffset {
    /// An offset with the formation's own heading.
    pub fn new(dx_m: f64, dy_m: f64) -> Self {
        SlotOffset {
            dx_m,
            dy_m,
            dheading_deg: 0.0,
        }
    }

    /// Checks that the three numbers are finite; `field` names the slot (e.g.
    /// `formation.slots[2]`).
    ///
    /// # Errors
    /// [`CoreError::NotFinite`] naming `{field}.dx_m`, `{field}.dy_m` or `{field}.dheading_deg`.
    pub fn validate(&self, field: &str) -> Result<(), CoreError> {
        limits::check_magnitude(format!("{field}.dx_m"), self.dx_m, MAX_LENGTH_M, "m")?;
        limits::check_magnitude(format!("{field}.dy_m"), self.dy_m, MAX_LENGTH_M, "m")?;
        limits::check_magnitude(
            format!("{field}.dheading_deg"),
            self.dheading_deg,
            MAX_ANGLE_DEG,
            "deg",
        )?;
        Ok(())
    }

    /// The slot pose when the formation's reference point is at `(x_m, y_m)` with heading
    /// `heading_rad` (the rigid transform of the module documentation).
    pub fn place(&self, x_m: f64, y_m: f64, heading_rad: f64) -> Pose {
        let (s, c) = heading_rad.sin_cos();
        Pose::new(
            x_m + self.dx_m * c - self.dy_m * s,
            y_m + self.dx_m * s + self.dy_m * c,
            heading_rad + self.dheading_deg.to_radians(),
        )
    }
}
