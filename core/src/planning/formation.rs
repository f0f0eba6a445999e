//! The formation trait: a target formation turns its placement variables into slot poses.
//!
//! Implementations live in `reform-formations` (or in user code): a formation is registered
//! with typetag, so a scenario file names it by `type = "circle"` and a new formation plugs in
//! without touching core.

use crate::error::CoreError;
use crate::placement_fit::SlotDrift;
use crate::pose::Pose;
use serde::{Deserialize, Serialize};

/// One placement variable of a formation (for example the rotation of the first slot of a
/// circle, or the x of a triangle's reference point).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlacementVariable {
    /// Name, e.g. `theta_o1` or `x`.
    pub name: String,
    /// Unit, e.g. `rad` or `m`.
    pub unit: String,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Whether the variable wraps (an angle): `lower` and `upper` are then the same point.
    pub periodic: bool,
    /// A value fixed by the user: the planner does not optimise a pinned variable.
    pub pinned: Option<f64>,
}

impl PlacementVariable {
    /// Whether the optimiser searches this variable.
    pub fn is_free(&self) -> bool {
        self.pinned.is_none()
    }
}

/// A target formation for `n` vehicles.
#[typetag::serde(tag = "type")]
pub trait Formation: Send + Sync + std::fmt::Debug {
    /// Checks the formation's parameters and that it can hold `n` vehicles.
    ///
    /// # Errors
    /// [`CoreError`] naming the offending field and value.
    fn validate(&self, n: usize) -> Result<(), CoreError>;

    /// The placement variables, pinned ones included, in the order [`Formation::slots`] takes.
    fn variables(&self) -> Vec<PlacementVariable>;

    /// The `n` slot poses for a full placement vector (one value per entry of
    /// [`Formation::variables`], pinned values included).
    ///
    /// # Errors
    /// [`CoreError`] when the placement has the wrong length or the formation cannot hold `n`.
    fn slots(&self, placement: &[f64], n: usize) -> Result<Vec<Pose>, CoreError>;

    /// How the slots move along one placement variable, when the formation can say so
    /// ([`SlotDrift`], its `variable` an index into [`Formation::variables`]): what proves a
    /// lower bound of the forming time between sampled placements. `None` (the default): no
    /// such statement, and bounds are heuristic.
    fn slot_drift(&self) -> Option<SlotDrift> {
        None
    }
}
