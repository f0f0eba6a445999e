//! Seeded random reconfiguration problems: `n` vehicles at random poses in a square region,
//! flying to a random circle (docs/model.md (8), (9)) or triangle (the paper's wedge), with the
//! paper's limits by default (v in [15, 20] m/s, R_min = 150 m, d_min = 40 m).
//!
//! Start positions are drawn with rejection so that no two vehicles start closer than
//! `d_min` (a problem that violates (5) at t = 0 is infeasible whatever the method). Problem
//! `i` of a sweep with base seed `s` is drawn from the ChaCha8 stream seeded with `s + i`,
//! so any problem can be rebuilt alone.

use crate::error::BenchError;
use rand::Rng;
use reform_core::formation::Formation;
use reform_core::problem::{PlannerOptions, Problem};
use reform_core::vehicle::Vehicle;
use reform_core::Pose;
use reform_formations::circle::{Circle, CircleDirection};
use reform_optimizers::run::rng_of;
use std::f64::consts::TAU;

/// Which target formations the generator draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetKind {
    /// Circles only.
    Circle,
    /// Triangles only.
    Triangle,
    /// Circle or triangle with equal probability.
    Mixed,
}

impl std::str::FromStr for TargetKind {
    type Err = BenchError;
    fn from_str(s: &str) -> Result<Self, BenchError> {
        match s {
            "circle" => Ok(TargetKind::Circle),
            "triangle" => Ok(TargetKind::Triangle),
            "mixed" => Ok(TargetKind::Mixed),
            _ => Err(BenchError::invalid(
                "target",
                s,
                "must be circle, triangle or mixed",
            )),
        }
    }
}

/// Give up drawing start positions after this many rejections: with the defaults (3 to 10
/// vehicles 40 m apart in a 400 m square) a draw is rejected with probability well under 1/2,
/// so 10 000 tries fail only when the settings cannot be met.
pub const MAX_REJECTIONS: usize = 10_000;

/// The settings of the random problems.
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemSpec {
    /// Number of vehicles.
    pub vehicles: usize,
    /// Side of the square start region centred on the origin, metres.
    pub region_m: f64,
    /// Distance range of the target's centre from the origin, metres.
    pub target_distance_m: [f64; 2],
    /// Circle radius range, metres.
    pub circle_radius_m: [f64; 2],
    /// Triangle spacing (along and lateral), metres.
    pub triangle_spacing_m: f64,
    /// Half-side of the box in which a triangle's leader is searched, metres.
    pub triangle_box_m: f64,
    /// Which formations.
    pub target: TargetKind,
    /// Speed limits, m/s.
    pub v_min_mps: f64,
    /// Speed limits, m/s.
    pub v_max_mps: f64,
    /// Minimum turning radius, metres.
    pub r_min_m: f64,
    /// Safety distance, metres.
    pub d_min_m: f64,
}

impl Default for ProblemSpec {
    /// The paper's limits and geometry: three vehicles in a 400 m square, a target 300 to 600 m
    /// away (the paper's circle is 424 m from its first vehicle), circle radius 150 to 300 m.
    fn default() -> Self {
        ProblemSpec {
            vehicles: 3,
            region_m: 400.0,
            target_distance_m: [300.0, 600.0],
            circle_radius_m: [150.0, 300.0],
            triangle_spacing_m: 100.0,
            triangle_box_m: 100.0,
            target: TargetKind::Circle,
            v_min_mps: 15.0,
            v_max_mps: 20.0,
            r_min_m: 150.0,
            d_min_m: 40.0,
        }
    }
}

/// A circle target.
pub fn circle(centre_x_m: f64, centre_y_m: f64, radius_m: f64, clockwise: bool) -> Box<dyn Formation> {
    Box::new(Circle {
        centre_x_m,
        centre_y_m,
        radius_m,
        direction: if clockwise {
            CircleDirection::Clockwise
        } else {
            CircleDirection::Anticlockwise
        },
        theta_o1_rad: None,
    })
}

