//! Scenario files: the vehicles, the target formation, the planner options, the optimiser and
//! the seed of one reconfiguration, in TOML or in the same structure as JSON.
//!
//! [`ScenarioFile`] is the file as written (headings in degrees, every optional field kept as
//! given); [`Scenario`] is what the planner takes: a validated [`Problem`] (the vehicles of
//! docs/model.md (1)-(2), the target formation of docs/model.md (8)-(9) or any other [`Formation`], and
//! the options of docs/model.md (5), (13)), plus the optimiser, its budget and the seed.
//!
//! # Layout and defaults (the one place where they are written down)
//!
//! ```toml
//! seed = 7                   # optional; default DEFAULT_SEED (= planner::DEFAULT_SEED, 7)
//! [planner]                  # optional table, every key optional
//! d_min_m = 40.0             # default 40 m (problem::DEFAULT_D_MIN_M, the paper's simulation)
//! words = "all"              # "all" (default), "csc" or a list such as ["LSL", "RSR"]
//! assignment = "fixed"       # "fixed" (default: vehicle i takes slot i) or "optimal"
//! rho_max_m = 600.0          # default: none (the planner chooses)
//! speed_model = "constant"   # "constant" (default) or "profile"
//! speed_reserve_mps = 1.0    # constant model: airspeed kept at both ends of the envelope
//!                            # for the time keeping against gusts; default 0
//! formation_speed_mps = 17.5 # profile model: speed at the slots; default the midpoint of
//!                            # the speed range common to all vehicles
//! path = "dubins"            # path family: "dubins" (default) or "clothoid" (continuous
//!                            # curvature, docs/paths.md)
//! roll_rate_deg_s = 10.0     # clothoid only: roll-rate limit; default 10 deg/s
//!                            # (path_family::DEFAULT_ROLL_RATE_DEG_S)
//! elongation = "fallback"    # default; or "fixed_speed": radii only, but for v_min = v_max
//!                            # (the paper's model; docs/model.md (13b))
//! [optimizer]                # optional; default: none (the planner chooses). typetag:
//! type = "pso"               # `type` names the optimiser, the other keys are its settings
//! [budget]                   # optional; default: none (the planner chooses)
//! iterations = 200           # or evaluations = 6000
//! [[vehicles]]               # one table per vehicle, at least one
//! id = "uav1"                # required, unique, not empty
//! x_m = 0.0                  # required: start east, metres
//! y_m = 0.0                  # required: start north, metres
//! heading_deg = 0.0          # required: start heading, degrees counter-clockwise from east
//! v_min_mps = 15.0           # required
//! v_max_mps = 20.0           # required, >= v_min_mps
//! r_min_m = 150.0            # minimum turning radius; or bank_max_deg (below)
//! bank_max_deg = 30.0        # bank limit; R_min = v_max^2 / (g tan phi_max), docs/model.md (2)
//! speed_mps = 18.0           # optional current speed; default none
//! accel_max_mps2 = 1.0       # optional; default vehicle::DEFAULT_ACCEL_MAX_MPS2 = 1 m/s^2
//! [wind]                     # optional: a steady uniform wind to plan for (docs/model.md (23)-(25))
//! speed_mps = 5.0            # required in the table: mean speed, m/s, >= 0
//! from_deg = 180.0           # required in the table: where it comes FROM, degrees
//!                            # counter-clockwise from east (as `reform simulate --wind`)
//! [simulation]               # optional: pass thresholds of `reform simulate`
//! cross_track_max_m = 2.0    # default 2 m (the paper's path-following result)
//! arrival_spread_max_s = 1.0 # default 1 s
//! [formation]                # required; typetag: `type` names the formation
//! type = "circle"
//! centre_x_m = 300.0
//! centre_y_m = 300.0
//! radius_m = 200.0
//! direction = "anticlockwise"
//! ```
//!
//! A vehicle needs `r_min_m` or `bank_max_deg`. With both, the larger radius holds (the vehicle
//! must satisfy both limits); the bank limit is kept for the speed-profile model either way.
//!
//! Every error names the field by its path in the file and the bad value
//! (`vehicles[2].v_min_mps: 25 is above v_max_mps 20`); syntax and type errors also give the
//! line and column (TOML) or line and column (JSON). Nothing here panics on bad input.

