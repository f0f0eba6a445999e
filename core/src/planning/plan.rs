//! The result of planning, and the plan file (`reform plan --json`): per vehicle its slot,
//! path and speed, the group's figures, the verdict as a list of typed [`Violation`]s, and an
//! echo of the problem, so that a plan file can be checked and flown without the scenario
//! that produced it ([`crate::plan_check`]).
//!
//! # The plan file (schema version [`PLAN_SCHEMA_VERSION`])
//!
//! ```json
//! {
//!   "schema_version": 2,
//!   "success": true,                 // derived: `violations` is empty
//!   "violations": [],                // e.g. {"kind": "separation", "pair": ["uav1", "uav2"], ...}
//!   "formation_time_s": 59.28,
//!   "min_separation": {"distance_m": 111.7, "lower_bound_m": 111.69, "pair": [0, 2], "time_s": 0.0},
//!   "problem": {                     // the problem, echoed
//!     "vehicles": [{"id": "uav1", "start": {"x": 0, "y": 0, "heading": 0}, "v_min_mps": 15, ...}],
//!     "d_min_m": 40, "words": "all", "assignment": "fixed", "speed_model": "constant",
//!     "radius_bounds_m": [[150, 600], ...],
//!     "formation": {"type": "circle", "centre_x_m": 300, "centre_y_m": 300, "radius_m": 200, ...}
//!   },
//!   "decision_variables": [          // after the radius repair
//!     {"name": "theta_o1", "unit": "rad", "value": 4.12},
//!     {"name": "radius_m[uav1]", "unit": "m", "value": 150}, ...
//!   ],
//!   "vehicles": [{"id": "uav1", "slot": 0, "slot_pose": {...}, "speed_mps": 18.2,
//!                 "arrival_window_s": [52.1, 69.4],
//!                 "path": {"family": "dubins", "start": {...}, "radius_m": 150, "word": "LSR",
//!                          "segment_lengths_m": [100.2, 700.1, 300.4]},
//!                 "profile": {...}}],   // only under the profile speed model
//!   "separation_margin_m": 0,
//!   "lower_bound": {"lower_bound_s": 59.1, "kind": "proven", "gap": 0.003},  // when the optimiser gives one
//!   "optimizer": {"optimizer": "pso", "best": {...}, "evaluations": 3030, "iterations": 100, "wall_time_s": 0.004},
//!   "seed": 7
//! }
//! ```
//!
//! Every plan is made by [`Plan::new`], which derives `success` from the violations and the
//! separation verdict from the minimum separation's certified lower bound.

use crate::cc_steer::CcPath;
use crate::dubins::{DubinsPath, WordSet};
use crate::elongation::ElongatedPath;
use crate::formation::PlacementVariable;
use crate::optimizer::{Fitness, LowerBound, OptimizationResult};
use crate::path::{Path, Segment};
use crate::path_family::PathFamily;
use crate::pose::Pose;
use crate::problem::{Problem, SlotAssignment, SpeedModel};
use crate::speed_profile::SpeedProfile;
use crate::vehicle::Vehicle;
use crate::wind::Wind;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Version of the plan file written by this reform. Version 1 was the unversioned layout
/// without the problem echo (a `reason` string instead of `violations`); this reform reads
/// only version 2.
pub const PLAN_SCHEMA_VERSION: u32 = 2;

/// The closest approach of two vehicles over the reconfiguration, with its certificate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MinSeparation {
    /// The reported minimum distance, metres: a distance actually attained (at `time_s`
    /// between the vehicles of `pair`), so never below the true minimum.
    pub distance_m: f64,
    /// A proven lower bound of the true minimum distance over `[0, T]`, metres
    /// (`distance_m - lower_bound_m` is the error bound of the scan, [`crate::separation`]).
    pub lower_bound_m: f64,
    /// Indices of the two vehicles (into [`Plan::vehicles`]).
    pub pair: [usize; 2],
    /// Time of the closest approach, seconds from the start.
    pub time_s: f64,
}

