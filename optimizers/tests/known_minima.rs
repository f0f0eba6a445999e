//! Every optimiser of the crate against functions whose minimum is known in closed form: a
//! shifted sphere in a box, and a periodic function whose minimum sits next to the wrap. Also:
//! every evaluated point lies in the box (periodicity respected), the evaluation budget is
//! never exceeded (counted by the test objective itself, not taken from settings), and the
//! same seed gives the same result. The paper's particle swarm is held to the same tests as
//! the comparators.

use reform_core::optimizer::{Budget, Fitness, Objective, Optimizer, SearchSpace};
use reform_optimizers::{ArgminPso, GridSearch, NelderMead, Pso, RandomSearch, SimulatedAnnealing};
use std::f64::consts::TAU;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// A test objective that counts its own calls and checks that every point lies in its box.
struct Probe<F: Fn(&[f64]) -> f64 + Sync> {
    f: F,
    space: SearchSpace,
    calls: AtomicUsize,
    outside: Mutex<Vec<Vec<f64>>>,
}

impl<F: Fn(&[f64]) -> f64 + Sync> Probe<F> {
    fn new(f: F, space: SearchSpace) -> Self {
        Probe {
            f,
            space,
            calls: AtomicUsize::new(0),
            outside: Mutex::new(vec![]),
        }
    }
}

impl<F: Fn(&[f64]) -> f64 + Sync> Objective for Probe<F> {
    fn dimension(&self) -> usize {
        self.space.dimension()
    }
    fn evaluate(&self, x: &[f64]) -> Fitness {
        self.calls.fetch_add(1, Ordering::SeqCst);
        let s = &self.space;
        let inside = (0..x.len()).all(|i| {
            x[i] >= s.lower[i]
                && if s.periodic[i] {
                    x[i] < s.upper[i]
                } else {
                    x[i] <= s.upper[i]
                }
        });
        if !inside {
            self.outside.lock().unwrap().push(x.to_vec());
        }
        Fitness::feasible((self.f)(x))
    }
}

fn optimizers() -> Vec<Box<dyn Optimizer>> {
    vec![
        Box::new(Pso::default()),
        Box::new(ArgminPso::default()),
        Box::new(NelderMead::default()),
        Box::new(SimulatedAnnealing {
            // The test functions span ~10 in value: a temperature of 1 accepts early climbs.
            initial_temperature: 1.0,
            ..SimulatedAnnealing::default()
        }),
        Box::new(RandomSearch::default()),
        Box::new(GridSearch::default()),
    ]
}

/// Budget of the accuracy tests: 3000 evaluations, the order of the planner's default budget.
const BUDGET: usize = 3000;

/// Accepted excess over the true minimum for the stochastic methods. Uniform random search
/// with 3000 points in a 3-d box of side 10 lands within ~0.35 of the minimum (cell side
/// (1000/3000)^(1/3) = 0.69, half of it), i.e. f ~ 0.12; 0.5 leaves a margin for an unlucky
/// seed and still fails any method that does not search.
const STOCHASTIC_TOLERANCE: f64 = 0.5;

/// Accepted excess of the methods that converge (swarm, simplex, annealing): they refine to
/// far below the random-search level on a smooth bowl.
const CONVERGENT_TOLERANCE: f64 = 1e-3;

fn sphere_space() -> SearchSpace {
    SearchSpace::new(vec![-5.0; 3], vec![5.0; 3], vec![false; 3]).unwrap()
}

const SPHERE_MIN: [f64; 3] = [1.3, -2.1, 0.7];

fn sphere(x: &[f64]) -> f64 {
    x.iter().zip(SPHERE_MIN).map(|(a, b)| (a - b).powi(2)).sum()
}

fn tolerance(name: &str, space: &SearchSpace, budget: usize) -> f64 {
    match name {
        "random_search" => STOCHASTIC_TOLERANCE,
        // Closed form: a grid of spacing h_i misses the minimum by at most h_i / 2 per variable.
        "grid_search" => {
            let d = space.dimension();
            let m = reform_optimizers::grid_search::points_per_variable(budget, d);
            (0..d)
                .map(|i| {
                    let w = space.upper[i] - space.lower[i];
                    let h = if space.periodic[i] {
                        w / m as f64
                    } else {
                        w / (m - 1) as f64
                    };
                    (h / 2.0).powi(2)
                })
                .sum::<f64>()
                * GRID_CURVATURE_BOUND
        }
        _ => CONVERGENT_TOLERANCE,
    }
}

/// Both test functions have second derivative at most 2 per variable (sphere: exactly 2;
/// `2 (1 - cos)`: at most 2), so f(x*) + sum_i (h_i/2)^2 bounds the best grid value.
const GRID_CURVATURE_BOUND: f64 = 1.0;

#[test]
fn every_optimizer_finds_the_shifted_sphere_minimum() {
    for opt in optimizers() {
        let probe = Probe::new(sphere, sphere_space());
        let r = opt
            .minimize(&probe, &sphere_space(), Budget::Evaluations(BUDGET), 11)
            .unwrap();
        let tol = tolerance(&opt.name(), &sphere_space(), BUDGET);
        assert!(
            r.best.value <= tol,
            "{}: best {} above tolerance {tol} at {:?}",
            opt.name(),
            r.best.value,
            r.best_x
        );
        // The reported value is the objective at the reported point.
        assert!((sphere(&r.best_x) - r.best.value).abs() < 1e-12, "{}", opt.name());
        assert!(
            probe.outside.lock().unwrap().is_empty(),
            "{} left the box",
            opt.name()
        );
    }
}

/// The periodic minimum: theta* = 2 pi - 0.03, next to the wrap, so half its basin is at the
/// bottom of the range and half at the top.
const THETA_MIN: f64 = TAU - 0.03;
const Y_MIN: f64 = 0.4;

