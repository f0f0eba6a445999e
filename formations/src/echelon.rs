//! The echelon: a diagonal line trailing back to one side of the leader.

use crate::placement::Placement;
use crate::rigid::{check_spacing, rigid_formation, RigidShape};
use crate::slot_offset::SlotOffset;
use crate::slot_patterns;
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// The side to which an [`Echelon`] trails.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EchelonSide {
    /// Each vehicle behind and to the right of the one ahead.
    #[default]
    Right,
    /// Each vehicle behind and to the left of the one ahead.
    Left,
}

/// An echelon: slot `k` at `(-k spacing_along_m, -+k spacing_lateral_m)`, behind slot 0 and to
/// its right (`side = "right"`) or left (`side = "left"`). Free variables: position and
/// heading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Echelon {
    /// Right (default) or left.
    #[serde(default)]
    pub side: EchelonSide,
    /// Step back per vehicle, metres.
    pub spacing_along_m: f64,
    /// Step aside per vehicle, metres.
    pub spacing_lateral_m: f64,
    /// Where the leader may be put.
    pub placement: Placement,
}

impl RigidShape for Echelon {
    fn validate_shape(&self) -> Result<(), CoreError> {
        check_spacing("spacing_along_m", self.spacing_along_m)?;
        check_spacing("spacing_lateral_m", self.spacing_lateral_m)
    }
    fn offsets(&self, n: usize) -> Vec<SlotOffset> {
        let lateral = match self.side {
            EchelonSide::Right => -self.spacing_lateral_m,
            EchelonSide::Left => self.spacing_lateral_m,
        };
        slot_patterns::diagonal(n, self.spacing_along_m, lateral)
    }
    fn placement(&self) -> &Placement {
        &self.placement
    }
}

rigid_formation!(Echelon, "echelon");