/// Why a plan does not meet its constraints: one entry per failed constraint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum Violation {
    /// No word of the problem's word set joins the vehicle's start to its slot (possible only
    /// for word sets without all four CSC words); the plan holds the shortest path of all six.
    NoPath {
        /// Vehicle id.
        vehicle: String,
        /// Its slot.
        slot: usize,
    },
    /// The forming time lies outside the vehicle's arrival window (docs/model.md (4)).
    ArrivalWindow {
        /// Vehicle id.
        vehicle: String,
        /// Earliest arrival the path allows, seconds.
        earliest_s: f64,
        /// Latest arrival the path allows, seconds.
        latest_s: f64,
        /// The forming time T, seconds.
        formation_time_s: f64,
    },
    /// Two vehicles may come closer than `d_min` (docs/model.md (5)): the certified lower
    /// bound of their minimum distance is below it.
    Separation {
        /// The two vehicle ids.
        pair: [String; 2],
        /// Time of the closest approach, seconds.
        time_s: f64,
        /// The reported (attained) minimum distance, metres.
        distance_m: f64,
        /// The certified lower bound of the minimum distance, metres.
        lower_bound_m: f64,
        /// The safety distance, metres.
        d_min_m: f64,
    },
    /// Under the profile speed model, no speed profile takes the vehicle to its slot at T.
    SpeedProfile {
        /// Vehicle id.
        vehicle: String,
        /// What the speed-profile solver said.
        reason: String,
    },
    /// Under the profile speed model, the vehicles' speed ranges have no common formation
    /// speed.
    NoFormationSpeed {
        /// The largest `v_min` of the vehicles, m/s.
        largest_v_min_mps: f64,
        /// The smallest `v_max` of the vehicles, m/s.
        smallest_v_max_mps: f64,
    },
    /// The best candidate has no finite forming time (no usable path for some vehicle).
    NoFormationTime,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::NoPath { vehicle, slot } => {
                write!(f, "{vehicle}: no word of the word set reaches slot {slot}")
            }
            Violation::ArrivalWindow {
                vehicle,
                earliest_s,
                latest_s,
                formation_time_s,
            } => write!(
                f,
                "{vehicle}: cannot arrive at T = {formation_time_s:.2} s within its speed limits \
                 (arrival window {earliest_s:.2}..{latest_s:.2} s)"
            ),
            Violation::Separation {
                pair,
                time_s,
                distance_m,
                lower_bound_m,
                d_min_m,
            } => write!(
                f,
                "separation between {} and {} at t = {time_s:.2} s: {distance_m:.2} m (proven \
                 at least {lower_bound_m:.3} m) is below d_min {d_min_m} m",
                pair[0], pair[1]
            ),
            Violation::SpeedProfile { vehicle, reason } => {
                write!(f, "{vehicle}: no speed profile: {reason}")
            }
            Violation::NoFormationSpeed {
                largest_v_min_mps,
                smallest_v_max_mps,
            } => write!(
                f,
                "the vehicles have no common formation speed (largest v_min \
                 {largest_v_min_mps} m/s is above smallest v_max {smallest_v_max_mps} m/s)"
            ),
            Violation::NoFormationTime => {
                write!(f, "the best candidate has no finite forming time")
            }
        }
    }
}

/// A vehicle's planned path, tagged by its family (`"family": "dubins"`): the one path type of
/// every path family ([`crate::path_family`]) that the objective, the separation, the arrival
/// windows, the speed profiles, the plan file, its check, the simulator and the mission export
/// work with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "family", rename_all = "snake_case")]
#[non_exhaustive]
pub enum PlannedPath {
    /// A Dubins path: start pose, radius, word and the three segment lengths.
    Dubins(DubinsPath),
    /// A Dubins path lengthened to an exact length by a trombone or a loiter circle at the
    /// vehicle's minimum radius ([`crate::elongation`]): `base` (the Dubins path) and
    /// `extension`.
    ElongatedDubins(ElongatedPath),
    /// A continuous-curvature path ([`crate::cc_steer`]): start pose, radius, the largest
    /// sharpness `sharpness_max_per_m2` it was planned with, word, and its segments (straights,
    /// arcs and clothoid transitions, each with its start pose and end curvatures).
    Clothoid(CcPath),
}

