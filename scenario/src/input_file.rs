//! The input of `reform simulate`, `export` and `mavlink`: a plan (`reform plan --json`
//! output) or a scenario, told apart by a discriminating key, each read with the errors of its
//! own kind.
//!
//! - A TOML file (any name not ending in `.json`) is a scenario.
//! - A JSON document with a top-level `formation` key is a scenario: every scenario has one
//!   and no plan does.
//! - Any other JSON document is a plan, or an object holding one under `plan` (the form
//!   `reform simulate --json` reports embed).
//!
//! So a plan missing `speed_mps` is reported as a plan missing `speed_mps`
//! (`vehicles[0]: missing field `speed_mps``), never as "not a scenario".

use crate::error::ScenarioError;
use crate::scenario_file::{json_error, path_text, Scenario};
use reform_core::plan::Plan;
use std::path::Path;

/// The key that only a scenario has at its top level.
pub const SCENARIO_KEY: &str = "formation";

/// The key under which a report may hold its plan.
pub const EMBEDDED_PLAN_KEY: &str = "plan";

/// What an input file holds.
#[derive(Debug)]
pub enum InputFile {
    /// A plan, to fly, export or upload as it is.
    Plan(Box<Plan>),
    /// A scenario, to plan first.
    Scenario(Box<Scenario>),
}

impl InputFile {
    /// Reads and parses `path`: a scenario when it is TOML or JSON with a `formation` key, a
    /// plan otherwise (see the [module documentation](self)).
    ///
    /// # Errors
    /// [`ScenarioError::Io`] when the file cannot be read; [`ScenarioError::Parse`] naming the
    /// field path (and line and column) of the first error of the chosen kind; the errors of
    /// [`Scenario::from_json_str`] for a scenario.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let (text, is_json) = crate::scenario_file::read_input(path.as_ref())?;
        if is_json {
            Self::from_json_str(&text)
        } else {
            Ok(InputFile::Scenario(Box::new(Scenario::from_toml_str(&text)?)))
        }
    }

    /// Parses a JSON document: a scenario when it has a top-level `formation` key, else a plan
    /// (itself, or under `plan`).
    ///
    /// # Errors
    /// As [`InputFile::from_path`].
    pub fn from_json_str(text: &str) -> Result<Self, ScenarioError> {
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| json_error(".".into(), &e))?;
        let Some(object) = value.as_object() else {
            return Err(ScenarioError::Parse {
                field: ".".into(),
                line: None,
                column: None,
                message: format!(
                    "expected a JSON object (a plan, or a scenario with a `{SCENARIO_KEY}`), got {}",
                    kind_of(&value)
                ),
            });
        };
        if object.contains_key(SCENARIO_KEY) {
            return Ok(InputFile::Scenario(Box::new(Scenario::from_json_str(text)?)));
        }
        if let Some(inner) = object.get(EMBEDDED_PLAN_KEY) {
            // No line numbers inside an embedded plan: it is read from the parsed value.
            check_schema_version(inner, &format!("{EMBEDDED_PLAN_KEY}."))?;
            let plan: Plan = serde_path_to_error::deserialize(inner).map_err(|e| ScenarioError::Parse {
                field: format!("{EMBEDDED_PLAN_KEY}.{}", path_text(e.path())),
                line: None,
                column: None,
                message: e.inner().to_string(),
            })?;
            reform_core::plan_check::check_plan(&plan)?;
            return Ok(InputFile::Plan(Box::new(plan)));
        }
        Ok(InputFile::Plan(Box::new(plan_from_json_str(text)?)))
    }
}

/// Refuses a plan document whose `schema_version` is not this reform's
/// ([`reform_core::plan::PLAN_SCHEMA_VERSION`]); `prefix` prefixes the field path.
fn check_schema_version(value: &serde_json::Value, prefix: &str) -> Result<(), ScenarioError> {
    let want = reform_core::plan::PLAN_SCHEMA_VERSION;
    match value.get("schema_version") {
        Some(v) if v.as_u64() == Some(u64::from(want)) => Ok(()),
        other => Err(ScenarioError::Parse {
            field: format!("{prefix}schema_version"),
            line: None,
            column: None,
            message: format!(
                "{}: this reform reads plan files of schema version {want} (a plan written by an \
                 older reform? plan it again)",
                other.map_or_else(|| "missing".to_string(), ToString::to_string)
            ),
        }),
    }
}

/// Parses a plan (`reform plan --json` output) and re-checks it
/// ([`reform_core::plan_check::check_plan`]).
///
/// # Errors
/// [`ScenarioError::Parse`] naming the field path, the line and the column of the first error
/// (`vehicles[0]: missing field `speed_mps``), or the schema version;
/// [`ScenarioError::Invalid`] holding [`reform_core::CoreError::PlanCheck`] when the plan fails
/// a check (naming the check, the vehicle and the field).
pub fn plan_from_json_str(text: &str) -> Result<Plan, ScenarioError> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| json_error(".".into(), &e))?;
    check_schema_version(&value, "")?;
    let mut de = serde_json::Deserializer::from_str(text);
    let plan: Plan = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let field = path_text(e.path());
        json_error(field, e.inner())
    })?;
    de.end().map_err(|e| json_error(".".into(), &e))?;
    reform_core::plan_check::check_plan(&plan)?;
    Ok(plan)
}

fn kind_of(value: &serde_json::Value) -> &'static str {
    match value {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}
