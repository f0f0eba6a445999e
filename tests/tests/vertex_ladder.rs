//! The vertex ladder (`reform_optimizers::fitted_ladder`) and the hybrid's use of it where no
//! step before its fitted swarm found a feasible plan.
//!
//! The problem is the wide population's five-vehicle problem 10019 (a triangle whose leader is
//! searched in a 200 m box). Its only plans known form at 1.7-2.2 times the placement's
//! earliest `T(p)`, at the box's corner of lowest `T(p)`, with the vehicles at the ends of
//! their windows (fractions `(0, 1, 0, 0, 1)` or `(1, 1, 0, 0, 1)`). The default without the
//! ladder found a plan with one seed draw of eight, the bench's reference (eight searches of
//! 30,000 evaluations) at 82.2 s.

#[path = "common/wide_problem.rs"]
mod wide_problem;

use reform_core::executor::{Executor, Run, Solver, Step};
use reform_core::objective::ReconfigurationObjective;
use reform_core::optimizer::{Budget, Minimizer, Objective};
use reform_core::placement_fit::PlacementFit;
use reform_core::planner::DEFAULT_BUDGET;
use reform_core::problem::Problem;
use reform_core::CoreError;
use reform_optimizers::fitted_ladder::{
    improving_ladder_delays, ladder_delays, near_miss_line, vertex_ladder, NearMiss, DELAY_BISECTIONS,
    IMPROVING_DELAY_PARTS, LADDER_STEP,
};
use reform_optimizers::fitted_swarm::{FittedObjective, FIT_TOLERANCE};
use reform_optimizers::hybrid::{LADDER_SHARE, NEAR_MISS_SHARE, UNPLANNED_MAX_DELAY};
use reform_optimizers::Pso;
use wide_problem::{assert_default_within, default_plan, independent_best_s, wide_problem, P95_GOAL};

/// The wide five-vehicle sweep's problem 10019 (base seed 10000, index 19).
const CORNER_PROBLEM: u64 = 10019;

/// Seeds of the default: the problem's own and offsets 7 and 13 of the eight-draw
/// measurement (docs/bench.md); without the ladder it found no plan with any of them.
const DEFAULT_SEEDS: [u64; 3] = [10019, 10026, 10032];

/// Evaluations the ladder may take in the test: the hybrid's share of its default budget.
const LADDER_EVALUATIONS: usize = (LADDER_SHARE * 9_090.0) as usize;

fn corner_problem() -> Problem {
    wide_problem(5, CORNER_PROBLEM)
}

/// How far past its cap the ladder may count: it checks the cap before each placement's fits
/// and before each candidate, so one placement's vertex fits (`2 n` vehicle fits, more where T
/// moves past a jump; about 150 Dubins queries on average on six wide problems, 8 counted
/// evaluations with five vehicles) or one evaluation can run past it; 30 with margin.
const ONE_CANDIDATE: usize = 30;

/// The corner of the placement box of lowest `T(p)`.
fn lowest_corner(objective: &ReconfigurationObjective) -> Vec<f64> {
    let space = objective.search_space();
    let mut best = (f64::INFINITY, vec![]);
    for c in 0..4 {
        let p: Vec<f64> = (0..2)
            .map(|j| {
                if (c >> j) & 1 == 1 {
                    space.upper[j]
                } else {
                    space.lower[j]
                }
            })
            .collect();
        let t = objective.earliest(&p).unwrap().latest_s;
        if t < best.0 {
            best = (t, p);
        }
    }
    best.1
}

/// A solver that runs the ladder alone and checks what it returns against the run's
/// objective.
#[derive(Debug)]
struct LadderOnly {
    placements: Vec<Vec<f64>>,
}

impl Solver for LadderOnly {
    type State = ();

    fn name(&self) -> String {
        "ladder-only".into()
    }

    fn init(&self, _run: &Run<'_>) -> Result<(), CoreError> {
        Ok(())
    }