use crate::error::ScenarioError;
use reform_core::dubins::WordSet;
use reform_core::formation::Formation;
use reform_core::limits::{
    self, MAX_ACCEL_MPS2, MAX_ANGLE_DEG, MAX_LENGTH_M, MAX_SPEED_MPS, MAX_TIME_S, MAX_VEHICLES,
    MIN_ACCEL_MPS2, MIN_SPEED_MPS, MIN_TURN_RADIUS_M,
};
use reform_core::optimizer::{Budget, Optimizer};
use reform_core::path_family::{PathFamily, DEFAULT_ROLL_RATE_DEG_S};
use reform_core::planner::Planner;
use reform_core::problem::{Elongation, PlannerOptions, Problem, SlotAssignment, SpeedModel};
use reform_core::vehicle::{Vehicle, DEFAULT_ACCEL_MAX_MPS2};
use reform_core::wind::Wind;
use reform_core::{CoreError, Pose};
use serde::{Deserialize, Serialize};

/// Seed used when a scenario gives none: the planner's own default, so that a file without a
/// seed plans like `reform plan` without one.
pub const DEFAULT_SEED: u64 = reform_core::planner::DEFAULT_SEED;

/// The `[planner]` table: every key optional, defaults as in [`PlannerOptions::default`].
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerSection {
    /// Safety distance, metres (docs/model.md (5)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub d_min_m: Option<f64>,
    /// Dubins words.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub words: Option<WordSet>,
    /// Slot assignment rule.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub assignment: Option<SlotAssignment>,
    /// Upper bound of each turning radius, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rho_max_m: Option<f64>,
    /// Speed model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_model: Option<SpeedModel>,
    /// Speed at the slots under the profile model, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub formation_speed_mps: Option<f64>,
    /// Airspeed reserve at both ends of the envelope, m/s (constant speed model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_reserve_mps: Option<f64>,
    /// Path family: `"dubins"` (default) or `"clothoid"` ([`reform_core::path_family`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<PathName>,
    /// Roll-rate limit of the clothoid family, degrees per second (default
    /// [`DEFAULT_ROLL_RATE_DEG_S`]); only with `path = "clothoid"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roll_rate_deg_s: Option<f64>,
    /// Which vehicles may fly an elongated path: `"fallback"` (default: any vehicle whose
    /// radius cannot bring it to T) or `"fixed_speed"` (only `v_min = v_max`, the paper's
    /// model otherwise) ([`Elongation`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elongation: Option<Elongation>,
}

/// The names of the path families in a scenario's `[planner] path`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PathName {
    /// Dubins paths (the default).
    Dubins,
    /// Continuous-curvature paths within the roll-rate limit `roll_rate_deg_s`.
    Clothoid,
}

impl PlannerSection {
    /// The planner options, with the defaults of [`PlannerOptions::default`] for every key
    /// left out.
    pub fn to_options(&self) -> PlannerOptions {
        let d = PlannerOptions::default();
        PlannerOptions {
            d_min_m: self.d_min_m.unwrap_or(d.d_min_m),
            words: self.words.unwrap_or(d.words),
            assignment: self.assignment.unwrap_or(d.assignment),
            rho_max_m: self.rho_max_m.or(d.rho_max_m),
            speed_model: self.speed_model.unwrap_or(d.speed_model),
            formation_speed_mps: self.formation_speed_mps.or(d.formation_speed_mps),
            wind: d.wind,
            speed_reserve_mps: self.speed_reserve_mps.unwrap_or(d.speed_reserve_mps),
            path_family: match self.path {
                None | Some(PathName::Dubins) => d.path_family,
                Some(PathName::Clothoid) => PathFamily::Clothoid {
                    roll_rate_deg_s: self.roll_rate_deg_s.unwrap_or(DEFAULT_ROLL_RATE_DEG_S),
                },
            },
            elongation: self.elongation.unwrap_or(d.elongation),
        }
    }

