//! Scenario files with the built-in formations: every shipped file in `scenarios/` loads, and
//! each class of bad input comes back as a typed error with the field path and the value.

use reform_core::observer::Observer;
use reform_core::optimizer::{Budget, Minimizer, Objective, OptimizationResult, Optimizer, SearchSpace};
use reform_core::problem::SlotAssignment;
use reform_core::CoreError;
use reform_scenario::{Scenario, ScenarioError, ScenarioFile};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// A stand-in optimiser for these tests (the real ones live in reform-optimizers): parsing a
/// scenario only needs the type registered.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TestSweep {
    steps: usize,
}

#[typetag::serde(name = "test_sweep")]
impl Optimizer for TestSweep {}

impl Minimizer for TestSweep {
    fn name(&self) -> String {
        "test_sweep".into()
    }
    fn minimize_observed(
        &self,
        _objective: &dyn Objective,
        _space: &SearchSpace,
        _budget: Budget,
        _seed: u64,
        _observer: &mut dyn Observer,
    ) -> Result<OptimizationResult, CoreError> {
        Err(CoreError::Infeasible("test stand-in".into()))
    }
}

fn scenarios_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

#[test]
fn every_shipped_scenario_loads_and_validates() {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(scenarios_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let s = Scenario::from_path(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            // And its slots exist for the middle of every variable's range.
            let p = &s.problem;
            let x: Vec<f64> = p
                .target
                .variables()
                .iter()
                .map(|v| v.pinned.unwrap_or(0.5 * (v.lower + v.upper)))
                .collect();
            let slots = p.target.slots(&x, p.vehicles.len()).unwrap();
            assert_eq!(slots.len(), p.vehicles.len());
            names.push(path.file_stem().unwrap().to_string_lossy().into_owned());
        }
    }
    names.sort();
    for required in [
        "circle_to_triangle",
        "flight_test",
        "ten_circle_to_circle",
        "triangle_to_circle",
        "triangle_to_circle_alt",
        "triangle_to_circle_wind",
    ] {
        assert!(
            names.iter().any(|n| n == required),
            "{required} missing: {names:?}"
        );
    }
}

