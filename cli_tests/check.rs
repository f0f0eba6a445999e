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
    // The files of scenarios/ and of its subfolders (the swarm cases in scenarios/swarm/).
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files.extend(std::fs::read_dir(&path).unwrap().map(|e| e.unwrap().path()));
        } else {
            files.push(path);
        }
    }
    assert!(files
        .iter()
        .any(|p| p.ends_with("swarm/circle_to_circle_100.toml")));
    for path in files {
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
    // rho_i in [R_min, rho_max]: no rho_max_m in the file, so the planner's default factor.
    let rho_max = reform_core::objective::DEFAULT_RHO_MAX_FACTOR * 150.0;
    assert!(out.contains(&format!("uav1 [150, {rho_max}]")), "{out}");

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
    assert!(out.contains("optimizer none given"), "{out}");
    assert!(out.contains("budget none given"), "{out}");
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

#[test]
fn a_plan_file_is_checked_and_a_mutated_one_refused_by_every_reader() {
    let (code, out, err) = run_reform(&["plan", "--json"], None);
    assert_eq!(code, 0, "{err}");
    let good = temp_file("plan_good", "json", &out);
    let (code, text, err) = run_reform(&["check", &good.display().to_string()], None);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("valid") && text.contains("separation recomputed"),
        "{text}"
    );
    // The path of uav2 moved 5 km east: refused by check, simulate, export and upload, exit 2,
    // with the vehicle, the check and the field named.
    let mut plan: serde_json::Value = serde_json::from_str(&out).unwrap();
    plan["vehicles"][1]["path"]["start"]["x"] = serde_json::json!(5000.0);
    let bad = temp_file("plan_bad", "json", &plan.to_string());
    let bad = bad.display().to_string();
    let out_dir = std::env::temp_dir().join(format!("reform_check_export_{}", std::process::id()));
    let out_dir = out_dir.display().to_string();
    let home = "47.0,8.0,400";
    for args in [
        vec!["check", bad.as_str()],
        vec!["simulate", bad.as_str()],
        vec![
            "export",
            bad.as_str(),
            "--home",
            home,
            "--format",
            "wpl",
            "--out",
            out_dir.as_str(),
        ],
        vec![
            "mavlink",
            "upload",
            bad.as_str(),
            "--home",
            home,
            "--vehicle",
            "uav1=udpout:127.0.0.1:9",
        ],
    ] {
        let (code, _, err) = run_reform(&args, None);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains("path start") && err.contains("uav2") && err.contains("vehicles[1].path.start.x"),
            "{args:?}: {err}"
        );
    }
    assert!(!std::path::Path::new(&out_dir).exists(), "nothing exported");
}
