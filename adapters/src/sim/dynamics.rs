//! The flight dynamics that fly a [`Simulation`](super::Simulation): by default the kinematic
//! model of [`super::aircraft`] inside the runner; any other engine (JSBSim, through
//! [`super::jsbsim`]) implements [`FleetDynamics`] and is stepped with
//! [`Simulation::step_with`](super::Simulation::step_with).
//!
//! The runner keeps the guidance: per step it computes each vehicle's bank and airspeed
//! command (L1 and time keeping on its reference path), the engine advances every vehicle by
//! one step under its command and the wind, and the runner projects and records the result.
//! The engine holds the altitude given at [`FleetDynamics::start`].

use super::aircraft::{AircraftState, Command};
use crate::error::AdapterError;
use reform_core::math::Vector2;

/// Flight dynamics for a whole fleet, advanced together on the runner's clock.
pub trait FleetDynamics {
    /// Short name for reports, e.g. "jsbsim".
    fn name(&self) -> &'static str;

    /// Puts every vehicle at its initial state (level, at its airspeed and heading, established
    /// in the mean wind `wind_mps`), to hold the altitude `altitude_m`.
    ///
    /// # Errors
    /// [`AdapterError::Engine`] when the engine cannot be started.
    fn start(
        &mut self,
        states: &[AircraftState],
        wind_mps: Vector2,
        altitude_m: f64,
    ) -> Result<(), AdapterError>;

    /// Advances every vehicle by `dt_s` under its command in the wind `wind_mps` (mean plus
    /// gust, uniform over the fleet) and writes the new states into `states`.
    ///
    /// # Errors
    /// [`AdapterError::Engine`] when the engine fails or stops answering.
    fn step(
        &mut self,
        states: &mut [AircraftState],
        commands: &[Command],
        wind_mps: Vector2,
        dt_s: f64,
    ) -> Result<(), AdapterError>;
}
