//! `reform simulate`: the paper's case by default, JSON/CSV/SVG outputs, wind, bad input.

use crate::run_reform;

fn temp_path(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("reform-cli-simulate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn default_flies_the_paper_case_within_the_paper_figures() {
    let (code, out, err) = run_reform(&["simulate", "--json"], None);
    assert_eq!(code, 0, "stderr: {err}\nstdout: {out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["success"], true);
    assert!(v["max_cross_track_m"].as_f64().unwrap() < 2.0);
    assert!(v["arrival_spread_s"].as_f64().unwrap() < 1.0);
    assert!(v["min_separation_m"].as_f64().unwrap() >= 40.0);
    assert_eq!(v["vehicles"].as_array().unwrap().len(), 3);
}

#[test]
fn csv_and_svg_are_written_and_wind_is_reported() {
    let csv = temp_path("run.csv");
    let svg = temp_path("run.svg");
    let (code, out, err) = run_reform(
        &[
            "simulate",
            "--wind",
            "5,180",
            "--calm-plan",
            "--csv",
            csv.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
        ],
        None,
    );
    // The plan is timed for still air (--calm-plan): 5 m/s from the south changes every ground speed by up
    // to 5 m/s, so over the 59 s re-forming the vehicles arrive seconds apart (18.6 s spread
    // for this seed), far beyond the 1 s threshold: the verdict is FAILED, exit code 1.
    assert_eq!(code, 1, "stderr: {err}\n{out}");
    assert!(out.contains("wind 5.0 m/s from 180 deg"), "{out}");
    assert!(out.contains("FAILED") && !out.contains("success"), "{out}");
    let spread_s: f64 = out
        .split("arrival spread ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no arrival spread in {out}"));
    assert!(spread_s > 1.0, "{spread_s}");
    assert!(
        out.contains(&format!("arrival spread {spread_s:.3} s exceeds 1 s")),
        "{out}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,id,x_m,y_m,heading_deg,bank_deg,airspeed_mps,ground_speed_mps,cross_track_m,lag_m"
    );
    let rows: Vec<&str> = lines.collect();
    // Three vehicles per sample, 50 Hz.
    assert_eq!(rows.len() % 3, 0);
    assert!(rows.len() > 3 * 50 * 60);
    assert!(rows[0].starts_with("0.000,uav1,0.0000,0.0000,"), "{}", rows[0]);
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.starts_with("<svg") && svg_text.contains("cross-track error"));
    // 3 planned and 3 flown paths, 3 cross-track lines, the separation line.
    assert!(svg_text.matches("<polyline").count() >= 10);
}