    /// Checks the keys that only make sense together: `roll_rate_deg_s` needs
    /// `path = "clothoid"`.
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] naming `planner.roll_rate_deg_s` and its value.
    pub fn validate(&self) -> Result<(), CoreError> {
        if let (Some(rate), false) = (self.roll_rate_deg_s, self.path == Some(PathName::Clothoid)) {
            return Err(CoreError::invalid(
                "planner.roll_rate_deg_s",
                rate,
                "applies to path = \"clothoid\" only (the Dubins family has no roll-rate limit)",
            ));
        }
        Ok(())
    }
}

/// The `[wind]` table: a steady uniform wind the plan is made for (docs/model.md (23)-(25)),
/// in the convention of `reform simulate --wind SPEED_MPS,FROM_DEG`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindSection {
    /// Wind speed, m/s.
    pub speed_mps: f64,
    /// The direction the wind comes from, degrees counter-clockwise from east.
    pub from_deg: f64,
}

impl WindSection {
    /// The wind, checked: a speed in `[0, MAX_SPEED_MPS]` (0 is calm air), a direction within
    /// [`MAX_ANGLE_DEG`].
    ///
    /// # Errors
    /// [`CoreError`] naming `wind.speed_mps` or `wind.from_deg` and the value.
    pub fn to_wind(&self) -> Result<Wind, CoreError> {
        limits::check_magnitude("wind.speed_mps", self.speed_mps, MAX_SPEED_MPS, "m/s")?;
        limits::check_magnitude("wind.from_deg", self.from_deg, MAX_ANGLE_DEG, "deg")?;
        Wind::from_speed_and_direction(self.speed_mps, self.from_deg.to_radians())
    }
}

/// One `[[vehicles]]` table as written in the file (heading and bank in degrees).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Identifier, unique in the scenario.
    pub id: String,
    /// Start east, metres.
    pub x_m: f64,
    /// Start north, metres.
    pub y_m: f64,
    /// Start heading, degrees counter-clockwise from east.
    pub heading_deg: f64,
    /// Minimum speed, m/s.
    pub v_min_mps: f64,
    /// Maximum speed, m/s.
    pub v_max_mps: f64,
    /// Minimum turning radius, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r_min_m: Option<f64>,
    /// Bank-angle limit, degrees (docs/model.md (2)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bank_max_deg: Option<f64>,
    /// Current speed, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_mps: Option<f64>,
    /// Longitudinal acceleration limit, m/s^2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub accel_max_mps2: Option<f64>,
}