    fn next_iter(&self, run: &Run<'_>, _state: &mut ()) -> Result<Step, CoreError> {
        let found = vertex_ladder(run, &self.placements, UNPLANNED_MAX_DELAY, LADDER_EVALUATIONS);
        let (x, f) = found.expect("the ladder found no feasible plan at the corner");
        assert!(f.is_feasible(), "{f:?}");
        assert_eq!(run.objective().evaluate(&x), f);
        Ok(Step::Done)
    }
}

#[test]
fn the_ladder_finds_the_corner_plan_that_the_swarms_miss() {
    let problem = corner_problem();
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let space = objective.search_space().clone();
    // The paper's PSO under the planner's default budget finds nothing with these seeds.
    for seed in [1, 2, 3] {
        let r = Pso::default()
            .minimize(&objective, &space, DEFAULT_BUDGET, seed)
            .unwrap();
        assert!(!r.best.is_feasible(), "seed {seed}: the PSO found {:?}", r.best);
    }
    let corner = lowest_corner(&objective);
    let solver = LadderOnly {
        placements: vec![corner.clone()],
    };
    let r = Executor::new(
        &solver,
        &objective,
        &space,
        Budget::Evaluations(10 * LADDER_EVALUATIONS),
        0,
    )
    .run()
    .unwrap();
    assert!(r.best.is_feasible(), "{:?}", r.best);
    assert!(
        r.evaluations <= LADDER_EVALUATIONS + ONE_CANDIDATE,
        "{} evaluations",
        r.evaluations
    );
    // The plan sits at the corner, every vehicle at an end of its window, on a rung.
    let x = &r.best_x;
    assert_eq!(&x[..2], &corner[..]);
    let fitted = FittedObjective::new(&objective).unwrap();
    let w = objective.window_fractions(x).unwrap();
    // The fit comes within FIT_TOLERANCE of each vertex; the fractions recomputed from the
    // path lengths add rounding and the arrival at T of the stretched vehicles, hence twice.
    for (i, f) in w.fractions.iter().enumerate() {
        assert!(
            f.min(1.0 - f) <= 2.0 * FIT_TOLERANCE,
            "vehicle {i} at fraction {f}"
        );
    }
    // It forms far later than the corner's earliest: found at the ladder's first delay, then
    // bisected towards 0 (fitted_ladder::earliest_feasible_delay).
    let delay = fitted.delay(x).unwrap();
    let rung = ladder_delays(UNPLANNED_MAX_DELAY)[0];
    assert!((0.6..=rung).contains(&delay), "delay {delay}, first rung {rung}");
    // The bracket's lower end, a 2^-DELAY_BISECTIONS of the rung below, is no feasible plan as
    // early at the same vertex (the bisection tried it, and its delay is above 0).
    let mut z = fitted.coordinates(x).unwrap();
    for f in &mut z[3..] {
        *f = f.round();
    }
    z[2] = delay - rung / (1u64 << DELAY_BISECTIONS) as f64;
    let earlier = fitted.evaluate(&z);
    assert!(
        !(earlier.is_feasible() && earlier.value < r.best.value),
        "{earlier:?} against {:?}",
        r.best
    );
    // And the bisection moved: the same vertex at the rung itself forms later.
    z[2] = rung;
    let at_rung = fitted.evaluate(&z);
    assert!(
        at_rung.is_feasible() && r.best.value < at_rung.value * (1.0 - FIT_TOLERANCE),
        "{at_rung:?} against {:?}",
        r.best
    );
    println!(
        "ladder: {:.3} s at delay {delay:.3}, fractions {:?}, {} evaluations",
        r.best.value, w.fractions, r.evaluations
    );
}

#[test]
fn the_default_plans_the_corner_problem() {
    let problem = corner_problem();
    for seed in DEFAULT_SEEDS {
        let plan = default_plan(&problem, seed);
        println!("seed {seed}: {:.3} s", plan.formation_time_s);
    }
}

