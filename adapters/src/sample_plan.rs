//! A hand-built plan of the paper's simulation (Chen et al. 2018, docs/model.md "Reference
//! cases": triangle at (0,0), (-100,-100), (100,-100) heading +x, to a circle), made with
//! [`reform_core::dubins::shortest`] and the circle's slot formula (docs/model.md (8), (9)) rather
//! than by the planner, so exporters, MAVLink tests and benches do not depend on it.

use crate::mission::LoiterCircle;
use reform_core::dubins::shortest;
use reform_core::formation::PlacementVariable;
use reform_core::optimizer::Fitness;
use reform_core::plan::{
    DecisionVariable, OptimizerReport, Plan, PlanParts, ProblemEcho, VehiclePlan, Violation,
};
use reform_core::pose::Pose;
use reform_core::separation::{min_separation, PreparedTrack};
use reform_core::vehicle::Vehicle;

/// The paper's target circle: centre (300, 300), radius 200 m, anticlockwise.
pub const SAMPLE_CIRCLE: LoiterCircle = LoiterCircle {
    centre_east_m: 300.0,
    centre_north_m: 300.0,
    radius_m: 200.0,
    clockwise: false,
};

/// Turning radius of the sample's paths, metres (the paper's R_min).
pub const SAMPLE_RADIUS_M: f64 = 150.0;

/// Safety distance of the sample, metres (the paper's d_min).
pub const SAMPLE_D_MIN_M: f64 = 40.0;

/// The three vehicles of the paper flying Dubins paths of radius [`SAMPLE_RADIUS_M`] to the
/// slots of `circle` at slot angle `theta_o1_rad`, each at the constant speed that makes all
/// arrive at the time of the longest path flown at 20 m/s (the paper's vehicles: 15-20 m/s,
/// R_min 150 m). Its verdict is honest: the separation is scanned like the planner's, and a
/// path too short to be flown at `v_min` until T is an arrival-window violation (at the
/// sample's slot angle 0.3 rad both happen: the plan is sample data, not a solution).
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
    let vehicles: Vec<VehiclePlan> = paths
        .iter()
        .enumerate()
        .map(|(i, (slot, path))| VehiclePlan {
            id: format!("uav{}", i + 1),
            slot: i,
            slot_pose: *slot,
            speed_mps: path.length() / t_s,
            arrival_window_s: [path.length() / 20.0, path.length() / 15.0],
            path: (*path).into(),
            profile: None,
        })
        .collect();
    let paper_vehicles: Vec<Vehicle> = vehicles
        .iter()
        .zip(starts)
        .map(|(v, start)| Vehicle::new(v.id.clone(), start, 15.0, 20.0, SAMPLE_RADIUS_M))
        .collect();
    let tracks: Vec<PreparedTrack> = paths
        .iter()
        .zip(&vehicles)
        .map(|((_, p), v)| PreparedTrack::new(p, v.speed_mps))
        .collect();
    let radii: Vec<(String, f64)> = vehicles.iter().map(|v| (v.id.clone(), SAMPLE_RADIUS_M)).collect();
    let variables = [PlacementVariable {
        name: "theta_o1".into(),
        unit: "rad".into(),
        lower: 0.0,
        upper: std::f64::consts::TAU,
        periodic: true,
        pinned: Some(theta_o1_rad),
    }];
    let mut problem = ProblemEcho::given_slots(
        &paper_vehicles,
        SAMPLE_D_MIN_M,
        vec![[SAMPLE_RADIUS_M, SAMPLE_RADIUS_M]; n],
    );
    problem.formation = serde_json::json!({
        "type": "circle",
        "centre_x_m": circle.centre_east_m,
        "centre_y_m": circle.centre_north_m,
        "radius_m": circle.radius_m,
        "direction": if circle.clockwise { "clockwise" } else { "anticlockwise" },
    });
    // Honest verdict: a path too short to be flown at 15 m/s or more for T.
    let violations = vehicles
        .iter()
        .filter(|v| v.arrival_window_s[1] < t_s)
        .map(|v| Violation::ArrivalWindow {
            vehicle: v.id.clone(),
            earliest_s: v.arrival_window_s[0],
            latest_s: v.arrival_window_s[1],
            formation_time_s: t_s,
        })
        .collect();
    Plan::new(PlanParts {
        formation_time_s: t_s,
        min_separation: min_separation(&tracks, t_s),
        problem,
        decision_variables: DecisionVariable::of(&variables, &[theta_o1_rad], &radii),
        vehicles,
        violations,
        separation_margin_m: 0.0,
        lower_bound: None,
        optimizer: OptimizerReport::none("hand-built", Fitness::feasible(t_s)),
        seed: 0,
    })
}
