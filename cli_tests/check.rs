//! `reform check`.

use crate::run_reform;
use std::path::PathBuf;

fn scenario(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name)
        .display()
        .to_string()
}

/// Writes `text` to a file of this test's own (unique per test and process) and returns its
/// path.
fn temp_file(test: &str, ext: &str, text: &str) -> PathBuf {
    let path = std::env::temp_dir().join(format!("reform_check_{test}_{}.{ext}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn every_shipped_scenario_checks() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let (code, out, err) = run_reform(&["check", &path.display().to_string()], None);
        assert_eq!(code, 0, "{}: {err}", path.display());
        assert!(out.contains(": valid"), "{out}");
    }
}

#[test]
fn prints_vehicles_limits_and_free_variables() {
    let (code, out, err) = run_reform(&["check", &scenario("triangle_to_circle.toml")], None);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("vehicles 3"), "{out}");
    assert!(out.contains("uav3"), "{out}");
    assert!(out.contains("150.00"), "{out}");
    assert!(out.contains("formation circle"), "{out}");
    assert!(
        out.contains("theta_o1   free in [0.000000, 6.283185] rad"),
        "{out}"
    );
    assert!(out.contains("periodic"), "{out}");
    assert!(out.contains("d_min_m 40"), "{out}");
    assert!(out.contains("seed 7"), "{out}");
    assert!(out.contains("budget 200 iterations"), "{out}");

    let (code, out, _) = run_reform(&["check", &scenario("circle_to_triangle.toml")], None);
    assert_eq!(code, 0);
    assert!(
        out.contains("x          free in [-200.000000, 800.000000] m"),
        "{out}"
    );
    assert!(
        out.contains("heading    pinned at 1.570796 rad (90.0000 deg)"),
        "{out}"
    );
}

#[test]
fn invalid_file_fails_with_the_field_and_value() {
    let text = std::fs::read_to_string(scenario("flight_test.toml"))
        .unwrap()
        .replacen("v_min_mps = 15.0", "v_min_mps = 25.0", 1);
    let path = temp_file("invalid", "toml", &text);
    let (code, out, err) = run_reform(&["check", &path.display().to_string()], None);
    std::fs::remove_file(&path).ok();
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("vehicles[0].v_min_mps: 25 is above v_max_mps 20"),
        "{err}"
    );
}

#[test]
fn syntax_error_and_missing_file_are_errors_not_panics() {
    let path = temp_file("syntax", "toml", "seed = 1\n[planner\n");
    let (code, _, err) = run_reform(&["check", &path.display().to_string()], None);
    std::fs::remove_file(&path).ok();
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("line 2, column"), "{err}");
    let (code, _, err) = run_reform(&["check", "/nonexistent/scenario.toml"], None);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("/nonexistent/scenario.toml"), "{err}");
}

#[test]
fn json_scenarios_check_too() {
    // The same structure as TOML: tables become objects.
    let json = r#"{
  "seed": 5,
  "vehicles": [
    {"id": "a", "x_m": 0.0, "y_m": 0.0, "heading_deg": 0.0, "v_min_mps": 15.0, "v_max_mps": 20.0, "r_min_m": 150.0}
  ],
  "formation": {"type": "circle", "centre_x_m": 300.0, "centre_y_m": 300.0, "radius_m": 200.0}
}"#;
    let path = temp_file("json", "json", json);
    let (code, out, err) = run_reform(&["check", &path.display().to_string()], None);
    std::fs::remove_file(&path).ok();
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("seed 5") && out.contains("vehicles 1"), "{out}");
}

#[test]
fn optimizer_and_its_settings_are_read_through_typetag() {
    let text = std::fs::read_to_string(scenario("triangle_to_circle.toml"))
        .unwrap()
        .replace(
            "[budget]",
            "[optimizer]\ntype = \"simulated_annealing\"\ninitial_temperature = 2.5\n\n[budget]",
        );
    let path = temp_file("optimizer", "toml", &text);
    let (code, out, err) = run_reform(&["check", &path.display().to_string()], None);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("optimizer simulated_annealing"), "{out}");
    assert!(out.contains("\"initial_temperature\":2.5"), "{out}");
    let bad = text.replace("initial_temperature = 2.5", "initial_temprature = 2.5");
    std::fs::write(&path, bad).unwrap();
    let (code, _, err) = run_reform(&["check", &path.display().to_string()], None);
    std::fs::remove_file(&path).ok();
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("optimizer") && err.contains("initial_temprature"),
        "{err}"
    );
}
