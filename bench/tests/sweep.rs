//! The bench engine end to end on a stand-in formulation (the reduced problem of docs/model.md (13)
//! without the separation test, built from core's Dubins paths): equal budgets are enforced by
//! counting even against an optimiser that ignores its budget, shards partition the sweep and
//! merge back to the full sweep, cancellation keeps finished problems, files are written.

use reform_bench::generator::{random_problem, ProblemSpec};
use reform_bench::method::{Formulation, Method, OptimizerMethod, StructuredMethod};
use reform_bench::output::{merge, read_runs, write_sweep, CONVERGENCE_SVG, RUNS_CSV, SUMMARY_MD};
use reform_bench::runner::{run_sweep, Case};
use reform_bench::shard::Shard;
use reform_core::dubins::shortest;
use reform_core::observer::Observer;
use reform_core::optimizer::{
    Budget, Fitness, Minimizer, Objective, OptimizationResult, Optimizer, SearchSpace,
};
use reform_core::problem::Problem;
use reform_core::CoreError;
use reform_optimizers::structured::StructuredSearch;
use reform_optimizers::{NelderMead, RandomSearch};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

/// Radius range of the stand-in: R_min to 4 R_min.
const RHO_SPAN: f64 = 4.0;

struct Reduced<'p> {
    problem: &'p Problem,
    calls: Arc<AtomicUsize>,
}

impl Objective for Reduced<'_> {
    fn dimension(&self) -> usize {
        1 + self.problem.vehicles.len()
    }
    fn evaluate(&self, x: &[f64]) -> Fitness {
        self.calls.fetch_add(1, Ordering::SeqCst);
        let n = self.problem.vehicles.len();
        let slots = self.problem.target.slots(&x[..1], n).unwrap();
        let mut t_max: f64 = 0.0;
        let mut t_latest = f64::INFINITY;
        for (i, v) in self.problem.vehicles.iter().enumerate() {
            let l = shortest(v.start, slots[i], x[1 + i]).unwrap().length();
            t_max = t_max.max(l / v.v_max_mps);
            t_latest = t_latest.min(l / v.v_min_mps);
        }
        Fitness {
            value: t_max,
            violation: (t_max - t_latest).max(0.0),
            tie_break: 0.0,
        }
    }
}

fn formulation(calls: Arc<AtomicUsize>) -> Arc<Formulation> {
    Arc::new(move |p: &Problem| {
        let n = p.vehicles.len();
        let mut lower = vec![0.0];
        let mut upper = vec![std::f64::consts::TAU];
        for v in &p.vehicles {
            lower.push(v.r_min_m);
            upper.push(RHO_SPAN * v.r_min_m);
        }
        let mut periodic = vec![true];
        periodic.extend(std::iter::repeat_n(false, n));
        let space = SearchSpace::new(lower, upper, periodic)?;
        let o: Box<dyn Objective + '_> = Box::new(Reduced {
            problem: p,
            calls: calls.clone(),
        });
        Ok::<_, CoreError>((o, space))
    })
}

/// An optimiser that claims it did 1 evaluation and spends twice its budget.
#[derive(Debug, Serialize, Deserialize)]
struct Greedy;

#[typetag::serde(name = "greedy_test")]
impl Optimizer for Greedy {}

/// Not a `Solver` run by the executor (which would count it): a `Minimizer` of its own that
/// calls the objective directly, so only the bench's counter stands between it and the budget.
impl Minimizer for Greedy {
    fn name(&self) -> String {
        "greedy_test".into()
    }
    fn minimize_observed(
        &self,
        o: &dyn Objective,
        s: &SearchSpace,
        b: Budget,
        seed: u64,
        _observer: &mut dyn Observer,
    ) -> Result<OptimizationResult, CoreError> {
        let Budget::Evaluations(n) = b else { unreachable!() };
        let mut best = (s.lower.clone(), Fitness::feasible(f64::INFINITY));
        for k in 0..2 * n {
            let mut x = s.lower.clone();
            x[0] = s.upper[0] * k as f64 / (2 * n) as f64;
            let f = o.evaluate(&x);
            if f.better_than(&best.1) {
                best = (x, f);
            }
        }
        Ok(OptimizationResult::new(self.name(), best.0, best.1)
            .with_counts(1, 1)
            .with_seed(seed))
    }
}