impl PlannedPath {
    /// The Dubins path, when the path is one.
    pub fn as_dubins(&self) -> Option<&DubinsPath> {
        match self {
            PlannedPath::Dubins(p) => Some(p),
            _ => None,
        }
    }

    /// The Dubins path the path is made of: the path itself, or the base of an elongated path
    /// (`None` for other families).
    pub fn base_dubins(&self) -> Option<&DubinsPath> {
        match self {
            PlannedPath::Dubins(p) => Some(p),
            PlannedPath::ElongatedDubins(p) => Some(&p.base),
            PlannedPath::Clothoid(_) => None,
        }
    }

    /// The path with `extension`: an elongated path when there is an extension and the path is
    /// a Dubins path, the path itself otherwise (only Dubins paths are elongated).
    pub fn with_extension(self, extension: Option<crate::elongation::Extension>) -> Self {
        match (self, extension) {
            (PlannedPath::Dubins(base), Some(e)) => PlannedPath::ElongatedDubins(ElongatedPath {
                base,
                extension: Some(e),
            }),
            (p, _) => p,
        }
    }

    /// The family's name, as the plan file tags it (`dubins`, `elongated_dubins`, `clothoid`).
    pub fn family_name(&self) -> &'static str {
        match self {
            PlannedPath::Dubins(_) => "dubins",
            PlannedPath::ElongatedDubins(_) => "elongated_dubins",
            PlannedPath::Clothoid(_) => "clothoid",
        }
    }

    /// Start pose.
    pub fn start(&self) -> Pose {
        match self {
            PlannedPath::Dubins(p) => p.start,
            PlannedPath::ElongatedDubins(p) => p.base.start,
            PlannedPath::Clothoid(p) => p.start,
        }
    }

    /// Total length, metres.
    #[inline]
    pub fn length(&self) -> f64 {
        match self {
            PlannedPath::Dubins(p) => p.length(),
            PlannedPath::ElongatedDubins(p) => Path::length(p),
            PlannedPath::Clothoid(p) => p.length(),
        }
    }

    /// Pose at arc length `s` (clamped to the path).
    pub fn pose_at(&self, s: f64) -> Pose {
        match self {
            PlannedPath::Dubins(p) => p.pose_at(s),
            PlannedPath::ElongatedDubins(p) => Path::pose_at(p, s),
            PlannedPath::Clothoid(p) => Path::pose_at(p, s),
        }
    }

    /// End pose.
    pub fn end(&self) -> Pose {
        self.pose_at(self.length())
    }

    /// The turning radius the path was planned with (its decision variable), metres: the
    /// Dubins radius, the base's radius of an elongated path, the clothoid path's radius (its
    /// largest curvature is the inverse).
    pub fn radius_m(&self) -> f64 {
        match self {
            PlannedPath::Dubins(p) => p.radius_m,
            PlannedPath::ElongatedDubins(p) => p.base.radius_m,
            PlannedPath::Clothoid(p) => p.radius_m,
        }
    }

    /// The smallest turning radius along the path, metres (infinite for a path of straights).
    pub fn min_radius_m(&self) -> f64 {
        match self {
            PlannedPath::Dubins(p) => p.radius_m,
            PlannedPath::ElongatedDubins(p) => p.min_radius_m(),
            PlannedPath::Clothoid(p) => p.radius_m,
        }
    }

    /// An upper bound of the curvature magnitude along the path, 1/m: the inverse of
    /// [`PlannedPath::min_radius_m`] (for a clothoid path, the inverse of its radius, which its
    /// transitions reach at most).
    pub fn max_curvature_per_m(&self) -> f64 {
        1.0 / self.min_radius_m()
    }

    /// The same path moved by `(dx_m, dy_m)`.
    pub fn translated(&self, dx_m: f64, dy_m: f64) -> Self {
        let mut out = self.clone();
        let shift = |p: &mut Pose| *p = Pose::new(p.x + dx_m, p.y + dy_m, p.heading);
        match &mut out {
            PlannedPath::Dubins(p) => shift(&mut p.start),
            PlannedPath::ElongatedDubins(p) => shift(&mut p.base.start),
            PlannedPath::Clothoid(p) => {
                shift(&mut p.start);
                for seg in &mut p.segments {
                    shift(&mut seg.start);
                }
            }
        }
        out
    }

    /// A short name of the path's shape for tables, e.g. `LSR` (`LSR+trombone` when
    /// elongated, `LSR~cc` for a continuous-curvature path).
    pub fn shape(&self) -> String {
        match self {
            PlannedPath::Dubins(p) => p.word.to_string(),
            PlannedPath::ElongatedDubins(p) => match p.extension {
                None => p.base.word.to_string(),
                Some(e) => format!("{}+{}", p.base.word, e.name()),
            },
            PlannedPath::Clothoid(p) => format!("{}~cc", p.word),
        }
    }
}

