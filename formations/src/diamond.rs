//! The diamond: a leader, two wingmen and a slot vehicle behind them.

use crate::placement::Placement;
use crate::rigid::{check_spacing, rigid_formation, RigidShape};
use crate::slot_offset::SlotOffset;
use crate::slot_patterns;
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// Slots of a diamond.
pub const DIAMOND_SLOTS: usize = 4;

/// A diamond of four: the leader at the reference point, the left and right wingmen at
/// `(-spacing_along_m, +-spacing_lateral_m)` (the first rank of a [`crate::Triangle`]) and the
/// slot vehicle at `(-2 spacing_along_m, 0)`. Holds at most four vehicles (fewer take the
/// first slots). Free variables: position and heading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Diamond {
    /// Step back from the leader to the wingmen and from them to the slot vehicle, metres.
    pub spacing_along_m: f64,
    /// Lateral distance of each wingman from the axis, metres.
    pub spacing_lateral_m: f64,
    /// Where the leader may be put.
    pub placement: Placement,
}

impl RigidShape for Diamond {
    fn validate_shape(&self) -> Result<(), CoreError> {
        check_spacing("spacing_along_m", self.spacing_along_m)?;
        check_spacing("spacing_lateral_m", self.spacing_lateral_m)
    }
    fn capacity(&self) -> Option<usize> {
        Some(DIAMOND_SLOTS)
    }
    fn offsets(&self, n: usize) -> Vec<SlotOffset> {
        let mut slots = slot_patterns::wedge(3, self.spacing_along_m, self.spacing_lateral_m);
        slots.push(SlotOffset::new(-2.0 * self.spacing_along_m, 0.0));
        slots.truncate(n);
        slots
    }
    fn placement(&self) -> &Placement {
        &self.placement
    }
}

rigid_formation!(Diamond, "diamond");