fn periodic_space() -> SearchSpace {
    SearchSpace::new(vec![0.0, -1.0], vec![TAU, 1.0], vec![true, false]).unwrap()
}

fn periodic(x: &[f64]) -> f64 {
    2.0 * (1.0 - (x[0] - THETA_MIN).cos()) + (x[1] - Y_MIN).powi(2)
}

#[test]
fn every_optimizer_finds_the_minimum_across_the_wrap_and_stays_in_the_box() {
    let space = periodic_space();
    for opt in optimizers() {
        let probe = Probe::new(periodic, periodic_space());
        let r = opt
            .minimize(&probe, &space, Budget::Evaluations(BUDGET), 5)
            .unwrap();
        let tol = tolerance(&opt.name(), &space, BUDGET);
        assert!(
            r.best.value <= tol,
            "{}: best {} above tolerance {tol} at {:?}",
            opt.name(),
            r.best.value,
            r.best_x
        );
        let outside = probe.outside.lock().unwrap();
        assert!(
            outside.is_empty(),
            "{} evaluated outside the box: {:?}",
            opt.name(),
            &outside[..1]
        );
        assert!((0.0..TAU).contains(&r.best_x[0]), "{}", opt.name());
    }
}

/// A function that is only minimal across the wrap: the methods that move (all but grid and
/// random) must end on the far side from a start basin on the other. Started anywhere, a
/// method that clamped the angle instead of wrapping it would stall at 0 for half the seeds.
#[test]
fn convergent_methods_cross_the_wrap() {
    let space = periodic_space();
    for opt in optimizers().into_iter().take(4) {
        for seed in 0..4 {
            let probe = Probe::new(periodic, periodic_space());
            let r = opt
                .minimize(&probe, &space, Budget::Evaluations(BUDGET), seed)
                .unwrap();
            let miss = space.displacement(0, r.best_x[0], THETA_MIN).abs();
            assert!(
                miss < 0.05,
                "{} seed {seed}: theta {} misses by {miss}",
                opt.name(),
                r.best_x[0]
            );
        }
    }
}

#[test]
fn budgets_are_enforced_by_counting() {
    // 257 is no multiple of the swarm size, of the Nelder-Mead starts or of a grid size.
    for budget in [1, 40, 257] {
        for opt in optimizers() {
            let probe = Probe::new(sphere, sphere_space());
            let run = opt.minimize(&probe, &sphere_space(), Budget::Evaluations(budget), 3);
            let particles = reform_optimizers::pso::DEFAULT_PARTICLES;
            if opt.name() == "pso" && budget < particles {
                // Below one evaluation per particle the swarm refuses the budget, naming it,
                // before evaluating anything.
                let e = run.unwrap_err();
                assert!(e.to_string().contains("budget.evaluations"), "{e}");
                assert_eq!(probe.calls.load(Ordering::SeqCst), 0);
                continue;
            }
            let r = run.unwrap();
            let calls = probe.calls.load(Ordering::SeqCst);
            assert!(
                calls <= budget,
                "{}: {calls} calls for a budget of {budget}",
                opt.name()
            );
            assert_eq!(r.evaluations, calls, "{} reports what it spent", opt.name());
            if let Some(last) = r.history.last() {
                assert!(last.evaluations <= calls);
                assert_eq!(last.best, r.best);
            }
        }
    }
}

#[test]
fn same_seed_same_result_and_the_seed_is_reported() {
    for opt in optimizers() {
        let run = |seed| {
            let probe = Probe::new(sphere, sphere_space());
            opt.minimize(&probe, &sphere_space(), Budget::Evaluations(500), seed)
                .unwrap()
        };
        let (a, b) = (run(9), run(9));
        assert_eq!(a.best_x, b.best_x, "{}", opt.name());
        assert_eq!(a.history, b.history, "{}", opt.name());
        assert_eq!(a.seed, 9);
    }
}

#[test]
fn history_is_monotone_and_ends_at_the_best() {
    for opt in optimizers() {
        let probe = Probe::new(sphere, sphere_space());
        let r = opt
            .minimize(&probe, &sphere_space(), Budget::Evaluations(600), 1)
            .unwrap();
        assert!(!r.history.is_empty(), "{}", opt.name());
        for w in r.history.windows(2) {
            assert!(w[1].best.value <= w[0].best.value, "{}", opt.name());
            assert!(w[1].evaluations > w[0].evaluations, "{}", opt.name());
        }
        assert_eq!(r.history.last().unwrap().best, r.best);
    }
}

#[test]
fn a_space_of_the_wrong_dimension_is_an_error_not_a_panic() {
    let probe = Probe::new(sphere, sphere_space());
    let wrong = SearchSpace::new(vec![0.0], vec![1.0], vec![false]).unwrap();
    for opt in optimizers() {
        assert!(
            opt.minimize(&probe, &wrong, Budget::Evaluations(10), 0).is_err(),
            "{}",
            opt.name()
        );
    }
}

#[test]
fn optimizers_round_trip_through_their_typetag_names() {
    for opt in optimizers() {
        let json = serde_json::to_string(&opt).unwrap();
        assert!(json.contains(&format!("\"type\":\"{}\"", opt.name())), "{json}");
        let back: Box<dyn Optimizer> = serde_json::from_str(&json).unwrap();
        assert_eq!(back.name(), opt.name());
    }
    let nm: Box<dyn Optimizer> = serde_json::from_str(r#"{"type":"nelder_mead","starts":0}"#).unwrap();
    let probe = Probe::new(sphere, sphere_space());
    let e = nm
        .minimize(&probe, &sphere_space(), Budget::Evaluations(10), 0)
        .unwrap_err();
    assert!(e.to_string().contains("starts"), "{e}");
}
