//! The reconfiguration problem: vehicles, a target formation and the planner options.

use crate::dubins::WordSet;
use crate::error::{compact_number, CoreError};
use crate::formation::Formation;
use crate::limits::{self, MAX_POSITION_M, MAX_VEHICLES};
use crate::path_family::PathFamily;
use crate::vehicle::Vehicle;
use crate::wind::Wind;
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

/// Which vehicles may fly an elongated path ([`crate::elongation`]: a trombone on the straight
/// or a loiter circle, arcs at `R_min`, ending exactly on the slot pose) instead of a longer
/// radius, to arrive later.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Elongation {
    /// Only fixed-speed vehicles (`v_min = v_max`, whose one arrival time no radius hits):
    /// every other vehicle is lengthened by its radius alone (the paper's model).
    FixedSpeed,
    /// Also any vehicle whose radius cannot bring its arrival window to T (its length jumps
    /// over the window where the shortest path gains a loop): it flies its path elongated to
    /// the least length that arrives at T, under the constant speed model in calm air.
    #[default]
    Fallback,
}

impl Elongation {
    /// Whether this is the default (serde's skip).
    pub fn is_default(&self) -> bool {
        *self == Elongation::default()
    }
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
    /// The steady uniform wind the plan is made for (docs/model.md (23)-(25)): paths are
    /// planned in the air frame, the slots reached over the ground at `T`. Calm by default.
    #[serde(default, skip_serializing_if = "Wind::is_calm")]
    pub wind: Wind,
    /// Airspeed kept in reserve at both ends of every vehicle's envelope under the constant
    /// speed model, m/s: the planned speeds lie in `[v_min + r, v_max - r]`, so that the
    /// flight's time keeping can still speed up or slow down against gusts (a vehicle planned
    /// at `v_max` cannot make up a head gust). 0 by default (the paper's model).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub speed_reserve_mps: f64,
    /// The path family the vehicles fly ([`crate::path_family`]): Dubins by default, or
    /// continuous-curvature paths within a roll-rate limit.
    #[serde(default, skip_serializing_if = "PathFamily::is_dubins")]
    pub path_family: PathFamily,
    /// Which vehicles may fly an elongated path to arrive later ([`Elongation`]).
    #[serde(default, skip_serializing_if = "Elongation::is_default")]
    pub elongation: Elongation,
}

/// Whether `x` is zero (serde's skip of a zero reserve).
fn is_zero(x: &f64) -> bool {
    *x == 0.0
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
            wind: Wind::CALM,
            speed_reserve_mps: 0.0,
            path_family: PathFamily::Dubins,
            elongation: Elongation::default(),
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
    /// Checks every vehicle, the options and that the formation holds the vehicles, each
    /// number against its limit ([`crate::limits`]); then that the slots of the formation lie
    /// in the frame ([`MAX_POSITION_M`]) at the lower corner, the middle and the upper corner
    /// of its placement box, and that every turning-radius bound is at least the vehicle's
    /// `R_min`. This is the whole check of [`crate::planner::Planner::new`]: what passes it
    /// plans.
    ///
    /// # Errors
    /// [`CoreError`] naming the first bad field and its value.
    pub fn validate(&self) -> Result<(), CoreError> {
        if self.vehicles.is_empty() {
            return Err(CoreError::invalid("vehicles", "[]", "needs at least one vehicle"));
        }
        if self.vehicles.len() > MAX_VEHICLES {
            return Err(CoreError::invalid(
                "vehicles",
                self.vehicles.len(),
                format!("are more than the limit of {MAX_VEHICLES} vehicles"),
            ));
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
        limits::check_length("d_min_m", self.options.d_min_m)?;
        if let Some(r) = self.options.rho_max_m {
            limits::check_length("rho_max_m", r)?;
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
        self.options.wind.validated("wind")?;
        let reserve = self.options.speed_reserve_mps;
        CoreError::check_finite("speed_reserve_mps", reserve)?;
        if reserve < 0.0 {
            return Err(CoreError::invalid("speed_reserve_mps", reserve, "must be >= 0"));
        }
        if reserve > 0.0 {
            if self.options.speed_model != SpeedModel::Constant {
                return Err(CoreError::invalid(
                    "speed_reserve_mps",
                    reserve,
                    "applies to the constant speed model only",
                ));
            }
            for (i, v) in self.vehicles.iter().enumerate() {
                if v.v_min_mps + reserve > v.v_max_mps - reserve {
                    return Err(CoreError::invalid(
                        "speed_reserve_mps",
                        reserve,
                        format!(
                            "leaves no speed to plan with for vehicles[{i}] ([{}, {}] m/s)",
                            v.v_min_mps, v.v_max_mps
                        ),
                    ));
                }
            }
        }
        if self.options.words.is_empty() {
            return Err(CoreError::invalid("words", "[]", "the word set is empty"));
        }
        self.options
            .path_family
            .validate(&self.vehicles, self.options.speed_model == SpeedModel::Constant)?;
        for (i, veh) in self.vehicles.iter().enumerate() {
            let rho_max = crate::objective::rho_max_m(self, i);
            if rho_max < veh.r_min_m {
                return Err(CoreError::invalid(
                    "rho_max_m",
                    rho_max,
                    format!("is below vehicles[{i}].r_min {}", veh.r_min_m),
                ));
            }
        }
        let n = self.vehicles.len();
        self.target.validate(n)?;
        self.check_slots_in_frame()
    }

    /// Checks that the formation's slots lie within [`MAX_POSITION_M`] of the origin at three
    /// placements: every free variable at its lower bound, at its midpoint, at its upper bound
    /// (pinned ones at their value).
    fn check_slots_in_frame(&self) -> Result<(), CoreError> {
        let vars = self.target.variables();
        for v in &vars {
            let field = format!("formation.{}", v.name);
            match v.pinned {
                Some(p) => {
                    CoreError::check_finite(field, p)?;
                }
                None => {
                    CoreError::check_finite(format!("{field} lower bound"), v.lower)?;
                    CoreError::check_finite(format!("{field} upper bound"), v.upper)?;
                }
            }
        }
        for (corner, weight) in [("lower", 0.0), ("middle", 0.5), ("upper", 1.0)] {
            let x: Vec<f64> = vars
                .iter()
                .map(|v| v.pinned.unwrap_or(v.lower + weight * (v.upper - v.lower)))
                .collect();
            let slots = self.target.slots(&x, self.vehicles.len())?;
            for (k, s) in slots.iter().enumerate() {
                if !(s.x.abs() <= MAX_POSITION_M && s.y.abs() <= MAX_POSITION_M) {
                    return Err(CoreError::invalid(
                        "formation",
                        format!(
                            "slot {} at ({}, {}) m",
                            k + 1,
                            compact_number(s.x),
                            compact_number(s.y)
                        ),
                        format!(
                            "lies beyond the limit of +-{} m at the {corner} end of the placement",
                            compact_number(MAX_POSITION_M)
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}
