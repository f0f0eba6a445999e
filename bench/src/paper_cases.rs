//! The paper's cases (Chen et al. 2018; docs/model.md, "The paper's cases") as bench problems:
//! the problems of the shipped scenario files (`reform_scenario::paper_cases`), so the bench
//! measures exactly what `reform plan scenarios/<file>` plans. The methods run with
//! [`PAPER_SEED`], the same for every method, rather than each file's seed.

use crate::runner::Case;
use reform_scenario::paper_cases::PaperCase;

/// Seed given to the methods on the paper's cases.
pub const PAPER_SEED: u64 = 2018;

/// The paper's cases, named `paper-<case>`.
pub fn paper_cases() -> Vec<Case> {
    [
        ("paper-triangle-to-circle", PaperCase::TriangleToCircle),
        ("paper-10-circle-to-circle", PaperCase::TenCircleToCircle),
        ("paper-flight-test", PaperCase::FlightTest),
        ("paper-circle-to-triangle", PaperCase::CircleToTriangle),
    ]
    .into_iter()
    .map(|(name, case)| Case {
        name: name.into(),
        seed: PAPER_SEED,
        problem: case.problem(),
    })
    .collect()
}