#[test]
fn paper_cases_read_as_documented() {
    let s = Scenario::from_path(scenarios_dir().join("triangle_to_circle.toml")).unwrap();
    assert!(s.problem.vehicles.iter().all(|v| v.start.heading == 0.0));
    assert_eq!(s.problem.options.d_min_m, 40.0);
    let alt = Scenario::from_path(scenarios_dir().join("triangle_to_circle_alt.toml")).unwrap();
    for (a, b) in s.problem.vehicles.iter().zip(&alt.problem.vehicles) {
        assert_eq!((a.start.x, a.start.y), (b.start.x, b.start.y));
        assert!((b.start.heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }
    let ten = Scenario::from_path(scenarios_dir().join("ten_circle_to_circle.toml")).unwrap();
    assert_eq!(ten.problem.vehicles.len(), 10);
    assert_eq!(ten.problem.options.assignment, SlotAssignment::Optimal);
    // The ten start on a circle of radius 400 m around the origin, headings tangent.
    for v in &ten.problem.vehicles {
        let r = v.start.x.hypot(v.start.y);
        assert!((r - 400.0).abs() < 1e-3, "{r}");
        let tangent = v.start.y.atan2(v.start.x) + std::f64::consts::FRAC_PI_2;
        assert!(reform_core::angle::signed_difference(v.start.heading, tangent).abs() < 1e-7);
    }
    let flight = Scenario::from_path(scenarios_dir().join("flight_test.toml")).unwrap();
    assert_eq!(flight.problem.options.d_min_m, 20.0);
    let back = Scenario::from_path(scenarios_dir().join("circle_to_triangle.toml")).unwrap();
    let vars = back.problem.target.variables();
    assert_eq!(vars.iter().filter(|v| v.is_free()).count(), 2, "{vars:?}");
}

#[test]
fn json_form_of_a_shipped_file_is_the_same_scenario() {
    let text = std::fs::read_to_string(scenarios_dir().join("circle_to_triangle.toml")).unwrap();
    let file = ScenarioFile::from_toml_str(&text).unwrap();
    let json = file.to_json_string().unwrap();
    let a = Scenario::from_toml_str(&text).unwrap();
    let b = Scenario::from_json_str(&json).unwrap();
    assert_eq!(a.problem.vehicles, b.problem.vehicles);
    assert_eq!(a.problem.options, b.problem.options);
    assert_eq!(a.problem.target.variables(), b.problem.target.variables());
    assert_eq!(a.seed, b.seed);
}

const BASE: &str = r#"
seed = 3
[optimizer]
type = "test_sweep"
steps = 12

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
"#;

fn error_of(text: &str) -> ScenarioError {
    Scenario::from_toml_str(text).expect_err("the file must be rejected")
}

/// Replaces the `k`-th (0-based) occurrence of `from`.
fn replace_nth(text: &str, from: &str, to: &str, k: usize) -> String {
    let (i, _) = text.match_indices(from).nth(k).expect("pattern present");
    format!("{}{}{}", &text[..i], to, &text[i + from.len()..])
}

#[test]
fn base_file_is_valid_with_the_optimizer() {
    let s = Scenario::from_toml_str(BASE).unwrap();
    assert_eq!(s.seed, 3);
    assert_eq!(s.optimizer.as_ref().unwrap().name(), "test_sweep");
}

#[test]
fn missing_field() {
    let e = error_of(&replace_nth(BASE, "v_max_mps = 20.0\n", "", 1));
    let ScenarioError::Parse {
        field, message, line, ..
    } = &e
    else {
        panic!("{e:?}")
    };
    assert_eq!(field, "vehicles[1]", "{e}");
    assert!(message.contains("missing field `v_max_mps`"), "{e}");
    assert!(line.is_some(), "{e}");
    let e = error_of(&BASE.replace("radius_m = 200.0\n", "")).to_string();
    assert!(
        e.contains("formation") && e.contains("missing field `radius_m`"),
        "{e}"
    );
}

#[test]
fn wrong_type() {
    let text = replace_nth(BASE, "y_m = -100.0", "y_m = \"south\"", 1);
    let line = 1 + text.lines().position(|l| l.contains("south")).unwrap();
    let e = error_of(&text);
    assert_eq!(
        e.to_string(),
        format!("line {line}, column 7: vehicles[2].y_m: invalid type: string \"south\", expected f64")
    );
    let text = BASE.replace("seed = 3", "seed = -3");
    assert_eq!(
        error_of(&text).to_string(),
        "line 2, column 8: seed: invalid value: integer `-3`, expected u64"
    );
    // Inside a typetag'd table (the formation) the path and the key's line survive too.
    let text = BASE.replace("radius_m = 200.0", "radius_m = [200.0]");
    let line = 1 + text.lines().position(|l| l.starts_with("radius_m")).unwrap();
    assert_eq!(
        error_of(&text).to_string(),
        format!("line {line}, column 12: formation.radius_m: invalid type: sequence, expected f64")
    );
}

#[test]
fn unknown_formation_type_lists_the_known_ones() {
    let e = error_of(&BASE.replace("type = \"circle\"", "type = \"hexagon\"")).to_string();
    assert!(e.contains("formation"), "{e}");
    assert!(e.contains("hexagon") && e.contains("`triangle`"), "{e}");
    let e = error_of(&BASE.replace("type = \"test_sweep\"", "type = \"annealing\"")).to_string();
    assert!(e.contains("optimizer") && e.contains("annealing"), "{e}");
}

#[test]
fn unknown_key_is_an_error() {
    let e = error_of(&BASE.replace("seed = 3", "seed = 3\nsede = 4")).to_string();
    assert!(e.contains("sede"), "{e}");
    let e = error_of(&replace_nth(BASE, "r_min_m", "rmin_m", 0)).to_string();
    assert!(e.contains("vehicles[0]") && e.contains("rmin_m"), "{e}");
}

#[test]
fn nan_or_infinite_number() {
    let e = error_of(&replace_nth(BASE, "x_m = 100.0", "x_m = nan", 0));
    assert_eq!(e.to_string(), "vehicles[2].x_m: NaN is not a finite number");
    let e = error_of(&replace_nth(BASE, "heading_deg = 0.0", "heading_deg = inf", 1));
    assert_eq!(
        e.to_string(),
        "vehicles[1].heading_deg: inf is not a finite number"
    );
    let e = error_of(&BASE.replace("centre_x_m = 300.0", "centre_x_m = -inf"));
    assert_eq!(e.to_string(), "formation.centre_x_m: -inf is not a finite number");
}

#[test]
fn v_min_above_v_max() {
    let e = error_of(&replace_nth(BASE, "v_min_mps = 15.0", "v_min_mps = 25.0", 2));
    assert_eq!(e.to_string(), "vehicles[2].v_min_mps: 25 is above v_max_mps 20");
}

#[test]
fn radius_not_positive() {
    for r in ["0.0", "-200.0"] {
        let e = error_of(&BASE.replace("radius_m = 200.0", &format!("radius_m = {r}")));
        assert!(e.to_string().starts_with("formation.radius_m: "), "{e}");
        assert!(
            e.to_string()
                .ends_with("is outside the allowed range (0, 100000] m"),
            "{e}"
        );
    }
    let e = error_of(&replace_nth(BASE, "r_min_m = 150.0", "r_min_m = 0.0", 1));
    assert_eq!(
        e.to_string(),
        "vehicles[1].r_min_m: 0 is outside the allowed range [1, 100000] m"
    );
    let e = error_of(&replace_nth(BASE, "r_min_m = 150.0", "", 0));
    assert!(e.to_string().contains("give r_min_m or bank_max_deg"), "{e}");
}

#[test]
fn duplicate_vehicle_id() {
    let e = error_of(&BASE.replace("id = \"c\"", "id = \"a\""));
    assert_eq!(e.to_string(), "vehicles[2].id: a is a duplicate id");
}

#[test]
fn zero_vehicles() {
    let start = BASE.find("[[vehicles]]").unwrap();
    let end = BASE.find("[formation]").unwrap();
    let none = format!("vehicles = []\n{}{}", &BASE[..start], &BASE[end..]);
    let e = error_of(&none);
    assert!(e.to_string().starts_with("vehicles: "), "{e}");
    let missing = format!("{}{}", &BASE[..start], &BASE[end..]);
    let e = error_of(&missing).to_string();
    assert!(e.contains("missing field `vehicles`"), "{e}");
}

#[test]
fn more_vehicles_than_slots() {
    let start = BASE.find("[formation]").unwrap();
    let diamond_of_two = format!(
        "{}[formation]\ntype = \"arbitrary\"\nslots = [{{ dx_m = 0.0, dy_m = 0.0 }}, {{ dx_m = -50.0, dy_m = 50.0 }}]\n[formation.placement]\nx_range_m = [0.0, 100.0]\ny_range_m = [0.0, 100.0]\n",
        &BASE[..start]
    );
    let e = error_of(&diamond_of_two);
    assert_eq!(
        e.to_string(),
        "vehicles: 3 are more than the 2 slots of the formation"
    );
}

#[test]
fn syntax_error_has_line_and_column() {
    let e = error_of(&BASE.replace("steps = 12", "steps = 12 13"));
    let ScenarioError::Parse { line, column, .. } = &e else {
        panic!("{e:?}")
    };
    assert_eq!(*line, Some(5), "{e}");
    assert!(column.is_some(), "{e}");
    let e = Scenario::from_json_str("{\"seed\": 1,\n \"vehicles\": [}").unwrap_err();
    let ScenarioError::Parse { line, .. } = &e else {
        panic!("{e:?}")
    };
    assert_eq!(*line, Some(2), "{e}");
}

#[test]
fn bad_formation_placement_names_the_field() {
    let start = BASE.find("[formation]").unwrap();
    let tri = format!(
        "{}[formation]\ntype = \"triangle\"\nspacing_along_m = 100.0\nspacing_lateral_m = 100.0\n[formation.placement]\nx_range_m = [500.0, 100.0]\ny_m = 0.0\n",
        &BASE[..start]
    );
    let e = error_of(&tri);
    assert_eq!(
        e.to_string(),
        "formation.placement.x_range_m[0]: 500 is above the upper bound 100"
    );
    let e = error_of(&tri.replace("x_range_m = [500.0, 100.0]", "x_range_m = [0.0, \"a\"]"));
    let ScenarioError::Parse { field, line, .. } = &e else {
        panic!("{e:?}")
    };
    assert_eq!(field, "formation.placement.x_range_m[1]", "{e}");
    let expected = 1 + tri.lines().position(|l| l.starts_with("x_range_m")).unwrap();
    assert_eq!(*line, Some(expected), "{e}");
}

#[test]
fn missing_file_is_an_io_error() {
    let e = Scenario::from_path(scenarios_dir().join("no_such_file.toml")).unwrap_err();
    assert!(matches!(e, ScenarioError::Io { .. }), "{e:?}");
}

#[test]
fn the_wind_table_sets_the_planned_wind_and_bad_values_name_the_field() {
    let s = Scenario::from_path(scenarios_dir().join("triangle_to_circle_wind.toml")).unwrap();
    let w = s.problem.options.wind;
    // 5 m/s from the west: the air mass moves east.
    assert!(
        (w.east_mps - 5.0).abs() < 1e-12 && w.north_mps.abs() < 1e-12,
        "{w:?}"
    );
    let calm = Scenario::from_path(scenarios_dir().join("triangle_to_circle.toml")).unwrap();
    assert!(calm.problem.options.wind.is_calm());
    let text = std::fs::read_to_string(scenarios_dir().join("triangle_to_circle_wind.toml")).unwrap();
    for (from, to, field) in [
        ("speed_mps = 5.0", "speed_mps = -5.0", "wind.speed_mps"),
        ("speed_mps = 5.0", "speed_mps = 1e9", "wind.speed_mps"),
        ("from_deg = 180.0", "from_deg = nan", "wind.from_deg"),
        ("from_deg = 180.0", "from_dge = 180.0", "wind"),
    ] {
        let bad = text.replace(from, to);
        assert_ne!(bad, text, "{to}: the edit must apply");
        let e = Scenario::from_toml_str(&bad).unwrap_err().to_string();
        assert!(e.contains(field), "{to}: {e}");
    }
    // The same table as JSON.
    let file = ScenarioFile::from_toml_str(&text).unwrap();
    let json = file.to_json_string().unwrap();
    assert!(json.contains("\"from_deg\": 180.0"), "{json}");
    let back = Scenario::from_json_str(&json).unwrap();
    assert_eq!(back.problem.options.wind, w);
}

#[test]
fn the_path_family_key_and_its_errors() {
    use reform_core::path_family::{PathFamily, DEFAULT_ROLL_RATE_DEG_S};
    let with = |planner: &str| BASE.replacen("seed = 3\n", &format!("seed = 3\n[planner]\n{planner}\n"), 1);
    let family = |planner: &str| {
        Scenario::from_toml_str(&with(planner))
            .unwrap()
            .problem
            .options
            .path_family
    };
    assert_eq!(
        Scenario::from_toml_str(BASE).unwrap().problem.options.path_family,
        PathFamily::Dubins
    );
    assert_eq!(family("path = \"dubins\""), PathFamily::Dubins);
    assert_eq!(
        family("path = \"clothoid\""),
        PathFamily::Clothoid {
            roll_rate_deg_s: DEFAULT_ROLL_RATE_DEG_S
        }
    );
    assert_eq!(
        family("path = \"clothoid\"\nroll_rate_deg_s = 25.0"),
        PathFamily::Clothoid {
            roll_rate_deg_s: 25.0
        }
    );
    for (planner, field, value) in [
        ("path = \"bezier\"", "planner.path", "bezier"),
        ("path = 3", "planner.path", "wanted string"),
        (
            "path = \"clothoid\"\nroll_rate_deg_s = -5.0",
            "planner.roll_rate_deg_s",
            "-5",
        ),
        (
            "path = \"clothoid\"\nroll_rate_deg_s = nan",
            "planner.roll_rate_deg_s",
            "NaN",
        ),
        (
            "path = \"clothoid\"\nroll_rate_deg_s = 5000.0",
            "planner.roll_rate_deg_s",
            "5000",
        ),
        // So slow that a turn's transitions at r_min = 150 m would turn more than pi.
        (
            "path = \"clothoid\"\nroll_rate_deg_s = 0.1",
            "planner.roll_rate_deg_s",
            "0.1",
        ),
        ("roll_rate_deg_s = 10.0", "planner.roll_rate_deg_s", "10"),
        (
            "path = \"dubins\"\nroll_rate_deg_s = 10.0",
            "planner.roll_rate_deg_s",
            "10",
        ),
    ] {
        let e = error_of(&with(planner)).to_string();
        assert!(e.contains(field) && e.contains(value), "{planner}: {e}");
    }
    // A fixed-speed vehicle has no clothoid path (only Dubins paths are elongated).
    let fixed = with("path = \"clothoid\"").replacen("v_min_mps = 15.0", "v_min_mps = 20.0", 1);
    let e = error_of(&fixed).to_string();
    assert!(e.contains("planner.path") && e.contains("fixed speed"), "{e}");
    // The same key as JSON.
    let file = ScenarioFile::from_toml_str(&with("path = \"clothoid\"\nroll_rate_deg_s = 12.5")).unwrap();
    let json = file.to_json_string().unwrap();
    assert!(
        json.contains("\"path\": \"clothoid\"") && json.contains("\"roll_rate_deg_s\": 12.5"),
        "{json}"
    );
}
