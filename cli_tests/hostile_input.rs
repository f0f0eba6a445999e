//! Hostile input against the binary: limits refused by `check` and `plan` alike,
//! the errors of the right kind, negative numbers read as values, every command through a
//! closed pipe and a full disk, export values an autopilot can use, one file per vehicle.

use crate::run_reform;
use reform_adapters::sample_plan::{triangle_to_circle_plan, SAMPLE_CIRCLE};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const SHIPPED: &str = include_str!("../scenarios/triangle_to_circle.toml");
const HOME: &str = "-35.363261,149.16523,584";

/// Writes `text` to `name` in `dir`; returns the path as text.
fn file(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn shipped_with(from: &str, to: &str) -> String {
    assert!(SHIPPED.contains(from), "{from:?}");
    SHIPPED.replacen(from, to, 1)
}

fn plan_file(dir: &Path, edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let mut v = serde_json::to_value(&plan).unwrap();
    edit(&mut v);
    file(dir, "plan.json", &serde_json::to_string_pretty(&v).unwrap())
}

/// Asserts exit 2 with an error that contains every one of `parts` and no panic.
fn assert_refused(args: &[&str], parts: &[&str]) {
    let (code, _, err) = run_reform(args, None);
    assert_eq!(code, 2, "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for p in parts {
        assert!(err.contains(p), "{args:?}: {err:?} lacks {p:?}");
    }
}

#[test]
fn check_and_plan_refuse_the_same_scenarios() {
    let dir = tempfile::tempdir().unwrap();
    for (from, to, field) in [
        ("v_max_mps = 20.0", "v_max_mps = 1e308", "vehicles[0].v_max_mps"),
        ("centre_x_m = 300.0", "centre_x_m = -1e9", "formation.centre_x_m"),
        ("r_min_m = 150.0", "r_min_m = 1e300", "vehicles[0].r_min_m"),
        (
            "d_min_m = 40.0",
            "d_min_m = 40.0\nrho_max_m = 100.0",
            "planner.rho_max_m",
        ),
        ("iterations = 200", "evaluations = 1", "budget.evaluations"),
        (
            "[budget]",
            "[optimizer]\ntype = \"pso\"\nparticles = 0\n[budget]",
            "optimizer.particles",
        ),
        (
            "[budget]",
            "[optimizer]\ntype = \"pso\"\nc1 = nan\n[budget]",
            "optimizer.c1",
        ),
        (
            "[budget]",
            "[optimizer]\ntype = \"pso\"\nparticles = 100000000\n[budget]",
            "optimizer.particles",
        ),
    ] {
        let path = file(dir.path(), "s.toml", &shipped_with(from, to));
        assert_refused(&["check", &path], &[field]);
        assert_refused(&["plan", &path], &[field]);
    }
}

#[test]
fn an_unknown_word_names_the_allowed_values() {
    let dir = tempfile::tempdir().unwrap();
    let path = file(
        dir.path(),
        "s.toml",
        &shipped_with("words = \"all\"", "words = [\"XYZ\"]"),
    );
    assert_refused(
        &["check", &path],
        &["planner.words", "LSL, RSR, LSR, RSL, RLR, LRL"],
    );
    let (_, _, err) = run_reform(&["check", &path], None);
    assert!(!err.contains("untagged"), "{err}");
}

#[test]
fn a_plan_missing_a_field_is_reported_as_a_plan() {
    let dir = tempfile::tempdir().unwrap();
    let path = plan_file(dir.path(), |v| {
        v["vehicles"][0].as_object_mut().unwrap().remove("speed_mps");
    });
    let out = dir.path().join("out").display().to_string();
    let args = ["export", &path, "--home", HOME, "--format", "wpl", "--out", &out];
    assert_refused(&args, &["vehicles[0]", "missing field `speed_mps`", "plan"]);
    let (_, _, err) = run_reform(&args, None);
    assert!(!err.contains("unknown field `success`"), "{err}");
    assert!(!err.contains("neither a plan nor a scenario"), "{err}");
    // simulate reads it the same way.
    assert_refused(&["simulate", &path], &["missing field `speed_mps`"]);
}

#[test]
fn negative_numbers_are_values_refused_where_negative_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    assert_refused(&["plan", "--seed", "-1"], &["-1", "a seed is a whole number"]);
    let path = plan_file(dir.path(), |_| {});
    let out = dir.path().join("out").display().to_string();
    assert_refused(
        &[
            "export", &path, "--home", HOME, "--format", "wpl", "--out", &out, "--alt-m", "-50",
        ],
        &["altitude_m", "-50"],
    );
    assert_refused(
        &[
            "mavlink",
            "serve-sim",
            &path,
            "--home",
            HOME,
            "--base-port",
            "0",
            "--speed-up",
            "-1",
        ],
        &["speed_up", "-1"],
    );
    let (_, _, err) = run_reform(&["plan", "--seed", "-1"], None);
    assert!(!err.contains("unexpected argument"), "{err}");
}

