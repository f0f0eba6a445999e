//! The reconfiguration cases of Chen et al. 2018 (docs/model.md, "The paper's cases"), built in
//! code: the built-in default of `reform plan`, the examples, the tests and the benchmarks.

use crate::circle::{Circle, CircleDirection};
use reform_core::problem::{PlannerOptions, Problem, SlotAssignment};
use reform_core::vehicle::Vehicle;
use reform_core::Pose;
use std::f64::consts::{FRAC_PI_2, TAU};

/// Minimum turning radius of the paper's vehicles, metres.
pub const PAPER_R_MIN_M: f64 = 150.0;
/// Speed envelope of the paper's vehicles, m/s.
pub const PAPER_SPEED_RANGE_MPS: [f64; 2] = [15.0, 20.0];
/// Safety distance of the paper's simulations, metres.
pub const PAPER_D_MIN_M: f64 = 40.0;

fn paper_vehicle(id: String, start: Pose) -> Vehicle {
    Vehicle::new(
        id,
        start,
        PAPER_SPEED_RANGE_MPS[0],
        PAPER_SPEED_RANGE_MPS[1],
        PAPER_R_MIN_M,
    )
}

/// The paper's simulation, triangle to circle: three vehicles at (0, 0), (-100, -100) and
/// (100, -100), heading along +x (the paper's third number, 0, read as the heading), to a
/// circle of centre (300, 300) and radius 200 m flown anticlockwise; `R_min` 150 m, speed in
/// [15, 20] m/s, `d_min` 40 m, fixed slot order (vehicle i takes slot i).
pub fn triangle_to_circle() -> Problem {
    let starts = [(0.0, 0.0), (-100.0, -100.0), (100.0, -100.0)];
    Problem {
        vehicles: starts
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| paper_vehicle(format!("uav{}", i + 1), Pose::new(x, y, 0.0)))
            .collect(),
        target: Box::new(Circle {
            centre_x_m: 300.0,
            centre_y_m: 300.0,
            radius_m: 200.0,
            direction: CircleDirection::Anticlockwise,
            theta_o1_rad: None,
        }),
        options: PlannerOptions {
            d_min_m: PAPER_D_MIN_M,
            ..PlannerOptions::default()
        },
    }
}

/// The paper's ten-vehicle case, circle to circle (the paper gives no coordinates; these are
/// ours): ten vehicles equally spaced on a circle of centre (0, 0) and radius 400 m, flying it
/// anticlockwise, to a circle of centre (1500, 1000) and radius 300 m, flown anticlockwise;
/// the paper's envelope and `d_min`, with the optimal (bottleneck) slot assignment.
pub fn ten_circle_to_circle() -> Problem {
    let n = 10;
    let start_radius_m = 400.0;
    Problem {
        vehicles: (0..n)
            .map(|i| {
                let theta = TAU * i as f64 / n as f64;
                paper_vehicle(
                    format!("uav{}", i + 1),
                    Pose::new(
                        start_radius_m * theta.cos(),
                        start_radius_m * theta.sin(),
                        theta + FRAC_PI_2,
                    ),
                )
            })
            .collect(),
        target: Box::new(Circle {
            centre_x_m: 1500.0,
            centre_y_m: 1000.0,
            radius_m: 300.0,
            direction: CircleDirection::Anticlockwise,
            theta_o1_rad: None,
        }),
        options: PlannerOptions {
            d_min_m: PAPER_D_MIN_M,
            assignment: SlotAssignment::Optimal,
            ..PlannerOptions::default()
        },
    }
}
