//! A seeded corpus of hostile inputs, run through the library functions that the binary calls
//! (`InputFile::from_json_str` / `Scenario::from_toml_str`, then the mission export and the
//! simulator set-up): mutations of every shipped scenario and of a plan JSON, numbers replaced
//! by NaN, infinities, 1e300, -1e9, 0, negatives and huge counts, keys removed, values of the
//! wrong type. Every case must end without a panic, and every refusal must name its field.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_adapters::geodesy::GeoPoint;
use reform_adapters::mission::{plan_missions, MissionOptions};
use reform_adapters::sim::{AircraftParams, SimConfig, Simulation};
use reform_core::optimizer::Budget;
use reform_scenario::{InputFile, Scenario, ScenarioError};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

/// Seed of the corpus: the same mutations on every run.
const CORPUS_SEED: u64 = 15;
/// Mutations per shipped scenario (five files: 400 in all).
const SCENARIO_MUTATIONS: usize = 80;
/// Mutations of the plan JSON.
const PLAN_MUTATIONS: usize = 200;

fn scenarios() -> Vec<(String, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(&p).unwrap())
        })
        .collect()
}

/// A path into a JSON tree: object keys and array indices.
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

fn leaves(v: &serde_json::Value, here: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, child) in m {
                here.push(Step::Key(k.clone()));
                out.push(here.clone());
                leaves(child, here, out);
                here.pop();
            }
        }
        serde_json::Value::Array(a) => {
            for (i, child) in a.iter().enumerate() {
                here.push(Step::Index(i));
                out.push(here.clone());
                leaves(child, here, out);
                here.pop();
            }
        }
        _ => {}
    }
}

fn parent_mut<'a>(root: &'a mut serde_json::Value, path: &[Step]) -> Option<&'a mut serde_json::Value> {
    let mut v = root;
    for s in &path[..path.len() - 1] {
        v = match s {
            Step::Key(k) => v.get_mut(k.as_str())?,
            Step::Index(i) => v.get_mut(*i)?,
        };
    }
    Some(v)
}

/// One hostile replacement value. The JSON stand-ins of NaN and the infinities are strings
/// (`"nan"`), turned into TOML's `nan` and `inf` by [`to_toml`]; in a plan JSON they are
/// wrong-typed values, as any hostile JSON can only be.
fn hostile_value(rng: &mut ChaCha8Rng, old: &serde_json::Value) -> serde_json::Value {
    use serde_json::json;
    let x = old.as_f64().unwrap_or(1.0);
    match rng.random_range(0..14) {
        0 => json!("__nan__"),
        1 => json!("__inf__"),
        2 => json!("__-inf__"),
        3 => json!(1e300),
        4 => json!(-1e9),
        5 => json!(1e9),
        6 => json!(0.0),
        7 => json!(-x),
        8 => json!(-1),
        9 => json!(i64::MAX),
        10 => json!(100_000_000u64),
        11 => json!("a string"),
        12 => json!([1.0, 2.0]),
        _ => json!(true),
    }
}

enum Mutation {
    Replace(serde_json::Value),
    Remove,
}

/// Applies a random mutation at a random place of `doc`; returns the path it touched.
fn mutate(rng: &mut ChaCha8Rng, doc: &mut serde_json::Value) -> Vec<Step> {
    let mut all = Vec::new();
    leaves(doc, &mut Vec::new(), &mut all);
    let path = all[rng.random_range(0..all.len())].clone();
    let parent = parent_mut(doc, &path).unwrap();
    let mutation = if rng.random_range(0..6) == 0 {
        Mutation::Remove
    } else {
        let old = match path.last().unwrap() {
            Step::Key(k) => parent[k.as_str()].clone(),
            Step::Index(i) => parent[*i].clone(),
        };
        Mutation::Replace(hostile_value(rng, &old))
    };
    match (path.last().unwrap(), mutation) {
        (Step::Key(k), Mutation::Remove) => {
            parent.as_object_mut().unwrap().remove(k.as_str());
        }
        (Step::Index(i), Mutation::Remove) => {
            parent.as_array_mut().unwrap().remove(*i);
        }
        (Step::Key(k), Mutation::Replace(v)) => parent[k.as_str()] = v,
        (Step::Index(i), Mutation::Replace(v)) => parent[*i] = v,
    }
    path
}

/// TOML text of a mutated scenario, with the NaN and infinity stand-ins as TOML's own;
/// `None` when the mutated tree has no TOML form (a table replaced by an array inside an
/// array of tables, say), which a hostile file cannot be either.
fn to_toml(doc: &serde_json::Value) -> Option<String> {
    let value: toml::Value = serde_json::from_value(doc.clone()).ok()?;
    let text = toml::to_string(&value).ok()?;
    Some(
        text.replace("\"__nan__\"", "nan")
            .replace("\"__-inf__\"", "-inf")
            .replace("\"__inf__\"", "inf"),
    )
}

