//! The error type of reform-scenario.

use reform_core::CoreError;
use thiserror::Error;

/// Everything that can go wrong with a scenario file. Each variant names the field (its path in
/// the file) and the bad value; [`ScenarioError::field`] returns that path.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// A scenario file (TOML or JSON) that cannot be read: bad syntax, a wrong type, a missing
    /// field or an unknown `type`. Carries the field path and, when known, the line and column.
    #[error("{}{field}: {message}", location_prefix(*line, *column))]
    Parse {
        /// Path of the offending field (e.g. `vehicles[2].v_min_mps`); `.` for the document.
        field: String,
        /// Line of the error, 1-based, when known.
        line: Option<usize>,
        /// Column of the error, 1-based, when known.
        column: Option<usize>,
        /// What the parser said.
        message: String,
    },
    /// A file that cannot be read.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What the operating system said.
        message: String,
    },
    /// A value that parses but is refused: out of its range, inconsistent with another, or
    /// beyond a limit of [`reform_core::limits`]. The core error names the field by its path in the
    /// file.
    #[error(transparent)]
    Invalid(#[from] CoreError),
}

impl ScenarioError {
    /// The path of the offending field in the file (`vehicles[2].v_min_mps`, `.` for the whole
    /// document), when the error has one.
    pub fn field(&self) -> Option<&str> {
        match self {
            ScenarioError::Parse { field, .. } => Some(field),
            ScenarioError::Io { .. } => None,
            ScenarioError::Invalid(e) => match e {
                CoreError::NotFinite { field, .. }
                | CoreError::InvalidParameter { field, .. }
                | CoreError::Dimension { field, .. }
                | CoreError::PlanCheck { field, .. } => Some(field),
                _ => None,
            },
        }
    }
}

/// `line L, column C: ` when the location is known, else nothing.
fn location_prefix(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!("line {l}, column {c}: "),
        (Some(l), None) => format!("line {l}: "),
        _ => String::new(),
    }
}
