//! Criterion benchmark of the continuous-curvature family (`reform_core::cc_steer`): the same
//! 10,000 seeded random queries as `benches/dubins.rs` (radii 50-300 m) with the sharpness of a
//! 10 deg/s roll rate at 20 m/s, answered as a whole path (`steer`) and as a length only
//! (`shortest_length`), the Dubins query on the same inputs for scale, and `pose_at` at ten
//! points along each of 1,000 built paths. Each iteration answers all queries; the time per
//! query is the iteration time divided by the number of queries.
//!
//! Run: `cargo bench -p reform-core --bench cc_steer -- --warm-up-time 1 --measurement-time 3`.

// `criterion_group!` generates a public function that cannot carry a doc comment.
#![allow(missing_docs)]

#[path = "common/random_queries.rs"]
mod random_queries;

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use random_queries::{queries, QUERIES};
use reform_core::cc_steer::CcSteer;
use reform_core::dubins::shortest_length;
use reform_core::path::Path;
use reform_core::steering::Steering;

/// Paths sampled by the `pose_at` benchmark, ten points each.
const SAMPLED_PATHS: usize = 1_000;

fn bench(c: &mut Criterion) {
    let qs = queries();
    let family = CcSteer::from_roll_rate(10f64.to_radians(), 20.0).unwrap();
    let mut g = c.benchmark_group("cc_steer_10k_queries");
    g.throughput(Throughput::Elements(QUERIES as u64));
    g.bench_function("cc_steer", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for (from, to, r) in &qs {
                sum += family.steer(*from, *to, *r).map_or(0.0, |p| p.length());
            }
            black_box(sum)
        })
    });
    g.bench_function("cc_shortest_length", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for (from, to, r) in &qs {
                sum += family.shortest_length(*from, *to, *r).unwrap_or(0.0);
            }
            black_box(sum)
        })
    });
    g.bench_function("dubins_shortest_length", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for (from, to, r) in &qs {
                sum += shortest_length(*from, *to, *r).unwrap_or(0.0);
            }
            black_box(sum)
        })
    });
    g.finish();
    let paths: Vec<_> = qs
        .iter()
        .take(SAMPLED_PATHS)
        .map(|(a, b, r)| family.steer(*a, *b, *r).unwrap())
        .collect();
    let mut g = c.benchmark_group("cc_pose_at_10k");
    g.throughput(Throughput::Elements((SAMPLED_PATHS * 10) as u64));
    g.bench_function("cc_pose_at", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for p in &paths {
                let l = p.length();
                for k in 0..10 {
                    sum += p.pose_at(l * (k as f64 + 0.5) / 10.0).x;
                }
            }
            black_box(sum)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
