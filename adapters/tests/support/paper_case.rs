//! Shared set-up of the simulator tests and bench: the paper's triangle-to-circle case
//! (Chen et al. 2018, section 5; docs/model.md "The paper's cases"), planned by brute force over the
//! slot angle, stretching short paths by larger radii. The third number the paper prints per
//! start is read as the heading (0: along +x).

use reform_adapters::sim::hand_plan::best_on_grid;
use reform_core::formation::Formation;
use reform_core::plan::Plan;
use reform_core::vehicle::Vehicle;
use reform_core::Pose;
use reform_formations::circle::{Circle, CircleDirection};
use std::sync::OnceLock;

/// The paper's three vehicles: v in [15, 20] m/s, R_min = 150 m.
pub fn vehicles() -> Vec<Vehicle> {
    [(0.0, 0.0), (-100.0, -100.0), (100.0, -100.0)]
        .iter()
        .enumerate()
        .map(|(k, &(x, y))| Vehicle::new(format!("uav{}", k + 1), Pose::new(x, y, 0.0), 15.0, 20.0, 150.0))
        .collect()
}

/// The paper's circle: centre (300, 300), R_o = 200 m, anticlockwise.
pub fn circle() -> Circle {
    Circle {
        centre_x_m: 300.0,
        centre_y_m: 300.0,
        radius_m: 200.0,
        direction: CircleDirection::Anticlockwise,
        theta_o1_rad: None,
    }
}

/// The best constant-speed plan over 360 slot angles and radii from 150 to 600 m in 5 m
/// steps, d_min = 40 m (computed once per test binary).
pub fn plan() -> Plan {
    static PLAN: OnceLock<Plan> = OnceLock::new();
    PLAN.get_or_init(search).clone()
}

fn search() -> Plan {
    let c = circle();
    let vehicles = vehicles();
    let grid: Vec<f64> = (0..360).map(|k| (k as f64).to_radians()).collect();
    best_on_grid(
        &vehicles,
        |theta| c.slots(&[theta], vehicles.len()).unwrap(),
        &grid,
        &(0..=90).map(|k| 150.0 + 5.0 * k as f64).collect::<Vec<_>>(),
        40.0,
        7,
    )
    .unwrap()
}
