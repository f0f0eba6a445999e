//! Criterion benchmarks of the speed-profile code (core/src/speed/speed_envelope.rs,
//! core/src/speed/speed_qp.rs): the exact arrival window, and one smooth on-time profile on a grid of
//! 200 nodes (goal: under 2 ms), built from scratch and re-solved on a built problem.
//!
//! Run: `cargo bench -p reform-core --bench speed_profile -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_main, Criterion};
use reform_core::dubins;
use reform_core::speed_envelope::{arrival_window, SpeedLimits};
use reform_core::speed_qp::{smooth_profile, SpeedQp, DEFAULT_INTERVALS};
use reform_core::Pose;

fn bench(c: &mut Criterion) {
    // A Dubins path of the paper's scale (R = 150 m), a 15 deg bank limit that binds on its
    // arcs (cap sqrt(150 g tan 15 deg) = 19.85 m/s < v_max 22 m/s), start at 19 m/s, join at
    // 16 m/s.
    let path = dubins::shortest(
        Pose::new(0.0, 0.0, 0.0),
        Pose::new(300.0, 500.0, std::f64::consts::PI),
        150.0,
    )
    .expect("a Dubins path");
    let limits = SpeedLimits {
        v_min_mps: 15.0,
        v_max_mps: 22.0,
        accel_max_mps2: 0.5,
        bank_max_rad: Some(15f64.to_radians()),
    };
    let (v0, v1) = (19.0, 16.0);
    let w = arrival_window(&path, &limits, v0, v1).expect("a window");
    let t = 0.5 * (w.earliest_s + w.latest_s);

    c.bench_function("arrival_window", |b| {
        b.iter(|| arrival_window(black_box(&path), &limits, v0, v1))
    });
    c.bench_function("profile_200_nodes_build_and_solve", |b| {
        b.iter(|| smooth_profile(black_box(&path), &limits, v0, v1, t, DEFAULT_INTERVALS))
    });
    let mut qp = SpeedQp::new(&path, &limits, v0, v1, DEFAULT_INTERVALS).expect("a problem");
    eprintln!(
        "profile grid: {} nodes, path {:.1} m, window [{:.3}, {:.3}] s, T = {:.3} s",
        qp.nodes_m().len(),
        path.length(),
        w.earliest_s,
        w.latest_s,
        t
    );
    c.bench_function("profile_200_nodes_resolve", |b| b.iter(|| qp.solve(black_box(t))));
    eprintln!("QP solves per profile: {}", qp.last_solves());
}

// criterion_group! generates an undocumented pub fn.
#[allow(missing_docs)]
mod group {
    criterion::criterion_group!(benches, super::bench);
}
use group::benches;
criterion_main!(benches);
