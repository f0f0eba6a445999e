//! One whole plan of one of the paper's cases with the default budget and seed, printed with
//! full precision: the program that the planner's instruction counts are taken on
//! (`valgrind --tool=callgrind` on the `profiling` build, see `docs/planner.md`), and a quick check that a speed-up
//! leaves the plan unchanged (the printed fingerprint covers the named decision variables after
//! the repair; the fitness and the separation are printed in full).
//!
//! Run: `cargo run --release --example plan_paper_case -- [3|10] [repeats]`.

use reform_core::planner::{Planner, DEFAULT_BUDGET, DEFAULT_SEED};
use reform_optimizers::Hybrid;
use reform_scenario::paper_cases::{ten_circle_to_circle, triangle_to_circle};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let case = args.get(1).map_or("3", String::as_str);
    let repeats: usize = args.get(2).map_or(Ok(1), |r| r.parse())?;
    let problem = match case {
        "3" => triangle_to_circle(),
        "10" => ten_circle_to_circle(),
        other => return Err(format!("case must be 3 or 10, got {other:?}").into()),
    };
    let planner = Planner::new(problem)?;
    for _ in 0..repeats {
        let plan = planner.plan(&Hybrid::default(), DEFAULT_BUDGET, DEFAULT_SEED)?;
        let r = &plan.optimizer;
        // FNV-1a over the debug text of the decision variables: any change shows.
        let decision = format!("{:?}", plan.decision_variables);
        let fingerprint = decision.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        });
        println!(
            "success {} T {:?} separation {:?}\nbest {:?}\ndecision {fingerprint:016x}",
            plan.success(),
            plan.formation_time_s,
            plan.min_separation,
            r.best
        );
    }
    Ok(())
}
