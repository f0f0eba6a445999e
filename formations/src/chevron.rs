//! The V (chevron): two straight arms that open behind a leader at a given angle.

use crate::placement::Placement;
use crate::rigid::{check_spacing, rigid_formation, RigidShape};
use crate::slot_offset::SlotOffset;
use crate::slot_patterns;
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// A V: slot 0 (the leader) at the reference point; the others alternate left and right on two
/// arms that trail back from it, `angle_deg` apart (the included angle of the V, in (0, 180]);
/// consecutive slots on an arm are `spacing_m` apart, so slot `k >= 1` of rank
/// `r = ceil(k / 2)` sits at `r * spacing_m * (-cos(angle / 2), +-sin(angle / 2))`. The wedge
/// pattern of [`crate::Triangle`] with spacings from an angle. Free variables: position and
/// heading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Chevron {
    /// Included angle between the two arms, degrees, in (0, 180].
    pub angle_deg: f64,
    /// Distance between consecutive slots on an arm, metres.
    pub spacing_m: f64,
    /// Where the leader may be put.
    pub placement: Placement,
}

impl RigidShape for Chevron {
    fn validate_shape(&self) -> Result<(), CoreError> {
        check_spacing("spacing_m", self.spacing_m)?;
        check_spacing("angle_deg", self.angle_deg)?;
        if self.angle_deg > 180.0 {
            return Err(CoreError::invalid(
                "formation.angle_deg",
                self.angle_deg,
                "must be at most 180 degrees",
            ));
        }
        Ok(())
    }
    fn offsets(&self, n: usize) -> Vec<SlotOffset> {
        let half = self.angle_deg.to_radians() / 2.0;
        slot_patterns::wedge(n, self.spacing_m * half.cos(), self.spacing_m * half.sin())
    }
    fn placement(&self) -> &Placement {
        &self.placement
    }
}

rigid_formation!(Chevron, "chevron");
