//! Any shape a user draws: an explicit list of slot offsets.

use crate::placement::Placement;
use crate::rigid::{rigid_formation, RigidShape};
use crate::slot_offset::SlotOffset;
use reform_core::limits::MAX_VEHICLES;
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// An explicit list of slots `(dx_m, dy_m, dheading_deg)` in the formation frame (x forward, y
/// left), placed rigidly by the placement's `(x, y, heading)`; vehicle `i` takes slot `i`.
/// Holds at most as many vehicles as it has slots (fewer take the first ones). Free variables:
/// position and rotation.
///
/// ```toml
/// [formation]
/// type = "arbitrary"
/// slots = [{ dx_m = 0.0, dy_m = 0.0 }, { dx_m = -50.0, dy_m = 80.0, dheading_deg = 10.0 }]
/// [formation.placement]
/// x_range_m = [0.0, 500.0]
/// y_range_m = [0.0, 500.0]
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arbitrary {
    /// The slots.
    pub slots: Vec<SlotOffset>,
    /// Where the frame's origin may be put.
    pub placement: Placement,
}

impl RigidShape for Arbitrary {
    fn validate_shape(&self) -> Result<(), CoreError> {
        if self.slots.is_empty() {
            return Err(CoreError::invalid(
                "formation.slots",
                "[]",
                "needs at least one slot",
            ));
        }
        if self.slots.len() > MAX_VEHICLES {
            return Err(CoreError::invalid(
                "formation.slots",
                self.slots.len(),
                format!("are more than the limit of {MAX_VEHICLES} slots (one per vehicle at most)"),
            ));
        }
        for (i, s) in self.slots.iter().enumerate() {
            s.validate(&format!("formation.slots[{i}]"))?;
        }
        Ok(())
    }
    fn capacity(&self) -> Option<usize> {
        Some(self.slots.len())
    }
    fn offsets(&self, n: usize) -> Vec<SlotOffset> {
        self.slots.iter().take(n).copied().collect()
    }
    fn placement(&self) -> &Placement {
        &self.placement
    }
}

rigid_formation!(Arbitrary, "arbitrary");
