//! Basin traps of five-vehicle bench circles (base seed 5000) and of the paper's circle ->
//! triangle case, kept as regressions.
//!
//! Problem 7: its lowest earliest forming time `T(p)` lies in a range of slot angles where no
//! fit meets the separation, while the second-lowest basin of `T(p)` holds the optimum in a
//! band of about 0.05 rad. A placement search whose uniform pass is not capped spends its
//! whole share there and ends with no feasible plan, and one that takes the centres in plain
//! `T(p)` order spends it in the infeasible basin; the hybrid then finds the band with some
//! seeds only.

use reform_bench::generator::{random_problem, ProblemSpec};
use reform_core::objective::ReconfigurationObjective;
use reform_core::optimizer::{Budget, Objective};
use reform_core::prelude::Minimizer;
use reform_optimizers::fitted_swarm::FittedObjective;
use reform_optimizers::{Hybrid, PlacementSearch};

/// The hybrid's share of the default budget given to the placement search on a circle (its
/// bound is proven): a fifth of 9,090 evaluations.
const PLACEMENT_EVALUATIONS: usize = 1800;

/// Brute-force angles over the slot angle's range (0.003 rad apart, a sixteenth of the band).
const ANGLES: usize = 2000;

/// How far above the brute force a search may stop: the brute force puts every vehicle at
/// the end of its window on a grid of angles, the searches move both freely (0.5 %, the
/// bench's p95 gap goal).
const GAP: f64 = 0.005;

/// The largest gap to an independent longer search that the bench aims at (2 %).
const LARGEST_GAP: f64 = 0.02;

/// Five-vehicle bench circle number `index` (base seed 5000, the paper's limits).
fn bench_circle(index: u64) -> reform_core::problem::Problem {
    let spec = ProblemSpec {
        vehicles: 5,
        ..ProblemSpec::default()
    };
    random_problem(&spec, 5000, index).unwrap()
}

/// The hybrid's plan under the planner's default budget with each of `seeds` is feasible and
/// at most `gap` above `mark_s`.
fn assert_hybrid_within(objective: &ReconfigurationObjective<'_>, seeds: &[u64], mark_s: f64, gap: f64) {
    let space = objective.search_space().clone();
    for &seed in seeds {
        let hybrid = Hybrid::default()
            .minimize(objective, &space, Budget::Iterations(100), seed)
            .unwrap();
        assert!(
            hybrid.best.is_feasible() && hybrid.best.value <= mark_s * (1.0 + gap),
            "hybrid with seed {seed}: {:?}, against {mark_s} s",
            hybrid.best
        );
    }
}

#[test]
fn the_searches_leave_an_infeasible_basin_for_the_feasible_one() {
    let problem = bench_circle(7);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let space = objective.search_space().clone();

    // Brute force, independent of both searches: every slot angle of a fine grid at the
    // earliest T of its placement, every vehicle arriving at T at full speed (fraction 1).
    let fitted = FittedObjective::new(&objective).unwrap();
    let (lo, hi) = (space.lower[0], space.upper[0]);
    let mut brute = f64::INFINITY;
    for k in 0..ANGLES {
        let angle = lo + (hi - lo) * (k as f64 + 0.5) / ANGLES as f64;
        let mut z = vec![angle, 0.0];
        z.extend(std::iter::repeat_n(1.0, problem.vehicles.len()));
        let Some(x) = fitted.decision(&z) else { continue };
        let f = objective.evaluate(&x);
        if f.is_feasible() {
            brute = brute.min(f.value);
        }
    }
    assert!(brute.is_finite(), "the brute force found no feasible plan");

    let placement = PlacementSearch::default()
        .minimize(&objective, &space, Budget::Evaluations(PLACEMENT_EVALUATIONS), 0)
        .unwrap();
    assert!(
        placement.best.is_feasible() && placement.best.value <= brute * (1.0 + GAP),
        "placement search {:?}, brute force {brute} s",
        placement.best
    );

    assert_hybrid_within(&objective, &[0, 1, 2, 3], brute, GAP);
}

/// A five-vehicle circle (base seed 5000, problem 41) whose optimum puts every vehicle at a
/// window fraction of its own (about 0, 0.95, 1, 0.84, 0.7): no common aim and no repair of
/// the placement search reaches it, so the search ends with no feasible plan; the hybrid
/// then polishes its least-violation candidate (`hybrid::INFEASIBLE_POLISH_SHARE`). Without
/// that polish the hybrid plans 31-67 % above the optimum with these seeds.
#[test]
fn an_infeasible_placement_search_is_polished_into_the_optimum_basin() {
    let problem = bench_circle(41);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let space = objective.search_space().clone();
    // An independent search with more than three times the hybrid's budget: the paper's PSO
    // over the radii, which finds this basin from the bench's seed.
    let long = reform_optimizers::Pso::default()
        .minimize(&objective, &space, Budget::Evaluations(30_000), 5041)
        .unwrap();
    assert!(long.best.is_feasible(), "{:?}", long.best);
    assert_hybrid_within(&objective, &[5048, 5082, 5094], long.best.value, LARGEST_GAP);
}

/// The paper's circle -> triangle case: its optimum (about 42.19 s, radii at `R_min`) has the
/// leader on the upper edge of its box (y = 800 m), at the end of a feasible band of leader
/// positions narrower than the screening grid's cells (45 m). No cell centre lies on the edge;
/// the placement search's face pass fits the outermost centres moved onto it, and its
/// candidates there seed the swarms, which reach the optimum. Without the pass the hybrid
/// stopped at 44.39 s, in another basin, with the bench's seed (2018) and with 2031 and 2059.
#[test]
fn the_face_pass_leads_to_an_optimum_on_the_edge_of_the_placement_box() {
    let problem = reform_scenario::paper_cases::PaperCase::CircleToTriangle.problem();
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let space = objective.search_space().clone();
    // An independent search: the paper's PSO over the radii with three seeds, each with more
    // than three times the hybrid's budget (it reaches the edge optimum with some seeds).
    let independent = [2u64, 3, 5]
        .iter()
        .map(|&seed| {
            reform_optimizers::Pso::default()
                .minimize(&objective, &space, Budget::Evaluations(30_000), seed)
                .unwrap()
        })
        .filter(|r| r.best.is_feasible())
        .min_by(|a, b| a.best.compare(&b.best))
        .unwrap();
    // The independent optimum has the leader on the box's upper edge (exactly: the swarm
    // projects its particles onto the box).
    assert_eq!(independent.best_x[1], space.upper[1], "{:?}", independent.best_x);
    assert_hybrid_within(&objective, &[2018, 2025, 2031, 2059], independent.best.value, GAP);
}
