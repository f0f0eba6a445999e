//! The reconfiguration problem: vehicles, a target formation and the planner options.

use crate::dubins::WordSet;
use crate::error::CoreError;
use crate::formation::Formation;
use crate::vehicle::Vehicle;
use serde::{Deserialize, Serialize};

/// Which vehicle takes which slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SlotAssignment {
    /// Vehicle i takes slot i (the paper).
    #[default]
    Fixed,
    /// For each placement, the bottleneck assignment that minimises the latest arrival.
    Optimal,
}

/// How each vehicle's speed is scheduled along its path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedModel {
    /// One constant speed `l_i / T` per vehicle (the paper).
    #[default]
    Constant,
    /// A smooth speed profile within the envelope (Clarabel QP).
    Profile,
}

/// Default safety distance, metres (the paper's simulation).
pub const DEFAULT_D_MIN_M: f64 = 40.0;

/// Planner options.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannerOptions {
    /// Minimum separation between any two vehicles at any time, metres (docs/model.md (5)).
    pub d_min_m: f64,
    /// Dubins words to choose from.
    pub words: WordSet,
    /// Slot assignment rule.
    pub assignment: SlotAssignment,
    /// Upper bound of each turning radius; `None` lets the planner choose a default.
    pub rho_max_m: Option<f64>,
    /// Speed model.
    pub speed_model: SpeedModel,
    /// Speed at which every vehicle joins its slot under the profile model, m/s; `None`: the
    /// midpoint of the speed range common to all vehicles
    /// ([`crate::profile_plan::formation_speed_mps`]). Must lie in every vehicle's
    /// `[v_min, v_max]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub formation_speed_mps: Option<f64>,
}

impl Default for PlannerOptions {
    fn default() -> Self {
        PlannerOptions {
            d_min_m: DEFAULT_D_MIN_M,
            words: WordSet::ALL,
            assignment: SlotAssignment::Fixed,
            rho_max_m: None,
            speed_model: SpeedModel::Constant,
            formation_speed_mps: None,
        }
    }
}

/// A reconfiguration problem.
#[derive(Debug, Serialize, Deserialize)]
pub struct Problem {
    /// The vehicles, in order.
    pub vehicles: Vec<Vehicle>,
    /// The target formation.
    pub target: Box<dyn Formation>,
    /// Planner options.
    pub options: PlannerOptions,
}

impl Problem {
    /// Checks every vehicle, the options and that the formation holds the vehicles.
    ///
    /// # Errors
    /// [`CoreError`] naming the first bad field and its value.
    pub fn validate(&self) -> Result<(), CoreError> {
        if self.vehicles.is_empty() {
            return Err(CoreError::invalid("vehicles", "[]", "needs at least one vehicle"));
        }
        let mut seen = std::collections::HashSet::new();
        for (i, v) in self.vehicles.iter().enumerate() {
            v.validate(&format!("vehicles[{i}]"))?;
            if !seen.insert(v.id.as_str()) {
                return Err(CoreError::invalid(
                    format!("vehicles[{i}].id"),
                    &v.id,
                    "is a duplicate id",
                ));
            }
        }
        CoreError::check_positive("d_min_m", self.options.d_min_m)?;
        if let Some(r) = self.options.rho_max_m {
            CoreError::check_positive("rho_max_m", r)?;
        }
        if let Some(v) = self.options.formation_speed_mps {
            CoreError::check_positive("formation_speed_mps", v)?;
            let [lo, hi] = crate::profile_plan::common_speed_range_mps(&self.vehicles);
            if !(lo..=hi).contains(&v) {
                return Err(CoreError::invalid(
                    "formation_speed_mps",
                    v,
                    format!("is outside the speed range common to all vehicles [{lo}, {hi}] m/s"),
                ));
            }
        }
        if self.options.words.is_empty() {
            return Err(CoreError::invalid("words", "[]", "the word set is empty"));
        }
        self.target.validate(self.vehicles.len())
    }
}
