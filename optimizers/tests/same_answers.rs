//! Every optimiser gives, for the same seed, the answer it gave before the run loop moved into
//! the executor (commit 339202b, where each optimiser ran its own loop): the same forming time
//! T to the bit, the same best point (fingerprinted bit by bit) and the same number of
//! evaluations, on the paper's triangle-to-circle case under both kinds of budget, and for
//! the PSO also on the ten-vehicle case. The figures were printed by that commit's code with
//! this test's calls; a change of any of them means that the seeded search itself changed.
//! One pin (Nelder-Mead under an evaluation budget) was re-recorded when the search began to
//! test the certified lower bound of the separation; the others were unchanged by it. The
//! ten-vehicle pin (optimal assignment) was re-recorded for the CAPT assignment. The problems
//! are planned under the paper's model of lengthening (`Elongation::FixedSpeed`: radii only),
//! the objective those figures were recorded with; the default elongation fallback makes
//! other candidates feasible and so changes what a seeded search finds.

use reform_core::optimizer::{Budget, Optimizer};
use reform_core::planner::Planner;
use reform_core::problem::{Elongation, Problem};
use reform_optimizers::structured::StructuredSearch;
use reform_optimizers::{ArgminPso, GridSearch, NelderMead, Pso, RandomSearch, SimulatedAnnealing};
use reform_scenario::paper_cases::{ten_circle_to_circle, triangle_to_circle};

/// FNV-1a over the bits of a point.
fn fingerprint(x: &[f64]) -> u64 {
    x.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, v| {
        (h ^ v.to_bits()).wrapping_mul(0x0100_0000_01b3)
    })
}

/// (budget, optimiser, bits of T, fingerprint of the best point, evaluations), as the
/// optimisers' own loops gave them.
const BEFORE: [(Budget, &str, u64, u64, usize); 11] = [
    (
        Budget::Evaluations(3000),
        "pso",
        0x404da3f7ced91687,
        0xd1dd832906c72452,
        3000,
    ),
    (
        Budget::Evaluations(3000),
        "argmin_pso",
        0x405080c49ba5e354,
        0xfac58a8a9f4c5ecc,
        3000,
    ),
    (
        Budget::Evaluations(3000),
        "nelder_mead",
        // Re-recorded when feasibility began to test the certified lower bound of the
        // separation (the pre-port loop gave 0x4050dfef9db22d0e, 0x0a1a5329b1b33ed3): a
        // simplex vertex that passed by the reported minimum fails by the bound.
        0x40553f6c8b439581,
        0x579dc1b4ebc2f94d,
        3000,
    ),
    (
        Budget::Evaluations(3000),
        "simulated_annealing",
        0x405082f1a9fbe76d,
        0x385e252090726eb3,
        3000,
    ),
    (
        Budget::Evaluations(3000),
        "random_search",
        0x40530147ae147ae1,
        0xa9c24239f5261212,
        3000,
    ),
    (
        Budget::Evaluations(3000),
        "grid_search",
        0x404e5f7ced916873,
        0x3c0e9b65a704e93d,
        2401,
    ),
    (
        Budget::Iterations(100),
        "pso",
        0x404da3f7ced91687,
        0xf01ac81db444affe,
        3030,
    ),
    (
        Budget::Iterations(100),
        "argmin_pso",
        0x405080c49ba5e354,
        0xfac58a8a9f4c5ecc,
        3030,
    ),
    (
        Budget::Iterations(100),
        "nelder_mead",
        0x4057f71a9fbe76c9,
        0xd85a50bbc7e9f627,
        1479,
    ),
    (
        Budget::Iterations(100),
        "simulated_annealing",
        0x405e44083126e979,
        0x31ba05fa98948948,
        101,
    ),
    (
        Budget::Iterations(100),
        "random_search",
        0x405e2189374bc6a8,
        0xeaddf54de550fcc0,
        100,
    ),
];

/// A paper case under the radii-only lengthening of the recorded figures (module docs).
fn radii_only(mut problem: Problem) -> Problem {
    problem.options.elongation = Elongation::FixedSpeed;
    problem
}

#[test]
fn every_optimizer_gives_the_answer_it_gave_with_its_own_loop() {
    let planner = Planner::new(radii_only(triangle_to_circle())).unwrap();
    let objective = planner.objective().unwrap();
    let space = objective.search_space().clone();
    let methods: Vec<Box<dyn Optimizer>> = vec![
        Box::new(Pso::default()),
        Box::new(ArgminPso::default()),
        Box::new(NelderMead::default()),
        Box::new(SimulatedAnnealing::default()),
        Box::new(RandomSearch {}),
        Box::new(GridSearch {}),
    ];
    // Every mismatch is collected, with the figures the code gives now, before failing.
    let mut mismatches = Vec::new();
    for (budget, name, t_bits, x_print, evaluations) in BEFORE {
        let m = methods.iter().find(|m| m.name() == name).unwrap();
        let r = m.minimize(&objective, &space, budget, 7).unwrap();
        let now = (r.best.value.to_bits(), fingerprint(&r.best_x), r.evaluations);
        if now != (t_bits, x_print, evaluations) {
            mismatches.push(format!(
                "{name} under {budget:?}: now ({:#x}, {:#x}, {}), T = {} s",
                now.0, now.1, now.2, r.best.value
            ));
        }
        assert!(r.best.is_feasible(), "{name}");
    }
    assert!(mismatches.is_empty(), "{}", mismatches.join("\n"));
    let r = StructuredSearch::default()
        .solve(&radii_only(triangle_to_circle()), &objective, &space, 3000, 7)
        .unwrap();
    assert_eq!(
        (r.best.value.to_bits(), fingerprint(&r.best_x), r.evaluations),
        (0x404dc76c8b439581, 0xa2adeaab2d70ff5a, 3000),
        "structured: T = {} s",
        r.best.value
    );
    let ten = Planner::new(radii_only(ten_circle_to_circle())).unwrap();
    let plan = ten.plan(&Pso::default(), Budget::Iterations(30), 7).unwrap();
    assert_eq!(
        // The plan holds the decision variables after the repair, not the optimiser's point:
        // T and the evaluations pin the answer. Re-recorded for the CAPT assignment with its
        // fixed floor: the optimal search ended at T = 108.13614 s (the
        // bottleneck assignment gave 0x405b08ea6995bc83, 108.13931 s, in 930 evaluations), and
        // the planner's floor search under `fixed` (108.13945 s) adds its 930 evaluations.
        // Re-recorded again when the assignment became a function of the placement alone (the
        // bottleneck refinement at R_min, not at the particle's radii; 0x405b08b6841fd538,
        // 108.13614 s before): 108.13621 s.
        (plan.formation_time_s.to_bits(), plan.optimizer.evaluations),
        (0x405b08b7bec03546, 1860),
        "ten vehicles: T = {} s",
        plan.formation_time_s
    );
}
