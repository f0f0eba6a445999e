//! The planner: a problem and an optimiser in, a [`Plan`] out (Algorithm 1 of Chen et al.
//! 2018, with the separation test folded into the objective as a constraint).
//!
//! Use: `Planner::new(problem)?.plan(&optimizer, DEFAULT_BUDGET, seed)?` with any
//! [`Optimizer`] (the paper's PSO is `reform_optimizers::Pso`); `examples/embed_planner.rs`
//! shows a whole host program.

use crate::error::CoreError;
use crate::objective::{Evaluation, ReconfigurationObjective};
use crate::optimizer::{Budget, OptimizationResult, Optimizer};
use crate::plan::{MinSeparation, Plan, VehiclePlan};
use crate::problem::{Problem, SpeedModel};

/// The default budget: 100 iterations (of a 30-particle swarm, 3030 evaluations), enough for
/// the paper's cases to converge to within 0.5 % of the brute-force optimum (see the tests).
pub const DEFAULT_BUDGET: Budget = Budget::Iterations(100);

/// The default seed of the command line and the examples.
pub const DEFAULT_SEED: u64 = 7;

/// Plans a reconfiguration problem.
#[derive(Debug)]
pub struct Planner {
    problem: Problem,
}

impl Planner {
    /// A planner for `problem`, validated once here.
    ///
    /// # Errors
    /// [`CoreError`] naming the first bad field of the problem.
    pub fn new(problem: Problem) -> Result<Self, CoreError> {
        ReconfigurationObjective::new(&problem)?;
        Ok(Planner { problem })
    }

    /// The problem.
    pub fn problem(&self) -> &Problem {
        &self.problem
    }

    /// The objective the optimiser minimises (MODEL.md (13)).
    ///
    /// # Errors
    /// None for a planner built by [`Planner::new`] (the problem is already validated); the
    /// signature passes on [`ReconfigurationObjective::new`]'s errors.
    pub fn objective(&self) -> Result<ReconfigurationObjective<'_>, CoreError> {
        ReconfigurationObjective::new(&self.problem)
    }

    /// Runs `optimizer` on the problem and returns the plan of the best candidate. An
    /// infeasible problem is an answer: `success = false` with the reason. Under
    /// `SpeedModel::Profile` each vehicle gets its speed profile and the separation is that of
    /// the profiles ([`crate::profile_plan::apply_profiles`]).
    ///
    /// # Errors
    /// [`CoreError`] when the optimiser rejects its settings or the budget.
    pub fn plan(&self, optimizer: &dyn Optimizer, budget: Budget, seed: u64) -> Result<Plan, CoreError> {
        let objective = self.objective()?;
        let result = optimizer.minimize(&objective, objective.search_space(), budget, seed)?;
        let evaluation = objective.evaluation(&result.best_x)?;
        let mut plan = self.plan_of(&evaluation, result);
        if self.problem.options.speed_model == SpeedModel::Profile {
            crate::profile_plan::apply_profiles(&self.problem, &mut plan);
        }
        Ok(plan)
    }

    /// The plan of one fully evaluated candidate, with the optimiser's report.
    pub fn plan_of(&self, e: &Evaluation, optimizer: OptimizationResult) -> Plan {
        let t = e.formation_time_s;
        let vehicles: Vec<VehiclePlan> = self
            .problem
            .vehicles
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let path = e.paths[i];
                VehiclePlan {
                    id: v.id.clone(),
                    slot: e.assignment[i],
                    slot_pose: e.slots[e.assignment[i]],
                    word: path.word,
                    radius_m: path.radius_m,
                    segment_lengths_m: path.segment_lengths_m,
                    length_m: path.length(),
                    speed_mps: e.speeds_mps[i],
                    arrival_window_s: e.windows_s[i],
                    path,
                    profile: None,
                }
            })
            .collect();
        let min_separation = e.separation.unwrap_or(MinSeparation {
            distance_m: f64::MAX,
            pair: [0, 0],
            time_s: 0.0,
        });
        let reason = self.reason(e);
        Plan {
            success: reason.is_none(),
            reason,
            formation_time_s: t,
            min_separation,
            min_separation_m: min_separation.distance_m,
            vehicles,
            seed: optimizer.seed,
            optimizer,
        }
    }

    /// Why a candidate fails, or `None` when it meets every constraint.
    fn reason(&self, e: &Evaluation) -> Option<String> {
        let mut reasons = Vec::new();
        let vehicles = &self.problem.vehicles;
        for (i, v) in vehicles.iter().enumerate() {
            if !e.has_path[i] {
                reasons.push(format!(
                    "{}: no word of the word set reaches slot {}",
                    v.id, e.assignment[i]
                ));
            }
            let w = e.windows_s[i];
            if e.formation_time_s > w[1] {
                reasons.push(format!(
                    "{}: arrives at T = {:.2} s only below v_min (window {:.2}..{:.2} s)",
                    v.id, e.formation_time_s, w[0], w[1]
                ));
            }
        }
        if let Some(s) = e.separation {
            let d_min = self.problem.options.d_min_m;
            if s.distance_m < d_min {
                reasons.push(format!(
                    "separation {:.2} m < d_min {d_min} m between {} and {} at t = {:.2} s",
                    s.distance_m, vehicles[s.pair[0]].id, vehicles[s.pair[1]].id, s.time_s
                ));
            }
        }
        if !e.fitness.value.is_finite() {
            reasons.push("the best candidate has no finite forming time".into());
        }
        (!reasons.is_empty()).then(|| reasons.join("; "))
    }
}
