//! The basin traps of the wide population (`reform bench --wide --target all`: line and
//! triangle targets whose leader is searched in a 200 m box, R_min, speed range and d_min drawn
//! per problem): problems on which the previous default (the placement search, then one
//! swarm seeded with its candidates) stopped 34-107 % above a plan that the paper's PSO finds
//! with another seed (the bench's run of each at 6,000 evaluations). The default must come
//! within [`TRAP_LEFT`] of an independent search run here (`wide_problem::independent_best_s`):
//! the best of the paper's PSO with four seeds, each with ten times the planner's default PSO
//! budget, over the same objective. That search is not exhaustive (a feasible T, so an upper bound of the
//! optimum): the check is that the default has left the trap, not that it is optimal. The
//! goal of 2 % for the largest gap (docs/bench.md) is not met on all of them (one line stays 6 % above, docs/bench.md).

#[path = "../../optimizers/tests/common/polish_only.rs"]
mod polish_only;
#[path = "common/wide_problem.rs"]
mod wide_problem;

use polish_only::polish_alone;
use reform_core::objective::ReconfigurationObjective;
use reform_core::optimizer::{Budget, Minimizer, Objective};
use reform_core::placement_fit::PlacementFit;
use reform_core::planner::DEFAULT_BUDGET;
use reform_core::problem::Problem;
use reform_optimizers::fitted_swarm::FittedObjective;
use reform_optimizers::hybrid::SEARCH_NEAR_MISS_SHARE;
use reform_optimizers::{PlacementSearch, Pso};
use wide_problem::{assert_default_within, default_plan, independent_best_s, wide_problem, P95_GOAL};

/// Within 10 % of the independent search: out of the traps (the previous default was 34-107 %
/// above), not yet at the goal of 2 % (one of the three is 6 % above).
const TRAP_LEFT: f64 = 0.10;

/// The trapped problems: (base seed of the wide three-vehicle sweep + index, the previous
/// default's T with that seed, seconds).
const TRAPPED: [(u64, f64); 3] = [(8004, 51.102), (8024, 111.342), (8039, 104.617)];

/// The default's plan of `problem` with `seed` under the planner's default budget: it must
/// succeed and come within [`TRAP_LEFT`] of `reference_s`; returns its gap to it.
fn default_gap(problem: &Problem, seed: u64, reference_s: f64, label: &str) -> f64 {
    let t = default_plan(problem, seed).formation_time_s;
    let gap = (t - reference_s) / reference_s;
    println!(
        "{label}: default {t:.3} s, independent {reference_s:.3} s, gap {:.2} %",
        100.0 * gap
    );
    assert!(
        gap <= TRAP_LEFT,
        "{label}: the default's {t:.3} s is {:.2} % above the independent {reference_s:.3} s",
        100.0 * gap
    );
    gap
}

#[test]
fn the_default_leaves_the_basin_traps_of_the_wide_population() {
    for (seed, previous_s) in TRAPPED {
        let problem = wide_problem(3, seed);
        let target = serde_json::to_value(&problem.target).unwrap()["type"].clone();
        let reference = independent_best_s(&problem);
        assert!(
            reference.is_finite(),
            "problem {seed}: the independent search found no plan"
        );
        // The trap is real: the independent search is well below the previous default.
        assert!(
            reference < 0.9 * previous_s,
            "problem {seed}: {reference} vs {previous_s}"
        );
        let label = format!("problem {seed} ({target}, previous default {previous_s} s)");
        default_gap(&problem, seed, reference, &label);
    }
}

/// A four-vehicle problem of the wide population (base seed 9000, problem 2) on which the
/// placement search's fits are costly (its vehicles' lengths jump over their windows): a
/// placement search that checked its share only between its iterations spends the hybrid's
/// whole budget in its uniform pass here, no swarm runs, and the default fails with every seed,
/// while the paper's PSO alone succeeds.
const COSTLY_FITS: u64 = 9002;

#[test]
fn the_placement_search_keeps_to_its_share_and_the_swarms_run() {
    let problem = wide_problem(4, COSTLY_FITS);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let space = objective.search_space().clone();
    // The trap is real: the paper's PSO finds a plan here with the default budget.
    let pso = Pso::default()
        .minimize(&objective, &space, DEFAULT_BUDGET, 1)
        .unwrap();
    assert!(
        pso.best.is_feasible(),
        "the paper's PSO found no plan: {:?}",
        pso.best
    );
    for seed in [1, 2, 3] {
        let plan = default_plan(&problem, seed);
        println!(
            "seed {seed}: default {:.3} s, the paper's PSO {:.3} s",
            plan.formation_time_s, pso.best.value
        );
    }
}