impl VehicleSpec {
    /// The vehicle in code units, checked against the limits of [`reform_core::limits`];
    /// `field` is its path in the file (`vehicles[2]`).
    ///
    /// # Errors
    /// [`CoreError`] naming `{field}.<key>` and the bad value: a number that is not finite or
    /// beyond its limit, `v_min_mps > v_max_mps`, an empty id, no turning limit at all, a bank
    /// limit outside (0, 90) degrees.
    pub fn to_vehicle(&self, field: &str) -> Result<Vehicle, CoreError> {
        if self.id.trim().is_empty() {
            return Err(CoreError::invalid(
                format!("{field}.id"),
                format!("{:?}", self.id),
                "must not be empty",
            ));
        }
        limits::check_position(format!("{field}.x_m"), self.x_m)?;
        limits::check_position(format!("{field}.y_m"), self.y_m)?;
        limits::check_magnitude(
            format!("{field}.heading_deg"),
            self.heading_deg,
            MAX_ANGLE_DEG,
            "deg",
        )?;
        let speed = |key: &str, v: f64| {
            limits::check_range(format!("{field}.{key}"), v, MIN_SPEED_MPS, MAX_SPEED_MPS, "m/s")
        };
        speed("v_min_mps", self.v_min_mps)?;
        speed("v_max_mps", self.v_max_mps)?;
        if self.v_min_mps > self.v_max_mps {
            return Err(CoreError::invalid(
                format!("{field}.v_min_mps"),
                self.v_min_mps,
                format!("is above v_max_mps {}", self.v_max_mps),
            ));
        }
        let radius = |key: &str, r: f64| {
            limits::check_range(format!("{field}.{key}"), r, MIN_TURN_RADIUS_M, MAX_LENGTH_M, "m")
        };
        if let Some(r) = self.r_min_m {
            radius("r_min_m", r)?;
        }
        let bank_max_rad = match self.bank_max_deg {
            Some(b) => {
                CoreError::check_positive(format!("{field}.bank_max_deg"), b)?;
                if b >= 90.0 {
                    return Err(CoreError::invalid(
                        format!("{field}.bank_max_deg"),
                        b,
                        "must be below 90 degrees",
                    ));
                }
                Some(b.to_radians())
            }
            None => None,
        };
        let from_bank = bank_max_rad.map(|b| Vehicle::r_min_from_bank(self.v_max_mps, b));
        if let (Some(rb), Some(b)) = (from_bank, self.bank_max_deg) {
            // The radius the bank limit gives at v_max must itself be a radius of the model.
            radius("bank_max_deg", rb).map_err(|_| {
                CoreError::invalid(
                    format!("{field}.bank_max_deg"),
                    b,
                    format!(
                        "gives a minimum turning radius of {rb:e} m at v_max_mps {} (docs/model.md (2)), \
                         outside the allowed range [{MIN_TURN_RADIUS_M}, {MAX_LENGTH_M}] m",
                        self.v_max_mps
                    ),
                )
            })?;
        }
        let r_min_m = match (self.r_min_m, from_bank) {
            (Some(r), Some(rb)) => r.max(rb),
            (Some(r), None) => r,
            (None, Some(rb)) => rb,
            (None, None) => {
                return Err(CoreError::invalid(
                    format!("{field}.r_min_m"),
                    "none",
                    "is missing: give r_min_m or bank_max_deg",
                ))
            }
        };
        if let Some(v) = self.speed_mps {
            limits::check_range(format!("{field}.speed_mps"), v, 0.0, MAX_SPEED_MPS, "m/s")?;
        }
        if let Some(a) = self.accel_max_mps2 {
            limits::check_range(
                format!("{field}.accel_max_mps2"),
                a,
                MIN_ACCEL_MPS2,
                MAX_ACCEL_MPS2,
                "m/s^2",
            )?;
        }
        let vehicle = Vehicle {
            id: self.id.clone(),
            start: Pose::new(self.x_m, self.y_m, self.heading_deg.to_radians()),
            speed_mps: self.speed_mps,
            v_min_mps: self.v_min_mps,
            v_max_mps: self.v_max_mps,
            r_min_m,
            bank_max_rad,
            accel_max_mps2: self.accel_max_mps2.unwrap_or(DEFAULT_ACCEL_MAX_MPS2),
        };
        vehicle.validate(field)?;
        Ok(vehicle)
    }
}

/// A scenario file as written: see the [module documentation](self) for the layout and the
/// defaults.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Seed of every random choice; default [`DEFAULT_SEED`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Planner options.
    #[serde(default)]
    pub planner: PlannerSection,
    /// The optimiser and its settings (typetag, `type = "..."`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimizer: Option<Box<dyn Optimizer>>,
    /// The optimiser's budget.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub budget: Option<Budget>,
    /// The vehicles, in order.
    pub vehicles: Vec<VehicleSpec>,
    /// A steady uniform wind to plan for; calm when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind: Option<WindSection>,
    /// Pass thresholds of a simulated flight of the plan.
    #[serde(default, skip_serializing_if = "SimulationSection::is_default")]
    pub simulation: SimulationSection,
    /// The target formation (typetag, `type = "..."`).
    pub formation: Box<dyn Formation>,
}

/// The `[simulation]` table: what a simulated flight of the plan must achieve to pass (the
/// separation threshold is the planner's `d_min_m`). `None` leaves the simulator's default.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSection {
    /// Largest allowed cross-track error after capture, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cross_track_max_m: Option<f64>,
    /// Largest allowed spread between the earliest and latest arrival, seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arrival_spread_max_s: Option<f64>,
}

impl SimulationSection {
    fn is_default(&self) -> bool {
        *self == SimulationSection::default()
    }

