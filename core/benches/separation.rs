//! Criterion benchmarks of the separation scan (core/src/planning/separation.rs) at the bench's
//! scale: seeded random Dubins tracks of three to five vehicles (starts in a 400 m square,
//! goals on a line 100 m apart, 300 to 600 m away, R = 150 m), flown at constant speeds that
//! arrive together. Each iteration scans all [`CASES`] cases once: the full minimum with the
//! tightest certificate (as the planner's final evaluation asks for it), and the scan that
//! stops below 40 m and certifies only that (as against a feasible bound). Also the two broad
//! phase steps (core/src/planning/separation_broad_phase.rs) on the coarse positions of four
//! and of twelve vehicles (either side of `ALL_PAIRS_MAX_VEHICLES`).
//!
//! Run: `cargo bench -p reform-core --bench separation -- --warm-up-time 1 --measurement-time 3`.

// `criterion_group!` generates a public function that cannot carry a doc comment.
#![allow(missing_docs)]

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_core::dubins;
use reform_core::separation::{min_separation_certified_until, PreparedTrack, Track, COARSE_INTERVALS};
use reform_core::separation_broad_phase::{candidate_pairs, closest_pair};
use reform_core::Pose;
use std::f64::consts::TAU;

/// Cases per iteration.
const CASES: usize = 64;
/// Seed of the cases.
const SEED: u64 = 2018;

/// One case: `n` tracks and their common arrival time.
fn case(rng: &mut ChaCha8Rng, n: usize) -> (Vec<PreparedTrack>, f64) {
    let (bearing, distance) = (rng.random_range(0.0..TAU), rng.random_range(300.0..600.0));
    let heading = rng.random_range(0.0..TAU);
    let paths: Vec<_> = (0..n)
        .map(|i| {
            let from = Pose::new(
                rng.random_range(-200.0..200.0),
                rng.random_range(-200.0..200.0),
                rng.random_range(0.0..TAU),
            );
            let along = 100.0 * (i as f64 - 0.5 * (n - 1) as f64);
            let to = Pose::new(
                distance * bearing.cos() - along * heading.sin(),
                distance * bearing.sin() + along * heading.cos(),
                heading,
            );
            dubins::shortest(from, to, 150.0).expect("a Dubins path")
        })
        .collect();
    // Arrive together at 18 m/s along the longest path.
    let horizon = paths.iter().map(|p| p.length()).fold(0.0, f64::max) / 18.0;
    let tracks = paths
        .iter()
        .map(|p| PreparedTrack::new(p, p.length() / horizon))
        .collect();
    (tracks, horizon)
}

/// The coarse positions of a case (every track at the coarse pass's times).
fn coarse_positions(tracks: &[PreparedTrack], horizon: f64) -> Vec<[f64; 2]> {
    (0..=COARSE_INTERVALS)
        .flat_map(|k| {
            let t = horizon * (k as f64 / COARSE_INTERVALS as f64);
            tracks.iter().map(move |tr| tr.state_at(t).0)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let mut g = c.benchmark_group("min_separation_64_cases");
    g.throughput(Throughput::Elements(CASES as u64));
    for n in [3, 4, 5] {
        let cases: Vec<_> = (0..CASES).map(|_| case(&mut rng, n)).collect();
        // The full minimum, and the scan against a feasible bound (stop and certificate at
        // the paper's safety distance, 40 m), as most of the planner's evaluations ask for it.
        for (name, level) in [("full", 0.0), ("until_40m", 40.0)] {
            let need = if level > 0.0 { level } else { f64::INFINITY };
            g.bench_function(format!("{name}_{n}_vehicles"), |b| {
                b.iter(|| {
                    let mut sum = 0.0;
                    for (tracks, horizon) in &cases {
                        let m = min_separation_certified_until(black_box(tracks), *horizon, level, need);
                        sum += m.map_or(0.0, |m| m.lower_bound_m);
                    }
                    black_box(sum)
                })
            });
        }
    }
    g.finish();

    let mut g = c.benchmark_group("broad_phase_64_cases");
    g.throughput(Throughput::Elements(CASES as u64));
    for n in [4, 12] {
        let cases: Vec<_> = (0..CASES)
            .map(|_| {
                let (tracks, horizon) = case(&mut rng, n);
                let speeds: Vec<f64> = tracks.iter().map(Track::speed_bound_mps).collect();
                let positions = coarse_positions(&tracks, horizon);
                // The threshold the scan asks for: the coarse minimum.
                let threshold = (0..=COARSE_INTERVALS)
                    .filter_map(|k| closest_pair(&positions[k * n..(k + 1) * n]))
                    .map(|(d2, _)| d2.sqrt())
                    .fold(f64::INFINITY, f64::min);
                (positions, speeds, horizon, threshold)
            })
            .collect();
        g.bench_function(format!("closest_pair_{n}_vehicles"), |b| {
            b.iter(|| {
                let mut sum = 0.0;
                for (positions, _, _, _) in &cases {
                    for k in 0..=COARSE_INTERVALS {
                        sum += closest_pair(black_box(&positions[k * n..(k + 1) * n])).map_or(0.0, |p| p.0);
                    }
                }
                black_box(sum)
            })
        });
        g.bench_function(format!("candidate_pairs_{n}_vehicles"), |b| {
            b.iter(|| {
                let mut count = 0;
                for (positions, speeds, horizon, threshold) in &cases {
                    let pairs = candidate_pairs(
                        black_box(positions),
                        n,
                        speeds,
                        *horizon,
                        COARSE_INTERVALS,
                        *threshold,
                    );
                    count += pairs.len();
                }
                black_box(count)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