/// A three-vehicle problem of the wide population (base seed 8000, problem 9) whose best known
/// plan (the bench's reference, 87.45 s) forms 43 % later than its placement's earliest T, two
/// vehicles at `v_min` and one arriving at full speed, the separation at `d_min`; the paper's
/// PSO over the radii stops at 91.0 s with most seeds.
const LATE_CORNER: u64 = 8009;

/// Seeds of both swarms: the fitted one reaches the corner with seeds 2 and 4 of these, the
/// paper's with none (with seeds 1 to 10: 5 and 4 of them, so alone neither is reliable; the
/// hybrid runs both).
const CORNER_SEEDS: [u64; 4] = [1, 2, 3, 4];

#[test]
fn the_fitted_swarm_reaches_a_late_corner_optimum() {
    let problem = wide_problem(3, LATE_CORNER);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let space = objective.search_space().clone();
    let fitted = FittedObjective::new(&objective).unwrap();
    let fitted_space = fitted.search_space(&space).unwrap();
    let k = objective.placement_dimension();
    let (mut best_fitted, mut best_radii) = (f64::INFINITY, f64::INFINITY);
    for seed in CORNER_SEEDS {
        let radii = Pso::default()
            .minimize(&objective, &space, DEFAULT_BUDGET, seed)
            .unwrap();
        let r = Pso::default()
            .minimize(&fitted, &fitted_space, DEFAULT_BUDGET, seed)
            .unwrap();
        assert!(r.best.is_feasible(), "seed {seed}: {:?}", r.best);
        // The fitted candidate is a plan of the planner's objective, with the same fitness.
        let x = fitted.decision(&r.best_x).unwrap();
        assert_eq!(objective.evaluate(&x), r.best, "seed {seed}");
        println!(
            "seed {seed}: fitted {:.3} s, radii {:.3} s",
            r.best.value, radii.best.value
        );
        if r.best.value < best_fitted {
            best_fitted = r.best.value;
            // The corner forms far later than the earliest its placement allows.
            let earliest = objective.earliest(&x[..k]).unwrap().latest_s;
            assert!(
                r.best.value > 1.3 * earliest,
                "{} s, T(p) {earliest} s",
                r.best.value
            );
        }
        if radii.best.is_feasible() {
            best_radii = best_radii.min(radii.best.value);
        }
    }
    assert!(
        best_fitted < 0.97 * best_radii,
        "fitted {best_fitted} s, radii {best_radii} s"
    );
}

/// A four-vehicle problem of the wide population (base seed 9000, problem 41) with three
/// basins: about 72 s, where the free swarms settle with most seeds (the paper's PSO with the
/// seeds below ends at 68.9-79.0 s), 67.9 s (the bench's reference) and 64.1 s (the
/// independent search here). A fitted swarm that started from its own random particles alone
/// left the default in the first, 12-17 % above the independent search, with six of eight
/// seeds; seeded with the free swarms' best personal bests it searches their basins along the
/// windows and reaches one of the two lower ones.
const THREE_BASINS: u64 = 9041;

/// Seeds of the default: the problem's own and two more (the bench's seed and offsets of the
/// eight-draw measurement, docs/bench.md).
const THREE_BASIN_SEEDS: [u64; 3] = [9041, 9048, 9054];

/// The goal for the largest gap (docs/bench.md), met here with two of the three seeds (the third
/// stops in the 67.9 s basin, about 6 % above).
const BASIN_GAP: f64 = 0.02;

/// How many of `seeds` bring the default within `goal` of the independent search of
/// `problem` (each within [`TRAP_LEFT`], [`default_gap`]).
fn seeds_within(problem: &Problem, seeds: &[u64], goal: f64) -> usize {
    let reference = independent_best_s(problem);
    assert!(reference.is_finite(), "the independent search found no plan");
    seeds
        .iter()
        .filter(|&&seed| default_gap(problem, seed, reference, &format!("seed {seed}")) <= goal)
        .count()
}

#[test]
fn the_seeded_fitted_swarm_leaves_the_free_swarms_basin() {
    let problem = wide_problem(4, THREE_BASINS);
    let within_goal = seeds_within(&problem, &THREE_BASIN_SEEDS, BASIN_GAP);
    assert!(within_goal >= 2, "{within_goal} of 3 seeds within {BASIN_GAP}");
}

