//! The error type of reform-core.

use thiserror::Error;

/// Everything that can go wrong in reform-core. Each variant names the field and the value.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CoreError {
    /// A number that must be finite is NaN or infinite.
    #[error("{field}: {value} is not a finite number")]
    NotFinite {
        /// Path of the offending field, e.g. `vehicles[2].start.x`.
        field: String,
        /// The offending value.
        value: f64,
    },
    /// A parameter outside its allowed range or inconsistent with another.
    #[error("{field}: {value} {reason}")]
    InvalidParameter {
        /// Path of the offending field.
        field: String,
        /// The offending value, as text.
        value: String,
        /// Why it is rejected, e.g. `is above v_max 20`.
        reason: String,
    },
    /// Vectors or lists whose lengths do not agree.
    #[error("{field}: expected {expected} entries, got {got}")]
    Dimension {
        /// Path of the offending field.
        field: String,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A request that the model cannot satisfy (for example an arrival time outside a window).
    #[error("infeasible: {0}")]
    Infeasible(String),
    /// A requested arrival time outside the arrival window that a path allows under the speed
    /// limits (see `speed_envelope::arrival_window`).
    #[error("arrival time {requested_s} s is outside the arrival window [{earliest_s}, {latest_s}] s")]
    ArrivalOutsideWindow {
        /// The requested arrival time, s.
        requested_s: f64,
        /// Earliest feasible arrival, s.
        earliest_s: f64,
        /// Latest feasible arrival, s.
        latest_s: f64,
    },
    /// A plan (read from a file) that fails one of the checks of [`crate::plan_check`].
    #[error("plan refused by the {check} check{}: {field}: {message}", vehicle_text(vehicle.as_deref()))]
    PlanCheck {
        /// The check that failed, e.g. `path start`.
        check: &'static str,
        /// The vehicle concerned, when the check is about one.
        vehicle: Option<String>,
        /// Path of the offending field, e.g. `vehicles[0].path.start.x`.
        field: String,
        /// What is wrong, with the values.
        message: String,
    },
    /// The convex solver (Clarabel) did not return a solution.
    #[error("solver: {0}")]
    Solver(String),
}

/// ` of vehicle ID` when a vehicle is named, else nothing.
fn vehicle_text(vehicle: Option<&str>) -> String {
    vehicle.map_or_else(String::new, |v| format!(" of vehicle {v}"))
}

impl CoreError {
    /// Shorthand for [`CoreError::InvalidParameter`].
    pub fn invalid(field: impl Into<String>, value: impl ToString, reason: impl Into<String>) -> Self {
        CoreError::InvalidParameter {
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    /// Returns `Err(NotFinite)` unless `value` is finite.
    ///
    /// # Errors
    /// [`CoreError::NotFinite`] naming `field` when `value` is NaN or infinite.
    pub fn check_finite(field: impl Into<String>, value: f64) -> Result<f64, Self> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(CoreError::NotFinite {
                field: field.into(),
                value,
            })
        }
    }

    /// Returns `Err` unless `value` is finite and strictly positive.
    ///
    /// # Errors
    /// [`CoreError::NotFinite`] or [`CoreError::InvalidParameter`] naming `field`.
    pub fn check_positive(field: impl Into<String>, value: f64) -> Result<f64, Self> {
        let field = field.into();
        let v = Self::check_finite(field.clone(), value)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(Self::invalid(field, compact_number(v), "must be > 0"))
        }
    }
}

/// A number as error text: plain decimal for everyday magnitudes, scientific notation for the
/// very small and very large (Rust's `Display` of `1e-300` is 300 digits long).
pub(crate) fn compact_number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}