    /// Checks that every given threshold is finite, positive and within its limit
    /// ([`limits::MAX_LENGTH_M`], [`MAX_TIME_S`]).
    ///
    /// # Errors
    /// [`CoreError`] naming `simulation.<field>` and its value.
    pub fn validate(&self) -> Result<(), CoreError> {
        if let Some(v) = self.cross_track_max_m {
            limits::check_length("simulation.cross_track_max_m", v)?;
        }
        if let Some(v) = self.arrival_spread_max_s {
            limits::check_range("simulation.arrival_spread_max_s", v, 0.0, MAX_TIME_S, "s")?;
        }
        Ok(())
    }
}

/// Line and column (1-based, column in characters) of byte offset `offset` of `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

/// The path that serde_path_to_error reports, with `.` for the document itself.
pub(crate) fn path_text(path: &serde_path_to_error::Path) -> String {
    let p = path.to_string();
    if p.is_empty() {
        ".".into()
    } else {
        p
    }
}

fn toml_error(text: &str, field: String, e: &toml::de::Error) -> ScenarioError {
    let mut offset = e.span().map(|span| span.start);
    // An error from inside a typetag'd table (the formation, the optimiser) passes through
    // erased-serde, which keeps the path but not the span: the span is the whole table's. The
    // key's own line is the first `key =` line from there on.
    if let (Some(start), Some(key)) = (offset, last_key(&field)) {
        if text[start..].starts_with('[') {
            offset = find_key_value(text, start, key).or(offset);
        }
    }
    let (line, column) = match offset {
        Some(o) => {
            let (l, c) = line_column(text, o);
            (Some(l), Some(c))
        }
        None => (None, None),
    };
    // erased-serde flattens the inner error to text and appends "in `key`" lines; the path
    // already says where.
    let message = e.message().split("\n\n").next().unwrap_or("").trim();
    ScenarioError::Parse {
        field,
        line,
        column,
        message: message.to_string(),
    }
}

/// The last key of a field path (`radius_m` of `formation.radius_m`, `x_range_m` of
/// `formation.placement.x_range_m[1]`).
fn last_key(field: &str) -> Option<&str> {
    let key = field.rsplit('.').next()?;
    let key = key.split('[').next()?;
    (!key.is_empty() && field.contains('.')).then_some(key)
}

/// Byte offset of the value of the first line `key = value` at or after `start`.
fn find_key_value(text: &str, start: usize, key: &str) -> Option<usize> {
    let mut line_start = start;
    for line in text[start..].split_inclusive('\n') {
        let trimmed = line.trim_start();
        if let Some(rest) = trimmed.strip_prefix(key) {
            if let Some(value) = rest.trim_start().strip_prefix('=') {
                let indent = line.len() - trimmed.len();
                let value_at = indent + key.len() + (rest.len() - value.len());
                let value_at = value_at + (value.len() - value.trim_start().len());
                return Some(line_start + value_at);
            }
        }
        line_start += line.len();
    }
    None
}

pub(crate) fn json_error(field: String, e: &serde_json::Error) -> ScenarioError {
    let known = e.line() > 0;
    // serde_json appends " at line L column C" to its message; the location has its own fields.
    let message = e.to_string();
    let message = match message.rfind(" at line ") {
        Some(i) if known => message[..i].to_string(),
        _ => message,
    };
    ScenarioError::Parse {
        field,
        line: known.then(|| e.line()),
        column: known.then(|| e.column()),
        message,
    }
}