fn cases(n: usize) -> Vec<Case> {
    let spec = ProblemSpec::default();
    (0..n)
        .map(|i| Case {
            name: format!("random-{i:04}"),
            seed: 100 + i as u64,
            problem: random_problem(&spec, 100, i as u64).unwrap(),
        })
        .collect()
}

fn methods(calls: Arc<AtomicUsize>) -> Vec<Box<dyn Method>> {
    let f = formulation(calls);
    vec![
        Box::new(OptimizerMethod {
            optimizer: Box::new(RandomSearch::default()),
            formulation: f.clone(),
        }),
        Box::new(OptimizerMethod {
            optimizer: Box::new(NelderMead::default()),
            formulation: f.clone(),
        }),
        Box::new(OptimizerMethod {
            optimizer: Box::new(Greedy),
            formulation: f,
        }),
    ]
}

const BUDGET: usize = 200;

#[test]
fn every_method_gets_the_same_counted_budget() {
    let calls = Arc::new(AtomicUsize::new(0));
    let cases = cases(3);
    let sweep = run_sweep(
        &cases,
        &methods(calls.clone()),
        BUDGET,
        Shard::ALL,
        &AtomicBool::new(false),
        &mut |_, _| {},
    )
    .unwrap();
    assert_eq!(sweep.records.len(), 9);
    assert!(sweep.errors.is_empty(), "{:?}", sweep.errors);
    for r in &sweep.records {
        assert!(r.evaluations <= BUDGET, "{r:?}");
    }
    // The greedy optimiser claims 1 evaluation; the bench counted what reached the objective.
    let greedy: Vec<_> = sweep
        .records
        .iter()
        .filter(|r| r.optimizer == "greedy_test")
        .collect();
    assert!(greedy.iter().all(|r| r.evaluations == BUDGET));
    // Only the counted evaluations reached the stand-in (the greedy one's extra calls were refused).
    let reached = calls.load(Ordering::SeqCst);
    let counted: usize = sweep.records.iter().map(|r| r.evaluations).sum();
    assert_eq!(reached, counted);
    // Gaps: a run has one exactly when it found a plan; zero for the best method of each
    // problem, non-negative everywhere.
    let mut checked = 0;
    for p in ["random-0000", "random-0001", "random-0002"] {
        let runs: Vec<_> = sweep.records.iter().filter(|r| r.problem == p).collect();
        for r in &runs {
            assert_eq!(r.gap.is_some(), r.success, "{r:?}");
        }
        let gaps: Vec<f64> = runs.iter().filter_map(|r| r.gap).collect();
        if !gaps.is_empty() {
            assert!(gaps.contains(&0.0), "{p}: {gaps:?}");
            assert!(gaps.iter().all(|&g| g >= 0.0), "{p}: {gaps:?}");
            checked += 1;
        }
    }
    // The gap checks above ran: some method found a plan on some problem.
    assert!(
        checked > 0,
        "no method found a plan on any problem: {:?}",
        sweep.records
    );
}

#[test]
fn shards_merge_back_into_the_full_sweep_and_files_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let cases = cases(5);
    let calls = Arc::new(AtomicUsize::new(0));
    let run = |shard| {
        run_sweep(
            &cases,
            &methods(calls.clone()),
            BUDGET,
            shard,
            &AtomicBool::new(false),
            &mut |_, _| {},
        )
        .unwrap()
    };
    let mut full = run(Shard::ALL);
    write_sweep(&dir.path().join("full"), &mut full.records, &full.traces, "").unwrap();
    let mut parts = vec![];
    for k in 1..=2 {
        let mut s = run(Shard { index: k, count: 2 });
        let d = dir.path().join(format!("shard{k}"));
        write_sweep(&d, &mut s.records, &s.traces, "").unwrap();
        parts.push(d);
    }
    let out = dir.path().join("merged");
    let inputs: Vec<&std::path::Path> = parts.iter().map(|p| p.as_path()).collect();
    let mut merged = merge(&inputs, &out).unwrap();
    let mut expected = read_runs(&dir.path().join("full").join(RUNS_CSV)).unwrap();
    let key = |r: &reform_bench::record::RunRecord| (r.problem.clone(), r.optimizer.clone());
    merged.sort_by_key(key);
    expected.sort_by_key(key);
    assert_eq!(merged.len(), expected.len());
    for (m, e) in merged.iter().zip(&expected) {
        assert_eq!(
            (m.success, m.t_s, m.gap, m.evaluations),
            (e.success, e.t_s, e.gap, e.evaluations),
            "{m:?}"
        );
    }
    let summary = std::fs::read_to_string(out.join(SUMMARY_MD)).unwrap();
    assert!(summary.contains("| random_search |"), "{summary}");
    let svg = std::fs::read_to_string(out.join(CONVERGENCE_SVG)).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("nelder_mead"));
}