impl From<DubinsPath> for PlannedPath {
    fn from(p: DubinsPath) -> Self {
        PlannedPath::Dubins(p)
    }
}

impl From<CcPath> for PlannedPath {
    fn from(p: CcPath) -> Self {
        PlannedPath::Clothoid(p)
    }
}

impl Path for PlannedPath {
    fn length(&self) -> f64 {
        PlannedPath::length(self)
    }

    fn pose_at(&self, s: f64) -> Pose {
        PlannedPath::pose_at(self, s)
    }

    fn curvature_at(&self, s: f64) -> f64 {
        match self {
            PlannedPath::Dubins(p) => Path::curvature_at(p, s),
            PlannedPath::ElongatedDubins(p) => Path::curvature_at(p, s),
            PlannedPath::Clothoid(p) => Path::curvature_at(p, s),
        }
    }

    fn segments(&self) -> Vec<Segment> {
        match self {
            PlannedPath::Dubins(p) => Path::segments(p),
            PlannedPath::ElongatedDubins(p) => Path::segments(p),
            PlannedPath::Clothoid(p) => Path::segments(p),
        }
    }
}

/// The plan of one vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehiclePlan {
    /// Vehicle id.
    pub id: String,
    /// Index of the slot it takes in the target formation, 0-based (slot 0 is the formation's
    /// first; the command line's tables print it 1-based).
    pub slot: usize,
    /// The slot pose it reaches at the formation time.
    pub slot_pose: Pose,
    /// Constant speed `length / T` (the paper's model; the mean speed under profiles), m/s.
    pub speed_mps: f64,
    /// Earliest and latest arrival the path allows within the envelope, seconds.
    pub arrival_window_s: [f64; 2],
    /// The path itself.
    pub path: PlannedPath,
    /// The speed profile, when the plan uses the profile speed model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<SpeedProfile>,
}

impl VehiclePlan {
    /// Path length, metres.
    pub fn length_m(&self) -> f64 {
        self.path.length()
    }

