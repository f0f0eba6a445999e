//! The paper's cases (Chen et al. 2018; docs/model.md, "The paper's cases") as bench problems.
//!
//! Readings chosen where the paper is silent: the third number of each start is a heading
//! along +x (0 rad); the 10-vehicle case starts on a circle of radius 300 m about the origin,
//! anticlockwise, and goes to a circle of radius 300 m centred at (900, 900); the flight test
//! uses the simulation's starts with d_min = 20 m; circle -> triangle starts the three vehicles
//! in the slots of the paper's circle at theta_o1 = 0 and searches the triangle's leader in a
//! 200 m box about (900, 300), heading east. The triangle case needs the `triangle` formation;
//! without it only the circle cases are returned.

use crate::generator::{circle, triangle, vehicles_at, ProblemSpec};
use crate::runner::Case;
use reform_core::problem::{PlannerOptions, Problem};
use reform_core::Pose;
use std::f64::consts::{FRAC_PI_2, TAU};

/// Seed given to the methods on the paper's cases.
pub const PAPER_SEED: u64 = 2018;

fn case(
    name: &str,
    starts: &[Pose],
    target: Box<dyn reform_core::formation::Formation>,
    d_min_m: f64,
) -> Case {
    let spec = ProblemSpec::default();
    Case {
        name: name.into(),
        seed: PAPER_SEED,
        problem: Problem {
            vehicles: vehicles_at(starts, &spec),
            target,
            options: PlannerOptions {
                d_min_m,
                ..PlannerOptions::default()
            },
        },
    }
}

/// Poses of `n` vehicles equally spaced on a circle, tangent anticlockwise (docs/model.md (8), (9)).
pub fn on_circle(cx: f64, cy: f64, r: f64, n: usize) -> Vec<Pose> {
    (0..n)
        .map(|i| {
            let th = TAU * i as f64 / n as f64;
            Pose::new(cx + r * th.cos(), cy + r * th.sin(), th + FRAC_PI_2)
        })
        .collect()
}

/// The paper's cases.
pub fn paper_cases() -> Vec<Case> {
    let triangle_starts = [
        Pose::new(0.0, 0.0, 0.0),
        Pose::new(-100.0, -100.0, 0.0),
        Pose::new(100.0, -100.0, 0.0),
    ];
    let mut cases = vec![
        case(
            "paper-triangle-to-circle",
            &triangle_starts,
            circle(300.0, 300.0, 200.0, false),
            40.0,
        ),
        case(
            "paper-10-circle-to-circle",
            &on_circle(0.0, 0.0, 300.0, 10),
            circle(900.0, 900.0, 300.0, false),
            40.0,
        ),
        case(
            "paper-flight-test",
            &triangle_starts,
            circle(300.0, 300.0, 200.0, false),
            20.0,
        ),
    ];
    if let Ok(t) = triangle(900.0, 300.0, 200.0, 100.0, 0.0) {
        cases.push(case(
            "paper-circle-to-triangle",
            &on_circle(300.0, 300.0, 200.0, 3),
            t,
            40.0,
        ));
    }
    cases
}