impl ScenarioFile {
    /// Parses a TOML scenario (no validation beyond types; see [`ScenarioFile::into_scenario`]).
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] with the field path, the line and column and the parser's message
    /// (syntax error, wrong type, missing field, unknown key, unknown formation or optimiser
    /// type).
    pub fn from_toml_str(text: &str) -> Result<Self, ScenarioError> {
        let de = toml::Deserializer::parse(text).map_err(|e| toml_error(text, ".".into(), &e))?;
        serde_path_to_error::deserialize(de).map_err(|e| {
            let field = path_text(e.path());
            toml_error(text, field, e.inner())
        })
    }

    /// Parses a JSON scenario of the same structure as the TOML one.
    ///
    /// # Errors
    /// As [`ScenarioFile::from_toml_str`].
    pub fn from_json_str(text: &str) -> Result<Self, ScenarioError> {
        let mut de = serde_json::Deserializer::from_str(text);
        let file: Self = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let field = path_text(e.path());
            json_error(field, e.inner())
        })?;
        de.end().map_err(|e| json_error(".".into(), &e))?;
        Ok(file)
    }

    /// Writes the scenario as TOML.
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] when a value has no TOML form.
    pub fn to_toml_string(&self) -> Result<String, ScenarioError> {
        toml::to_string(self).map_err(|e| CoreError::invalid("scenario", "toml", e.to_string()).into())
    }

    /// Writes the scenario as pretty JSON.
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] when a value has no JSON form (a NaN).
    pub fn to_json_string(&self) -> Result<String, ScenarioError> {
        serde_json::to_string_pretty(self)
            .map_err(|e| CoreError::invalid("scenario", "json", e.to_string()).into())
    }

    /// Converts and validates: vehicles in code units, defaults filled in, the problem checked
    /// as the planner checks it ([`Planner::validate`]: at least one and at most
    /// [`MAX_VEHICLES`] vehicles, unique ids, every number within [`reform_core::limits`],
    /// the options, the formation holds the vehicles), and the optimiser's settings and budget
    /// ([`reform_core::optimizer::Minimizer::validate`]). `reform check` and `reform plan` run
    /// exactly this.
    ///
    /// # Errors
    /// [`CoreError`] naming the first bad field (`vehicles[2].v_min_mps`, `formation.radius_m`,
    /// `planner.d_min_m`, ...) and its value.
    pub fn into_scenario(self) -> Result<Scenario, ScenarioError> {
        // Counted before anything is converted, so that a file of a million vehicles is
        // refused before a million are built.
        if self.vehicles.len() > MAX_VEHICLES {
            return Err(CoreError::invalid(
                "vehicles",
                self.vehicles.len(),
                format!("are more than the limit of {MAX_VEHICLES} vehicles"),
            )
            .into());
        }
        let vehicles = self
            .vehicles
            .iter()
            .enumerate()
            .map(|(i, v)| v.to_vehicle(&format!("vehicles[{i}]")))
            .collect::<Result<Vec<_>, _>>()?;
        self.planner.validate()?;
        let mut options = self.planner.to_options();
        if let Some(w) = &self.wind {
            options.wind = w.to_wind()?;
        }
        let problem = Problem {
            vehicles,
            target: self.formation,
            options,
        };
        // The planner's own check: what passes here, `Planner::new` accepts.
        Planner::validate(&problem).map_err(planner_field)?;
        self.simulation.validate()?;
        let scenario = Scenario {
            problem,
            optimizer: self.optimizer,
            budget: self.budget,
            seed: self.seed.unwrap_or(DEFAULT_SEED),
            simulation: self.simulation,
        };
        // And the optimiser's check of its settings and budget, defaults filled in, as the
        // planner does before it runs.
        let (optimizer, budget) = scenario.optimizer_and_budget();
        optimizer.validate(budget)?;
        Ok(scenario)
    }
}

/// [`Problem::validate`] names the options without their table; in a file they sit under
/// `[planner]`.
fn planner_field(e: CoreError) -> CoreError {
    match e {
        CoreError::NotFinite { field, value } if is_option(&field) => CoreError::NotFinite {
            field: format!("planner.{field}"),
            value,
        },
        CoreError::InvalidParameter { field, value, reason } if is_option(&field) => {
            CoreError::InvalidParameter {
                field: format!("planner.{field}"),
                value,
                reason,
            }
        }
        other => other,
    }
}

fn is_option(field: &str) -> bool {
    matches!(
        field,
        "d_min_m"
            | "rho_max_m"
            | "words"
            | "formation_speed_mps"
            | "speed_reserve_mps"
            | "roll_rate_deg_s"
            | "path"
    )
}

/// A validated scenario: the problem, the optimiser and its budget, the seed.
#[derive(Debug)]
pub struct Scenario {
    /// The reconfiguration problem (validated).
    pub problem: Problem,
    /// The optimiser named in the file; `None` lets the planner choose.
    pub optimizer: Option<Box<dyn Optimizer>>,
    /// The budget named in the file; `None` lets the planner choose.
    pub budget: Option<Budget>,
    /// The seed ([`DEFAULT_SEED`] when the file gives none).
    pub seed: u64,
    /// Pass thresholds of a simulated flight.
    pub simulation: SimulationSection,
}

