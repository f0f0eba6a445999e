//! Loading a plan re-checks it (`reform_core::plan_check`): the planner's own plans pass and
//! survive a JSON round trip unchanged; a plan file mutated in each way a hostile or careless
//! edit can take is refused, with the check and the field named.

use reform_core::optimizer::Budget;
use reform_core::plan::Plan;
use reform_core::plan_check::check_plan;
use reform_core::planner::Planner;
use reform_core::problem::{Problem, SlotAssignment, SpeedModel};
use reform_core::CoreError;
use reform_scenario::error::ScenarioError;
use reform_scenario::input_file::plan_from_json_str;

/// Reads a plan file's text as the commands do (parse, schema version, check).
fn read_plan(text: &str) -> Result<Plan, ScenarioError> {
    plan_from_json_str(text)
}
use reform_optimizers::Pso;
use reform_scenario::paper_cases::{ten_circle_to_circle, triangle_to_circle};
use serde_json::{json, Value};
use std::sync::OnceLock;

fn plan_of(problem: Problem, iterations: usize) -> Plan {
    Planner::new(problem)
        .unwrap()
        .plan(&Pso::default(), Budget::Iterations(iterations), 7)
        .unwrap()
}

/// The paper's case at constant speed, as JSON (planned once for all tests).
fn constant_plan() -> &'static Value {
    static PLAN: OnceLock<Value> = OnceLock::new();
    PLAN.get_or_init(|| serde_json::to_value(plan_of(triangle_to_circle(), 30)).unwrap())
}

/// The paper's case under speed profiles, as JSON.
fn profile_plan() -> &'static Value {
    static PLAN: OnceLock<Value> = OnceLock::new();
    PLAN.get_or_init(|| {
        let mut problem = triangle_to_circle();
        problem.options.speed_model = SpeedModel::Profile;
        serde_json::to_value(plan_of(problem, 30)).unwrap()
    })
}

/// The refusal of `plan` after `mutate`: the check's name and the field path.
fn refusal(plan: &Value, mutate: impl FnOnce(&mut Value)) -> (String, String, String) {
    let mut v = plan.clone();
    mutate(&mut v);
    match read_plan(&v.to_string()) {
        Ok(_) => panic!("the mutated plan was accepted"),
        Err(ScenarioError::Invalid(CoreError::PlanCheck {
            check,
            field,
            message,
            ..
        })) => (check.to_string(), field, message),
        Err(e @ ScenarioError::Parse { .. }) => {
            let ScenarioError::Parse { field, .. } = &e else {
                unreachable!()
            };
            ("parse".into(), field.clone(), e.to_string())
        }
        Err(e) => panic!("unexpected error {e:?}"),
    }
}

fn assert_refused(plan: &Value, mutate: impl FnOnce(&mut Value), check: &str, field: &str) {
    let (c, f, message) = refusal(plan, mutate);
    assert_eq!((c.as_str(), f.as_str()), (check, field), "{message}");
}

#[test]
fn the_planners_plans_pass_and_round_trip() {
    let mut ten = ten_circle_to_circle();
    ten.options.assignment = SlotAssignment::Optimal;
    for plan in [
        serde_json::from_value::<Plan>(constant_plan().clone()).unwrap(),
        serde_json::from_value::<Plan>(profile_plan().clone()).unwrap(),
        plan_of(ten, 30),
    ] {
        assert!(plan.success(), "{:?}", plan.violations());
        let report = check_plan(&plan).unwrap();
        // The recomputed separation is the plan's own.
        assert_eq!(report.min_separation, plan.min_separation);
        let text = serde_json::to_string_pretty(&plan).unwrap();
        assert_eq!(read_plan(&text).unwrap(), plan, "the JSON round trip is exact");
    }
}

