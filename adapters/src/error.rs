//! The error type of reform-adapters.

use thiserror::Error;

/// Everything that can go wrong in reform-adapters.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AdapterError {
    /// A drawing backend failed (for an SVG written to memory, only on invalid geometry).
    #[error("plot: {0}")]
    Plot(String),
}
