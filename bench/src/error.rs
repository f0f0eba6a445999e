//! The error type of reform-bench.

use reform_core::CoreError;
use thiserror::Error;

/// Everything that can go wrong in a benchmark run or merge. Each variant names what failed.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum BenchError {
    /// A problem or optimiser setting rejected by the model.
    #[error(transparent)]
    Core(#[from] CoreError),
    /// A bad benchmark setting (field, value, reason).
    #[error("{field}: {value} {reason}")]
    InvalidSetting {
        /// The setting, e.g. `shard`.
        field: String,
        /// Its value, as text.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
    /// Reading or writing a file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// A CSV file that cannot be read or written.
    #[error("{path}: {source}")]
    Csv {
        /// The file.
        path: String,
        /// The cause.
        source: csv::Error,
    },
    /// Drawing a plot.
    #[error("{path}: plot: {reason}")]
    Plot {
        /// The file.
        path: String,
        /// What the plotting library said.
        reason: String,
    },
}

impl BenchError {
    /// Shorthand for [`BenchError::InvalidSetting`].
    pub fn invalid(field: impl Into<String>, value: impl ToString, reason: impl Into<String>) -> Self {
        BenchError::InvalidSetting {
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}
