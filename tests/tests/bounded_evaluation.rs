//! The planner's objective evaluated against a bound (`Objective::evaluate_against`, what the
//! swarms call with each particle's personal best) must agree with the full evaluation: it
//! returns the candidate's exact fitness whenever the candidate beats the bound, and `None`
//! or a fitness that does not beat it otherwise. Its separation scan stops early once the
//! bound is out of reach (below `d_min` against a feasible bound, below `d_min` less the
//! bound's spare violation against an infeasible one), so this checks those stops against
//! the full scan on random candidates of random wide bench problems, under both assignments.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_bench::generator::{random_problem, ProblemSpec, Spread, TargetKind};
use reform_core::objective::ReconfigurationObjective;
use reform_core::optimizer::{Fitness, Objective};
use reform_core::problem::SlotAssignment;

/// Random problems per vehicle count and assignment.
const PROBLEMS: u64 = 4;

/// Random candidates per problem; each one's full fitness is also the bound of the others.
const CANDIDATES: usize = 24;

fn spec(vehicles: usize) -> ProblemSpec {
    ProblemSpec {
        vehicles,
        target: TargetKind::All,
        spread: Some(Spread::wide()),
        ..ProblemSpec::default()
    }
}

/// What the comparisons saw: cases by the kind of bound and whether the candidate beat it.
#[derive(Default, Debug)]
struct Seen {
    infeasible_bound_lost: usize,
    infeasible_bound_won: usize,
    feasible_bound: usize,
}

fn check(objective: &ReconfigurationObjective<'_>, label: &str, rng: &mut ChaCha8Rng, seen: &mut Seen) {
    let space = objective.search_space().clone();
    let points: Vec<Vec<f64>> = (0..CANDIDATES)
        .map(|_| {
            (0..space.dimension())
                .map(|d| space.lower[d] + (space.upper[d] - space.lower[d]) * rng.random::<f64>())
                .collect()
        })
        .collect();
    let full: Vec<Fitness> = points.iter().map(|x| objective.evaluate(x)).collect();
    for (i, x) in points.iter().enumerate() {
        for (j, bound) in full.iter().enumerate() {
            if i == j || bound.value.is_nan() {
                continue;
            }
            let against = objective.evaluate_against(x, Some(bound));
            if full[i].better_than(bound) {
                assert_eq!(
                    against,
                    Some(full[i]),
                    "{label}: candidate {i} against the bound of {j}: {bound:?}"
                );
            } else if let Some(f) = against {
                assert!(
                    !f.better_than(bound),
                    "{label}: candidate {i} reported better than the bound of {j}"
                );
            }
            match (bound.is_feasible(), full[i].better_than(bound)) {
                (true, _) => seen.feasible_bound += 1,
                (false, true) => seen.infeasible_bound_won += 1,
                (false, false) => seen.infeasible_bound_lost += 1,
            }
        }
    }
}

#[test]
fn evaluation_against_a_bound_agrees_with_the_full_evaluation() {
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    let mut seen = Seen::default();
    for vehicles in [3, 4, 5] {
        for assignment in [SlotAssignment::Fixed, SlotAssignment::Optimal] {
            for index in 0..PROBLEMS {
                let mut problem = random_problem(&spec(vehicles), 700 + vehicles as u64, index).unwrap();
                problem.options.assignment = assignment;
                let objective = ReconfigurationObjective::new(&problem).unwrap();
                let label = format!("{vehicles} vehicles, {assignment:?}, problem {index}");
                check(&objective, &label, &mut rng, &mut seen);
            }
        }
    }
    // Both kinds of bound and both outcomes against an infeasible one were exercised.
    assert!(seen.feasible_bound > 0, "{seen:?}");
    assert!(seen.infeasible_bound_won > 0, "{seen:?}");
    assert!(seen.infeasible_bound_lost > 0, "{seen:?}");
}