fn path_text(path: &[Step]) -> String {
    let mut s = String::new();
    for step in path {
        match step {
            Step::Key(k) if s.is_empty() => s.push_str(k),
            Step::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Step::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// A refusal names its field: the error has a field path, and its text names the mutated key
/// or a key of the path above it (a removed key is named by its table: `vehicles[1]: missing
/// field `v_max_mps``).
fn assert_names_field(e: &ScenarioError, path: &[Step], case: &str) {
    let field = e.field().unwrap_or_else(|| panic!("{case}: no field in {e}"));
    assert!(!field.is_empty(), "{case}: empty field in {e}");
    let text = e.to_string();
    let named = path.iter().any(|s| match s {
        Step::Key(k) => text.contains(k.as_str()),
        Step::Index(_) => false,
    }) || field == ".";
    assert!(named, "{case}: {text:?} names none of {}", path_text(path));
}

#[test]
fn mutated_scenarios_are_refused_with_their_field_or_accepted_within_the_limits() {
    reform_formations::link();
    let mut rng = ChaCha8Rng::seed_from_u64(CORPUS_SEED);
    let (mut accepted, mut refused) = (0, 0);
    for (name, text) in scenarios() {
        let toml_doc: toml::Value = toml::from_str(&text).unwrap();
        let base = serde_json::to_value(&toml_doc).unwrap();
        for k in 0..SCENARIO_MUTATIONS {
            let mut doc = base.clone();
            let path = mutate(&mut rng, &mut doc);
            let case = format!("{name} mutation {k} at {}", path_text(&path));
            let Some(mutated) = to_toml(&doc) else {
                continue;
            };
            let outcome = catch_unwind(AssertUnwindSafe(|| Scenario::from_toml_str(&mutated)))
                .unwrap_or_else(|_| panic!("{case}: panicked on\n{mutated}"));
            match outcome {
                Ok(s) => {
                    accepted += 1;
                    // What is accepted is what the planner accepts.
                    s.into_run()
                        .unwrap_or_else(|e| panic!("{case}: read but not plannable: {e}"));
                }
                Err(e) => {
                    refused += 1;
                    assert_names_field(&e, &path, &case);
                }
            }
        }
    }
    // The corpus is hostile: most mutations are refused, some (a zero heading, a pinned angle)
    // are fine.
    assert!(refused > accepted, "{refused} refused, {accepted} accepted");
    assert!(accepted > 0, "no mutation was accepted");
}

/// A plan of the paper's case, planned quickly (the corpus mutates its JSON).
fn plan_json() -> serde_json::Value {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let mut s = Scenario::from_path(dir.join("triangle_to_circle.toml")).unwrap();
    s.budget = Some(Budget::Iterations(5));
    let plan = s.into_run().unwrap().plan().unwrap();
    serde_json::to_value(&plan).unwrap()
}

#[test]
fn mutated_plans_are_refused_with_their_field_or_exported_without_a_panic() {
    let base = plan_json();
    let mut rng = ChaCha8Rng::seed_from_u64(CORPUS_SEED + 1);
    let home = GeoPoint::new(28.2, 112.9, 50.0, "home").unwrap();
    let options = MissionOptions::new(home);
    let (mut parsed, mut refused) = (0, 0);
    for k in 0..PLAN_MUTATIONS {
        let mut doc = base.clone();
        let path = mutate(&mut rng, &mut doc);
        let case = format!("plan mutation {k} at {}", path_text(&path));
        let text = serde_json::to_string(&doc).unwrap();
        let outcome = catch_unwind(AssertUnwindSafe(|| InputFile::from_json_str(&text)))
            .unwrap_or_else(|_| panic!("{case}: panicked while reading"));
        match outcome {
            Ok(InputFile::Plan(plan)) => {
                parsed += 1;
                // Export and the simulator's set-up (where allocation happens) must answer,
                // with missions or with an error, never with a panic or an abort.
                let exported = catch_unwind(AssertUnwindSafe(|| plan_missions(&plan, &options)));
                assert!(exported.is_ok(), "{case}: the export panicked");
                let aircraft = vec![AircraftParams::paper(); plan.vehicles.len()];
                let set_up = catch_unwind(AssertUnwindSafe(|| {
                    Simulation::new(&plan, &aircraft, &SimConfig::default()).map(|_| ())
                }));
                assert!(set_up.is_ok(), "{case}: the simulator's set-up panicked");
            }
            Ok(InputFile::Scenario(_)) => panic!("{case}: a plan read as a scenario"),
            Err(e) => {
                refused += 1;
                assert_names_field(&e, &path, &case);
            }
        }
    }
    assert!(refused > 0 && parsed > 0, "{refused} refused, {parsed} parsed");
}
