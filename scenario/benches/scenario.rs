//! Cost of reading a scenario file: parse and validate the ten-vehicle case.
//!
//! Run: `cargo bench -p reform-scenario --bench scenario -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_main, Criterion};
use reform_scenario::Scenario;

fn bench_parse(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenarios/ten_circle_to_circle.toml"
    );
    let text = std::fs::read_to_string(path).unwrap();
    c.bench_function("scenario/parse+validate/ten_circle_to_circle", |b| {
        b.iter(|| Scenario::from_toml_str(black_box(&text)).unwrap())
    });
}

/// The group (in a private module: `criterion_group!` makes an undocumented `pub fn`).
mod group {
    use super::bench_parse;
    use criterion::{criterion_group, Criterion};
    criterion_group! {
        name = benches;
        config = Criterion::default();
        targets = bench_parse
    }
}
criterion_main!(group::benches);