/// The wide three-vehicle problem 8032 (checked against [`independent_best_s`]): its best
/// plans known lie in a corner of the placement box with the separation active and one vehicle
/// elongated by a loiter, the fractions `(0, 0, 1)`. The default stopped 5.3-9.4 % above the
/// bench's reference in every one of eight seed draws without a ladder for a better plan
/// than the best found, 2.0-2.6 % with it (at `(0, 1, 0)`: the fit of `(0, 0, 1)` moved T past a
/// jump of the first vehicle's length, to 132.5 s), and within 0.04 % since the ladder's fits
/// move T no later than a loiter needs (`FitAim::loiter`).
const BETTER_AT_CORNER: u64 = 8032;

/// Seeds of the default: the problem's own and offsets 7 and 13 of the eight-draw measurement.
const BETTER_AT_CORNER_SEEDS: [u64; 3] = [8032, 8039, 8045];

/// How far above the independent search the default may stop: the goal for the p95 gap
/// (0.5 %, docs/bench.md).
const CORNER_GAP: f64 = 0.005;

#[test]
fn the_ladder_improves_a_corner_plan() {
    let problem = wide_problem(3, BETTER_AT_CORNER);
    let independent = independent_best_s(&problem);
    assert!(independent.is_finite(), "the independent search found no plan");
    for seed in BETTER_AT_CORNER_SEEDS {
        let t = default_plan(&problem, seed).formation_time_s;
        println!("seed {seed}: {t:.3} s, independent {independent:.3} s");
        assert!(
            t <= independent * (1.0 + CORNER_GAP),
            "seed {seed}: {t:.3} s against the independent {independent:.3} s"
        );
    }
}

/// The wide three-vehicle problem 8051 (a line abreast whose leader is searched in a 200 m
/// box): its optimum lies on the box's edge x = upper, about half way along y. The default
/// stopped at 20.648 s, with y at its lower end, in every one of eight seed draws (3.5 % above
/// the bench's reference), and the ladder's edge points and finer delays reach that edge.
const OPTIMUM_ON_AN_EDGE: u64 = 8051;

/// A plan of 8051 found by the bench's reference (its PSO with uniformly started radii, seed
/// 8053, 30,000 evaluations), rounded to a millimetre: leader (x, y), then the three radii.
/// The test re-evaluates it, so it is a feasible T that an independent search reached.
const REFERENCE_PLAN: [f64; 5] = [22.661, 394.922, 89.853, 89.853, 108.604];

/// Seeds of the default: the problem's own and offsets 7 and 13 of the eight-draw measurement.
const ON_AN_EDGE_SEEDS: [u64; 3] = [8051, 8058, 8064];

/// How far above the reference's plan the default may stop: the goal for the p95 gap (0.5 %,
/// docs/bench.md).
const EDGE_GAP: f64 = 0.005;

#[test]
fn the_ladder_reaches_an_optimum_on_an_edge_of_the_box() {
    let problem = wide_problem(3, OPTIMUM_ON_AN_EDGE);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let reference = objective.evaluate(&REFERENCE_PLAN);
    assert!(reference.is_feasible(), "the reference's plan: {reference:?}");
    let space = objective.search_space();
    assert_eq!(
        REFERENCE_PLAN[0],
        (space.upper[0] * 1e3).round() / 1e3,
        "on the edge"
    );
    for seed in ON_AN_EDGE_SEEDS {
        let t = default_plan(&problem, seed).formation_time_s;
        println!(
            "seed {seed}: {t:.3} s, the reference's plan {:.3} s",
            reference.value
        );
        assert!(
            t <= reference.value * (1.0 + EDGE_GAP),
            "seed {seed}: {t:.3} s against the reference's {:.3} s",
            reference.value
        );
    }
}

