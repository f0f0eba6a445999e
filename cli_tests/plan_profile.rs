//! `reform plan --speed-model profile`: per-vehicle speed profiles in the JSON and a
//! speed-over-time chart in the SVG.

use crate::run_reform;

#[test]
fn json_carries_an_on_time_profile_per_vehicle() {
    let (code, out, err) = run_reform(&["plan", "--speed-model", "profile", "--json"], None);
    assert_eq!(code, 0, "stderr: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    assert_eq!(v["success"], true);
    let t = v["formation_time_s"].as_f64().unwrap();
    for veh in v["vehicles"].as_array().unwrap() {
        let p = &veh["profile"];
        let arr = |k: &str| -> Vec<f64> {
            p[k].as_array()
                .unwrap_or_else(|| panic!("profile.{k} missing in {veh}"))
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        };
        let (s, speed, time) = (arr("s_m"), arr("speed_mps"), arr("time_s"));
        assert!(s.len() > 100 && speed.len() == s.len() && time.len() == s.len());
        let length_m: f64 = veh["path"]["segment_lengths_m"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .sum();
        assert!((s[s.len() - 1] - length_m).abs() < 1e-6);
        assert!(
            (time[time.len() - 1] - t).abs() < 1e-3,
            "arrival {} vs T {t}",
            time[time.len() - 1]
        );
        // The paper's vehicles: [15, 20] m/s; no current speed given, so they start and end at
        // the formation speed, the midpoint 17.5 m/s.
        assert!(speed.iter().all(|x| (15.0 - 1e-9..=20.0 + 1e-9).contains(x)));
        assert!((speed[0] - 17.5).abs() < 1e-9 && (speed[speed.len() - 1] - 17.5).abs() < 1e-9);
    }
}

#[test]
fn constant_model_has_no_profile_and_bad_model_is_rejected() {
    let (code, out, _) = run_reform(&["plan", "--speed-model", "constant", "--json"], None);
    assert_eq!(code, 0);
    assert!(!out.contains("\"profile\""));
    let (code, _, err) = run_reform(&["plan", "--speed-model", "fast"], None);
    assert_ne!(code, 0);
    assert!(err.contains("fast"), "{err}");
}

#[test]
fn svg_gains_a_speed_over_time_chart() {
    let dir = std::env::temp_dir().join(format!("reform-plan-profile-svg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("plan.svg");
    let args = [
        "plan",
        "--speed-model",
        "profile",
        "--svg",
        file.to_str().unwrap(),
    ];
    let (code, _, err) = run_reform(&args, None);
    assert_eq!(code, 0, "stderr: {err}");
    let svg = std::fs::read_to_string(&file).unwrap();
    assert!(svg.contains("speed over time") && svg.contains("uav3 speed"));
    let plain = dir.join("plain.svg");
    let (code, _, _) = run_reform(&["plan", "--svg", plain.to_str().unwrap()], None);
    assert_eq!(code, 0);
    assert!(!std::fs::read_to_string(&plain)
        .unwrap()
        .contains("speed over time"));
    std::fs::remove_dir_all(&dir).unwrap();
}
