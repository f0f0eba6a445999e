//! `reform plan`: the built-in default case, its JSON and its SVG.

use crate::run_reform;

#[test]
fn default_case_prints_a_table_and_succeeds() {
    let (code, out, err) = run_reform(&["plan"], None);
    assert_eq!(code, 0, "stderr: {err}");
    for needle in [
        "uav1",
        "uav2",
        "uav3",
        "formation time T",
        "min separation",
        "success            yes",
    ] {
        assert!(out.contains(needle), "missing {needle:?} in\n{out}");
    }
}

#[test]
fn no_arguments_runs_the_default_plan() {
    let (code, out, err) = run_reform(&[], None);
    assert_eq!(code, 0, "stderr: {err}");
    assert!(out.contains("formation time T"), "{out}");
}

#[test]
fn json_has_the_agreed_fields_and_consistent_numbers() {
    let (code, out, err) = run_reform(&["plan", "--json"], None);
    assert_eq!(code, 0, "stderr: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    assert_eq!(v["schema_version"], 2);
    assert_eq!(v["success"], true);
    assert_eq!(v["violations"], serde_json::json!([]));
    let t = v["formation_time_s"].as_f64().unwrap();
    // The separation is certified: the proven bound clears d_min and lies within a millimetre
    // of the attained distance.
    let sep = &v["min_separation"];
    let (d, lower) = (
        sep["distance_m"].as_f64().unwrap(),
        sep["lower_bound_m"].as_f64().unwrap(),
    );
    assert!(lower >= 40.0 && lower <= d && d - lower <= 1e-3, "{sep}");
    // The problem is echoed, the formation with its parameters, the decision variables named.
    let problem = &v["problem"];
    assert_eq!(problem["d_min_m"], 40.0);
    assert_eq!(problem["formation"]["type"], "circle");
    assert_eq!(problem["formation"]["radius_m"], 200.0);
    assert_eq!(problem["vehicles"].as_array().unwrap().len(), 3);
    let names: Vec<&str> = v["decision_variables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["theta_o1", "radius_m[uav1]", "radius_m[uav2]", "radius_m[uav3]"]
    );
    let vehicles = v["vehicles"].as_array().unwrap();
    assert_eq!(vehicles.len(), 3);
    for (k, veh) in vehicles.iter().enumerate() {
        for key in ["id", "slot", "slot_pose", "speed_mps", "path"] {
            assert!(!veh[key].is_null(), "missing {key} in {veh}");
        }
        // Nothing that the path already says.
        for key in ["word", "radius_m", "length_m", "segment_lengths_m"] {
            assert!(veh[key].is_null(), "{key} duplicates the path in {veh}");
        }
        let path = &veh["path"];
        assert_eq!(path["family"], "dubins");
        // The named radius is the path's, after the repair.
        assert_eq!(v["decision_variables"][k + 1]["value"], path["radius_m"]);
        // Every vehicle flies its length in exactly T, within the speed limits.
        let l: f64 = path["segment_lengths_m"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .sum();
        let s = veh["speed_mps"].as_f64().unwrap();
        assert!((l / s - t).abs() < 1e-6 * t, "{l} / {s} vs {t}");
        assert!((15.0 - 1e-9..=20.0 + 1e-9).contains(&s), "{s}");
    }
}

#[test]
fn svg_is_written() {
    let dir = std::env::temp_dir().join(format!("reform-plan-svg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("plan.svg");
    let (code, _, err) = run_reform(&["plan", "--svg", file.to_str().unwrap()], None);
    assert_eq!(code, 0, "stderr: {err}");
    let svg = std::fs::read_to_string(&file).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("uav3") && svg.contains("min separation"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_missing_scenario_is_an_error_naming_the_file() {
    let (code, _, err) = run_reform(&["plan", "no/such/scenario.toml"], None);
    assert_eq!(code, 2);
    assert!(err.contains("no/such/scenario.toml"), "{err}");
}

#[test]
fn a_scenario_file_is_planned() {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/triangle_to_circle.toml");
    let (code, out, err) = run_reform(&["plan", file, "--json", "--seed", "3"], None);
    assert_eq!(code, 0, "stderr: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    assert_eq!(v["success"], true);
    assert_eq!(v["seed"], 3, "--seed overrides the file's seed");
    assert_eq!(v["vehicles"].as_array().unwrap().len(), 3);
}

#[test]
fn an_infeasible_scenario_exits_with_1_and_says_why() {
    let mut text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/triangle_to_circle.toml"
    ))
    .unwrap();
    // Each edit must find its line, or the scenario is not the infeasible one this test means.
    for (from, to) in [
        ("v_min_mps = 15.0", "v_min_mps = 20.0"),
        (
            "speed_model = \"constant\"",
            "speed_model = \"constant\"\nrho_max_m = 150.0",
        ),
        ("iterations = 200", "iterations = 10"),
    ] {
        assert!(text.contains(from), "the scenario has no {from:?}");
        text = text.replace(from, to);
    }
    let dir = std::env::temp_dir().join(format!("reform-plan-infeasible-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("infeasible.toml");
    std::fs::write(&file, text).unwrap();
    let (code, out, err) = run_reform(&["plan", file.to_str().unwrap()], None);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(code, 1, "stdout: {out}\nstderr: {err}");
    assert!(
        out.contains("success            no")
            && out.contains("violation")
            && out.contains("cannot arrive at T"),
        "{out}"
    );
}

#[test]
fn wind_is_planned_for_and_recorded_in_the_plan_file() {
    let (code, out, err) = run_reform(&["plan", "--json", "--wind", "5,180"], None);
    assert_eq!(code, 0, "stderr: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    // From the west: the air mass moves towards +x.
    let w = &v["problem"]["wind"];
    assert!((w["east_mps"].as_f64().unwrap() - 5.0).abs() < 1e-12, "{w}");
    assert!(w["north_mps"].as_f64().unwrap().abs() < 1e-12, "{w}");
    let (_, calm, _) = run_reform(&["plan", "--json"], None);
    let calm: serde_json::Value = serde_json::from_str(&calm).unwrap();
    assert!(
        calm["problem"].get("wind").is_none(),
        "a calm plan records no wind"
    );
    let (t, t_calm) = (
        v["formation_time_s"].as_f64().unwrap(),
        calm["formation_time_s"].as_f64().unwrap(),
    );
    assert!((t - t_calm).abs() > 0.05, "{t} vs {t_calm}");
    let (code, out, _) = run_reform(&["plan", "--wind", "5,180"], None);
    assert_eq!(code, 0);
    assert!(out.contains("wind 5.0 m/s from 180 deg"), "{out}");
    for bad in ["5", "5,180,1", "-5,180", "5,north"] {
        let (code, _, err) = run_reform(&["plan", "--wind", bad], None);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(err.contains("--wind"), "{bad}: {err}");
    }
}

#[test]
fn a_speed_reserve_keeps_the_speeds_inside_the_envelope() {
    let (code, out, err) = run_reform(&["plan", "--json", "--speed-reserve-mps", "1"], None);
    assert_eq!(code, 0, "stderr: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["problem"]["speed_reserve_mps"], 1.0);
    for veh in v["vehicles"].as_array().unwrap() {
        let s = veh["speed_mps"].as_f64().unwrap();
        assert!(
            (16.0 - 1e-9..=19.0 + 1e-9).contains(&s),
            "{s} m/s outside [16, 19]"
        );
    }
    let (_, calm, _) = run_reform(&["plan", "--json"], None);
    let calm: serde_json::Value = serde_json::from_str(&calm).unwrap();
    assert!(calm["problem"].get("speed_reserve_mps").is_none());
    for bad in ["-1", "3", "nan"] {
        let (code, _, err) = run_reform(&["plan", "--speed-reserve-mps", bad], None);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(err.contains("speed_reserve_mps"), "{bad}: {err}");
    }
}

#[test]
fn the_clothoid_family_plans_checks_flies_and_names_its_errors() {
    let (code, out, err) = run_reform(&["plan", "--path", "clothoid", "--json"], None);
    assert_eq!(code, 0, "stderr: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    assert_eq!(
        v["problem"]["path_family"],
        serde_json::json!({"family": "clothoid", "roll_rate_deg_s": 10.0})
    );
    for p in v["vehicles"].as_array().unwrap() {
        assert_eq!(p["path"]["family"], "clothoid", "{p}");
        assert!(p["path"]["sharpness_max_per_m2"].as_f64().unwrap() > 0.0, "{p}");
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("clothoid.json");
    std::fs::write(&file, &out).unwrap();
    let path = file.to_str().unwrap();
    let (code, out, err) = run_reform(&["check", path], None);
    assert_eq!(code, 0, "stderr: {err}\n{out}");
    let (code, out, err) = run_reform(&["simulate", path, "--json"], None);
    assert_eq!(code, 0, "stderr: {err}");
    let r: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    assert_eq!(r["success"], true, "{r}");
    // A roll rate without the clothoid family, and one too slow for the radius.
    let (code, _, err) = run_reform(&["plan", "--roll-rate-deg-s", "5"], None);
    assert_ne!(code, 0);
    assert!(
        err.contains("--roll-rate-deg-s 5") && err.contains("clothoid"),
        "{err}"
    );
    let (code, _, err) = run_reform(&["plan", "--path", "clothoid", "--roll-rate-deg-s", "0.1"], None);
    assert_ne!(code, 0);
    assert!(err.contains("roll_rate_deg_s") && err.contains("0.1"), "{err}");
}

#[test]
fn the_elongation_rule_is_an_option_and_names_its_errors() {
    // The paper's case needs no elongation: both rules give its optimum.
    for rule in ["fallback", "fixed_speed"] {
        let (code, out, err) = run_reform(&["plan", "--elongation", rule, "--json"], None);
        assert_eq!(code, 0, "{rule}: {err}");
        let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
        let t = v["formation_time_s"].as_f64().unwrap();
        assert!((t - 59.281).abs() < 0.01, "{rule}: T = {t} s");
    }
    let (code, _, err) = run_reform(&["plan", "--elongation", "always"], None);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--elongation") && err.contains("always"), "{err}");
}
