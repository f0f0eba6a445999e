//! The triangle of Chen et al. 2018 (the "penetrating" wedge): a leader ahead, the others
//! behind it on both sides.

use crate::placement::Placement;
use crate::rigid::{check_spacing, rigid_formation, RigidShape};
use crate::slot_offset::SlotOffset;
use crate::slot_patterns;
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// A wedge: slot 0 (the leader) at the reference point; slot `k >= 1` in rank
/// `r = ceil(k / 2)`, `r * spacing_along_m` behind the leader and `r * spacing_lateral_m` to
/// its left (odd `k`) or right (even `k`). Three vehicles make the paper's triangle: with
/// spacings of 100 m heading north, the leader at (0, 0) and the others at (-100, -100) and
/// (100, -100). All headings equal the formation heading. Free variables: the leader's
/// position in the placement box and, unless pinned, the heading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Triangle {
    /// Distance between ranks along the heading, metres.
    pub spacing_along_m: f64,
    /// Lateral step per rank, metres.
    pub spacing_lateral_m: f64,
    /// Where the leader may be put.
    pub placement: Placement,
}

impl RigidShape for Triangle {
    fn validate_shape(&self) -> Result<(), CoreError> {
        check_spacing("spacing_along_m", self.spacing_along_m)?;
        check_spacing("spacing_lateral_m", self.spacing_lateral_m)
    }
    fn offsets(&self, n: usize) -> Vec<SlotOffset> {
        slot_patterns::wedge(n, self.spacing_along_m, self.spacing_lateral_m)
    }
    fn placement(&self) -> &Placement {
        &self.placement
    }
}

rigid_formation!(Triangle, "triangle");
