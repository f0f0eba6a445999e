//! Criterion benchmark of each optimiser on the paper's triangle-to-circle objective (docs/model.md
//! (13)) with the same budget of 3,000 evaluations and the same seed: the time of one whole run
//! per optimiser, on the planner's objective as `Planner::plan` builds it. What each run finds
//! (T, feasibility, evaluations) is printed once before the timings, so the speed of a method
//! is never read apart from its answer. `reform bench` compares the same optimisers over 104
//! problems; this bench gives the statistics of one case.
//!
//! Run: `cargo bench -p reform-optimizers --bench optimizers -- --warm-up-time 1 --measurement-time 3`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use reform_core::optimizer::{Budget, Optimizer};
use reform_core::planner::Planner;
use reform_optimizers::{ArgminPso, GridSearch, NelderMead, Pso, RandomSearch, SimulatedAnnealing};
use reform_scenario::paper_cases::triangle_to_circle;

/// Evaluations per run: the paper's 30 particles x 100 iterations, as in `reform bench`.
const EVALUATIONS: usize = 3_000;
/// Seed of every run.
const SEED: u64 = 7;

fn optimizers(c: &mut Criterion) {
    let planner = Planner::new(triangle_to_circle()).expect("the paper's case is valid");
    let objective = planner.objective().expect("valid");
    let space = objective.search_space().clone();
    let methods: Vec<Box<dyn Optimizer>> = vec![
        Box::new(Pso::default()),
        Box::new(ArgminPso::default()),
        Box::new(NelderMead::default()),
        Box::new(SimulatedAnnealing::default()),
        Box::new(RandomSearch {}),
        Box::new(GridSearch {}),
    ];
    let budget = Budget::Evaluations(EVALUATIONS);
    for m in &methods {
        let r = m
            .minimize(&objective, &space, budget, SEED)
            .expect("the settings are valid");
        println!(
            "{}: T = {:.3} s, feasible {}, {} evaluations",
            m.name(),
            r.best.value,
            r.best.is_feasible(),
            r.evaluations
        );
    }
    let mut g = c.benchmark_group("optimizers/triangle_to_circle_3");
    g.sample_size(10);
    for m in &methods {
        g.bench_function(m.name(), |b| {
            b.iter(|| {
                let r = m.minimize(&objective, &space, budget, SEED).expect("valid");
                black_box(r.best.value)
            });
        });
    }
    g.finish();
}

// `criterion_group!` generates a public function that cannot carry a doc comment.
#[allow(missing_docs)]
mod group {
    use super::*;
    criterion_group!(benches, optimizers);
}
criterion_main!(group::benches);
