//! What one run of one method on one problem leaves behind: a row of `runs.csv`, and the
//! convergence trace (`history.csv`) from which the plots are drawn.

use serde::{Deserialize, Serialize};

/// One row of `runs.csv`: one method on one problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Problem name, unique within a sweep (e.g. `random-0007`, `paper-triangle-to-circle`).
    pub problem: String,
    /// Method name (the optimiser's typetag name).
    pub optimizer: String,
    /// Seed of the run.
    pub seed: u64,
    /// Whether a feasible plan was found.
    pub success: bool,
    /// Forming time T of the best plan, seconds; `None` when no feasible plan was found.
    pub t_s: Option<f64>,
    /// Relative gap `(T - T_best) / T_best` to the best T any method found on the problem;
    /// `None` when this run failed or no method succeeded.
    pub gap: Option<f64>,
    /// Relative gap `(T - T_ref) / T_ref` to the reference method's T on the problem
    /// ([`REFERENCE`]; negative when this run beat it); `None` when this run or the reference
    /// failed, or the sweep has no reference.
    #[serde(default)]
    pub gap_to_reference: Option<f64>,
    /// Objective evaluations spent (counted, not taken from settings).
    pub evaluations: usize,
    /// Wall time of the run, seconds.
    pub wall_time_s: f64,
}

/// One point of a convergence trace: best T so far after `evaluations` evaluations (a row of
/// `history.csv`). Only feasible improvements are traced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TracePoint {
    /// Problem name.
    pub problem: String,
    /// Method name.
    pub optimizer: String,
    /// Evaluations spent when this value was reached.
    pub evaluations: usize,
    /// Best feasible T so far, seconds.
    pub best_t_s: f64,
}

/// The name of the reference method ([`crate::method::ReferenceMethod`]): its T is what the
/// other methods' [`RunRecord::gap_to_reference`] is measured against.
pub const REFERENCE: &str = "reference";

/// Fills in [`RunRecord::gap`] from the best successful T per problem among `records`, and
/// [`RunRecord::gap_to_reference`] from the [`REFERENCE`] method's T.
pub fn fill_gaps(records: &mut [RunRecord]) {
    let mut best = std::collections::BTreeMap::<String, f64>::new();
    let mut reference = std::collections::BTreeMap::<String, f64>::new();
    for r in records.iter() {
        if let (true, Some(t)) = (r.success, r.t_s) {
            let b = best.entry(r.problem.clone()).or_insert(t);
            *b = b.min(t);
            if r.optimizer == REFERENCE {
                reference.insert(r.problem.clone(), t);
            }
        }
    }
    for r in records.iter_mut() {
        r.gap_to_reference = match (r.success, r.t_s, reference.get(&r.problem)) {
            (true, Some(t), Some(&b)) if b > 0.0 => Some((t - b) / b),
            _ => None,
        };
    }
    for r in records.iter_mut() {
        r.gap = match (r.success, r.t_s, best.get(&r.problem)) {
            (true, Some(t), Some(&b)) if b > 0.0 => Some((t - b) / b),
            _ => None,
        };
    }
}
