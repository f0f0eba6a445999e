//! The planner: a problem and an optimiser in, a [`Plan`] out (Algorithm 1 of Chen et al.
//! 2018, with the separation test folded into the objective as a constraint).
//!
//! Use: `Planner::new(problem)?.plan(&optimizer, DEFAULT_BUDGET, seed)?` with any
//! [`Minimizer`] (the paper's PSO is `reform_optimizers::Pso`; a scenario file's optimiser is a
//! `Box<dyn Optimizer>`, which is one too); `examples/embed_planner.rs` shows a whole host
//! program. [`Planner::plan_observed`] also takes an [`Observer`]: a progress display, a
//! [`StopFlag`](crate::observer::StopFlag) for Ctrl-C.

use crate::error::CoreError;
use crate::objective::{Evaluation, ReconfigurationObjective};
use crate::observer::{NoObserver, Observer};
use crate::optimizer::{Budget, Minimizer, OptimizationResult};
use crate::plan::{MinSeparation, Plan, VehiclePlan};
use crate::problem::{Problem, SpeedModel};

/// The default budget: 100 iterations (of a 30-particle swarm, 3030 evaluations), enough for
/// the paper's cases to converge to within 0.5 % of the brute-force optimum (see the tests).
pub const DEFAULT_BUDGET: Budget = Budget::Iterations(100);

/// The default seed of the command line and the examples.
pub const DEFAULT_SEED: u64 = 7;

/// Under the profile speed model, how many times the planner searches again when the
/// vehicles, flying their speed profiles, come closer than `d_min` although the constant
/// speeds of the search keep it. Each search demands more separation (the shortfall plus
/// [`PROFILE_SEPARATION_STEP_M`]); three bound the planning time at four searches.
pub const PROFILE_SEPARATION_RETRIES: usize = 3;

/// Separation added beyond the shortfall on each new search, metres: the profiles move the
/// vehicles by up to tens of metres from their constant-speed positions (a vehicle 5 m/s
/// faster for 10 s is 50 m ahead), so demanding only the shortfall would often fall short
/// again; 5 m is an eighth of the paper's 40 m `d_min`.
pub const PROFILE_SEPARATION_STEP_M: f64 = 5.0;

/// Plans a reconfiguration problem.
#[derive(Debug)]
pub struct Planner {
    problem: Problem,
}

impl Planner {
    /// A planner for `problem`, validated once here ([`Planner::validate`]).
    ///
    /// # Errors
    /// [`CoreError`] naming the first bad field of the problem.
    pub fn new(problem: Problem) -> Result<Self, CoreError> {
        Self::validate(&problem)?;
        Ok(Planner { problem })
    }

    /// The planner's whole check of a problem, without planning: [`Problem::validate`] (every
    /// number against [`crate::limits`]) and the search box it gives. A problem that passes is
    /// accepted by [`Planner::new`]; `reform check` and `reform plan` refuse the same problems.
    ///
    /// # Errors
    /// [`CoreError`] naming the first bad field of the problem.
    pub fn validate(problem: &Problem) -> Result<(), CoreError> {
        ReconfigurationObjective::new(problem).map(|_| ())
    }

    /// The problem.
    pub fn problem(&self) -> &Problem {
        &self.problem
    }

    /// The objective the optimiser minimises (docs/model.md (13)).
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
    /// the profiles ([`crate::profile_plan::apply_profiles`]). The search assumes constant
    /// speeds; when the profiles then come closer than `d_min`, the planner searches again
    /// (the same seed and budget) demanding the shortfall plus [`PROFILE_SEPARATION_STEP_M`]
    /// more, up to [`PROFILE_SEPARATION_RETRIES`] times, and reports the margin it used
    /// (`Plan::separation_margin_m`); if none succeeds, the first plan is the answer.
    ///
    /// # Errors
    /// [`CoreError`] when the optimiser rejects its settings or the budget
    /// ([`Minimizer::validate`]).
    pub fn plan<M: Minimizer + ?Sized>(
        &self,
        optimizer: &M,
        budget: Budget,
        seed: u64,
    ) -> Result<Plan, CoreError> {
        self.plan_observed(optimizer, budget, seed, &mut NoObserver)
    }

    /// [`Planner::plan`], telling `observer` how each search goes (after its initialisation
    /// and after each iteration; a search again under the profile speed model starts again
    /// from iteration 0). When the observer stops a search, the plan is that of the best
    /// candidate so far (`plan.optimizer.interrupted`), and no further search is made.
    ///
    /// # Errors
    /// As [`Planner::plan`].
    pub fn plan_observed<M: Minimizer + ?Sized>(
        &self,
        optimizer: &M,
        budget: Budget,
        seed: u64,
        observer: &mut dyn Observer,
    ) -> Result<Plan, CoreError> {
        optimizer.validate(budget)?;
        let profile = self.problem.options.speed_model == SpeedModel::Profile;
        let d_min = self.problem.options.d_min_m;
        let mut margin_m = 0.0;
        let mut first: Option<Plan> = None;
        for attempt in 0..=PROFILE_SEPARATION_RETRIES {
            let objective = self.objective()?.with_separation_margin_m(margin_m)?;
            let result =
                optimizer.minimize_observed(&objective, objective.search_space(), budget, seed, observer)?;
            let interrupted = result.interrupted;
            let evaluation = objective.evaluation(&result.best_x)?;
            let mut plan = self.plan_of(&evaluation, result);
            plan.separation_margin_m = margin_m;
            if !profile {
                return Ok(plan);
            }
            let searched_feasible = evaluation.fitness.is_feasible();
            crate::profile_plan::apply_profiles(&self.problem, &mut plan);
            let profiled = plan.vehicles.iter().all(|v| v.profile.is_some());
            let shortfall_m = d_min - plan.min_separation_m;
            if plan.success || interrupted || !(searched_feasible && profiled && shortfall_m > 0.0) {
                // Done, or failed for a reason more separation cannot mend.
                return Ok(if plan.success { plan } else { first.unwrap_or(plan) });
            }
            // Closer than d_min only because of the profiles: search again demanding more.
            margin_m += shortfall_m + PROFILE_SEPARATION_STEP_M;
            if attempt == 0 {
                first = Some(plan);
            }
        }
        // No search kept d_min under the profiles: the answer is the first one, with its reason.
        Ok(first.expect("the first attempt is kept when it fails"))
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
            separation_margin_m: 0.0,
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
