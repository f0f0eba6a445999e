//! Criterion benchmark of Dubins shortest-path queries: the same 10,000 seeded random
//! queries answered by reform (`shortest`, and the length-only fast path `shortest_length`) and
//! by the `dubins_paths` crate, in one run. Each iteration answers all 10,000 queries; the
//! throughput is reported in queries per second, so the time per query is the iteration time
//! divided by 10,000.
//!
//! Run: `cargo bench -p reform-core --bench dubins -- --warm-up-time 1 --measurement-time 3`.

// `criterion_group!` generates a public function that cannot carry a doc comment.
#![allow(missing_docs)]

#[path = "common/random_queries.rs"]
mod random_queries;

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use dubins_paths::f64::{DubinsPath as Their, PosRot};
use random_queries::{queries, QUERIES};
use reform_core::dubins::{shortest, shortest_in, shortest_length, WordSet};

/// The benchmark group: the same queries for each implementation.
fn bench(c: &mut Criterion) {
    let qs = queries();
    let theirs: Vec<(PosRot, PosRot, f64)> = qs
        .iter()
        .map(|(a, b, r)| {
            (
                PosRot::from_floats(a.x, a.y, a.heading),
                PosRot::from_floats(b.x, b.y, b.heading),
                *r,
            )
        })
        .collect();
    let mut g = c.benchmark_group("dubins_10k_queries");
    g.throughput(Throughput::Elements(QUERIES as u64));
    g.bench_function("reform_shortest", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for (from, to, r) in &qs {
                sum += shortest(*from, *to, *r).map_or(0.0, |p| p.length());
            }
            black_box(sum)
        })
    });
    g.bench_function("reform_shortest_length", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for (from, to, r) in &qs {
                sum += shortest_length(*from, *to, *r).unwrap_or(0.0);
            }
            black_box(sum)
        })
    });
    g.bench_function("reform_shortest_csc", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for (from, to, r) in &qs {
                sum += shortest_in(*from, *to, *r, WordSet::CSC).map_or(0.0, |p| p.length());
            }
            black_box(sum)
        })
    });
    g.bench_function("dubins_paths_shortest_from", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for (from, to, r) in &theirs {
                sum += Their::shortest_from(*from, *to, *r).map_or(0.0, |p| p.length());
            }
            black_box(sum)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