    /// Arc length flown at time `t` seconds (clamped to the path).
    pub fn arc_length_at_time(&self, t: f64) -> f64 {
        match &self.profile {
            Some(p) => p.arc_length_at_time(t),
            None => (self.speed_mps * t.max(0.0)).min(self.length_m()),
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

/// Whether `x` is zero (serde's skip of a zero reserve).
fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// The problem a plan solves, echoed in the plan file: enough to re-check the plan
/// ([`crate::plan_check`]) and to fly it with each vehicle's own limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProblemEcho {
    /// The vehicles, in the order of [`Plan::vehicles`]: ids, start poses and limits.
    pub vehicles: Vec<Vehicle>,
    /// Minimum separation between any two vehicles at any time, metres (docs/model.md (5)).
    pub d_min_m: f64,
    /// The Dubins words the planner chose from.
    pub words: WordSet,
    /// The slot assignment rule.
    pub assignment: SlotAssignment,
    /// The speed model.
    pub speed_model: SpeedModel,
    /// The formation speed option of the profile model, m/s, when the problem set it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub formation_speed_mps: Option<f64>,
    /// The airspeed reserve the constant speeds were planned with, m/s
    /// ([`crate::problem::PlannerOptions::speed_reserve_mps`]; 0, and left out, by default).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub speed_reserve_mps: f64,
    /// Per vehicle the bounds `[r_min, rho_max]` of its turning radius, metres.
    pub radius_bounds_m: Vec<[f64; 2]>,
    /// The steady uniform wind the plan is made for (docs/model.md (23)-(25)): the paths are
    /// in the air frame, and a vehicle is over the ground at its path's pose plus `W t`, so
    /// each path ends on its slot's air-frame target `G - W T`. Calm (and left out of the
    /// file) for a calm-air plan.
    #[serde(default, skip_serializing_if = "Wind::is_calm")]
    pub wind: Wind,
    /// The path family the plan is made with, and its parameters (the roll-rate limit of the
    /// clothoid family, `{"family": "clothoid", "roll_rate_deg_s": 10.0}`); Dubins (and left out
    /// of the file) by default.
    #[serde(default, skip_serializing_if = "PathFamily::is_dubins")]
    pub path_family: PathFamily,
    /// The target formation as a scenario names it (`type` and its parameters); a plan made
    /// from given slots without a formation holds `{"type": "given_slots"}`.
    pub formation: serde_json::Value,
}

impl ProblemEcho {
    /// The echo of `problem`.
    pub fn of(problem: &Problem) -> Self {
        let radius_bounds_m = (0..problem.vehicles.len())
            .map(|i| {
                [
                    problem.vehicles[i].r_min_m,
                    crate::objective::rho_max_m(problem, i),
                ]
            })
            .collect();
        ProblemEcho {
            vehicles: problem.vehicles.clone(),
            d_min_m: problem.options.d_min_m,
            words: problem.options.words,
            assignment: problem.options.assignment,
            speed_model: problem.options.speed_model,
            formation_speed_mps: problem.options.formation_speed_mps,
            speed_reserve_mps: problem.options.speed_reserve_mps,
            radius_bounds_m,
            wind: problem.options.wind,
            path_family: problem.options.path_family,
            formation: serde_json::to_value(&problem.target)
                .unwrap_or_else(|e| serde_json::json!({ "type": "unknown", "error": e.to_string() })),
        }
    }

    /// The echo of a constant-speed problem with given slots and no formation: all words,
    /// fixed assignment, the radius bounds given.
    pub fn given_slots(vehicles: &[Vehicle], d_min_m: f64, radius_bounds_m: Vec<[f64; 2]>) -> Self {
        ProblemEcho {
            vehicles: vehicles.to_vec(),
            d_min_m,
            words: WordSet::ALL,
            assignment: SlotAssignment::Fixed,
            speed_model: SpeedModel::Constant,
            formation_speed_mps: None,
            speed_reserve_mps: 0.0,
            radius_bounds_m,
            wind: Wind::CALM,
            path_family: PathFamily::Dubins,
            formation: serde_json::json!({ "type": "given_slots" }),
        }
    }
}

/// One named decision variable of the plan, after the radius repair: a placement variable of
/// the formation (`theta_o1`, `x`, ...), or the turning radius of a vehicle
/// (`radius_m[uav1]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DecisionVariable {
    /// Name, e.g. `theta_o1` or `radius_m[uav1]`.
    pub name: String,
    /// Unit, e.g. `rad` or `m`.
    pub unit: String,
    /// Value.
    pub value: f64,
    /// Whether the user fixed the value (a pinned placement variable, not searched).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub pinned: bool,
}

impl DecisionVariable {
    /// The name of vehicle `id`'s turning radius.
    pub fn radius_name(id: &str) -> String {
        format!("radius_m[{id}]")
    }

