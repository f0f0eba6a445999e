//! Planar poses: position in metres and heading in radians counter-clockwise from +x.

use crate::error::CoreError;
use crate::math::{Point2, Vector2};
use serde::{Deserialize, Serialize};

/// A planar pose (docs/model.md conventions): `x` east and `y` north in metres, `heading` in radians
/// counter-clockwise from +x. Constructors normalise the heading to `[0, 2 pi)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// East coordinate, metres.
    pub x: f64,
    /// North coordinate, metres.
    pub y: f64,
    /// Heading, radians counter-clockwise from +x.
    pub heading: f64,
}

impl Pose {
    /// A pose with the heading normalised to `[0, 2 pi)`. Does not check finiteness; see
    /// [`Pose::try_new`].
    pub fn new(x: f64, y: f64, heading_rad: f64) -> Self {
        Pose {
            x,
            y,
            heading: crate::angle::normalize(heading_rad),
        }
    }

    /// A pose whose three numbers are checked to be finite.
    ///
    /// # Errors
    /// [`CoreError::NotFinite`] naming `x`, `y` or `heading`.
    pub fn try_new(x: f64, y: f64, heading_rad: f64) -> Result<Self, CoreError> {
        Self::new(x, y, heading_rad).validated("pose")
    }

    /// Checks that every number is finite; `field` prefixes the error's field path.
    ///
    /// # Errors
    /// [`CoreError::NotFinite`] naming `{field}.x`, `{field}.y` or `{field}.heading`.
    pub fn validated(self, field: &str) -> Result<Self, CoreError> {
        CoreError::check_finite(format!("{field}.x"), self.x)?;
        CoreError::check_finite(format!("{field}.y"), self.y)?;
        CoreError::check_finite(format!("{field}.heading"), self.heading)?;
        Ok(self)
    }

    /// The position as a point.
    pub fn position(&self) -> Point2 {
        Point2::new(self.x, self.y)
    }

    /// The unit vector along the heading.
    pub fn direction(&self) -> Vector2 {
        Vector2::new(self.heading.cos(), self.heading.sin())
    }

    /// Euclidean distance between the positions of two poses, metres.
    pub fn distance_to(&self, other: &Pose) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }
}
