//! The error type of reform-adapters: what can go wrong when a plan meets the world
//! (simulation settings, plots,
//! mission files, MAVLink transport).

use reform_core::CoreError;
use thiserror::Error;

/// Everything that can go wrong in reform-adapters. Each variant names the field and the value.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AdapterError {
    /// An error of the core model (a bad pose, vehicle or path).
    #[error(transparent)]
    Core(#[from] CoreError),
    /// A setting outside its allowed range or inconsistent with another.
    #[error("{field}: {value} {reason}")]
    InvalidParameter {
        /// Path of the offending field, e.g. `sim.step_s`.
        field: String,
        /// The offending value, as text.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
    /// Something the adapter does not handle (for example a clothoid segment in the simulator).
    #[error("unsupported: {0}")]
    Unsupported(String),
    /// Drawing a plot failed.
    #[error("plot: {0}")]
    Plot(String),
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
    #[error("{context}: {reason}")]
    Io {
        /// What was being done.
        context: String,
        /// The operating system's error, as text.
        reason: String,
    },
    /// An external flight dynamics engine (JSBSim through its bridge process) could not be
    /// started or stopped answering.
    #[error("{engine} engine: {reason}")]
    Engine {
        /// The engine, e.g. "jsbsim".
        engine: &'static str,
        /// What went wrong, and what to do about it when known.
        reason: String,
    },
    /// A MAVLink message could not be encoded.
    #[error("MAVLink encoding of {message}: {reason}")]
    Encode {
        /// Message name.
        message: &'static str,
        /// The crate's error, as text.
        reason: String,
    },
}

impl AdapterError {
    /// Shorthand for [`AdapterError::InvalidParameter`].
    pub fn invalid(field: impl Into<String>, value: impl ToString, reason: impl Into<String>) -> Self {
        AdapterError::InvalidParameter {
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    /// Shorthand for [`AdapterError::Io`].
    pub fn io(context: impl Into<String>, source: std::io::Error) -> Self {
        AdapterError::Io {
            context: context.into(),
            reason: source.to_string(),
        }
    }

    /// `value` if it is finite and strictly positive.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] naming `field` and `value` otherwise.
    pub fn check_positive(field: impl Into<String>, value: f64) -> Result<f64, Self> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(Self::invalid(field, value, "must be a finite number above 0"))
        }
    }

    /// `value` if it is finite and `>= 0`.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] naming `field` and `value` otherwise.
    pub fn check_non_negative(field: impl Into<String>, value: f64) -> Result<f64, Self> {
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(Self::invalid(field, value, "must be a finite number >= 0"))
        }
    }
}