    /// The named decision variables of a placement (pinned values included) and the radii of
    /// the vehicles' paths.
    pub fn of(variables: &[PlacementVariable], placement: &[f64], radii: &[(String, f64)]) -> Vec<Self> {
        let mut out: Vec<Self> = variables
            .iter()
            .zip(placement)
            .map(|(v, &value)| DecisionVariable {
                name: v.name.clone(),
                unit: v.unit.clone(),
                value,
                pinned: v.pinned.is_some(),
            })
            .collect();
        out.extend(radii.iter().map(|(id, r)| DecisionVariable {
            name: Self::radius_name(id),
            unit: "m".into(),
            value: *r,
            pinned: false,
        }));
        out
    }
}

/// What the optimiser reported (the unnamed decision vector it searched is in
/// [`Plan::decision_variables`], named and after the repair).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizerReport {
    /// Name of the optimiser.
    pub optimizer: String,
    /// The fitness of its best point.
    pub best: Fitness,
    /// Objective evaluations spent.
    pub evaluations: usize,
    /// Iterations done.
    pub iterations: usize,
    /// Wall time of the run, seconds.
    pub wall_time_s: f64,
    /// Whether the run was stopped before its budget (Ctrl-C): the plan is the best so far.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub interrupted: bool,
}

impl OptimizerReport {
    /// The report of an optimiser run.
    pub fn of(r: &OptimizationResult) -> Self {
        OptimizerReport {
            optimizer: r.optimizer.clone(),
            best: r.best,
            evaluations: r.evaluations,
            iterations: r.iterations,
            wall_time_s: r.wall_time_s,
            interrupted: r.interrupted,
        }
    }

    /// The report of a plan made without an optimiser (`name` says how, e.g. `hand-built`).
    pub fn none(name: &str, best: Fitness) -> Self {
        OptimizerReport {
            optimizer: name.into(),
            best,
            evaluations: 0,
            iterations: 0,
            wall_time_s: 0.0,
            interrupted: false,
        }
    }
}

/// Everything a plan is made of except what [`Plan::new`] derives (the schema version,
/// `success` and the separation verdict).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanParts {
    /// The forming time T, seconds (docs/model.md (6)).
    pub formation_time_s: f64,
    /// The closest approach over `[0, T]` (`None` for a single vehicle).
    pub min_separation: Option<MinSeparation>,
    /// The problem echo.
    pub problem: ProblemEcho,
    /// The named decision variables after the repair.
    pub decision_variables: Vec<DecisionVariable>,
    /// Per-vehicle plans, in the order of the problem's vehicles.
    pub vehicles: Vec<VehiclePlan>,
    /// Violations other than separation (which [`Plan::new`] derives).
    pub violations: Vec<Violation>,
    /// Separation the search demanded beyond `d_min`, metres.
    pub separation_margin_m: f64,
    /// The optimiser's lower bound of the forming time, with the gap of this plan's T to it.
    pub lower_bound: Option<LowerBound>,
    /// What the optimiser reported.
    pub optimizer: OptimizerReport,
    /// The seed used.
    pub seed: u64,
}

/// A complete plan: what `reform plan --json` writes (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// The plan file's schema version, [`PLAN_SCHEMA_VERSION`] for plans made here.
    pub schema_version: u32,
    /// Whether the plan meets every constraint: in the file for readers, always
    /// `violations.is_empty()` for a plan made by [`Plan::new`] (read it with
    /// [`Plan::success`]; [`crate::plan_check`] refuses a file where the two disagree).
    success: bool,
    /// What the plan violates; empty when it meets every constraint.
    violations: Vec<Violation>,
    /// The forming time T, seconds (docs/model.md (6)).
    pub formation_time_s: f64,
    /// The closest approach over `[0, T]` (`None` for a single vehicle).
    pub min_separation: Option<MinSeparation>,
    /// The problem the plan solves.
    pub problem: ProblemEcho,
    /// The named decision variables (placement, then one radius per vehicle), after the
    /// radius repair.
    pub decision_variables: Vec<DecisionVariable>,
    /// Per-vehicle plans, in the order of the problem's vehicles.
    pub vehicles: Vec<VehiclePlan>,
    /// Separation the search demanded beyond `d_min`, metres: 0, except under the profile
    /// speed model when the vehicles flying their profiles came closer than `d_min` and the
    /// planner searched again with this margin ([`crate::planner::Planner::plan`]).
    #[serde(default)]
    pub separation_margin_m: f64,
    /// A lower bound of the forming time over the whole search, when the optimiser gives
    /// one, with its kind (proven or heuristic) and the gap of this plan's T to it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower_bound: Option<LowerBound>,
    /// What the optimiser reported.
    pub optimizer: OptimizerReport,
    /// The seed used.
    pub seed: u64,
}

