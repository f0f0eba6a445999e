//! `reform bench`: a small sweep prints the table and writes its files; shards merge back into
//! the full sweep; bad settings are errors naming the option.

use crate::run_reform;

/// A sweep small enough for the debug test profile: 2 random problems, no paper cases, two
/// cheap methods, 150 evaluations.
const SMALL: [&str; 9] = [
    "bench",
    "--problems",
    "2",
    "--no-paper",
    "--budget",
    "150",
    "--optimizers",
    "random_search,structured",
    "--quiet",
];

#[test]
fn small_sweep_prints_the_table_and_writes_the_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let mut args = SMALL.to_vec();
    args.extend(["--out", out.to_str().unwrap()]);
    let (code, stdout, stderr) = run_reform(&args, None);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("| random_search |") && stdout.contains("| structured |"),
        "{stdout}"
    );
    for f in ["runs.csv", "history.csv", "summary.md", "convergence.svg"] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert!(
        runs.starts_with("problem,optimizer,seed,success,t_s,gap,gap_to_reference,evaluations,wall_time_s")
    );
    // 2 problems x 2 methods, each within the budget.
    let rows: Vec<&str> = runs.lines().skip(1).collect();
    assert_eq!(rows.len(), 4, "{runs}");
    for r in rows {
        let evals: usize = r.split(',').nth(7).unwrap().parse().unwrap();
        assert!(evals <= 150, "{r}");
    }
}

#[test]
fn shards_merge_into_the_full_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let mut dirs = vec![];
    for k in 1..=2 {
        let d = dir.path().join(format!("s{k}"));
        let shard = format!("{k}/2");
        let mut args = SMALL.to_vec();
        args.extend(["--shard", &shard, "--out", d.to_str().unwrap()]);
        let (code, _, stderr) = run_reform(&args, None);
        assert_eq!(code, 0, "{stderr}");
        dirs.push(d);
    }
    let merged = dir.path().join("merged");
    let (code, stdout, stderr) = run_reform(
        &[
            "bench",
            "merge",
            dirs[0].to_str().unwrap(),
            dirs[1].to_str().unwrap(),
            "--out",
            merged.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("2 problems, 4 runs"), "{stdout}");
    let runs = std::fs::read_to_string(merged.join("runs.csv")).unwrap();
    assert!(
        runs.contains("random-0000") && runs.contains("random-0001"),
        "{runs}"
    );
}

#[test]
fn bad_settings_name_the_option() {
    let (code, _, stderr) = run_reform(&["bench", "--shard", "3/2", "--quiet"], None);
    assert_ne!(code, 0);
    assert!(stderr.contains("shard"), "{stderr}");
    let (code, _, stderr) = run_reform(&["bench", "--optimizers", "nonsense", "--quiet"], None);
    assert_ne!(code, 0);
    assert!(stderr.contains("nonsense"), "{stderr}");
}
