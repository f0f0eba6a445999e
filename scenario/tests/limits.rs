//! The limits of `reform_core::limits` and the optimiser checks, applied when a scenario is
//! read: each hostile value is refused with its field, its value and the limit,
//! by the same function `reform check` and `reform plan` call (`Scenario::from_toml_str`).

use reform_core::limits::{MAX_PARTICLES, MAX_VEHICLES};
use reform_scenario::{Scenario, ScenarioError};

const SHIPPED: &str = include_str!("../../scenarios/triangle_to_circle.toml");

fn refused(text: &str) -> ScenarioError {
    Scenario::from_toml_str(text).expect_err("the scenario must be refused")
}

/// Replaces the first occurrence of `from`, asserting that it is there.
fn with(from: &str, to: &str) -> String {
    assert!(SHIPPED.contains(from), "{from:?} not in the shipped file");
    SHIPPED.replacen(from, to, 1)
}

/// Asserts the error names `field` and contains every one of `parts`.
fn assert_names(e: &ScenarioError, field: &str, parts: &[&str]) {
    assert_eq!(e.field(), Some(field), "{e}");
    let text = e.to_string();
    for p in parts {
        assert!(text.contains(p), "{text:?} lacks {p:?}");
    }
}

#[test]
fn the_shipped_file_is_accepted() {
    Scenario::from_toml_str(SHIPPED).unwrap();
}

#[test]
fn v_max_of_1e308_is_refused_not_planned_for_ever() {
    let e = refused(&with("v_max_mps = 20.0", "v_max_mps = 1e308"));
    assert_names(&e, "vehicles[0].v_max_mps", &["1e308", "[1, 340] m/s"]);
}

#[test]
fn a_formation_centre_at_minus_1e9_is_refused() {
    let e = refused(&with("centre_x_m = 300.0", "centre_x_m = -1e9"));
    assert_names(&e, "formation.centre_x_m", &["-1e9", "+-100000 m"]);
}

#[test]
fn numbers_of_1e9_in_lengths_speeds_and_positions_are_refused() {
    for (from, to, field) in [
        ("x_m = 0.0", "x_m = 1e9", "vehicles[0].x_m"),
        ("y_m = -100.0", "y_m = 1e9", "vehicles[1].y_m"),
        ("r_min_m = 150.0", "r_min_m = 1e9", "vehicles[0].r_min_m"),
        ("v_min_mps = 15.0", "v_min_mps = 1e9", "vehicles[0].v_min_mps"),
        ("radius_m = 200.0", "radius_m = 1e9", "formation.radius_m"),
        ("d_min_m = 40.0", "d_min_m = 1e9", "planner.d_min_m"),
        (
            "heading_deg = 0.0",
            "heading_deg = 1e9",
            "vehicles[0].heading_deg",
        ),
    ] {
        let e = refused(&with(from, to));
        assert_names(&e, field, &["1e9"]);
    }
}

#[test]
fn r_min_of_1e300_is_refused_not_a_success_with_t_3e299() {
    let e = refused(&with("r_min_m = 150.0", "r_min_m = 1e300"));
    assert_names(&e, "vehicles[0].r_min_m", &["1e300", "[1, 100000] m"]);
    // And a bank limit that gives a radius outside the range names the bank limit.
    let e = refused(&with("r_min_m = 150.0", "bank_max_deg = 89.99999999"));
    assert_names(&e, "vehicles[0].bank_max_deg", &["minimum turning radius"]);
}

#[test]
fn rho_max_below_r_min_is_refused_when_read_as_when_planned() {
    let e = refused(&with("d_min_m = 40.0", "d_min_m = 40.0\nrho_max_m = 100.0"));
    assert_names(&e, "planner.rho_max_m", &["100", "r_min 150"]);
}

#[test]
fn budgets_of_0_or_1_evaluations_are_refused() {
    let e = refused(&with("iterations = 200", "evaluations = 0"));
    assert_names(&e, "budget.evaluations", &["0"]);
    // One evaluation is below the default PSO's one per particle (30).
    let e = refused(&with("iterations = 200", "evaluations = 1"));
    assert_names(&e, "budget.evaluations", &["1", "per particle (30)"]);
    let e = refused(&with("iterations = 200", "iterations = 0"));
    assert_names(&e, "budget.iterations", &["0"]);
    let e = refused(&with("iterations = 200", "iterations = 1000000000000"));
    assert_names(&e, "budget.iterations", &["1000000000000", "100000"]);
}

fn with_optimizer(settings: &str) -> String {
    with(
        "[budget]",
        &format!("[optimizer]\ntype = \"pso\"\n{settings}\n\n[budget]"),
    )
}

#[test]
fn optimiser_settings_are_checked_when_read() {
    let e = refused(&with_optimizer("particles = 0"));
    assert_names(&e, "optimizer.particles", &["0"]);
    let e = refused(&with_optimizer("particles = 100000000"));
    assert_names(
        &e,
        "optimizer.particles",
        &["100000000", &MAX_PARTICLES.to_string()],
    );
    let e = refused(&with_optimizer("c1 = nan"));
    assert_names(&e, "optimizer.c1", &["NaN"]);
    Scenario::from_toml_str(&with_optimizer("particles = 12")).unwrap();
}

#[test]
fn an_unknown_word_names_the_allowed_ones() {
    let e = refused(&with("words = \"all\"", "words = [\"XYZ\"]"));
    assert_eq!(e.field(), Some("planner.words"), "{e}");
    let text = e.to_string();
    assert!(text.contains("\"XYZ\""), "{text}");
    assert!(text.contains("LSL, RSR, LSR, RSL, RLR, LRL"), "{text}");
    assert!(!text.contains("untagged"), "{text}");
    let e = refused(&with("words = \"all\"", "words = \"some\""));
    assert!(e.to_string().contains("\"all\", \"csc\""), "{e}");
    let e = refused(&with("words = \"all\"", "words = 3"));
    assert!(e.to_string().contains("\"all\", \"csc\""), "{e}");
    let set = Scenario::from_toml_str(&with("words = \"all\"", "words = [\"lsl\", \"RSR\"]")).unwrap();
    assert_eq!(set.problem.options.words.words().count(), 2);
}

#[test]
fn too_many_vehicles_are_refused_before_they_are_built() {
    let start = SHIPPED.find("[[vehicles]]").unwrap();
    let end = SHIPPED.find("[formation]").unwrap();
    let mut text = SHIPPED[..start].to_string();
    for i in 0..=MAX_VEHICLES {
        text.push_str(&format!(
            "[[vehicles]]\nid = \"v{i}\"\nx_m = 0.0\ny_m = 0.0\nheading_deg = 0.0\n\
             v_min_mps = 15.0\nv_max_mps = 20.0\nr_min_m = 150.0\n"
        ));
    }
    text.push_str(&SHIPPED[end..]);
    let e = refused(&text);
    assert_names(&e, "vehicles", &["10001", "10000"]);
}

#[test]
fn simulation_thresholds_are_bounded() {
    let text = format!("{SHIPPED}\n[simulation]\narrival_spread_max_s = 1e300\n");
    let e = refused(&text);
    assert_names(&e, "simulation.arrival_spread_max_s", &["1e300"]);
}
