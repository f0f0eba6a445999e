//! # reform-adapters
//!
//! What connects a plan to the world: a fixed-wing simulator with path following, MAVLink
//! (mission upload, simulated vehicles a ground station can watch) and mission and plot export.
#![warn(missing_docs)]

pub mod error;
pub mod geodesy;
pub mod mavlink;
pub mod mission;
pub mod plot_plan;
pub mod plot_speed;
pub mod sample_plan;
pub mod sim;

pub use error::AdapterError;
