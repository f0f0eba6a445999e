//! Where a rigid formation may be put: its reference point inside a box and its heading, each
//! free (searched by the planner) or pinned to a value by the user.
//!
//! In a scenario file this is the `[formation.placement]` table:
//!
//! ```toml
//! [formation.placement]
//! x_range_m = [200.0, 600.0]   # the box of the reference point's x; or pin it: x_m = 400.0
//! y_range_m = [200.0, 600.0]   # the same for y; or y_m = ...
//! heading_deg = 90.0           # pins the heading; leave it out to search it, over
//! heading_range_deg = [0, 360] # this interval (default: the whole circle, periodic)
//! ```

use crate::slot_offset::SlotOffset;
use reform_core::formation::PlacementVariable;
use reform_core::limits::{self, MAX_ANGLE_DEG, MAX_POSITION_M};
use reform_core::{CoreError, Pose};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Width of a heading interval, degrees, from which on it is treated as the whole circle (and
/// the heading variable as periodic). A millionth of a degree below 360 only absorbs rounding
/// in a user's `[0, 360]`; any real restriction is far wider than that.
pub const FULL_CIRCLE_DEG: f64 = 360.0 - 1e-6;

/// Placement of a rigid formation: the reference point (offset `(0, 0)`) and the heading.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Placement {
    /// Bounds of the reference point's east coordinate, metres, when it is searched.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x_range_m: Option<[f64; 2]>,
    /// Bounds of the reference point's north coordinate, metres, when it is searched.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y_range_m: Option<[f64; 2]>,
    /// Pins the reference point's east coordinate, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x_m: Option<f64>,
    /// Pins the reference point's north coordinate, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y_m: Option<f64>,
    /// Pins the formation heading, degrees counter-clockwise from east.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading_deg: Option<f64>,
    /// Bounds of the heading, degrees, when it is searched (default: the whole circle).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading_range_deg: Option<[f64; 2]>,
}

/// Number of placement variables of a rigid formation: x, y, heading.
pub const PLACEMENT_DIMENSION: usize = 3;

/// Checks a `[lo, hi]` range whose ends are within `limit` (a position or an angle).
fn check_range(field: &str, r: [f64; 2], limit: f64, unit: &str) -> Result<(), CoreError> {
    limits::check_magnitude(format!("{field}[0]"), r[0], limit, unit)?;
    limits::check_magnitude(format!("{field}[1]"), r[1], limit, unit)?;
    if r[0] > r[1] {
        return Err(CoreError::invalid(
            format!("{field}[0]"),
            r[0],
            format!("is above the upper bound {}", r[1]),
        ));
    }
    Ok(())
}

impl Placement {
    /// A placement with every variable pinned.
    pub fn pinned(x_m: f64, y_m: f64, heading_deg: f64) -> Self {
        Placement {
            x_m: Some(x_m),
            y_m: Some(y_m),
            heading_deg: Some(heading_deg),
            ..Placement::default()
        }
    }

    /// A placement whose reference point is searched in a box, heading pinned or free.
    pub fn in_box(x_range_m: [f64; 2], y_range_m: [f64; 2], heading_deg: Option<f64>) -> Self {
        Placement {
            x_range_m: Some(x_range_m),
            y_range_m: Some(y_range_m),
            heading_deg,
            ..Placement::default()
        }
    }

    /// Checks every number; `field` prefixes error paths (`formation.placement`).
    ///
    /// # Errors
    /// [`CoreError`] naming the field: a number that is not finite, a range whose lower bound
    /// is above its upper one, a heading range wider than 360 degrees, or a coordinate with
    /// neither a range nor a pinned value.
    pub fn validate(&self, field: &str) -> Result<(), CoreError> {
        for (name, pin, range) in [("x", self.x_m, self.x_range_m), ("y", self.y_m, self.y_range_m)] {
            if let Some(v) = pin {
                limits::check_position(format!("{field}.{name}_m"), v)?;
            }
            if let Some(r) = range {
                check_range(&format!("{field}.{name}_range_m"), r, MAX_POSITION_M, "m")?;
            }
            if pin.is_none() && range.is_none() {
                return Err(CoreError::invalid(
                    format!("{field}.{name}_range_m"),
                    "none",
                    format!("is missing: give {name}_range_m = [lo, hi] or pin {name}_m"),
                ));
            }
        }
        if let Some(h) = self.heading_deg {
            limits::check_magnitude(format!("{field}.heading_deg"), h, MAX_ANGLE_DEG, "deg")?;
        }
        if let Some(r) = self.heading_range_deg {
            let f = format!("{field}.heading_range_deg");
            check_range(&f, r, MAX_ANGLE_DEG, "deg")?;
            if r[1] - r[0] > 360.0 {
                return Err(CoreError::invalid(
                    f,
                    format!("[{}, {}]", r[0], r[1]),
                    "is wider than 360 degrees",
                ));
            }
        }
        Ok(())
    }

    /// The three placement variables `x` (m), `y` (m), `heading` (rad), in that order. A
    /// pinned coordinate without a range gets the degenerate bounds `[pin, pin]`.
    pub fn variables(&self) -> Vec<PlacementVariable> {
        let coordinate = |name: &str, pin: Option<f64>, range: Option<[f64; 2]>| {
            let [lower, upper] = range.unwrap_or([pin.unwrap_or(0.0); 2]);
            PlacementVariable {
                name: name.into(),
                unit: "m".into(),
                lower,
                upper,
                periodic: false,
                pinned: pin,
            }
        };
        let (lower, upper, periodic) = match self.heading_range_deg {
            Some([lo, hi]) if hi - lo < FULL_CIRCLE_DEG => (lo.to_radians(), hi.to_radians(), false),
            Some([lo, _]) => (lo.to_radians(), lo.to_radians() + TAU, true),
            None => (0.0, TAU, true),
        };
        vec![
            coordinate("x", self.x_m, self.x_range_m),
            coordinate("y", self.y_m, self.y_range_m),
            PlacementVariable {
                name: "heading".into(),
                unit: "rad".into(),
                lower,
                upper,
                periodic,
                pinned: self.heading_deg.map(f64::to_radians),
            },
        ]
    }

    /// Places `offsets` at the placement vector `[x_m, y_m, heading_rad]`.
    ///
    /// # Errors
    /// [`CoreError::Dimension`] when `placement` does not have three entries.
    pub fn place(offsets: &[SlotOffset], placement: &[f64]) -> Result<Vec<Pose>, CoreError> {
        let &[x, y, heading] = placement else {
            return Err(CoreError::Dimension {
                field: "placement".into(),
                expected: PLACEMENT_DIMENSION,
                got: placement.len(),
            });
        };
        Ok(offsets.iter().map(|o| o.place(x, y, heading)).collect())
    }
}
