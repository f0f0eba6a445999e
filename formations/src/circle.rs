//! The circular (observation) formation of the paper, docs/model.md (8), (9).

use reform_core::formation::{Formation, PlacementVariable};
use reform_core::limits::{self, MAX_ANGLE_DEG};
use reform_core::placement_fit::SlotDrift;
use reform_core::{CoreError, Pose};
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, TAU};

/// Direction in which the vehicles fly around a circle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CircleDirection {
    /// Counter-clockwise: slot heading = slot angle + pi/2.
    #[default]
    Anticlockwise,
    /// Clockwise: slot heading = slot angle - pi/2.
    Clockwise,
}

/// `n` slots equally spaced on a circle of centre `(centre_x_m, centre_y_m)` and radius
/// `radius_m`: slot i sits at angle `theta_o1 + 2 pi (i - 1) / n` (docs/model.md (8), (9)) with its
/// heading tangent to the circle in `direction`. Free variable: `theta_o1`, the angle of the
/// first slot, periodic in `[0, 2 pi)`; `theta_o1_rad` pins it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Circle {
    /// Centre, east, metres.
    pub centre_x_m: f64,
    /// Centre, north, metres.
    pub centre_y_m: f64,
    /// Radius, metres.
    pub radius_m: f64,
    /// Direction of flight around the circle.
    #[serde(default)]
    pub direction: CircleDirection,
    /// Pins the angle of the first slot, radians, when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub theta_o1_rad: Option<f64>,
}

#[typetag::serde(name = "circle")]
impl Formation for Circle {
    fn validate(&self, n: usize) -> Result<(), CoreError> {
        limits::check_position("formation.centre_x_m", self.centre_x_m)?;
        limits::check_position("formation.centre_y_m", self.centre_y_m)?;
        limits::check_length("formation.radius_m", self.radius_m)?;
        if let Some(t) = self.theta_o1_rad {
            limits::check_magnitude("formation.theta_o1_rad", t, MAX_ANGLE_DEG.to_radians(), "rad")?;
        }
        if n == 0 {
            return Err(CoreError::invalid(
                "vehicles",
                0,
                "a circle needs at least one vehicle",
            ));
        }
        Ok(())
    }

    fn variables(&self) -> Vec<PlacementVariable> {
        vec![PlacementVariable {
            name: "theta_o1".into(),
            unit: "rad".into(),
            lower: 0.0,
            upper: TAU,
            periodic: true,
            pinned: self.theta_o1_rad,
        }]
    }

    fn slots(&self, placement: &[f64], n: usize) -> Result<Vec<Pose>, CoreError> {
        if placement.len() != 1 {
            return Err(CoreError::Dimension {
                field: "placement".into(),
                expected: 1,
                got: placement.len(),
            });
        }
        let side = match self.direction {
            CircleDirection::Anticlockwise => FRAC_PI_2,
            CircleDirection::Clockwise => -FRAC_PI_2,
        };
        Ok((0..n)
            .map(|i| {
                let theta = placement[0] + TAU * i as f64 / n as f64;
                Pose::new(
                    self.centre_x_m + self.radius_m * theta.cos(),
                    self.centre_y_m + self.radius_m * theta.sin(),
                    theta + side,
                )
            })
            .collect())
    }

    /// Every slot slides along the circle: as `theta_o1` grows by `delta`, each moves forward
    /// by the arc `R_o delta` when the formation circles anticlockwise (headings `theta + pi/2`
    /// point towards growing angles), as it falls when it circles clockwise; the arc's radius
    /// is the circle's.
    fn slot_drift(&self) -> Option<SlotDrift> {
        Some(SlotDrift {
            variable: 0,
            forward_sign: match self.direction {
                CircleDirection::Anticlockwise => 1.0,
                CircleDirection::Clockwise => -1.0,
            },
            metres_per_unit: self.radius_m,
            turn_radius_m: self.radius_m,
        })
    }
}
