//! The sweep: every method on every problem of a shard with the same evaluation budget, one
//! after the other (wall times are single-run times), checking a cancellation flag between
//! problems so that an interrupted sweep keeps every problem it finished.

use crate::error::BenchError;
use crate::method::Method;
use crate::record::{fill_gaps, RunRecord, TracePoint};
use crate::shard::Shard;
use reform_core::problem::Problem;
use std::sync::atomic::{AtomicBool, Ordering};

/// One problem of a sweep.
#[derive(Debug)]
pub struct Case {
    /// Unique name, e.g. `random-0007`.
    pub name: String,
    /// Seed given to every method on this problem.
    pub seed: u64,
    /// The problem.
    pub problem: Problem,
}

/// What a sweep produced.
#[derive(Debug, Default)]
pub struct Sweep {
    /// One record per finished problem and method, gaps filled.
    pub records: Vec<RunRecord>,
    /// Convergence traces of the finished runs.
    pub traces: Vec<TracePoint>,
    /// Whether the sweep was cancelled before its end.
    pub cancelled: bool,
    /// Runs that ended in an error (problem, method, message); they count as failures.
    pub errors: Vec<(String, String, String)>,
}

/// Runs `methods` on the cases of `shard` with `budget` evaluations each. `progress` is told
/// (finished, total) after each problem. When `cancel` becomes true the sweep stops before the
/// next problem (a problem is kept only if every method finished on it).
pub fn run_sweep(
    cases: &[Case],
    methods: &[Box<dyn Method>],
    budget: usize,
    shard: Shard,
    cancel: &AtomicBool,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Sweep, BenchError> {
    if budget == 0 {
        return Err(BenchError::invalid("budget", budget, "must be >= 1 evaluation"));
    }
    let mine: Vec<&Case> = cases
        .iter()
        .enumerate()
        .filter(|(i, _)| shard.contains(*i))
        .map(|(_, c)| c)
        .collect();
    let mut sweep = Sweep::default();
    for (done, case) in mine.iter().enumerate() {
        if cancel.load(Ordering::SeqCst) {
            sweep.cancelled = true;
            break;
        }
        let mut records = vec![];
        let mut traces = vec![];
        for m in methods {
            let name = m.name();
            match m.solve(&case.problem, budget, case.seed) {
                Ok(r) => {
                    let success = r.best.is_feasible() && r.best.value.is_finite();
                    traces.extend(
                        r.history
                            .iter()
                            .filter(|h| h.best.is_feasible())
                            .map(|h| TracePoint {
                                problem: case.name.clone(),
                                optimizer: name.clone(),
                                evaluations: h.evaluations,
                                best_t_s: h.best.value,
                            }),
                    );
                    records.push(RunRecord {
                        problem: case.name.clone(),
                        optimizer: name,
                        seed: case.seed,
                        success,
                        t_s: success.then_some(r.best.value),
                        gap: None,
                        gap_to_reference: None,
                        evaluations: r.evaluations,
                        wall_time_s: r.wall_time_s,
                    });
                }
                Err(e) => {
                    sweep
                        .errors
                        .push((case.name.clone(), name.clone(), e.to_string()));
                    records.push(RunRecord {
                        problem: case.name.clone(),
                        optimizer: name,
                        seed: case.seed,
                        success: false,
                        t_s: None,
                        gap: None,
                        gap_to_reference: None,
                        evaluations: 0,
                        wall_time_s: 0.0,
                    });
                }
            }
        }
        sweep.records.extend(records);
        sweep.traces.extend(traces);
        progress(done + 1, mine.len());
    }
    fill_gaps(&mut sweep.records);
    Ok(sweep)
}