#[test]
fn cancellation_keeps_the_finished_problems() {
    let cases = cases(4);
    let cancel = AtomicBool::new(false);
    let calls = Arc::new(AtomicUsize::new(0));
    let sweep = run_sweep(
        &cases,
        &methods(calls),
        BUDGET,
        Shard::ALL,
        &cancel,
        &mut |done, _| {
            if done == 2 {
                cancel.store(true, Ordering::SeqCst);
            }
        },
    )
    .unwrap();
    assert!(sweep.cancelled);
    assert_eq!(sweep.records.len(), 2 * 3);
}

fn structured(calls: Arc<AtomicUsize>) -> StructuredMethod {
    StructuredMethod {
        search: StructuredSearch::default(),
        formulation: formulation(calls),
    }
}

/// Length of vehicle i's shortest path to its slot of placement theta at radius rho.
fn length(p: &Problem, theta: f64, i: usize, rho: f64) -> f64 {
    let slots = p.target.slots(&[theta], p.vehicles.len()).unwrap();
    shortest(p.vehicles[i].start, slots[i], rho).unwrap().length()
}

#[test]
fn structured_fits_radii_so_t_is_the_shortest_length_bound() {
    let calls = Arc::new(AtomicUsize::new(0));
    let mut feasible = 0;
    for case in cases(4) {
        let p = &case.problem;
        let r = structured(calls.clone()).solve(p, 1500, case.seed).unwrap();
        assert!(r.evaluations <= 1500, "{}", r.evaluations);
        if !r.best.is_feasible() {
            continue;
        }
        feasible += 1;
        let theta = r.best_x[0];
        // T is the latest vehicle's shortest length (over rho, brute force on 400 radii) at
        // full speed, at the found placement.
        let bound = (0..p.vehicles.len())
            .map(|i| {
                let v = &p.vehicles[i];
                (0..=400)
                    .map(|k| {
                        length(
                            p,
                            theta,
                            i,
                            v.r_min_m * (1.0 + (RHO_SPAN - 1.0) * k as f64 / 400.0),
                        )
                    })
                    .fold(f64::INFINITY, f64::min)
                    / v.v_max_mps
            })
            .fold(0.0, f64::max);
        // The golden-section refinement may go a little below the 400-radius grid, never above.
        assert!(
            r.best.value <= bound + 1e-9 && r.best.value >= bound * (1.0 - 1e-3),
            "{}: T {} vs bound {bound}",
            case.name,
            r.best.value
        );
        // Every fitted length lies in its window [T v_min, T v_max].
        for (i, v) in p.vehicles.iter().enumerate() {
            let l = length(p, theta, i, r.best_x[1 + i]);
            assert!(l >= r.best.value * v.v_min_mps - 1e-6 && l <= r.best.value * v.v_max_mps + 1e-6);
        }
    }
    assert!(feasible >= 2, "only {feasible} of 4 problems solved");
}

#[test]
fn structured_matches_a_brute_force_minimum_over_the_placement() {
    // One vehicle: T(theta) = min over rho of l / v_max; brute force over a fine theta grid
    // and a rho grid is the independent truth.
    let spec = ProblemSpec {
        vehicles: 1,
        ..ProblemSpec::default()
    };
    let calls = Arc::new(AtomicUsize::new(0));
    for i in 0..3 {
        let p = random_problem(&spec, 55, i).unwrap();
        let v = &p.vehicles[0];
        let mut brute = f64::INFINITY;
        for a in 0..720 {
            let theta = std::f64::consts::TAU * a as f64 / 720.0;
            for k in 0..8 {
                let rho = v.r_min_m * (1.0 + 3.0 * k as f64 / 7.0);
                brute = brute.min(length(&p, theta, 0, rho) / v.v_max_mps);
            }
        }
        let r = structured(calls.clone()).solve(&p, 3000, 1).unwrap();
        assert!(r.best.is_feasible());
        // Brute force on a 0.5 degree grid can miss the minimum by a little; the solver may
        // not be above it by more than 0.1 %.
        assert!(
            r.best.value <= brute * 1.001,
            "problem {i}: {} vs brute {brute}",
            r.best.value
        );
    }
}
