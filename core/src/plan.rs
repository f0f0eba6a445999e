//! The result of planning: per vehicle its slot, path and speed, plus the group's figures.

use crate::dubins::{DubinsPath, DubinsWord};
use crate::optimizer::OptimizationResult;
use crate::pose::Pose;
use crate::speed_profile::SpeedProfile;
use serde::{Deserialize, Serialize};

/// The closest approach of two vehicles over the reconfiguration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MinSeparation {
    /// Distance, metres.
    pub distance_m: f64,
    /// Indices of the two vehicles (into [`Plan::vehicles`]).
    pub pair: [usize; 2],
    /// Time of the closest approach, seconds from the start.
    pub time_s: f64,
}

/// The plan of one vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VehiclePlan {
    /// Vehicle id.
    pub id: String,
    /// Index of the slot it takes in the target formation.
    pub slot: usize,
    /// The slot pose it reaches at the formation time.
    pub slot_pose: Pose,
    /// Word of its Dubins path.
    pub word: DubinsWord,
    /// Turning radius of its path, metres.
    pub radius_m: f64,
    /// Lengths of the three segments, metres.
    pub segment_lengths_m: [f64; 3],
    /// Path length, metres.
    pub length_m: f64,
    /// Constant speed `length / T` (the paper's model), m/s.
    pub speed_mps: f64,
    /// Earliest and latest arrival the path allows within the envelope, seconds.
    pub arrival_window_s: [f64; 2],
    /// The path itself.
    pub path: DubinsPath,
    /// The speed profile, when the plan uses the profile speed model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<SpeedProfile>,
}

impl VehiclePlan {
    /// Arc length flown at time `t` seconds (clamped to the path).
    pub fn arc_length_at_time(&self, t: f64) -> f64 {
        match &self.profile {
            Some(p) => p.arc_length_at_time(t),
            None => (self.speed_mps * t.max(0.0)).min(self.length_m),
        }
    }

    /// Pose at time `t` seconds on the planned path.
    pub fn pose_at_time(&self, t: f64) -> Pose {
        self.path.pose_at(self.arc_length_at_time(t))
    }

    /// Planned speed at time `t`, m/s.
    pub fn speed_at_time(&self, t: f64) -> f64 {
        match &self.profile {
            Some(p) => p.speed_at_time(t),
            None => self.speed_mps,
        }
    }
}

/// A complete plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Whether the plan meets every constraint.
    pub success: bool,
    /// Why not, when `success` is false.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The forming time T, seconds (docs/model.md (6)).
    pub formation_time_s: f64,
    /// The closest approach over `[0, T]`.
    pub min_separation: MinSeparation,
    /// Minimum separation distance, metres (repeated at top level for reports).
    pub min_separation_m: f64,
    /// Per-vehicle plans, in the order of the problem's vehicles.
    pub vehicles: Vec<VehiclePlan>,
    /// Separation the search demanded beyond `d_min`, metres: 0, except under the profile
    /// speed model when the vehicles flying their profiles came closer than `d_min` and the
    /// planner searched again with this margin ([`crate::planner::Planner::plan`]).
    #[serde(default)]
    pub separation_margin_m: f64,
    /// What the optimiser reported.
    pub optimizer: OptimizationResult,
    /// The seed used.
    pub seed: u64,
}