#[test]
fn export_refuses_values_no_autopilot_can_use() {
    let dir = tempfile::tempdir().unwrap();
    let path = plan_file(dir.path(), |_| {});
    let out = dir.path().join("out").display().to_string();
    let base = [
        "export",
        path.as_str(),
        "--home",
        HOME,
        "--format",
        "wpl",
        "--out",
        out.as_str(),
    ];
    for (extra, field) in [
        (["--alt-m", "1e39"], "altitude_m"),
        (["--acceptance-radius-m", "1e39"], "acceptance_radius_m"),
        (["--loiter", "1e308,0,100,ccw"], "loiter.centre_east_m"),
        (["--arc-spacing-m", "1e-6"], "arc_spacing_m"),
    ] {
        let mut args = base.to_vec();
        args.extend(extra);
        assert_refused(&args, &[field]);
    }
    assert!(
        !Path::new(&out).join("uav1.waypoints").exists(),
        "nothing is written"
    );
}

#[test]
fn an_arc_of_1e12_m_is_refused_not_sampled() {
    let dir = tempfile::tempdir().unwrap();
    let path = plan_file(dir.path(), |v| {
        v["vehicles"][0]["path"]["segment_lengths_m"][0] = serde_json::json!(1e12);
    });
    let out = dir.path().join("out").display().to_string();
    assert_refused(
        &["export", &path, "--home", HOME, "--format", "wpl", "--out", &out],
        &["segment_lengths_m[0]"],
    );
}

#[test]
fn a_forming_time_of_1e6_s_is_refused_by_simulate_not_allocated() {
    let dir = tempfile::tempdir().unwrap();
    let path = plan_file(dir.path(), |v| v["formation_time_s"] = serde_json::json!(1e6));
    assert_refused(&["simulate", &path], &["formation_time_s"]);
}

#[test]
fn vehicles_that_would_share_a_file_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for ids in [["a/b", "a_b"], ["uav1", "uav1"]] {
        let path = plan_file(dir.path(), |v| {
            v["vehicles"][0]["id"] = serde_json::json!(ids[0]);
            v["vehicles"][1]["id"] = serde_json::json!(ids[1]);
            v["problem"]["vehicles"][0]["id"] = serde_json::json!(ids[0]);
            v["problem"]["vehicles"][1]["id"] = serde_json::json!(ids[1]);
            // The plan's own verdict names the vehicles too: rename them there.
            let renamed = serde_json::to_string(&v["violations"])
                .unwrap()
                .replace("\"uav1\"", &format!("{:?}", ids[0]))
                .replace("\"uav2\"", &format!("{:?}", ids[1]));
            v["violations"] = serde_json::from_str(&renamed).unwrap();
        });
        let out = dir.path().join(format!("out-{}", ids[1]));
        let out = out.display().to_string();
        assert_refused(
            &["export", &path, "--home", HOME, "--format", "wpl", "--out", &out],
            &["vehicles[1].id", ids[0], "same file name"],
        );
    }
}

/// The commands of the closed-pipe and full-disk tests, each writing to stdout.
fn writing_commands(dir: &Path) -> Vec<Vec<String>> {
    let scenario = file(dir, "s.toml", SHIPPED);
    let plan = plan_file(dir, |_| {});
    let out = dir.join("out").display().to_string();
    let sweep = dir.join("sweep").display().to_string();
    let to_strings = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    vec![
        to_strings(&["check", &scenario]),
        to_strings(&["plan", &scenario]),
        to_strings(&["simulate", &plan]),
        to_strings(&["export", &plan, "--home", HOME, "--format", "csv", "--out", &out]),
        to_strings(&[
            "dubins",
            "--from",
            "0,0,0",
            "--to",
            "500,200,90",
            "--radius",
            "100",
        ]),
        to_strings(&[
            "bench",
            "--problems",
            "1",
            "--no-paper",
            "--budget",
            "60",
            "--optimizers",
            "random_search",
            "--quiet",
            "--out",
            &sweep,
        ]),
        to_strings(&[
            "mavlink",
            "serve-sim",
            &plan,
            "--home",
            HOME,
            "--base-port",
            "0",
            "--duration-s",
            "0.2",
        ]),
    ]
}

fn reform() -> Command {
    Command::new(env!("CARGO_BIN_EXE_reform"))
}

#[test]
fn every_command_ends_quietly_on_a_closed_pipe() {
    let dir = tempfile::tempdir().unwrap();
    for args in writing_commands(dir.path()) {
        // The reader is gone before the first write, as in `{ sleep 0.3; reform ...; } | true`:
        // the read end is closed right after the start, long before the process has loaded
        // and written anything.
        let mut child = reform()
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_ne!(out.status.code(), Some(101), "{args:?}: {err}");
        assert!(out.status.success(), "{args:?}: {:?} {err}", out.status);
    }
}

#[test]
fn every_command_reports_a_full_disk() {
    if !PathBuf::from("/dev/full").exists() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for args in writing_commands(dir.path()) {
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let out = reform()
            .args(&args)
            .stdout(Stdio::from(full))
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("No space left on device"), "{args:?}: {err}");
    }
}
