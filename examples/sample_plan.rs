//! Prints the hand-built sample plan (the paper's triangle to circle, built from Dubins paths
//! without the planner) as JSON: the input of `scripts/pymavlink_interop.py`.
//!
//! `cargo run --example sample_plan > scripts/interop_plan.json`

use reform_adapters::sample_plan::{triangle_to_circle_plan, SAMPLE_CIRCLE};

fn main() {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    match serde_json::to_string_pretty(&plan) {
        Ok(s) => println!("{s}"),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    }
}