impl Scenario {
    /// Parses and validates a TOML scenario.
    ///
    /// # Errors
    /// As [`ScenarioFile::from_toml_str`] and [`ScenarioFile::into_scenario`].
    pub fn from_toml_str(text: &str) -> Result<Self, ScenarioError> {
        ScenarioFile::from_toml_str(text)?.into_scenario()
    }

    /// Parses and validates a JSON scenario.
    ///
    /// # Errors
    /// As [`ScenarioFile::from_json_str`] and [`ScenarioFile::into_scenario`].
    pub fn from_json_str(text: &str) -> Result<Self, ScenarioError> {
        ScenarioFile::from_json_str(text)?.into_scenario()
    }

    /// Reads, parses and validates a scenario file: JSON when the name ends in `.json`, TOML
    /// otherwise.
    ///
    /// # Errors
    /// [`ScenarioError::Io`] when the file cannot be read, else as [`Scenario::from_toml_str`].
    pub fn from_path(path: impl AsRef<std::path::Path>) -> Result<Self, ScenarioError> {
        let (text, is_json) = read_input(path.as_ref())?;
        if is_json {
            Self::from_json_str(&text)
        } else {
            Self::from_toml_str(&text)
        }
    }
}

/// The text of an input file and whether its name ends in `.json` (else it is read as TOML):
/// the one reader of [`Scenario::from_path`] and [`crate::InputFile::from_path`].
///
/// # Errors
/// [`ScenarioError::Io`] naming the path when the file cannot be read.
pub(crate) fn read_input(path: &std::path::Path) -> Result<(String, bool), ScenarioError> {
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let is_json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    Ok((text, is_json))
}

#[cfg(test)]
mod tests {
    use super::*;
    use reform_core::formation::PlacementVariable;

    /// A one-slot-per-vehicle formation for these tests (the real ones live in
    /// reform-formations, which core cannot depend on): vehicle i sits at (spacing_m * i, 0).
    #[derive(Debug, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct TestRow {
        spacing_m: f64,
        capacity: usize,
    }

    #[typetag::serde(name = "test_row")]
    impl Formation for TestRow {
        fn validate(&self, n: usize) -> Result<(), CoreError> {
            CoreError::check_positive("formation.spacing_m", self.spacing_m)?;
            if n > self.capacity {
                return Err(CoreError::invalid("vehicles", n, "exceed the capacity"));
            }
            Ok(())
        }
        fn variables(&self) -> Vec<PlacementVariable> {
            Vec::new()
        }
        fn slots(&self, _placement: &[f64], n: usize) -> Result<Vec<Pose>, CoreError> {
            Ok((0..n)
                .map(|i| Pose::new(self.spacing_m * i as f64, 0.0, 0.0))
                .collect())
        }
    }

    const GOOD: &str = r#"
seed = 7
[planner]
d_min_m = 20.0
words = "csc"

[budget]
iterations = 50

[[vehicles]]
id = "a"
x_m = 1.0
y_m = 2.0
heading_deg = 90.0
v_min_mps = 15.0
v_max_mps = 20.0
r_min_m = 150.0

[[vehicles]]
id = "b"
x_m = 0.0
y_m = 0.0
heading_deg = 0.0
v_min_mps = 15.0
v_max_mps = 20.0
bank_max_deg = 30.0

