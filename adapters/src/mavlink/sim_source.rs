//! The fixed-wing simulator (`crate::sim`, L1 guidance on the planned paths) as the state
//! source of MAVLink endpoints: one simulation of the whole group, shared by the endpoints,
//! stepped forward on demand to the time each endpoint asks for.

use super::state_source::{StateSource, VehicleState};
use crate::error::AdapterError;
use crate::sim::{AircraftParams, SimConfig, Simulation};
use reform_core::math::GRAVITY_MPS2;
use reform_core::plan::Plan;
use std::sync::{Arc, Mutex};

/// Airspeed below which the turn rate is taken as zero, m/s (a fixed wing never flies this
/// slowly; avoids dividing by zero on a degenerate state).
const MIN_TURN_SPEED_MPS: f64 = 1.0;

/// One vehicle of a shared simulation.
#[derive(Debug, Clone)]
pub struct SimulatedVehicle {
    sim: Arc<Mutex<Simulation>>,
    index: usize,
    step_s: f64,
    altitude_m: f64,
}

/// One [`SimulatedVehicle`] per vehicle of `plan`, all sharing one simulation.
///
/// # Errors
/// As [`Simulation::new`].
pub fn simulated_fleet(
    plan: &Plan,
    aircraft: &[AircraftParams],
    config: &SimConfig,
    altitude_m: f64,
) -> Result<Vec<SimulatedVehicle>, AdapterError> {
    let sim = Arc::new(Mutex::new(Simulation::new(plan, aircraft, config)?));
    Ok((0..plan.vehicles.len())
        .map(|index| SimulatedVehicle {
            sim: Arc::clone(&sim),
            index,
            step_s: config.step_s,
            altitude_m,
        })
        .collect())
}

impl StateSource for SimulatedVehicle {
    /// Steps the shared simulation up to `t_s` (it never goes back; after its duration the
    /// state stays as it ended).
    fn state_at(&self, t_s: f64) -> VehicleState {
        let mut sim = self.sim.lock().unwrap_or_else(|e| e.into_inner());
        while sim.time_s() + 0.5 * self.step_s < t_s && !sim.is_finished() {
            sim.step();
        }
        let s = sim.states()[self.index];
        let speed = s.airspeed_mps;
        // The simulator's bank is positive in a left turn; MAVLink roll is positive right wing
        // down. Coordinated turn: psi_dot = g tan(phi) / v.
        let turn_rate_rps = if speed > MIN_TURN_SPEED_MPS {
            GRAVITY_MPS2 * s.bank_rad.tan() / speed
        } else {
            0.0
        };
        VehicleState {
            east_m: s.x_m,
            north_m: s.y_m,
            alt_m: self.altitude_m,
            heading_rad: s.heading_rad,
            speed_mps: speed,
            bank_rad: -s.bank_rad,
            turn_rate_rps,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample_plan::{triangle_to_circle_plan, SAMPLE_CIRCLE};

    /// The simulated vehicles follow their planned paths: at mid-course each is within 5 m of
    /// its path (the paper reports cross-track errors below 2 m; the sample plan's speeds need
    /// not lie in the aircraft's envelope, so only the cross-track distance is checked).
    #[test]
    fn simulated_vehicles_stay_near_their_plan() {
        let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
        let aircraft = vec![AircraftParams::paper(); plan.vehicles.len()];
        let fleet = simulated_fleet(&plan, &aircraft, &SimConfig::default(), 100.0).unwrap();
        let t = 0.5 * plan.formation_time_s;
        for (k, v) in fleet.iter().enumerate() {
            let s = v.state_at(t);
            let path = &plan.vehicles[k].path;
            let n = (path.length() / 0.25).ceil() as usize;
            let d = (0..=n)
                .map(|j| {
                    let p = path.pose_at(path.length() * j as f64 / n as f64);
                    (s.east_m - p.x).hypot(s.north_m - p.y)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(d < 5.0, "vehicle {k}: {d} m from its path");
            assert_eq!(s.alt_m, 100.0);
        }
        // Asking for an earlier time does not rewind.
        let later = fleet[0].state_at(0.0);
        let p0 = plan.vehicles[0].path.start();
        assert!((later.east_m - p0.x).hypot(later.north_m - p0.y) > 1.0);
    }
}
