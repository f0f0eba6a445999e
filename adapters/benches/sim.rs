//! Criterion benchmarks of the simulator: the paper's three vehicles for 150 s at 50 Hz (goal:
//! under 150 ms per run, 1000 times faster than real time), in calm air and in gusty wind,
//! and a fleet of copies of the paper's case, sequential against parallel vehicle updates.
//!
//! Run: `cargo bench -p reform-adapters --bench sim -- --warm-up-time 1 --measurement-time 3`.

#[path = "../tests/support/paper_case.rs"]
mod paper_case;

use criterion::{criterion_main, BenchmarkId, Criterion};
use reform_adapters::sim::{simulate, AircraftParams, SimConfig, WindConfig};
use reform_core::plan::Plan;
use reform_core::Pose;
use std::hint::black_box;

fn config(wind: WindConfig) -> SimConfig {
    SimConfig {
        duration_s: Some(150.0),
        wind,
        seed: 1,
        ..SimConfig::default()
    }
}

/// `copies` copies of the paper's plan, each moved 3 km east of the previous one.
fn fleet(plan: &Plan, copies: usize) -> Plan {
    let mut out = plan.clone();
    out.vehicles.clear();
    for c in 0..copies {
        for v in &plan.vehicles {
            let mut v = v.clone();
            let dx = 3000.0 * c as f64;
            v.path = v.path.translated(dx, 0.0);
            v.slot_pose = Pose::new(v.slot_pose.x + dx, v.slot_pose.y, v.slot_pose.heading);
            v.id = format!("{}-{c}", v.id);
            out.vehicles.push(v);
        }
    }
    out
}

fn bench(c: &mut Criterion) {
    let plan = paper_case::plan();
    let aircraft: Vec<AircraftParams> = paper_case::vehicles()
        .iter()
        .map(AircraftParams::from_vehicle)
        .collect();
    let mut g = c.benchmark_group("sim_paper_3_vehicles_150s_50hz");
    for (name, wind) in [
        ("calm", WindConfig::calm()),
        ("gusty_5mps", WindConfig::gusty(5.0, 0.8)),
    ] {
        let cfg = config(wind);
        g.bench_function(name, |b| {
            b.iter(|| simulate(black_box(&plan), &aircraft, &cfg).unwrap())
        });
    }
    g.finish();

    // Hold pattern and slots are per copy: fly them straight so copies stay independent.
    let mut g = c.benchmark_group("sim_fleet_150s_50hz");
    g.sample_size(10);
    for copies in [4, 16] {
        let big = fleet(&plan, copies);
        let ac: Vec<AircraftParams> = (0..copies).flat_map(|_| aircraft.clone()).collect();
        for (mode, threshold) in [("sequential", usize::MAX), ("parallel", 1)] {
            let cfg = SimConfig {
                parallel_min_vehicles: threshold,
                hold: Some(reform_adapters::sim::HoldPattern::Straight),
                ..config(WindConfig::calm())
            };
            g.bench_with_input(BenchmarkId::new(mode, big.vehicles.len()), &big, |b, p| {
                b.iter(|| simulate(black_box(p), &ac, &cfg).unwrap())
            });
        }
    }
    g.finish();
}

// The macro's generated function has no doc comment.
#[allow(missing_docs)]
mod group {
    criterion::criterion_group!(benches, super::bench);
}
criterion_main!(group::benches);
