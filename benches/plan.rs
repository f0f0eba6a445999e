//! One whole plan (objective + PSO + plan assembly) of the paper's cases, with the default
//! budget: goal under 5 ms for the three-vehicle triangle-to-circle case and under 50 ms for
//! the ten-vehicle circle-to-circle case (release). Also one objective evaluation of each, the
//! unit the optimisers spend, and the triangle-to-circle case with the clothoid family
//! (`planner.path = "clothoid"`, continuous-curvature paths).
//!
//! Run: `cargo bench --bench plan -- --warm-up-time 1 --measurement-time 3`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use reform_core::optimizer::Objective;
use reform_core::path_family::PathFamily;
use reform_core::planner::{Planner, DEFAULT_BUDGET, DEFAULT_SEED};
use reform_optimizers::Pso;
use reform_scenario::paper_cases::{ten_circle_to_circle, triangle_to_circle};

fn whole_plans(c: &mut Criterion) {
    let pso = Pso::default();
    let mut clothoid = triangle_to_circle();
    clothoid.options.path_family = PathFamily::CLOTHOID;
    for (name, problem) in [
        ("plan/triangle_to_circle_3", triangle_to_circle()),
        ("plan/circle_to_circle_10", ten_circle_to_circle()),
        ("plan/triangle_to_circle_3_clothoid", clothoid),
    ] {
        let planner = Planner::new(problem).expect("the paper's case is valid");
        c.bench_function(name, |b| {
            b.iter(|| {
                let plan = planner.plan(&pso, DEFAULT_BUDGET, DEFAULT_SEED).expect("plans");
                black_box(plan.formation_time_s)
            });
        });
        let objective = planner.objective().expect("valid");
        let x: Vec<f64> = objective
            .search_space()
            .lower
            .iter()
            .zip(&objective.search_space().upper)
            .map(|(lo, hi)| 0.5 * (lo + hi))
            .collect();
        c.bench_function(&name.replace("plan/", "evaluate/"), |b| {
            b.iter(|| black_box(objective.evaluate(black_box(&x))));
        });
    }
}

// `criterion_group!` generates a public function that cannot carry a doc comment.
#[allow(missing_docs)]
mod group {
    use super::*;
    criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = whole_plans
    }
}
criterion_main!(group::benches);
