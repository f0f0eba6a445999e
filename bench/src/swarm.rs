//! Swarm-scale cases: `n` vehicles re-forming from one circle to the same circle further
//! east, and the sweep of `reform bench --vehicles 10,30,100` over vehicle counts.
//!
//! Geometry (the issue's "circle to circle" swarms): the vehicles fly anticlockwise, equally
//! spaced on a circle of radius `R = s / (2 sin(pi / n))` about the origin, so that
//! neighbours are [`SWARM_NEIGHBOUR_SPACING_M`] apart (the spacing of the ten-vehicle
//! scenario's start circle); the target is the same circle, centred [`SWARM_GAP_M`] beyond
//! touching (`2 R + gap` east), flown anticlockwise, its rotation free. For 50 vehicles this
//! is a 1,476 m circle moved 4,353 m east.

use reform_core::optimizer::Budget;
use reform_core::plan::Plan;
use reform_core::planner::Planner;
use reform_core::problem::{PlannerOptions, Problem, SlotAssignment};
use reform_core::vehicle::Vehicle;
use reform_core::{CoreError, Pose};
use reform_formations::circle::{Circle, CircleDirection};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Distance between neighbours on the start and target circles, metres: that of the
/// ten-vehicle scenario's start circle (`2 x 300 m x sin 18 deg`).
pub const SWARM_NEIGHBOUR_SPACING_M: f64 = 185.4;

/// Gap between the start and target circles, metres (centres `2 R + gap` apart).
pub const SWARM_GAP_M: f64 = 1401.0;

/// The settings of a swarm case.
#[derive(Debug, Clone, PartialEq)]
pub struct SwarmSpec {
    /// Number of vehicles.
    pub vehicles: usize,
    /// Speed range, m/s (`v_min = v_max` for fixed-speed aircraft).
    pub speed_range_mps: [f64; 2],
    /// Minimum turning radius, metres.
    pub r_min_m: f64,
    /// Safety distance, metres.
    pub d_min_m: f64,
    /// Slot assignment rule.
    pub assignment: SlotAssignment,
}

impl Default for SwarmSpec {
    /// The issue's swarms: v in [15, 20] m/s, R_min 150 m, d_min 40 m, optimal assignment.
    fn default() -> Self {
        SwarmSpec {
            vehicles: 50,
            speed_range_mps: [15.0, 20.0],
            r_min_m: 150.0,
            d_min_m: 40.0,
            assignment: SlotAssignment::Optimal,
        }
    }
}

/// Radius of the circle of `n` vehicles [`SWARM_NEIGHBOUR_SPACING_M`] apart, metres.
pub fn swarm_circle_radius_m(n: usize) -> f64 {
    if n < 2 {
        return SWARM_NEIGHBOUR_SPACING_M;
    }
    SWARM_NEIGHBOUR_SPACING_M / (2.0 * (PI / n as f64).sin())
}

/// The circle-to-circle problem of `spec` (module docs).
pub fn circle_to_circle(spec: &SwarmSpec) -> Problem {
    let n = spec.vehicles;
    let r = swarm_circle_radius_m(n);
    let vehicles = (0..n)
        .map(|i| {
            let theta = TAU * i as f64 / n.max(1) as f64;
            Vehicle::new(
                format!("uav{}", i + 1),
                Pose::new(r * theta.cos(), r * theta.sin(), theta + FRAC_PI_2),
                spec.speed_range_mps[0],
                spec.speed_range_mps[1],
                spec.r_min_m,
            )
        })
        .collect();
    Problem {
        vehicles,
        target: Box::new(Circle {
            centre_x_m: 2.0 * r + SWARM_GAP_M,
            centre_y_m: 0.0,
            radius_m: r,
            direction: CircleDirection::Anticlockwise,
            theta_o1_rad: None,
        }),
        options: PlannerOptions {
            d_min_m: spec.d_min_m,
            assignment: spec.assignment,
            ..PlannerOptions::default()
        },
    }
}

/// One row of a vehicle-count sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SwarmRun {
    /// Number of vehicles.
    pub vehicles: usize,
    /// Slot assignment rule.
    pub assignment: SlotAssignment,
    /// The plan.
    pub plan: Plan,
    /// Wall time of the whole plan, seconds.
    pub wall_time_s: f64,
}

/// Plans the circle-to-circle case of `spec` with `optimizer`, `budget` and `seed`, timed.
///
/// # Errors
/// [`CoreError`] when the problem or the optimiser's settings are rejected.
pub fn run_swarm_case(
    spec: &SwarmSpec,
    optimizer: &dyn reform_core::optimizer::Optimizer,
    budget: Budget,
    seed: u64,
) -> Result<SwarmRun, CoreError> {
    let planner = Planner::new(circle_to_circle(spec))?;
    let started = std::time::Instant::now();
    let plan = planner.plan(optimizer, budget, seed)?;
    Ok(SwarmRun {
        vehicles: spec.vehicles,
        assignment: spec.assignment,
        plan,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

/// The markdown table of a sweep: per run the vehicle count, assignment, success, T, the
/// minimum separation and the wall time.
pub fn swarm_markdown(runs: &[SwarmRun]) -> String {
    let mut out = String::from(
        "| vehicles | assignment | success | T (s) | min separation (m) | wall time (s) |\n\
         |---|---|---|---|---|---|\n",
    );
    for r in runs {
        let assignment = match r.assignment {
            SlotAssignment::Fixed => "fixed",
            SlotAssignment::Optimal => "optimal",
        };
        out.push_str(&format!(
            "| {} | {} | {} | {:.2} | {:.1} | {:.3} |\n",
            r.vehicles,
            assignment,
            if r.plan.success() { "yes" } else { "no" },
            r.plan.formation_time_s,
            r.plan.min_separation_m(),
            r.wall_time_s
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fifty_vehicles_are_the_issue_geometry() {
        let p = circle_to_circle(&SwarmSpec::default());
        assert_eq!(p.vehicles.len(), 50);
        let r = swarm_circle_radius_m(50);
        assert!((r - 1476.0).abs() < 1.0, "{r}");
        let (a, b) = (&p.vehicles[0].start, &p.vehicles[1].start);
        assert!((a.distance_to(b) - SWARM_NEIGHBOUR_SPACING_M).abs() < 1e-6);
        let slots = p.target.slots(&[0.0], 50).unwrap();
        assert!((slots[0].x - (3.0 * r + SWARM_GAP_M)).abs() < 1e-6);
        assert!(((2.0 * r + SWARM_GAP_M) - 4353.0).abs() < 1.0);
        p.validate().unwrap();
    }
}
