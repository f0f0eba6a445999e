//! Per-method statistics over a sweep and the markdown table that shows them.
//!
//! Gap statistics are taken over the problems on which at least one method succeeded; a run
//! that failed on such a problem counts as an infinite gap (it found nothing), so a method
//! that fails on more than 5 % of them shows an infinite p95 rather than a flattering one.
//! Gaps to the reference ([`crate::record::REFERENCE`]) are taken the same way over the
//! problems the reference solved (a method may beat the reference: its gap is then negative).

use crate::record::RunRecord;
use std::collections::{BTreeMap, BTreeSet};

/// The statistics of one method.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodSummary {
    /// Method name.
    pub optimizer: String,
    /// Problems run.
    pub problems: usize,
    /// Problems with a feasible plan.
    pub successes: usize,
    /// Problems where some method succeeded and this one did not.
    pub missed: usize,
    /// Median relative gap to the best T.
    pub median_gap: f64,
    /// 95th-percentile relative gap.
    pub p95_gap: f64,
    /// Largest relative gap.
    pub max_gap: f64,
    /// 95th-percentile relative gap to the reference (NaN without a reference).
    pub p95_gap_to_reference: f64,
    /// Largest relative gap to the reference (NaN without a reference).
    pub max_gap_to_reference: f64,
    /// Median evaluations per run.
    pub median_evaluations: f64,
    /// Median wall time per run, seconds.
    pub median_wall_time_s: f64,
}

impl MethodSummary {
    /// Success rate in `[0, 1]`.
    pub fn success_rate(&self) -> f64 {
        if self.problems == 0 {
            0.0
        } else {
            self.successes as f64 / self.problems as f64
        }
    }
}

/// The `q`-quantile (`q` in `[0, 1]`) of `values` by linear interpolation between order
/// statistics (the "type 7" rule of R and NumPy); NaN for no values. Infinite values sort last.
pub fn quantile(values: &[f64], q: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut v = values.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    let h = q.clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    if lo == hi || v[lo] == v[hi] {
        v[lo]
    } else {
        v[lo] + (h - lo as f64) * (v[hi] - v[lo])
    }
}

/// Summaries per method, in the order methods first appear in `records`. `records` must have
/// their gaps filled ([`crate::record::fill_gaps`]).
pub fn summarize(records: &[RunRecord]) -> Vec<MethodSummary> {
    let solved: BTreeSet<&str> = records
        .iter()
        .filter(|r| r.success)
        .map(|r| r.problem.as_str())
        .collect();
    let solved_by_reference: BTreeSet<&str> = records
        .iter()
        .filter(|r| r.success && r.optimizer == crate::record::REFERENCE)
        .map(|r| r.problem.as_str())
        .collect();
    let mut order: Vec<&str> = vec![];
    let mut by: BTreeMap<&str, Vec<&RunRecord>> = BTreeMap::new();
    for r in records {
        if !by.contains_key(r.optimizer.as_str()) {
            order.push(&r.optimizer);
        }
        by.entry(&r.optimizer).or_default().push(r);
    }
    order
        .into_iter()
        .map(|name| {
            let runs = &by[name];
            let gaps: Vec<f64> = runs
                .iter()
                .filter(|r| solved.contains(r.problem.as_str()))
                .map(|r| r.gap.unwrap_or(f64::INFINITY))
                .collect();
            let to_reference: Vec<f64> = runs
                .iter()
                .filter(|r| solved_by_reference.contains(r.problem.as_str()))
                .map(|r| r.gap_to_reference.unwrap_or(f64::INFINITY))
                .collect();
            let evals: Vec<f64> = runs.iter().map(|r| r.evaluations as f64).collect();
            let walls: Vec<f64> = runs.iter().map(|r| r.wall_time_s).collect();
            MethodSummary {
                optimizer: name.to_string(),
                problems: runs.len(),
                successes: runs.iter().filter(|r| r.success).count(),
                missed: runs
                    .iter()
                    .filter(|r| !r.success && solved.contains(r.problem.as_str()))
                    .count(),
                median_gap: quantile(&gaps, 0.5),
                p95_gap: quantile(&gaps, 0.95),
                max_gap: quantile(&gaps, 1.0),
                p95_gap_to_reference: quantile(&to_reference, 0.95),
                max_gap_to_reference: quantile(&to_reference, 1.0),
                median_evaluations: quantile(&evals, 0.5),
                median_wall_time_s: quantile(&walls, 0.5),
            }
        })
        .collect()
}

