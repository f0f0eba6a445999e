//! The reconfiguration cases of Chen et al. 2018 (docs/model.md, "The paper's cases"), each
//! written once: as the scenario files `scenarios/*.toml` that ship with reform, compiled into
//! this crate. `reform plan` with no argument, the examples, the tests and the benchmarks all
//! read them from here, so a case can never differ between a file a user copies and the figure
//! a document gives for it.
//!
//! ```
//! use reform_scenario::paper_cases::{self, PaperCase};
//!
//! let problem = paper_cases::triangle_to_circle();
//! assert_eq!(problem.vehicles.len(), 3);
//! let ten = PaperCase::TenCircleToCircle.scenario();
//! assert_eq!(ten.problem.vehicles.len(), 10);
//! assert_eq!(ten.seed, 7);
//! ```

use crate::scenario_file::Scenario;
use reform_core::problem::Problem;

/// One of the paper's cases, as shipped in `scenarios/`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum PaperCase {
    /// `triangle_to_circle.toml`: the paper's simulation, three vehicles from a triangle
    /// (headings east) to a circle about a target; the built-in default of `reform plan`.
    TriangleToCircle,
    /// `triangle_to_circle_alt.toml`: the same starts read with the triangle flying north.
    TriangleToCircleAlt,
    /// `circle_to_triangle.toml`: the way back, from the circle to a wedge whose leader's
    /// position is free in a box.
    CircleToTriangle,
    /// `ten_circle_to_circle.toml`: ten vehicles from one circle to another, optimal slot
    /// assignment (the geometry is ours: the paper gives none).
    TenCircleToCircle,
    /// `flight_test.toml`: the paper's flight test, `d_min` 20 m, with an acceleration limit.
    FlightTest,
}

impl PaperCase {
    /// Every case, in the order of the files' names.
    pub const ALL: [PaperCase; 5] = [
        PaperCase::CircleToTriangle,
        PaperCase::FlightTest,
        PaperCase::TenCircleToCircle,
        PaperCase::TriangleToCircle,
        PaperCase::TriangleToCircleAlt,
    ];

    /// The file's name in `scenarios/`.
    pub fn file_name(self) -> &'static str {
        match self {
            PaperCase::TriangleToCircle => "triangle_to_circle.toml",
            PaperCase::TriangleToCircleAlt => "triangle_to_circle_alt.toml",
            PaperCase::CircleToTriangle => "circle_to_triangle.toml",
            PaperCase::TenCircleToCircle => "ten_circle_to_circle.toml",
            PaperCase::FlightTest => "flight_test.toml",
        }
    }

    /// The file's text, as shipped.
    pub fn toml(self) -> &'static str {
        match self {
            PaperCase::TriangleToCircle => {
                include_str!("../../scenarios/triangle_to_circle.toml")
            }
            PaperCase::TriangleToCircleAlt => {
                include_str!("../../scenarios/triangle_to_circle_alt.toml")
            }
            PaperCase::CircleToTriangle => {
                include_str!("../../scenarios/circle_to_triangle.toml")
            }
            PaperCase::TenCircleToCircle => {
                include_str!("../../scenarios/ten_circle_to_circle.toml")
            }
            PaperCase::FlightTest => include_str!("../../scenarios/flight_test.toml"),
        }
    }

    /// The case as a validated scenario: its problem, seed and budget as the file gives them.
    ///
    /// # Panics
    /// Never for the shipped files: each is compiled in and read by this crate's tests
    /// (`every_paper_case_reads`), so a file that failed to read would fail the build's tests.
    pub fn scenario(self) -> Scenario {
        match Scenario::from_toml_str(self.toml()) {
            Ok(s) => s,
            Err(e) => panic!("the shipped scenarios/{} does not read: {e}", self.file_name()),
        }
    }

    /// The case's reconfiguration problem.
    pub fn problem(self) -> Problem {
        self.scenario().problem
    }
}

/// The paper's simulation, triangle to circle ([`PaperCase::TriangleToCircle`]): three vehicles
/// at (0, 0), (-100, -100) and (100, -100), heading east, to a circle of centre (300, 300) and
/// radius 200 m flown anticlockwise; `R_min` 150 m, speed in [15, 20] m/s, `d_min` 40 m, fixed
/// slot order.
pub fn triangle_to_circle() -> Problem {
    PaperCase::TriangleToCircle.problem()
}

/// The ten-vehicle case, circle to circle ([`PaperCase::TenCircleToCircle`]): ten vehicles
/// equally spaced on a circle of centre (0, 0) and radius 400 m, flying it anticlockwise, to a
/// circle of centre (1500, 1000) and radius 300 m; the paper's envelope and `d_min`, with the
/// optimal slot assignment.
pub fn ten_circle_to_circle() -> Problem {
    PaperCase::TenCircleToCircle.problem()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_paper_case_reads() {
        for case in PaperCase::ALL {
            let s = case.scenario();
            assert!(!s.problem.vehicles.is_empty(), "{case:?}");
        }
    }

    #[test]
    fn every_shipped_file_is_a_paper_case_and_the_same_text() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
        for case in PaperCase::ALL {
            let on_disk = std::fs::read_to_string(dir.join(case.file_name())).unwrap();
            assert_eq!(on_disk, case.toml(), "{}", case.file_name());
        }
    }

    #[test]
    fn the_ten_vehicle_case_has_the_documented_geometry() {
        let p = ten_circle_to_circle();
        assert_eq!(p.vehicles.len(), 10);
        for (i, v) in p.vehicles.iter().enumerate() {
            let angle = std::f64::consts::TAU * i as f64 / 10.0;
            // The file's coordinates are the shortest decimal forms of 400 cos and 400 sin, so
            // they read back bit for bit; the heading goes through degrees (one rounding).
            assert_eq!(v.start.x, 400.0 * angle.cos());
            assert_eq!(v.start.y, 400.0 * angle.sin());
            let tangent = angle + std::f64::consts::FRAC_PI_2;
            assert!(reform_core::angle::signed_difference(v.start.heading, tangent).abs() < 1e-12);
        }
    }
}