#[test]
fn the_improving_ladder_divides_a_small_box() {
    // A box of 0.072 (problem 8051's): eighths, coarse to fine, where the plain ladder gives
    // the box's end alone.
    let max_delay = 0.072;
    assert_eq!(ladder_delays(max_delay), vec![max_delay]);
    let delays = improving_ladder_delays(max_delay);
    let parts = IMPROVING_DELAY_PARTS as f64;
    assert_eq!(delays.len(), IMPROVING_DELAY_PARTS);
    assert!((delays[0] - max_delay / 2.0).abs() < 1e-15, "{delays:?}");
    let mut sorted = delays.clone();
    sorted.sort_by(f64::total_cmp);
    for (i, d) in sorted.iter().enumerate() {
        let want = max_delay * (i + 1) as f64 / parts;
        assert!((d - want).abs() < 1e-12, "{delays:?}");
    }
    // A wide box keeps the plain ladder's spacing.
    assert_eq!(improving_ladder_delays(1.5), ladder_delays(1.5));
    assert!(improving_ladder_delays(1.5).len() > IMPROVING_DELAY_PARTS);
    assert!(LADDER_STEP * 0.5 <= 1.5 / parts);
}

/// The wide three-vehicle problem 8006: its plans form at about 2.2 times the placement's
/// earliest `T(p)` on the edge of lowest y of the box, vehicles at or near the ends of their
/// windows (the bench's reference plan: 44.142 s, fractions `(0, 1, 0.999)`, delay 1.19).
/// The ladder meets them only at its seventh rung (delay 1.3125) or later; while each
/// vertex's radii were fitted vehicle by vehicle, its share ran out at the third rung, and
/// the default found no plan at all with these seeds (offsets 13, 29, 41 and 67 of the
/// eight-draw measurement, docs/bench.md).
const LATE_RUNG: u64 = 8006;

/// The seeds with which the default found no plan of [`LATE_RUNG`].
const LATE_RUNG_SEEDS: [u64; 4] = [8019, 8035, 8047, 8073];

/// The bench reference's T of [`LATE_RUNG`], seconds.
const LATE_RUNG_REFERENCE_S: f64 = 44.142;

/// How far above the reference the default may plan [`LATE_RUNG`] with [`LATE_RUNG_SEEDS`]:
/// 1 %. These seeds check that the ladder reaches the late rung at all (they found no plan
/// while each vertex was fitted on its own); how close the default then comes is checked
/// against [`P95_GOAL`] with [`NEAR_MISS_SEEDS`].
const LATE_RUNG_GAP: f64 = 0.01;

#[test]
fn the_default_plans_a_problem_whose_plans_lie_on_a_late_rung() {
    let problem = wide_problem(3, LATE_RUNG);
    assert_default_within(&problem, &LATE_RUNG_SEEDS, LATE_RUNG_REFERENCE_S, LATE_RUNG_GAP);
}

/// The wide five-vehicle problem 10003: with a ladder for a better plan that stopped at its
/// first one, the default planned 86.5-94.2 s with seven seed draws of eight, and 60.85 s with
/// one; going on past it, 60.85 s with seven (the bench's reference, 111.69 s, is far above).
const BEYOND_THE_FIRST: u64 = 10003;

/// Seeds of the default: the problem's own and offsets 7 and 13 of the eight-draw measurement,
/// with which it planned 88.585, 87.208 and 94.230 s.
const BEYOND_THE_FIRST_SEEDS: [u64; 3] = [10003, 10010, 10016];

/// The best plan known of [`BEYOND_THE_FIRST`], seconds (the default's with these seeds).
const BEYOND_THE_FIRST_BEST_S: f64 = 60.85;

#[test]
fn the_ladder_goes_on_past_its_first_better_plan() {
    let problem = wide_problem(5, BEYOND_THE_FIRST);
    for seed in BEYOND_THE_FIRST_SEEDS {
        let t = default_plan(&problem, seed).formation_time_s;
        println!("seed {seed}: {t:.3} s");
        assert!(
            t <= BEYOND_THE_FIRST_BEST_S * (1.0 + EDGE_GAP),
            "seed {seed}: {t:.3} s against {BEYOND_THE_FIRST_BEST_S} s"
        );
    }
}