/// A triangle (wedge) target whose leader is searched in a box of half-side `box_m` around
/// `(x_m, y_m)`, heading pinned to `heading_deg`. Built through its typetag name, so the
/// generator needs nothing of the formation but its scenario-file form.
///
/// # Errors
/// [`BenchError::Core`] when no `triangle` formation is registered or it rejects the values.
pub fn triangle(
    x_m: f64,
    y_m: f64,
    box_m: f64,
    spacing_m: f64,
    heading_deg: f64,
) -> Result<Box<dyn Formation>, BenchError> {
    let json = serde_json::json!({
        "type": "triangle",
        "spacing_along_m": spacing_m,
        "spacing_lateral_m": spacing_m,
        "placement": {
            "x_range_m": [x_m - box_m, x_m + box_m],
            "y_range_m": [y_m - box_m, y_m + box_m],
            "heading_deg": heading_deg,
        }
    });
    serde_json::from_value(json).map_err(|e| {
        BenchError::Core(reform_core::CoreError::invalid(
            "formation.type",
            "triangle",
            e.to_string(),
        ))
    })
}

/// Vehicles with the spec's limits at the given poses, ids `uav1`, `uav2`, ...
pub fn vehicles_at(poses: &[Pose], spec: &ProblemSpec) -> Vec<Vehicle> {
    poses
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            Vehicle::new(
                format!("uav{}", i + 1),
                p,
                spec.v_min_mps,
                spec.v_max_mps,
                spec.r_min_m,
            )
        })
        .collect()
}

/// Random problem number `index` of a sweep with base seed `seed`.
///
/// # Errors
/// [`BenchError`] when the spec is invalid (e.g. the vehicles do not fit the region) or the
/// drawn problem fails validation.
pub fn random_problem(spec: &ProblemSpec, seed: u64, index: u64) -> Result<Problem, BenchError> {
    if spec.vehicles == 0 {
        return Err(BenchError::invalid("vehicles", 0, "must be >= 1"));
    }
    for (field, r) in [
        ("target_distance_m", spec.target_distance_m),
        ("circle_radius_m", spec.circle_radius_m),
    ] {
        if !(r[0].is_finite() && r[1].is_finite() && 0.0 <= r[0] && r[0] <= r[1]) {
            return Err(BenchError::invalid(
                field,
                format!("{r:?}"),
                "must be 0 <= low <= high",
            ));
        }
    }
    for (field, v) in [("region_m", spec.region_m), ("d_min_m", spec.d_min_m)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(BenchError::invalid(field, v, "must be finite and > 0"));
        }
    }
    let mut rng = rng_of(seed.wrapping_add(index));
    let half = spec.region_m / 2.0;
    let mut poses: Vec<Pose> = vec![];
    let mut rejections = 0;
    while poses.len() < spec.vehicles {
        let p = Pose::new(
            rng.random_range(-half..=half),
            rng.random_range(-half..=half),
            rng.random_range(0.0..TAU),
        );
        if poses.iter().all(|q| q.distance_to(&p) >= spec.d_min_m) {
            poses.push(p);
        } else {
            rejections += 1;
            if rejections > MAX_REJECTIONS {
                return Err(BenchError::invalid(
                    "region_m",
                    spec.region_m,
                    format!("cannot hold {} vehicles {} m apart", spec.vehicles, spec.d_min_m),
                ));
            }
        }
    }
    let bearing = rng.random_range(0.0..TAU);
    let distance = rng.random_range(spec.target_distance_m[0]..=spec.target_distance_m[1]);
    let (cx, cy) = (distance * bearing.cos(), distance * bearing.sin());
    let use_triangle = match spec.target {
        TargetKind::Circle => false,
        TargetKind::Triangle => true,
        TargetKind::Mixed => rng.random_bool(0.5),
    };
    let target = if use_triangle {
        let heading_deg = rng.random_range(0.0..360.0);
        triangle(cx, cy, spec.triangle_box_m, spec.triangle_spacing_m, heading_deg)?
    } else {
        let radius = rng.random_range(spec.circle_radius_m[0]..=spec.circle_radius_m[1]);
        circle(cx, cy, radius, rng.random_bool(0.5))
    };
    let problem = Problem {
        vehicles: vehicles_at(&poses, spec),
        target,
        options: PlannerOptions {
            d_min_m: spec.d_min_m,
            ..PlannerOptions::default()
        },
    };
    problem.validate()?;
    Ok(problem)
}