[formation]
type = "test_row"
spacing_m = 50.0
capacity = 3
"#;

    #[test]
    fn good_file_converts_with_units_and_defaults() {
        let s = Scenario::from_toml_str(GOOD).unwrap();
        assert_eq!(s.seed, 7);
        assert_eq!(s.budget, Some(Budget::Iterations(50)));
        assert!(s.optimizer.is_none());
        let o = &s.problem.options;
        assert_eq!(o.d_min_m, 20.0);
        assert_eq!(o.words, WordSet::CSC);
        assert_eq!(o.assignment, SlotAssignment::Fixed);
        let a = &s.problem.vehicles[0];
        assert!((a.start.heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(a.accel_max_mps2, DEFAULT_ACCEL_MAX_MPS2);
        // docs/model.md (2) at v_max: 400 / (g tan 30 deg).
        let b = &s.problem.vehicles[1];
        let expected = 400.0 / (reform_core::math::GRAVITY_MPS2 * 30f64.to_radians().tan());
        assert!((b.r_min_m - expected).abs() < 1e-9, "{}", b.r_min_m);
    }

    #[test]
    fn toml_and_json_forms_agree() {
        let file = ScenarioFile::from_toml_str(GOOD).unwrap();
        let json = file.to_json_string().unwrap();
        let back = ScenarioFile::from_json_str(&json).unwrap();
        assert_eq!(back.vehicles, file.vehicles);
        assert_eq!(back.planner, file.planner);
        let toml_again = back.to_toml_string().unwrap();
        let again = ScenarioFile::from_toml_str(&toml_again).unwrap();
        assert_eq!(again.vehicles, file.vehicles);
        assert_eq!(again.seed, Some(7));
    }

    fn err_of(text: &str) -> String {
        Scenario::from_toml_str(text).unwrap_err().to_string()
    }

    #[test]
    fn syntax_error_has_line_and_column() {
        let bad = GOOD.replace("d_min_m = 20.0", "d_min_m = = 20.0");
        let e = Scenario::from_toml_str(&bad).unwrap_err();
        let ScenarioError::Parse { line, column, .. } = &e else {
            panic!("{e:?}")
        };
        assert_eq!(*line, Some(4), "{e}");
        assert!(column.is_some(), "{e}");
    }

    #[test]
    fn wrong_type_names_the_path() {
        let bad = GOOD.replace("v_max_mps = 20.0\nr_min_m", "v_max_mps = \"fast\"\nr_min_m");
        let e = err_of(&bad);
        assert!(e.contains("vehicles[0].v_max_mps"), "{e}");
        assert!(e.contains("line 16, column 13"), "{e}");
    }

    #[test]
    fn v_min_above_v_max_names_both_values() {
        let bad = GOOD.replace(
            "v_min_mps = 15.0\nv_max_mps = 20.0\nbank",
            "v_min_mps = 25.0\nv_max_mps = 20.0\nbank",
        );
        assert_eq!(err_of(&bad), "vehicles[1].v_min_mps: 25 is above v_max_mps 20");
    }

    #[test]
    fn json_errors_have_path_and_line() {
        let file = ScenarioFile::from_toml_str(GOOD).unwrap();
        let json = file
            .to_json_string()
            .unwrap()
            .replace("\"d_min_m\": 20.0", "\"d_min_m\": true");
        let e = Scenario::from_json_str(&json).unwrap_err();
        let ScenarioError::Parse { field, line, .. } = &e else {
            panic!("{e:?}")
        };
        assert_eq!(field, "planner.d_min_m");
        assert!(line.is_some());
    }

    #[test]
    fn planner_option_errors_are_under_planner() {
        let bad = GOOD.replace("d_min_m = 20.0", "d_min_m = -1.0");
        assert!(
            err_of(&bad).starts_with("planner.d_min_m: -1"),
            "{}",
            err_of(&bad)
        );
    }

    #[test]
    fn formation_speed_reads_and_must_suit_every_vehicle() {
        assert_eq!(
            Scenario::from_toml_str(GOOD)
                .unwrap()
                .problem
                .options
                .formation_speed_mps,
            None
        );
        let set = GOOD.replace("d_min_m = 20.0", "d_min_m = 20.0\nformation_speed_mps = 16.5");
        let s = Scenario::from_toml_str(&set).unwrap();
        assert_eq!(s.problem.options.formation_speed_mps, Some(16.5));
        // Both vehicles fly [15, 20] m/s: 21 m/s is outside, and the error says so.
        let bad = GOOD.replace("d_min_m = 20.0", "d_min_m = 20.0\nformation_speed_mps = 21.0");
        let e = err_of(&bad);
        assert!(e.starts_with("planner.formation_speed_mps: 21"), "{e}");
        assert!(e.contains("[15, 20]"), "{e}");
    }

    #[test]
    fn line_column_counts_characters() {
        assert_eq!(line_column("ab\ncdé f", 7), (2, 4));
        assert_eq!(line_column("x", 99), (1, 2));
    }
}
