//! The files of a sweep: `runs.csv` (one row per problem and method), `history.csv` (the
//! convergence traces), `summary.md` (the table) and `convergence.svg`; and the merge of
//! several sweep directories (shards) into one.

use crate::convergence::draw_convergence;
use crate::error::BenchError;
use crate::record::{fill_gaps, RunRecord, TracePoint};
use crate::stats::{markdown_table, summarize};
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::path::Path;

/// File name of the per-run table.
pub const RUNS_CSV: &str = "runs.csv";
/// File name of the convergence traces.
pub const HISTORY_CSV: &str = "history.csv";
/// File name of the summary table.
pub const SUMMARY_MD: &str = "summary.md";
/// File name of the convergence plot.
pub const CONVERGENCE_SVG: &str = "convergence.svg";

fn write_csv<T: Serialize>(path: &Path, rows: &[T]) -> Result<(), BenchError> {
    let err = |source| BenchError::Csv {
        path: path.display().to_string(),
        source,
    };
    let mut w = csv::Writer::from_path(path).map_err(err)?;
    for r in rows {
        w.serialize(r).map_err(err)?;
    }
    w.flush().map_err(|source| BenchError::Io {
        path: path.display().to_string(),
        source,
    })
}

fn read_csv<T: DeserializeOwned>(path: &Path) -> Result<Vec<T>, BenchError> {
    let err = |source| BenchError::Csv {
        path: path.display().to_string(),
        source,
    };
    let mut r = csv::Reader::from_path(path).map_err(err)?;
    r.deserialize().collect::<Result<Vec<T>, _>>().map_err(err)
}

/// Reads a `runs.csv`.
///
/// # Errors
/// [`BenchError::Csv`] naming the file when it is missing or malformed.
pub fn read_runs(path: &Path) -> Result<Vec<RunRecord>, BenchError> {
    read_csv(path)
}

/// Reads a `history.csv`.
///
/// # Errors
/// [`BenchError::Csv`] naming the file when it is missing or malformed.
pub fn read_history(path: &Path) -> Result<Vec<TracePoint>, BenchError> {
    read_csv(path)
}

/// The summary document: a heading line, the table, and `notes`.
pub fn summary_markdown(records: &[RunRecord], notes: &str) -> String {
    let problems: std::collections::BTreeSet<&str> = records.iter().map(|r| r.problem.as_str()).collect();
    format!(
        "# reform bench\n\n{} problems, {} runs.\n\n{}\n{}",
        problems.len(),
        records.len(),
        markdown_table(&summarize(records)),
        notes
    )
}

/// Writes `runs.csv`, `history.csv`, `summary.md` and `convergence.svg` into `dir` (created
/// if missing). Gaps are recomputed from `records`.
///
/// # Errors
/// [`BenchError`] naming the file that could not be written.
pub fn write_sweep(
    dir: &Path,
    records: &mut [RunRecord],
    traces: &[TracePoint],
    notes: &str,
) -> Result<(), BenchError> {
    std::fs::create_dir_all(dir).map_err(|source| BenchError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    fill_gaps(records);
    write_csv(&dir.join(RUNS_CSV), records)?;
    write_csv(&dir.join(HISTORY_CSV), traces)?;
    let summary = dir.join(SUMMARY_MD);
    std::fs::write(&summary, summary_markdown(records, notes)).map_err(|source| BenchError::Io {
        path: summary.display().to_string(),
        source,
    })?;
    draw_convergence(&dir.join(CONVERGENCE_SVG), records, traces)
}

/// Joins the sweeps in `inputs` (each a directory with `runs.csv` and `history.csv`, e.g. one
/// per shard) into `out`. A (problem, method) pair present in several inputs is kept once,
/// from the first input that has it.
///
/// # Errors
/// [`BenchError`] naming the file that could not be read or written.
pub fn merge(inputs: &[&Path], out: &Path) -> Result<Vec<RunRecord>, BenchError> {
    let mut seen = std::collections::HashSet::new();
    let mut records = vec![];
    let mut traces = vec![];
    for dir in inputs {
        let mut kept = std::collections::HashSet::new();
        for r in read_runs(&dir.join(RUNS_CSV))? {
            let key = (r.problem.clone(), r.optimizer.clone());
            if seen.insert(key.clone()) {
                kept.insert(key);
                records.push(r);
            }
        }
        let history = dir.join(HISTORY_CSV);
        if history.exists() {
            for t in read_history(&history)? {
                if kept.contains(&(t.problem.clone(), t.optimizer.clone())) {
                    traces.push(t);
                }
            }
        }
    }
    let notes = format!("Merged from {} sweep directories.\n", inputs.len());
    write_sweep(out, &mut records, &traces, &notes)?;
    Ok(records)
}
