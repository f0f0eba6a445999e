//! Seeded random reconfiguration problems: `n` vehicles at random poses in a square region,
//! flying to a random circle (docs/model.md (8), (9)), triangle (the paper's wedge) or line
//! abreast, with the paper's limits by default (v in [15, 20] m/s, R_min = 150 m,
//! d_min = 40 m), or with limits drawn per problem ([`Spread`]).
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
    /// Lines abreast only (slot 0's position searched, heading pinned).
    Line,
    /// Circle or triangle with equal probability.
    Mixed,
    /// Circle, triangle or line, each with probability 1/3.
    All,
}

impl std::str::FromStr for TargetKind {
    type Err = BenchError;
    fn from_str(s: &str) -> Result<Self, BenchError> {
        match s {
            "circle" => Ok(TargetKind::Circle),
            "triangle" => Ok(TargetKind::Triangle),
            "line" => Ok(TargetKind::Line),
            "mixed" => Ok(TargetKind::Mixed),
            "all" => Ok(TargetKind::All),
            _ => Err(BenchError::invalid(
                "target",
                s,
                "must be circle, triangle, line, mixed or all",
            )),
        }
    }
}

/// Give up drawing start positions after this many rejections: with the defaults (3 to 10
/// vehicles 40 m apart in a 400 m square) a draw is rejected with probability well under 1/2,
/// so 10 000 tries fail only when the settings cannot be met.
pub const MAX_REJECTIONS: usize = 10_000;

/// Ranges from which each problem draws its own limits (uniformly, shared by its vehicles),
/// instead of the fixed limits of [`ProblemSpec`].
#[derive(Debug, Clone, PartialEq)]
pub struct Spread {
    /// Minimum turning radius, metres.
    pub r_min_m: [f64; 2],
    /// Maximum speed, m/s.
    pub v_max_mps: [f64; 2],
    /// Minimum speed as a fraction of the maximum one.
    pub v_min_fraction: [f64; 2],
    /// Safety distance, metres.
    pub d_min_m: [f64; 2],
}

impl Spread {
    /// The wide population: R_min 50-200 m, v_max 16-30 m/s with v_min at 0.5-0.9 of it
    /// (speed ranges from 1.6 m/s to 15 m/s wide), d_min 10-60 m.
    pub fn wide() -> Self {
        Spread {
            r_min_m: [50.0, 200.0],
            v_max_mps: [16.0, 30.0],
            v_min_fraction: [0.5, 0.9],
            d_min_m: [10.0, 60.0],
        }
    }
}

/// Limits of one problem (the spec's, or drawn from its [`Spread`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Limits {
    v_min_mps: f64,
    v_max_mps: f64,
    r_min_m: f64,
    d_min_m: f64,
}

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
    /// Spacing of a line's slots, metres.
    pub line_spacing_m: f64,
    /// Half-side of the box in which a triangle's leader or a line's slot 0 is searched, metres.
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
    /// When set, each problem draws its limits from these ranges and the four fixed limits
    /// above are not used.
    pub spread: Option<Spread>,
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
            line_spacing_m: 100.0,
            triangle_box_m: 100.0,
            target: TargetKind::Circle,
            v_min_mps: 15.0,
            v_max_mps: 20.0,
            r_min_m: 150.0,
            d_min_m: 40.0,
            spread: None,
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
    formation_from_json(json, "triangle")
}

/// A formation from its scenario-file form `json`, whose typetag name is `type_name`.
///
/// # Errors
/// [`BenchError::Core`] naming `formation.type` when no formation of that name is registered
/// or it rejects the values.
fn formation_from_json(json: serde_json::Value, type_name: &str) -> Result<Box<dyn Formation>, BenchError> {
    serde_json::from_value(json).map_err(|e| {
        BenchError::Core(reform_core::CoreError::invalid(
            "formation.type",
            type_name,
            e.to_string(),
        ))
    })
}

/// A line abreast whose slot 0 is searched in a box of half-side `box_m` around
/// `(x_m, y_m)`, heading pinned to `heading_deg`, built through its typetag name.
///
/// # Errors
/// [`BenchError::Core`] when no `line` formation is registered or it rejects the values.
pub fn line(
    x_m: f64,
    y_m: f64,
    box_m: f64,
    spacing_m: f64,
    heading_deg: f64,
) -> Result<Box<dyn Formation>, BenchError> {
    let json = serde_json::json!({
        "type": "line",
        "spacing_m": spacing_m,
        "placement": {
            "x_range_m": [x_m - box_m, x_m + box_m],
            "y_range_m": [y_m - box_m, y_m + box_m],
            "heading_deg": heading_deg,
        }
    });
    formation_from_json(json, "line")
}

/// Vehicles with the spec's limits at the given poses, ids `uav1`, `uav2`, ...
pub fn vehicles_at(poses: &[Pose], spec: &ProblemSpec) -> Vec<Vehicle> {
    let limits = Limits {
        v_min_mps: spec.v_min_mps,
        v_max_mps: spec.v_max_mps,
        r_min_m: spec.r_min_m,
        d_min_m: spec.d_min_m,
    };
    vehicles_with(poses, &limits)
}