#[test]
fn an_honest_infeasible_plan_is_a_valid_file() {
    // No room to stretch the paths: the windows cannot meet, and the plan says so.
    let mut problem = triangle_to_circle();
    for v in &mut problem.vehicles {
        v.v_min_mps = 20.0;
    }
    problem.options.rho_max_m = Some(150.0);
    let plan = plan_of(problem, 10);
    assert!(!plan.success());
    let text = serde_json::to_string(&plan).unwrap();
    assert_eq!(read_plan(&text).unwrap(), plan);
}

#[test]
fn a_moved_path_start_is_refused() {
    assert_refused(
        constant_plan(),
        |v| v["vehicles"][1]["path"]["start"]["x"] = json!(5000.0),
        "path start",
        "vehicles[1].path.start.x",
    );
    assert_refused(
        constant_plan(),
        |v| v["vehicles"][0]["path"]["start"]["heading"] = json!(1.0),
        "path start",
        "vehicles[0].path.start.heading",
    );
}

#[test]
fn a_path_that_misses_its_slot_is_refused() {
    assert_refused(
        constant_plan(),
        |v| {
            let x = v["vehicles"][2]["slot_pose"]["x"].as_f64().unwrap();
            v["vehicles"][2]["slot_pose"]["x"] = json!(x + 1.0);
        },
        "path end",
        "vehicles[2].path",
    );
    assert_refused(
        constant_plan(),
        |v| {
            let l = v["vehicles"][0]["path"]["segment_lengths_m"][1].as_f64().unwrap();
            v["vehicles"][0]["path"]["segment_lengths_m"][1] = json!(l + 10.0);
        },
        "path end",
        "vehicles[0].path",
    );
}

#[test]
fn a_radius_below_r_min_is_refused() {
    assert_refused(
        constant_plan(),
        |v| v["vehicles"][0]["path"]["radius_m"] = json!(0.0),
        "turning radius",
        "vehicles[0].path.radius_m",
    );
    assert_refused(
        constant_plan(),
        |v| v["vehicles"][0]["path"]["radius_m"] = json!(100.0),
        "turning radius",
        "vehicles[0].path.radius_m",
    );
}

#[test]
fn bad_speeds_are_refused() {
    assert_refused(
        constant_plan(),
        |v| v["vehicles"][0]["speed_mps"] = json!(-20.0),
        "speed",
        "vehicles[0].speed_mps",
    );
    // A speed that does not arrive at T.
    assert_refused(
        constant_plan(),
        |v| {
            let s = v["vehicles"][1]["speed_mps"].as_f64().unwrap();
            v["vehicles"][1]["speed_mps"] = json!(s * 1.01);
        },
        "arrival at T",
        "vehicles[1].speed_mps",
    );
    // Limits that the plan's speeds break, with no violation declared: v_max of the fastest
    // vehicle 1 m/s below its speed.
    let plan = constant_plan();
    let speeds: Vec<f64> = (0..3)
        .map(|k| plan["vehicles"][k]["speed_mps"].as_f64().unwrap())
        .collect();
    let fastest = (0..3).max_by(|&a, &b| speeds[a].total_cmp(&speeds[b])).unwrap();
    assert_refused(
        plan,
        |v| v["problem"]["vehicles"][fastest]["v_max_mps"] = json!(speeds[fastest] - 1.0),
        "speed limits",
        &format!("vehicles[{fastest}].speed_mps"),
    );
    assert_refused(
        constant_plan(),
        |v| v["formation_time_s"] = json!(80.0),
        "arrival at T",
        "vehicles[0].speed_mps",
    );
}

#[test]
fn no_vehicles_is_refused() {
    assert_refused(
        constant_plan(),
        |v| {
            v["vehicles"] = json!([]);
            v["problem"]["vehicles"] = json!([]);
            v["problem"]["radius_bounds_m"] = json!([]);
        },
        "vehicles",
        "problem.vehicles",
    );
    assert_refused(
        constant_plan(),
        |v| v["vehicles"] = json!([]),
        "vehicles",
        "vehicles",
    );
}

