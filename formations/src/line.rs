//! The line: vehicles abreast (side by side) or in trail (one behind the other).

use crate::placement::Placement;
use crate::rigid::{check_spacing, rigid_formation, RigidShape};
use crate::slot_offset::SlotOffset;
use crate::slot_patterns;
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// How the vehicles of a [`Line`] stand relative to the heading.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LineArrangement {
    /// Side by side, perpendicular to the heading, stepping to the right of slot 0.
    #[default]
    Abreast,
    /// One behind the other along the heading.
    Trail,
}

/// A straight line of slots `spacing_m` apart: abreast, slot `k` at `(0, -k spacing_m)` (to the
/// right of slot 0); in trail, at `(-k spacing_m, 0)` (behind it). Free variables: the position
/// of slot 0 and the heading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Line {
    /// Abreast (default) or in trail.
    #[serde(default)]
    pub arrangement: LineArrangement,
    /// Distance between neighbours, metres.
    pub spacing_m: f64,
    /// Where slot 0 may be put.
    pub placement: Placement,
}

impl RigidShape for Line {
    fn validate_shape(&self) -> Result<(), CoreError> {
        check_spacing("spacing_m", self.spacing_m)
    }
    fn offsets(&self, n: usize) -> Vec<SlotOffset> {
        match self.arrangement {
            LineArrangement::Abreast => slot_patterns::grid(n, n, 0.0, self.spacing_m),
            LineArrangement::Trail => slot_patterns::grid(n, 1, self.spacing_m, 0.0),
        }
    }
    fn placement(&self) -> &Placement {
        &self.placement
    }
}

rigid_formation!(Line, "line");