fn vehicles_with(poses: &[Pose], limits: &Limits) -> Vec<Vehicle> {
    poses
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            Vehicle::new(
                format!("uav{}", i + 1),
                p,
                limits.v_min_mps,
                limits.v_max_mps,
                limits.r_min_m,
            )
        })
        .collect()
}

/// A uniform draw from `[r[0], r[1]]` (the low end when the range is empty).
fn draw(rng: &mut impl Rng, r: [f64; 2]) -> f64 {
    if r[1] > r[0] {
        rng.random_range(r[0]..=r[1])
    } else {
        r[0]
    }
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
    if let Some(sp) = &spec.spread {
        for (field, r) in [
            ("spread.r_min_m", sp.r_min_m),
            ("spread.v_max_mps", sp.v_max_mps),
            ("spread.v_min_fraction", sp.v_min_fraction),
            ("spread.d_min_m", sp.d_min_m),
        ] {
            if !(r[0].is_finite() && r[1].is_finite() && 0.0 < r[0] && r[0] <= r[1]) {
                return Err(BenchError::invalid(
                    field,
                    format!("{r:?}"),
                    "must be 0 < low <= high",
                ));
            }
        }
        if sp.v_min_fraction[1] > 1.0 {
            return Err(BenchError::invalid(
                "spread.v_min_fraction",
                format!("{:?}", sp.v_min_fraction),
                "must be at most 1",
            ));
        }
    }
    let mut rng = rng_of(seed.wrapping_add(index));
    // Drawn first, so that the start positions keep the problem's own d_min apart; the fixed
    // limits draw nothing (the streams of earlier sweeps stay the same).
    let limits = match &spec.spread {
        Some(sp) => {
            let r_min_m = draw(&mut rng, sp.r_min_m);
            let v_max_mps = draw(&mut rng, sp.v_max_mps);
            let v_min_mps = v_max_mps * draw(&mut rng, sp.v_min_fraction);
            let d_min_m = draw(&mut rng, sp.d_min_m);
            Limits {
                v_min_mps,
                v_max_mps,
                r_min_m,
                d_min_m,
            }
        }
        None => Limits {
            v_min_mps: spec.v_min_mps,
            v_max_mps: spec.v_max_mps,
            r_min_m: spec.r_min_m,
            d_min_m: spec.d_min_m,
        },
    };
    let half = spec.region_m / 2.0;
    let mut poses: Vec<Pose> = vec![];
    let mut rejections = 0;
    while poses.len() < spec.vehicles {
        let p = Pose::new(
            rng.random_range(-half..=half),
            rng.random_range(-half..=half),
            rng.random_range(0.0..TAU),
        );
        if poses.iter().all(|q| q.distance_to(&p) >= limits.d_min_m) {
            poses.push(p);
        } else {
            rejections += 1;
            if rejections > MAX_REJECTIONS {
                return Err(BenchError::invalid(
                    "region_m",
                    spec.region_m,
                    format!(
                        "cannot hold {} vehicles {} m apart",
                        spec.vehicles, limits.d_min_m
                    ),
                ));
            }
        }
    }
    let bearing = rng.random_range(0.0..TAU);
    let distance = rng.random_range(spec.target_distance_m[0]..=spec.target_distance_m[1]);
    let (cx, cy) = (distance * bearing.cos(), distance * bearing.sin());
    #[derive(Clone, Copy)]
    enum Drawn {
        Circle,
        Triangle,
        Line,
    }
    let drawn = match spec.target {
        TargetKind::Circle => Drawn::Circle,
        TargetKind::Triangle => Drawn::Triangle,
        TargetKind::Line => Drawn::Line,
        TargetKind::Mixed => {
            if rng.random_bool(0.5) {
                Drawn::Triangle
            } else {
                Drawn::Circle
            }
        }
        TargetKind::All => [Drawn::Circle, Drawn::Triangle, Drawn::Line][rng.random_range(0..3usize)],
    };
    let target = match drawn {
        Drawn::Triangle => {
            let heading_deg = rng.random_range(0.0..360.0);
            triangle(cx, cy, spec.triangle_box_m, spec.triangle_spacing_m, heading_deg)?
        }
        Drawn::Line => {
            let heading_deg = rng.random_range(0.0..360.0);
            line(cx, cy, spec.triangle_box_m, spec.line_spacing_m, heading_deg)?
        }
        Drawn::Circle => {
            let radius = rng.random_range(spec.circle_radius_m[0]..=spec.circle_radius_m[1]);
            circle(cx, cy, radius, rng.random_bool(0.5))
        }
    };
    let problem = Problem {
        vehicles: vehicles_with(&poses, &limits),
        target,
        options: PlannerOptions {
            d_min_m: limits.d_min_m,
            ..PlannerOptions::default()
        },
    };
    problem.validate()?;
    Ok(problem)
}