#[test]
fn inconsistent_profiles_are_refused() {
    assert_refused(
        profile_plan(),
        |v| {
            v["vehicles"][0]["profile"]["speed_mps"]
                .as_array_mut()
                .unwrap()
                .pop();
        },
        "profile arrays",
        "vehicles[0].profile.speed_mps",
    );
    assert_refused(
        profile_plan(),
        |v| v["vehicles"][1]["profile"]["time_s"][5] = json!(0.0),
        "profile times",
        "vehicles[1].profile.time_s[5]",
    );
    assert_refused(
        profile_plan(),
        |v| {
            let s = v["vehicles"][2]["profile"]["speed_mps"][7].as_f64().unwrap();
            v["vehicles"][2]["profile"]["speed_mps"][7] = json!(s + 1.0);
        },
        "profile consistency",
        "vehicles[2].profile.time_s[7]",
    );
    assert_refused(
        profile_plan(),
        |v| v["vehicles"][0]["profile"] = Value::Null,
        "speed model",
        "vehicles[0].profile",
    );
    // A NaN is written as null: the parser names the field.
    assert_refused(
        profile_plan(),
        |v| v["vehicles"][0]["profile"]["s_m"][3] = Value::Null,
        "parse",
        "vehicles[0].profile.s_m[3]",
    );
}

#[test]
fn a_separation_the_paths_do_not_keep_is_refused() {
    // d_min raised above the separation flown, with no violation declared.
    assert_refused(
        constant_plan(),
        |v| v["problem"]["d_min_m"] = json!(500.0),
        "separation",
        "min_separation",
    );
    // A certificate above what the vehicles actually reach.
    assert_refused(
        constant_plan(),
        |v| v["min_separation"]["lower_bound_m"] = json!(1000.0),
        "separation",
        "min_separation.lower_bound_m",
    );
}

#[test]
fn a_verdict_that_contradicts_the_violations_is_refused() {
    assert_refused(
        constant_plan(),
        |v| {
            v["violations"] = json!([{"kind": "no_formation_time"}]);
        },
        "verdict",
        "success",
    );
    assert_refused(
        constant_plan(),
        |v| v["decision_variables"][1]["value"] = json!(151.0),
        "decision variables",
        "decision_variables[radius_m[uav1]]",
    );
}

#[test]
fn a_file_of_another_schema_is_refused_naming_the_version() {
    assert_refused(
        constant_plan(),
        |v| {
            v.as_object_mut().unwrap().remove("schema_version");
        },
        "parse",
        "schema_version",
    );
    assert_refused(
        constant_plan(),
        |v| v["schema_version"] = json!(1),
        "parse",
        "schema_version",
    );
    // A missing field is named.
    let (_, _, message) = refusal(constant_plan(), |v| {
        v["vehicles"][0].as_object_mut().unwrap().remove("speed_mps");
    });
    assert!(message.contains("speed_mps"), "{message}");
}

/// The paper's case planned by the placement search, which reports a lower bound of T.
fn bounded_plan() -> &'static Value {
    static PLAN: OnceLock<Value> = OnceLock::new();
    PLAN.get_or_init(|| {
        let plan = Planner::new(triangle_to_circle())
            .unwrap()
            .plan(
                &reform_optimizers::PlacementSearch::default(),
                Budget::Iterations(30),
                7,
            )
            .unwrap();
        serde_json::to_value(plan).unwrap()
    })
}

