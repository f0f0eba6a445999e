//! # reform-formations
//!
//! The built-in target formations of reform behind [`reform_core::formation::Formation`]:
//! circle, triangle, line, arbitrary slot sets and the usual shapes of formation flight.
//! Each is registered with typetag, so scenario files name them by `type`.
#![warn(missing_docs)]

pub mod circle;
pub mod paper_cases;

pub use circle::{Circle, CircleDirection};
