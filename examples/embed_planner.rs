//! Embedding the reform planner in a host program: build a problem in code (no file), plan it
//! with the paper's particle swarm and read the result.
//!
//! Run with `cargo run --release --example embed_planner`.

use reform_core::planner::{Planner, DEFAULT_BUDGET};
use reform_core::problem::{PlannerOptions, Problem};
use reform_core::vehicle::Vehicle;
use reform_core::Pose;
use reform_formations::{Circle, CircleDirection};
use reform_optimizers::Hybrid;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Three vehicles (start pose: x, y metres, heading radians CCW from east), envelope:
    // v in [15, 20] m/s, R_min = 150 m.
    let vehicles = [(0.0, 0.0), (-100.0, -100.0), (100.0, -100.0)]
        .iter()
        .enumerate()
        .map(|(i, &(x, y))| Vehicle::new(format!("uav{}", i + 1), Pose::new(x, y, 0.0), 15.0, 20.0, 150.0))
        .collect();
    let problem = Problem {
        vehicles,
        target: Box::new(Circle {
            centre_x_m: 300.0,
            centre_y_m: 300.0,
            radius_m: 200.0,
            direction: CircleDirection::Anticlockwise,
            theta_o1_rad: None,
        }),
        options: PlannerOptions {
            d_min_m: 40.0,
            ..PlannerOptions::default()
        },
    };
    let planner = Planner::new(problem)?;
    let plan = planner.plan(&Hybrid::default(), DEFAULT_BUDGET, 7)?;
    println!(
        "success {}  T = {:.2} s  min separation {:.1} m",
        plan.success(),
        plan.formation_time_s,
        plan.min_separation_m()
    );
    for v in plan.violations() {
        println!("violation: {v}");
    }
    for v in &plan.vehicles {
        println!(
            "{} -> slot {}: {} rho {:.1} m, {:.1} m at {:.2} m/s",
            v.id,
            v.slot,
            v.path.shape(),
            v.path.min_radius_m(),
            v.length_m(),
            v.speed_mps
        );
    }
    // Where is uav1 halfway through the manoeuvre?
    let mid = plan.vehicles[0].pose_at_time(plan.formation_time_s / 2.0);
    println!(
        "uav1 at T/2: ({:.1}, {:.1}) heading {:.1} deg",
        mid.x,
        mid.y,
        mid.heading.to_degrees()
    );
    Ok(())
}