#[test]
fn a_plan_with_a_lower_bound_passes_and_a_false_bound_is_refused() {
    let plan: Plan = read_plan(&bounded_plan().to_string()).expect("the planner's plan passes");
    assert!(plan.success());
    let b = plan.lower_bound.expect("the placement search gives a bound");
    assert!(b.lower_bound_s <= plan.formation_time_s);
    assert_eq!(
        b.gap,
        Some((plan.formation_time_s - b.lower_bound_s) / plan.formation_time_s)
    );
    let t = plan.formation_time_s;
    assert_refused(
        bounded_plan(),
        |v| v["lower_bound"]["lower_bound_s"] = json!(t + 1.0),
        "lower bound",
        "lower_bound.lower_bound_s",
    );
    assert_refused(
        bounded_plan(),
        |v| v["lower_bound"]["lower_bound_s"] = json!(-1.0),
        "lower bound",
        "lower_bound.lower_bound_s",
    );
    assert_refused(
        bounded_plan(),
        |v| v["lower_bound"]["gap"] = json!(0.5),
        "lower bound",
        "lower_bound.gap",
    );
    assert_refused(
        bounded_plan(),
        |v| {
            v["lower_bound"].as_object_mut().unwrap().remove("gap");
        },
        "lower bound",
        "lower_bound.gap",
    );
    assert_refused(
        bounded_plan(),
        |v| v["lower_bound"]["kind"] = json!("certain"),
        "parse",
        "lower_bound.kind",
    );
}

/// Ten fixed-speed vehicles (`v_min = v_max = 20`, `rho_max = r_min`): some fly elongated paths
/// (`"family": "elongated_dubins"`), as JSON.
fn elongated_plan() -> &'static Value {
    static PLAN: OnceLock<Value> = OnceLock::new();
    PLAN.get_or_init(|| {
        let mut problem = ten_circle_to_circle();
        for v in &mut problem.vehicles {
            v.v_min_mps = 20.0;
            v.v_max_mps = 20.0;
        }
        problem.options.rho_max_m = Some(150.0);
        let plan = plan_of(problem, 30);
        assert!(plan.success(), "{:?}", plan.violations());
        serde_json::to_value(plan).unwrap()
    })
}

/// The index of a vehicle of `plan` whose path is elongated with the extension `kind`.
fn elongated_vehicle(plan: &Value, kind: &str) -> Option<usize> {
    plan["vehicles"]
        .as_array()
        .unwrap()
        .iter()
        .position(|v| v["path"]["family"] == "elongated_dubins" && v["path"]["extension"]["kind"] == kind)
}

#[test]
fn elongated_paths_pass_and_their_edits_are_refused() {
    let plan = elongated_plan();
    let read = read_plan(&plan.to_string()).unwrap();
    assert_eq!(serde_json::to_value(&read).unwrap(), *plan);
    let k = elongated_vehicle(plan, "trombone")
        .or_else(|| elongated_vehicle(plan, "loiter"))
        .expect("some path is elongated");
    assert_refused(
        plan,
        |v| v["vehicles"][k]["path"]["extension"]["radius_m"] = json!(100.0),
        "path extension",
        &format!("vehicles[{k}].path.extension.radius_m"),
    );
    assert_refused(
        plan,
        |v| v["vehicles"][k]["path"]["extension"]["side"] = json!(0.5),
        "path extension",
        &format!("vehicles[{k}].path.extension.side"),
    );
    assert_refused(
        plan,
        |v| v["vehicles"][k]["path"]["base"]["radius_m"] = json!(100.0),
        "turning radius",
        &format!("vehicles[{k}].path.base.radius_m"),
    );
    // Without its extension the path is shorter than the speed times T: it arrives early.
    let (check, _, message) = refusal(plan, |v| {
        let base = v["vehicles"][k]["path"]["base"].clone();
        let mut path = base.as_object().unwrap().clone();
        path.insert("family".into(), json!("dubins"));
        v["vehicles"][k]["path"] = Value::Object(path);
    });
    assert_eq!(check, "arrival at T", "{message}");
    let k = elongated_vehicle(plan, "trombone").expect("some path has a trombone");
    // A trombone wider than the straight it sits on.
    assert_refused(
        plan,
        |v| v["vehicles"][k]["path"]["base"]["segment_lengths_m"][1] = json!(1.0),
        "path extension",
        &format!("vehicles[{k}].path.extension.turn_rad"),
    );
    assert_refused(
        plan,
        |v| v["vehicles"][k]["path"]["extension"]["turn_rad"] = json!(2.0),
        "path extension",
        &format!("vehicles[{k}].path.extension.turn_rad"),
    );
}
