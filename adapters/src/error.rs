//! The error type of the adapters crate: bad export options, unreadable mission files,
//! MAVLink transport failures.

use thiserror::Error;

/// What can go wrong in an adapter. Every variant names the field, file or peer involved.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum AdapterError {
    /// A parameter is out of its domain.
    #[error("invalid {field} = {value}: {reason}")]
    InvalidParameter {
        /// Which parameter.
        field: String,
        /// Its value, as text.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
    /// A mission file could not be parsed.
    #[error("{format} line {line}: {reason}")]
    Parse {
        /// The file format (e.g. "QGC WPL 110").
        format: &'static str,
        /// 1-based line (0 when the format has no lines, e.g. JSON).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A socket or file operation failed.
    #[error("{context}: {source}")]
    Io {
        /// What was being done.
        context: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A MAVLink message could not be encoded.
    #[error("MAVLink encoding of {message}: {reason}")]
    Encode {
        /// Message name.
        message: &'static str,
        /// The crate's error, as text.
        reason: String,
    },
    /// An error from the core crate.
    #[error(transparent)]
    Core(#[from] reform_core::error::CoreError),
}

impl AdapterError {
    /// Shorthand for [`AdapterError::InvalidParameter`].
    pub fn invalid(field: &str, value: impl std::fmt::Display, reason: &str) -> Self {
        AdapterError::InvalidParameter {
            field: field.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        }
    }

    /// Shorthand for [`AdapterError::Io`].
    pub fn io(context: impl Into<String>, source: std::io::Error) -> Self {
        AdapterError::Io {
            context: context.into(),
            source,
        }
    }
}
