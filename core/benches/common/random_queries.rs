//! The seeded random queries shared by the path benchmarks (`benches/dubins.rs`,
//! `benches/cc_steer.rs`), so that every family is timed on the same inputs.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_core::Pose;
use std::f64::consts::TAU;

/// Number of queries per iteration.
pub const QUERIES: usize = 10_000;
/// Seed of the queries.
pub const SEED: u64 = 2018;

/// The queries: positions uniform in a 2 km square, headings uniform, radii in [50, 300] m
/// (the paper's scale: vehicles a few hundred metres apart, radii of 100-200 m).
pub fn queries() -> Vec<(Pose, Pose, f64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    (0..QUERIES)
        .map(|_| {
            let mut pose = || {
                Pose::new(
                    rng.random_range(-1000.0..1000.0),
                    rng.random_range(-1000.0..1000.0),
                    rng.random_range(0.0..TAU),
                )
            };
            let (a, b) = (pose(), pose());
            (a, b, rng.random_range(50.0..300.0))
        })
        .collect()
}