#[test]
fn a_plan_json_is_flown() {
    // A one-vehicle straight plan written by hand in the plan file layout (schema version 2).
    let plan = serde_json::json!({
        "schema_version": 2,
        "success": true,
        "violations": [],
        "formation_time_s": 50.0,
        "min_separation": null,
        "problem": {
            "vehicles": [{"id": "solo", "start": {"x": 0.0, "y": 0.0, "heading": 0.0},
                          "speed_mps": null, "v_min_mps": 15.0, "v_max_mps": 20.0, "r_min_m": 150.0,
                          "bank_max_rad": null, "accel_max_mps2": 1.0}],
            "d_min_m": 40.0, "words": "all", "assignment": "fixed", "speed_model": "constant",
            "radius_bounds_m": [[150.0, 600.0]],
            "formation": {"type": "given_slots"}
        },
        "decision_variables": [{"name": "radius_m[solo]", "unit": "m", "value": 150.0}],
        "vehicles": [{
            "id": "solo", "slot": 0,
            "slot_pose": {"x": 1000.0, "y": 0.0, "heading": 0.0},
            "speed_mps": 20.0, "arrival_window_s": [50.0, 66.7],
            "path": {"family": "dubins", "start": {"x": 0.0, "y": 0.0, "heading": 0.0}, "radius_m": 150.0,
                     "word": "LSL", "segment_lengths_m": [0.0, 1000.0, 0.0]}
        }],
        "optimizer": {"optimizer": "none", "best": {"value": 50.0, "violation": 0.0, "tie_break": 0.0},
                      "evaluations": 0, "iterations": 0, "wall_time_s": 0.0},
        "seed": 0
    });
    let path = temp_path("plan.json");
    std::fs::write(&path, plan.to_string()).unwrap();
    let (code, out, err) = run_reform(&["simulate", path.to_str().unwrap(), "--json"], None);
    assert_eq!(code, 0, "stderr: {err}\nstdout: {out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["max_cross_track_m"].as_f64().unwrap() < 1e-9);
    assert!((v["vehicles"][0]["arrival_time_s"].as_f64().unwrap() - 50.0).abs() < 1e-6);
}

#[test]
fn bad_wind_is_an_error_naming_the_option() {
    let (code, _, err) = run_reform(&["simulate", "--wind", "fast,0"], None);
    assert_eq!(code, 2);
    assert!(err.contains("--wind") && err.contains("fast"), "{err}");
    let (code, _, err) = run_reform(&["simulate", "--wind", "-3,0"], None);
    assert_eq!(code, 2);
    assert!(err.contains("--wind") && err.contains("-3"), "{err}");
}

#[test]
fn a_scenario_file_is_planned_and_flown_with_its_d_min() {
    let toml = r#"
seed = 3
[planner]
d_min_m = 30.0
[[vehicles]]
id = "a"
x_m = 0.0
y_m = 0.0
heading_deg = 0.0
v_min_mps = 15.0
v_max_mps = 20.0
r_min_m = 150.0
[[vehicles]]
id = "b"
x_m = -100.0
y_m = -100.0
heading_deg = 0.0
v_min_mps = 15.0
v_max_mps = 20.0
r_min_m = 150.0
[[vehicles]]
id = "c"
x_m = 100.0
y_m = -100.0
heading_deg = 0.0
v_min_mps = 15.0
v_max_mps = 20.0
r_min_m = 150.0
[formation]
type = "circle"
centre_x_m = 300.0
centre_y_m = 300.0
radius_m = 200.0
direction = "anticlockwise"
"#;
    let path = temp_path("paper.toml");
    std::fs::write(&path, toml).unwrap();
    let (code, out, err) = run_reform(&["simulate", path.to_str().unwrap(), "--json"], None);
    assert_eq!(code, 0, "stderr: {err}\nstdout: {out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["thresholds"]["d_min_m"], 30.0);
    assert_eq!(v["seed"], 3);
    assert_eq!(v["vehicles"][2]["id"], "c");
    assert!(v["max_cross_track_m"].as_f64().unwrap() < 2.0);
    // A bad field is reported by its path.
    std::fs::write(
        &path,
        toml.replace(
            "v_min_mps = 15.0\nv_max_mps = 20.0\nr_min_m = 150.0\n[formation]",
            "v_min_mps = 25.0\nv_max_mps = 20.0\nr_min_m = 150.0\n[formation]",
        ),
    )
    .unwrap();
    let (code, _, err) = run_reform(&["simulate", path.to_str().unwrap()], None);
    assert_eq!(code, 2);
    assert!(err.contains("vehicles[2].v_min") && err.contains("25"), "{err}");

    // Thresholds come from the scenario's [simulation] table: an impossible 1 mm cross-track
    // bound fails the same flight that passed above, and a bad threshold is named.
    let strict = toml.replace(
        "[formation]",
        "[simulation]\ncross_track_max_m = 0.001\narrival_spread_max_s = 5.0\n[formation]",
    );
    std::fs::write(&path, &strict).unwrap();
    let (code, out, err) = run_reform(&["simulate", path.to_str().unwrap(), "--json"], None);
    assert_eq!(code, 1, "stderr: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["thresholds"]["cross_track_max_m"], 0.001);
    assert_eq!(v["thresholds"]["arrival_spread_max_s"], 5.0);
    assert_eq!(v["success"], false);
    std::fs::write(
        &path,
        strict.replace("cross_track_max_m = 0.001", "cross_track_max_m = -1.0"),
    )
    .unwrap();
    let (code, _, err) = run_reform(&["simulate", path.to_str().unwrap()], None);
    assert_eq!(code, 2);
    assert!(
        err.contains("simulation.cross_track_max_m") && err.contains("-1"),
        "{err}"
    );
}

#[test]
fn the_json_of_reform_plan_is_flown() {
    let (code, plan_json, err) = run_reform(&["plan", "--json"], None);
    assert_eq!(code, 0, "{err}");
    let path = temp_path("planned.json");
    std::fs::write(&path, &plan_json).unwrap();
    let (code, out, err) = run_reform(&["simulate", path.to_str().unwrap(), "--json"], None);
    assert_eq!(code, 0, "stderr: {err}\nstdout: {out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let plan: serde_json::Value = serde_json::from_str(&plan_json).unwrap();
    assert_eq!(v["formation_time_s"], plan["formation_time_s"]);
    assert!(v["max_cross_track_m"].as_f64().unwrap() < 2.0);
    assert!(v["arrival_spread_s"].as_f64().unwrap() < 1.0);
}

/// Runs `reform simulate ARGS` with `REFORM_PYTHON` set to `python`.
fn run_with_python(python: &str, args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_reform"))
        .arg("simulate")
        .args(args)
        .env("REFORM_PYTHON", python)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn jsbsim_engine_without_python_or_jsbsim_is_a_clear_error() {
    // No interpreter at all.
    let (code, _, err) = run_with_python("/nonexistent/python3", &["--engine", "jsbsim"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("cannot start the Python interpreter") && err.contains("pip install jsbsim==1.3.3"),
        "{err}"
    );
    // An interpreter without the jsbsim module: Python with its site-packages switched off
    // (-S), which is where pip puts jsbsim.
    if std::process::Command::new("python3")
        .arg("-c")
        .arg("1")
        .output()
        .is_err()
    {
        eprintln!("notice: no python3 on this machine, the missing-module case is not checked");
        return;
    }
    let wrapper = temp_path("python-without-site");
    std::fs::write(&wrapper, "#!/bin/sh\nexec python3 -S \"$@\"\n").unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&wrapper, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    let (code, out, err) = run_with_python(wrapper.to_str().unwrap(), &["--engine", "jsbsim"]);
    assert_eq!(code, 2, "{out}\n{err}");
    assert!(
        err.contains("jsbsim-missing") && err.contains("python3 -m pip install jsbsim==1.3.3"),
        "{err}"
    );
}

#[test]
fn wind_takes_an_optional_gust_sigma() {
    let (code, out, err) = run_reform(&["simulate", "--wind", "3,90,0", "--json"], None);
    assert!(code == 0 || code == 1, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["wind"]["gust_sigma_mps"], 0.0, "{}", v["wind"]);
    let (code, _, err) = run_reform(&["simulate", "--wind", "3,90,-1"], None);
    assert_eq!(code, 2);
    assert!(err.contains("gust sigma -1"), "{err}");
}

#[test]
fn planned_for_the_wind_it_is_flown_in_the_paper_case_arrives_together() {
    // The default case planned for 5 m/s from the west and flown in it, gusts off.
    let (code, out, err) = run_reform(&["simulate", "--wind", "5,180,0", "--json"], None);
    assert_eq!(code, 0, "stderr: {err}\n{out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["arrival_spread_s"].as_f64().unwrap() < 1.0, "{out}");
    assert!(v["max_cross_track_m"].as_f64().unwrap() < 2.0, "{out}");
    assert_eq!(v["wind"]["gust_sigma_mps"].as_f64().unwrap(), 0.0, "{out}");
}

#[test]
fn a_scenario_with_a_wind_table_is_planned_for_it_and_flown_in_it() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/triangle_to_circle_wind.toml"
    );
    let (code, out, err) = run_reform(&["simulate", file, "--json"], None);
    assert_eq!(code, 0, "stderr: {err}\n{out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // Flown in the scenario's steady wind.
    assert!(
        (v["wind"]["speed_mps"].as_f64().unwrap() - 5.0).abs() < 1e-12,
        "{}",
        v["wind"]
    );
    assert_eq!(v["wind"]["gust_sigma_mps"].as_f64().unwrap(), 0.0);
    assert!(v["arrival_spread_s"].as_f64().unwrap() < 1.0, "{out}");
    assert!(v["max_cross_track_m"].as_f64().unwrap() < 2.0, "{out}");
    // The same scenario planned for calm air arrives spread in that wind.
    let (code, out, _) = run_reform(&["simulate", file, "--calm-plan", "--json"], None);
    assert_eq!(code, 1, "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["arrival_spread_s"].as_f64().unwrap() > 2.0, "{out}");
    // A wind-aware plan file is re-checked on loading and flown as it is.
    let (code, plan, err) = run_reform(&["plan", file, "--json"], None);
    assert_eq!(code, 0, "{err}");
    let path = temp_path("windy-plan.json");
    std::fs::write(&path, &plan).unwrap();
    let (code, out, err) = run_reform(
        &["simulate", path.to_str().unwrap(), "--wind", "5,180,0", "--json"],
        None,
    );
    assert_eq!(code, 0, "stderr: {err}\n{out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["arrival_spread_s"].as_f64().unwrap() < 1.0, "{out}");
    // With its wind edited out, the plan's paths no longer end on the slots: refused.
    let mut edited: serde_json::Value = serde_json::from_str(&plan).unwrap();
    edited["problem"].as_object_mut().unwrap().remove("wind");
    std::fs::write(&path, edited.to_string()).unwrap();
    let (code, _, err) = run_reform(&["simulate", path.to_str().unwrap()], None);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("path end"), "{err}");
}
