//! `reform export`.

use crate::run_reform;
use reform_adapters::mission::wpl::parse_wpl;
use reform_adapters::sample_plan::{triangle_to_circle_plan, SAMPLE_CIRCLE};

fn temp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("reform-export-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn writes_one_wpl_per_vehicle_and_one_geojson() {
    let dir = temp_dir("wpl");
    let plan_path = dir.join("plan.json");
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    std::fs::write(&plan_path, serde_json::to_string(&plan).unwrap()).unwrap();
    let out = dir.join("out");
    let args = |fmt: &'static str| {
        vec![
            "export".to_string(),
            plan_path.display().to_string(),
            "--home".into(),
            "-35.363261,149.16523,584".into(),
            "--format".into(),
            fmt.into(),
            "--out".into(),
            out.display().to_string(),
        ]
    };
    let a = args("wpl");
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    let (code, stdout, err) = run_reform(&a, None);
    assert_eq!(code, 0, "{err}");
    assert_eq!(stdout.lines().count(), 3, "{stdout}");
    for v in &plan.vehicles {
        let text = std::fs::read_to_string(out.join(format!("{}.waypoints", v.id))).unwrap();
        let (home, items) = parse_wpl(&text).unwrap();
        assert_eq!(home.alt_m, 584.0);
        // Ends with the loiter on the recovered target circle (anticlockwise: negative radius).
        assert_eq!(items.last().unwrap().command_id(), 17);
        assert!((items.last().unwrap().params[2] + 200.0).abs() < 1e-3);
    }
    let a = args("geojson");
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    let (code, _, err) = run_reform(&a, None);
    assert_eq!(code, 0, "{err}");
    let g: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("plan.geojson")).unwrap()).unwrap();
    assert_eq!(g["type"], "FeatureCollection");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_home_is_named() {
    let dir = temp_dir("bad");
    let plan_path = dir.join("plan.json");
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    std::fs::write(&plan_path, serde_json::to_string(&plan).unwrap()).unwrap();
    let p = plan_path.display().to_string();
    let o = dir.display().to_string();
    let (code, _, err) = run_reform(
        &["export", &p, "--home", "95,0,0", "--format", "csv", "--out", &o],
        None,
    );
    assert_ne!(code, 0);
    assert!(err.contains("lat_deg") && err.contains("95"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_scenario_is_planned_then_exported_with_its_target_circle() {
    let dir = temp_dir("scenario");
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/triangle_to_circle.toml");
    let o = dir.display().to_string();
    let (code, out, err) = run_reform(
        &[
            "export",
            scenario,
            "--home",
            "47.397742,8.545594,488",
            "--format",
            "plan",
            "--out",
            &o,
        ],
        None,
    );
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.matches(".plan").count(), 3, "{out}");
    let text = std::fs::read_to_string(dir.join("uav1.plan")).unwrap();
    let (_, items) = reform_adapters::mission::qgc_plan::parse_qgc_plan(&text).unwrap();
    let last = items.last().unwrap();
    // The scenario's circle: R = 200 m, anticlockwise (negative loiter radius).
    assert_eq!(last.command_id(), 17);
    assert!((last.params[2] + 200.0).abs() < 1e-3, "{:?}", last.params);
    let _ = std::fs::remove_dir_all(&dir);
}
