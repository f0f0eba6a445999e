//! The grid (box): ranks of vehicles abreast, one rank behind the other.

use crate::placement::Placement;
use crate::rigid::{check_spacing, rigid_formation, RigidShape};
use crate::slot_offset::SlotOffset;
use crate::slot_patterns;
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// A grid of `columns` vehicles per rank: slot `k` in rank `k / columns` and column
/// `k % columns`, at `(-rank spacing_along_m, -column spacing_lateral_m)` (ranks behind slot 0,
/// columns to its right). With `rows` given it holds at most `rows * columns` vehicles;
/// without, as many ranks as needed. Free variables: position and heading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// Vehicles per rank, at least 1.
    pub columns: usize,
    /// Number of ranks, if limited.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rows: Option<usize>,
    /// Distance between ranks, metres.
    pub spacing_along_m: f64,
    /// Distance between columns, metres.
    pub spacing_lateral_m: f64,
    /// Where slot 0 (front left) may be put.
    pub placement: Placement,
}

impl RigidShape for Grid {
    fn validate_shape(&self) -> Result<(), CoreError> {
        if self.columns == 0 {
            return Err(CoreError::invalid("formation.columns", 0, "must be >= 1"));
        }
        if self.rows == Some(0) {
            return Err(CoreError::invalid("formation.rows", 0, "must be >= 1"));
        }
        check_spacing("spacing_along_m", self.spacing_along_m)?;
        check_spacing("spacing_lateral_m", self.spacing_lateral_m)
    }
    fn capacity(&self) -> Option<usize> {
        self.rows.map(|r| r.saturating_mul(self.columns))
    }
    fn offsets(&self, n: usize) -> Vec<SlotOffset> {
        slot_patterns::grid(n, self.columns, self.spacing_along_m, self.spacing_lateral_m)
    }
    fn placement(&self) -> &Placement {
        &self.placement
    }
}

rigid_formation!(Grid, "grid");