/// A four-vehicle problem of the wide population (base seed 9000, problem 1) whose plans form
/// at about 20 s, a few percent above the earliest its placements allow: a fitted swarm over
/// delays up to twice `T(p)` spreads its particles over forming times that cannot win. With
/// that box the default stopped 0.4-3.1 % above the bench's reference over eight draws of the
/// swarms' seeds, and 0.38-0.76 % above the independent search here with the seeds below; with
/// the box up to the best plan found ([`reform_optimizers::hybrid::fitted_max_delay`]),
/// 0.05-0.26 %.
const BEST_PLAN_BOX: u64 = 9001;

/// Seeds of the default: the problem's own and offsets 7, 13 and 29 of the eight-draw
/// measurement (docs/bench.md).
const BEST_PLAN_BOX_SEEDS: [u64; 4] = [9001, 9008, 9014, 9030];

#[test]
fn the_fitted_swarms_box_reaches_the_best_plan_found() {
    let problem = wide_problem(4, BEST_PLAN_BOX);
    let within_goal = seeds_within(&problem, &BEST_PLAN_BOX_SEEDS, P95_GOAL);
    assert_eq!(within_goal, BEST_PLAN_BOX_SEEDS.len(), "seeds within {P95_GOAL}");
}

/// The wide five-vehicle problem 10012: the least-violation candidate of a short placement
/// search, 0.038 m short of the separation at 74.53 s, lies next to the best plans known
/// (71.09 s), which the swarms did not reach (they planned 73.5-75.0 s, the bench's reference
/// 73.401 s).
const SHORT_OF_THE_SEPARATION: u64 = 10012;

/// Seeds of the default: the problem's own (75.026 s without the compass search from the
/// placement search's candidate, hybrid step 1b) and offsets 7 and 13 of the eight-draw
/// measurement.
const SHORT_SEEDS: [u64; 3] = [10012, 10019, 10025];

/// The bench reference's T of [`SHORT_OF_THE_SEPARATION`], seconds.
const SHORT_REFERENCE_S: f64 = 73.401;

/// Evaluations of the short placement search whose candidate step 1b polishes: a fifth of its
/// share in the default run, where it ends short of the separation (from 300 on, its fits
/// near jumps of the lengths cheap, it plans 71.09 s itself).
const SHORT_SEARCH_EVALUATIONS: usize = 200;

#[test]
fn the_default_and_a_compass_search_from_the_placement_searchs_near_miss_plan_below_the_reference() {
    let problem = wide_problem(5, SHORT_OF_THE_SEPARATION);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let space = objective.search_space().clone();
    // The premise: a short placement search ends on an infeasible candidate.
    let r = PlacementSearch::default()
        .minimize(
            &objective,
            &space,
            Budget::Evaluations(SHORT_SEARCH_EVALUATIONS),
            0,
        )
        .unwrap();
    assert!(!r.best.is_feasible(), "{:?}", r.best);
    // Step 1b from it, with its share of the default budget: a plan below the reference,
    // checked by the objective's own evaluation.
    let share = (SEARCH_NEAR_MISS_SHARE * 9_090.0) as usize;
    let (_, found) = polish_alone(&objective, &r.best_x, share, share);
    let (x, f) = found.expect("the compass search finds a plan");
    let e = objective.evaluation(&x).unwrap();
    assert_eq!(e.fitness.violation, 0.0, "{f:?}");
    assert!(e.fitness.value < SHORT_REFERENCE_S, "{:?}", e.fitness);
    // And the default, below the reference: a gap under 0.
    assert_default_within(&problem, &SHORT_SEEDS, SHORT_REFERENCE_S, 0.0);
}

/// A four-vehicle problem of the wide kind held out from the tuning (problem 18 of base seed
/// 21000): its only plans known lie on the face of upper y of the placement box at delay 0
/// (every vehicle's window fraction at an end, T at the placement's earliest `T(p)`), for x
/// in a band of 44 m of the box's 200 m, which the placement search reaches only with four
/// times its share.
const ON_A_FACE_AT_DELAY_0: u64 = 21018;

/// Seeds of the default: the problem's own and offset 7 of the held-out measurement (the
/// default without the ladder's rung at delay 0, `hybrid::ZERO_DELAY_RUNG_SHARE`, found no
/// plan with the second).
const FACE_SEEDS: [u64; 2] = [21018, 21025];

/// The bench reference's T of [`ON_A_FACE_AT_DELAY_0`], seconds (the paper's PSO finds it
/// with the problem's own seed too).
const FACE_REFERENCE_S: f64 = 64.669;

#[test]
fn the_default_plans_a_problem_whose_plans_lie_on_a_face_at_delay_0() {
    let problem = wide_problem(4, ON_A_FACE_AT_DELAY_0);
    assert_default_within(&problem, &FACE_SEEDS, FACE_REFERENCE_S, P95_GOAL);
}
