//! A hand-built plan of the paper's simulation (Chen et al. 2018, docs/model.md "Reference
//! cases": triangle at (0,0), (-100,-100), (100,-100) heading +x, to a circle), made with
//! [`reform_core::dubins::shortest`] and the circle's slot formula (docs/model.md (8), (9)) rather
//! than by the planner, so exporters, MAVLink tests and benches do not depend on it.

use crate::mission::LoiterCircle;
use reform_core::dubins::shortest;
use reform_core::optimizer::{Fitness, OptimizationResult};
use reform_core::plan::{MinSeparation, Plan, VehiclePlan};
use reform_core::pose::Pose;

/// The paper's target circle: centre (300, 300), radius 200 m, anticlockwise.
pub const SAMPLE_CIRCLE: LoiterCircle = LoiterCircle {
    centre_east_m: 300.0,
    centre_north_m: 300.0,
    radius_m: 200.0,
    clockwise: false,
};

/// Turning radius of the sample's paths, metres (the paper's R_min).
pub const SAMPLE_RADIUS_M: f64 = 150.0;

/// The three vehicles of the paper flying Dubins paths of radius [`SAMPLE_RADIUS_M`] to the
/// slots of `circle` at slot angle `theta_o1_rad`, each at the constant speed that makes all
/// arrive at the time of the longest path flown at 20 m/s.
pub fn triangle_to_circle_plan(circle: LoiterCircle, theta_o1_rad: f64) -> Plan {
    let starts = [
        Pose::new(0.0, 0.0, 0.0),
        Pose::new(-100.0, -100.0, 0.0),
        Pose::new(100.0, -100.0, 0.0),
    ];
    let side = if circle.clockwise { -1.0 } else { 1.0 };
    let n = starts.len();
    let paths: Vec<_> = starts
        .iter()
        .enumerate()
        .map(|(i, &start)| {
            let theta = theta_o1_rad + std::f64::consts::TAU * i as f64 / n as f64;
            let slot = Pose::new(
                circle.centre_east_m + circle.radius_m * theta.cos(),
                circle.centre_north_m + circle.radius_m * theta.sin(),
                theta + side * std::f64::consts::FRAC_PI_2,
            );
            let path = shortest(start, slot, SAMPLE_RADIUS_M).expect("valid poses and radius");
            (slot, path)
        })
        .collect();
    let t_s = paths.iter().map(|(_, p)| p.length()).fold(0.0, f64::max) / 20.0;
    let vehicles = paths
        .iter()
        .enumerate()
        .map(|(i, (slot, path))| VehiclePlan {
            id: format!("uav{}", i + 1),
            slot: i,
            slot_pose: *slot,
            word: path.word,
            radius_m: path.radius_m,
            segment_lengths_m: path.segment_lengths_m,
            length_m: path.length(),
            speed_mps: path.length() / t_s,
            arrival_window_s: [path.length() / 20.0, path.length() / 15.0],
            path: *path,
            profile: None,
        })
        .collect();
    Plan {
        success: true,
        reason: None,
        formation_time_s: t_s,
        min_separation: MinSeparation {
            distance_m: 0.0,
            pair: [0, 1],
            time_s: 0.0,
        },
        min_separation_m: 0.0,
        vehicles,
        separation_margin_m: 0.0,
        optimizer: OptimizationResult::new("hand-built", vec![theta_o1_rad], Fitness::feasible(t_s)),
        seed: 0,
    }
}
