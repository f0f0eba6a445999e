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
use crate::optimizer::{Budget, LowerBound, Minimizer, OptimizationResult};
use crate::plan::{DecisionVariable, OptimizerReport, Plan, PlanParts, ProblemEcho, VehiclePlan, Violation};
use crate::problem::{Problem, SlotAssignment, SpeedModel};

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

/// Whether plan `a` is strictly better than plan `b` by Deb's rules on the final plans: a
/// successful plan beats a failed one; of two successful plans the one that forms earlier
/// (beyond the objective's [`crate::objective::T_TIE_RESOLUTION_S`]); of two failed plans the
/// one whose search ended with the better fitness.
fn plan_is_better(a: &Plan, b: &Plan) -> bool {
    match (a.success(), b.success()) {
        (true, false) => true,
        (false, true) => false,
        (true, true) => a.formation_time_s < b.formation_time_s - crate::objective::T_TIE_RESOLUTION_S,
        (false, false) => a.optimizer.best.better_than(&b.optimizer.best),
    }
}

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
    /// infeasible problem is an answer: a plan with its [`Violation`]s. Under
    /// `SpeedModel::Profile` each vehicle gets its speed profile and the separation is that of
    /// the profiles ([`crate::profile_plan::apply_profiles`]). The search assumes constant
    /// speeds; when the profiles then come closer than `d_min`, the planner searches again
    /// (the same seed and budget) demanding the shortfall plus [`PROFILE_SEPARATION_STEP_M`]
    /// more, up to [`PROFILE_SEPARATION_RETRIES`] times, and reports the margin it used
    /// (`Plan::separation_margin_m`); if none succeeds, the first plan is the answer.
    ///
    /// Under `SlotAssignment::Optimal` the planner then searches once more under `Fixed` (same
    /// optimiser, budget and seed: the plan `fixed` would give) and keeps the better final
    /// plan (a successful one, then the earlier T), so `optimal` never ends worse than `fixed`;
    /// the optimiser report then counts the evaluations and wall time of both searches.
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
        let assignment = self.problem.options.assignment;
        let plan = self.search(optimizer, budget, seed, observer, assignment)?;
        if assignment != SlotAssignment::Optimal || plan.optimizer.interrupted {
            return Ok(plan);
        }
        // The floor of `optimal`: the plan `fixed` gives with the same optimiser, budget and
        // seed. The objective already takes the better of the two assignments at every
        // point, but two stochastic searches can still end either way round; keeping the
        // better final plan makes `optimal` never worse than `fixed` (docs/planner.md).
        let floor = self.search(optimizer, budget, seed, observer, SlotAssignment::Fixed)?;
        // A bound of the optimal search bounds this problem; the fixed search's bounds only
        // the fixed assignment's, so it is not kept.
        let bound = plan.lower_bound;
        let (best, other) = if plan_is_better(&floor, &plan) {
            (floor, plan)
        } else {
            (plan, floor)
        };
        let feasible_t = best.success().then_some(best.formation_time_s);
        // The report counts both searches.
        let mut parts = best.into_parts();
        parts.lower_bound = bound.map(|b| {
            LowerBound::new(
                feasible_t.map_or(b.lower_bound_s, |t| b.lower_bound_s.min(t)),
                b.kind,
                feasible_t,
            )
        });
        parts.optimizer.evaluations += other.optimizer.evaluations;
        parts.optimizer.wall_time_s += other.optimizer.wall_time_s;
        parts.optimizer.interrupted |= other.optimizer.interrupted;
        Ok(Plan::new(parts))
    }

    /// One search under the slot assignment rule `assignment`, with the profile retries of
    /// [`Planner::plan`].
    fn search<M: Minimizer + ?Sized>(
        &self,
        optimizer: &M,
        budget: Budget,
        seed: u64,
        observer: &mut dyn Observer,
        assignment: SlotAssignment,
    ) -> Result<Plan, CoreError> {
        let profile = self.problem.options.speed_model == SpeedModel::Profile;
        let d_min = self.problem.options.d_min_m;
        let mut margin_m = 0.0;
        let mut first: Option<Plan> = None;
        for attempt in 0..=PROFILE_SEPARATION_RETRIES {
            let objective = self
                .objective()?
                .with_separation_margin_m(margin_m)?
                .with_assignment(assignment);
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
            let plan = crate::profile_plan::apply_profiles(&self.problem, plan);
            let profiled = plan.vehicles.iter().all(|v| v.profile.is_some());
            let shortfall_m = d_min - plan.min_separation.map_or(f64::INFINITY, |s| s.lower_bound_m);
            if plan.success() || interrupted || !(searched_feasible && profiled && shortfall_m > 0.0) {
                // Done, or failed for a reason more separation cannot mend.
                return Ok(if plan.success() {
                    plan
                } else {
                    first.unwrap_or(plan)
                });
            }
            // Closer than d_min only because of the profiles: search again demanding more.
            margin_m += shortfall_m + PROFILE_SEPARATION_STEP_M;
            if attempt == 0 {
                first = Some(plan);
            }
        }
        // No search kept d_min under the profiles: the answer is the first one, with its violations.
        Ok(first.expect("the first attempt is kept when it fails"))
    }

    /// The plan of one fully evaluated candidate, with the optimiser's report: the paths,
    /// speeds and windows of the evaluation, the named decision variables after the radius
    /// repair (the radii of the paths), and the violations ([`Plan::new`] adds the separation).
    pub fn plan_of(&self, e: &Evaluation, optimizer: OptimizationResult) -> Plan {
        let t = e.formation_time_s;
        let vehicles: Vec<VehiclePlan> = self
            .problem
            .vehicles
            .iter()
            .enumerate()
            .map(|(i, v)| VehiclePlan {
                id: v.id.clone(),
                slot: e.assignment[i],
                slot_pose: e.slots[e.assignment[i]],
                speed_mps: e.speeds_mps[i],
                arrival_window_s: e.windows_s[i],
                path: e.paths[i].clone().with_extension(e.extensions[i]),
                profile: None,
            })
            .collect();
        let radii: Vec<(String, f64)> = self
            .problem
            .vehicles
            .iter()
            .zip(&e.paths)
            .map(|(v, p)| (v.id.clone(), p.radius_m()))
            .collect();
        let decision_variables = DecisionVariable::of(&self.problem.target.variables(), &e.placement, &radii);
        let mut plan = Plan::new(PlanParts {
            formation_time_s: t,
            min_separation: e.separation,
            problem: ProblemEcho::of(&self.problem),
            decision_variables,
            vehicles,
            violations: self.violations(e),
            separation_margin_m: 0.0,
            lower_bound: None,
            seed: optimizer.seed,
            optimizer: OptimizerReport::of(&optimizer),
        });
        // The optimiser's bound, its gap taken to this plan's exact T (a bound is never above
        // a feasible T: the optimiser's is to its T rounded to the objective's resolution).
        let feasible_t = plan.success().then_some(t);
        plan.lower_bound = optimizer.lower_bound.map(|b| {
            LowerBound::new(
                feasible_t.map_or(b.lower_bound_s, |t| b.lower_bound_s.min(t)),
                b.kind,
                feasible_t,
            )
        });
        plan
    }

    /// What a candidate violates besides separation (which [`Plan::new`] derives).
    fn violations(&self, e: &Evaluation) -> Vec<Violation> {
        let mut out = Vec::new();
        for (i, v) in self.problem.vehicles.iter().enumerate() {
            if !e.has_path[i] {
                out.push(Violation::NoPath {
                    vehicle: v.id.clone(),
                    slot: e.assignment[i],
                });
            }
            let w = e.windows_s[i];
            if e.formation_time_s > w[1] + crate::objective::WINDOW_TOLERANCE_S {
                out.push(Violation::ArrivalWindow {
                    vehicle: v.id.clone(),
                    earliest_s: w[0],
                    latest_s: w[1],
                    formation_time_s: e.formation_time_s,
                });
            }
        }
        if !e.fitness.value.is_finite() {
            out.push(Violation::NoFormationTime);
        }
        out
    }
}
