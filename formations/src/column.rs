//! The column: vehicles in trail, one behind the other.

use crate::placement::Placement;
use crate::rigid::{check_spacing, rigid_formation, RigidShape};
use crate::slot_offset::SlotOffset;
use crate::slot_patterns;
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// A column (trail): slot `k` at `(-k spacing_m, 0)`, straight behind slot 0 with its heading;
/// the same slots as a [`crate::Line`] in trail. Free variables: position and heading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Column {
    /// Distance between consecutive vehicles, metres.
    pub spacing_m: f64,
    /// Where the head of the column may be put.
    pub placement: Placement,
}

impl RigidShape for Column {
    fn validate_shape(&self) -> Result<(), CoreError> {
        check_spacing("spacing_m", self.spacing_m)
    }
    fn offsets(&self, n: usize) -> Vec<SlotOffset> {
        slot_patterns::grid(n, 1, self.spacing_m, 0.0)
    }
    fn placement(&self) -> &Placement {
        &self.placement
    }
}

rigid_formation!(Column, "column");