fn percent(x: f64) -> String {
    if x.is_nan() {
        "-".into()
    } else if x.is_infinite() {
        "inf".into()
    } else {
        format!("{:.3} %", 100.0 * x)
    }
}

/// The markdown table of the summaries.
pub fn markdown_table(summaries: &[MethodSummary]) -> String {
    let mut s = String::from(
        "| optimiser | success | missed | median gap | p95 gap | max gap | p95 gap to reference | max gap to reference | median evaluations | median wall time |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    for m in summaries {
        s.push_str(&format!(
            "| {} | {}/{} ({:.1} %) | {} | {} | {} | {} | {} | {} | {:.0} | {:.2} ms |\n",
            m.optimizer,
            m.successes,
            m.problems,
            100.0 * m.success_rate(),
            m.missed,
            percent(m.median_gap),
            percent(m.p95_gap),
            percent(m.max_gap),
            percent(m.p95_gap_to_reference),
            percent(m.max_gap_to_reference),
            m.median_evaluations,
            1e3 * m.median_wall_time_s,
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(problem: &str, optimizer: &str, t: Option<f64>) -> RunRecord {
        RunRecord {
            problem: problem.into(),
            optimizer: optimizer.into(),
            seed: 0,
            success: t.is_some(),
            t_s: t,
            gap: None,
            gap_to_reference: None,
            evaluations: 10,
            wall_time_s: 0.5,
        }
    }

    #[test]
    fn quantile_follows_the_type_7_rule() {
        // NumPy: np.quantile([1, 2, 3, 4], [0.5, 0.95]) = [2.5, 3.85].
        let v = [4.0, 1.0, 3.0, 2.0];
        assert!((quantile(&v, 0.5) - 2.5).abs() < 1e-12);
        assert!((quantile(&v, 0.95) - 3.85).abs() < 1e-12);
        assert_eq!(quantile(&[7.0], 0.95), 7.0);
        assert!(quantile(&[], 0.5).is_nan());
        assert_eq!(quantile(&[1.0, f64::INFINITY], 1.0), f64::INFINITY);
    }

    #[test]
    fn gaps_are_relative_to_the_best_and_failures_count_as_infinite() {
        let mut r = vec![
            rec("p1", "a", Some(100.0)),
            rec("p1", "b", Some(101.0)),
            rec("p2", "a", None),
            rec("p2", "b", Some(50.0)),
            rec("p3", "a", None),
            rec("p3", "b", None),
        ];
        crate::record::fill_gaps(&mut r);
        assert_eq!(r[0].gap, Some(0.0));
        assert!((r[1].gap.unwrap() - 0.01).abs() < 1e-12);
        let s = summarize(&r);
        assert_eq!(s[0].optimizer, "a");
        // a: gaps over p1, p2 (p3 solved by nobody) = [0, inf].
        assert_eq!((s[0].successes, s[0].missed, s[0].problems), (1, 1, 3));
        assert_eq!(s[0].median_gap, f64::INFINITY);
        // b: gaps [0.01, 0] -> median 0.005.
        assert!((s[1].median_gap - 0.005).abs() < 1e-12);
        assert_eq!(s[1].missed, 0);
        let table = markdown_table(&s);
        assert!(table.contains("| a | 1/3 (33.3 %) | 1 | inf |"), "{table}");
    }
}