impl Plan {
    /// The one way to make a plan: `success` is derived from the violations, and a
    /// [`Violation::Separation`] is added when the certified lower bound of the minimum
    /// separation is below `d_min` (any separation violation in `parts` is replaced by it).
    pub fn new(parts: PlanParts) -> Self {
        let PlanParts {
            formation_time_s,
            min_separation,
            problem,
            decision_variables,
            vehicles,
            mut violations,
            separation_margin_m,
            lower_bound,
            optimizer,
            seed,
        } = parts;
        violations.retain(|v| !matches!(v, Violation::Separation { .. }));
        if let Some(s) = min_separation {
            let d_min_m = problem.d_min_m;
            // A NaN bound is a violation too.
            if s.lower_bound_m.is_nan() || s.lower_bound_m < d_min_m {
                let id = |k: usize| vehicles.get(k).map_or_else(|| format!("#{k}"), |v| v.id.clone());
                violations.push(Violation::Separation {
                    pair: [id(s.pair[0]), id(s.pair[1])],
                    time_s: s.time_s,
                    distance_m: s.distance_m,
                    lower_bound_m: s.lower_bound_m,
                    d_min_m,
                });
            }
        }
        Plan {
            schema_version: PLAN_SCHEMA_VERSION,
            success: violations.is_empty(),
            violations,
            formation_time_s,
            min_separation,
            problem,
            decision_variables,
            vehicles,
            separation_margin_m,
            lower_bound,
            optimizer,
            seed,
        }
    }

    /// The plan's parts, to change some and make a new plan with [`Plan::new`].
    pub fn into_parts(self) -> PlanParts {
        PlanParts {
            formation_time_s: self.formation_time_s,
            min_separation: self.min_separation,
            problem: self.problem,
            decision_variables: self.decision_variables,
            vehicles: self.vehicles,
            violations: self.violations,
            separation_margin_m: self.separation_margin_m,
            lower_bound: self.lower_bound,
            optimizer: self.optimizer,
            seed: self.seed,
        }
    }

    /// Whether the plan meets every constraint: no violations.
    pub fn success(&self) -> bool {
        self.violations.is_empty()
    }

    /// The `success` field as the file gave it (equal to [`Plan::success`] for a plan made
    /// by [`Plan::new`]).
    pub fn stored_success(&self) -> bool {
        self.success
    }

    /// What the plan violates; empty when it meets every constraint.
    pub fn violations(&self) -> &[Violation] {
        &self.violations
    }

    /// The minimum separation distance, metres (infinite for a single vehicle).
    pub fn min_separation_m(&self) -> f64 {
        self.min_separation.map_or(f64::INFINITY, |s| s.distance_m)
    }

    /// The steady uniform wind the plan is made for ([`ProblemEcho::wind`]; calm for a
    /// calm-air plan).
    pub fn wind(&self) -> Wind {
        self.problem.wind
    }

    /// Ground pose of vehicle `i` at time `t` seconds: its planned (air-frame) pose plus the
    /// wind's drift, docs/model.md (23); the planned pose itself in calm air. `None` for an index
    /// beyond the vehicles.
    pub fn ground_pose_at_time(&self, i: usize, t: f64) -> Option<Pose> {
        let v = self.vehicles.get(i)?;
        Some(self.problem.wind.ground_pose(v.pose_at_time(t), t.max(0.0)))
    }

    /// The value of the decision variable `name`, when the plan has it.
    pub fn decision_variable(&self, name: &str) -> Option<f64> {
        self.decision_variables
            .iter()
            .find(|d| d.name == name)
            .map(|d| d.value)
    }
}