/// Seeds with which the default without the search from the ladder's near miss planned
/// [`LATE_RUNG`] at 50.8-50.9 s (offsets 0, 7, 53 and 79 of the eight-draw measurement): a
/// swarm finds that plan before the ladder, and the ladder's rungs miss the band of delays of
/// the better plans (docs/bench.md). With it they plan 44.21-44.25 s, within [`P95_GOAL`].
const NEAR_MISS_SEEDS: [u64; 4] = [8006, 8013, 8059, 8085];

#[test]
fn the_default_reaches_a_band_of_delays_between_the_rungs() {
    let problem = wide_problem(3, LATE_RUNG);
    assert_default_within(&problem, &NEAR_MISS_SEEDS, LATE_RUNG_REFERENCE_S, P95_GOAL);
}

/// A solver that runs the line search from one near miss alone.
#[derive(Debug)]
struct LineOnly {
    near: NearMiss,
}

impl Solver for LineOnly {
    type State = ();

    fn name(&self) -> String {
        "near-miss-line".into()
    }

    fn init(&self, _run: &Run<'_>) -> Result<(), CoreError> {
        Ok(())
    }

    fn next_iter(&self, run: &Run<'_>, _state: &mut ()) -> Result<Step, CoreError> {
        let (x, f) = near_miss_line(run, &self.near, LINE_EVALUATIONS).expect("no point evaluated");
        assert_eq!(run.objective().evaluate(&x), f);
        Ok(Step::Done)
    }
}

/// Evaluations the line search may take in the test: the hybrid's share for the near miss.
const LINE_EVALUATIONS: usize = (NEAR_MISS_SHARE * 9_090.0) as usize;

#[test]
fn the_near_miss_line_finds_the_band_between_two_rungs() {
    // LATE_RUNG's plans at the middle of the box's edge of lowest y, every vehicle at an end
    // of its window (0, 1, 1), lie in a band of delays narrower than the rungs: at the
    // improving ladder's rungs of a box of 1.55 (a plan of 50.9 s to beat) around three
    // quarters of it, none is feasible.
    let problem = wide_problem(3, LATE_RUNG);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let space = objective.search_space().clone();
    let fitted = FittedObjective::new(&objective)
        .unwrap()
        .with_max_delay(1.55)
        .unwrap()
        .with_loiter(true);
    let placement = [0.5 * (space.lower[0] + space.upper[0]), space.lower[1]];
    let (max_delay, spacing) = (1.55, 1.55 / 4.0);
    let at = |delay: f64| vec![placement[0], placement[1], delay, 0.0, 1.0, 1.0];
    let rung = 0.75 * max_delay;
    for delay in [rung - spacing, rung, rung + spacing] {
        let f = fitted.evaluate(&at(delay));
        assert!(!f.is_feasible(), "delay {delay}: {f:?}");
    }
    let z = at(rung);
    let x = fitted.decision(&z).unwrap();
    let fitness = objective.evaluate(&x);
    assert!(!fitness.is_feasible() && fitness.value < 50.9, "{fitness:?}");
    let near = NearMiss {
        x,
        z,
        fitness,
        spacing,
        max_delay,
    };
    let r = Executor::new(
        &LineOnly { near },
        &objective,
        &space,
        Budget::Evaluations(10 * LINE_EVALUATIONS),
        0,
    )
    .run()
    .unwrap();
    // A plan between the rungs, checked by the full evaluation (the exact separation).
    let e = objective.evaluation(&r.best_x).unwrap();
    assert!(e.fitness.is_feasible(), "{:?}", e.fitness);
    assert!(e.separation.unwrap().lower_bound_m >= problem.options.d_min_m);
    let delay = fitted.delay(&r.best_x).unwrap();
    assert!(rung < delay && delay < rung + spacing, "delay {delay}");
    assert!(r.best.value < 50.9, "{:?}", r.best);
    assert!(
        r.evaluations <= LINE_EVALUATIONS + ONE_CANDIDATE,
        "{}",
        r.evaluations
    );
    println!(
        "line: {:.3} s at delay {delay:.4} in {} evaluations",
        r.best.value, r.evaluations
    );
}
