//! Cost of the formation layer inside the planner's loop: `slots()` is called once per
//! objective evaluation, so it must be negligible next to the Dubins paths it feeds (a Dubins
//! query costs on the order of a microsecond). (The cost of reading a scenario
//! file is measured in reform-scenario's bench.)
//!
//! Run: `cargo bench -p reform-formations --bench formations -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_main, Criterion};
use reform_core::formation::Formation;
use reform_formations::*;

fn placement() -> Placement {
    Placement::in_box([0.0, 1000.0], [0.0, 1000.0], None)
}

fn formations() -> Vec<(&'static str, Box<dyn Formation>)> {
    vec![
        (
            "circle",
            Box::new(Circle {
                centre_x_m: 300.0,
                centre_y_m: 300.0,
                radius_m: 200.0,
                direction: CircleDirection::Anticlockwise,
                theta_o1_rad: None,
            }),
        ),
        (
            "triangle",
            Box::new(Triangle {
                spacing_along_m: 100.0,
                spacing_lateral_m: 100.0,
                placement: placement(),
            }),
        ),
        (
            "grid",
            Box::new(Grid {
                columns: 4,
                rows: None,
                spacing_along_m: 50.0,
                spacing_lateral_m: 50.0,
                placement: placement(),
            }),
        ),
    ]
}

fn bench_slots(c: &mut Criterion) {
    for (name, f) in formations() {
        let x: Vec<f64> = f.variables().iter().map(|v| 0.5 * (v.lower + v.upper)).collect();
        c.bench_function(&format!("slots/{name}/n=10"), |b| {
            b.iter(|| f.slots(black_box(&x), black_box(10)).unwrap())
        });
    }
}

/// The group (in a private module: `criterion_group!` makes an undocumented `pub fn`).
mod group {
    use super::bench_slots;
    use criterion::{criterion_group, Criterion};
    criterion_group! {
        name = benches;
        config = Criterion::default();
        targets = bench_slots
    }
}
criterion_main!(group::benches);
