//! The default optimiser (typetag name `hybrid`): the placement search, then several
//! independent runs of the paper's particle swarm, one swarm over the fitted parametrisation,
//! one swarm seeded with the best of them all, and a local polish of the best plan.
//!
//! 1. [`PlacementSearch`] with [`PLACEMENT_SHARE`] of the budget ([`PROVEN_PLACEMENT_SHARE`]
//!    where its bound is proven, the extra share taken from step 2): a deterministic global search
//!    over the placement only (Lipschitz branch and bound with the trisection of DIRECT, Jones,
//!    Perttunen and Stuckman 1993), each vehicle's radius fitted exactly inside; it ends on
//!    its own when every cell's lower bound is within [`crate::placement_search::BOUND_TOLERANCE`]
//!    of its best plan. Where its bound is proven it runs without its repair
//!    ([`PROVEN_REPAIR_EVALUATIONS`]).
//!
//!    1b. Where step 1's bound is not proven and it found no feasible plan, a compass search
//!    ([`crate::fitted_polish`]) from its least-violation candidate with
//!    [`SEARCH_NEAR_MISS_SHARE`] of the budget (taken from step 2): that candidate is often a
//!    plan just short of the separation, which the compass search reaches.
//! 2. A multi-start of [`FREE_SWARMS`] independent runs of [`Pso`] (Chen et al. 2018,
//!    docs/model.md (14), (15)), unseeded, each with its own random streams and an equal part
//!    of [`FREE_SHARE`] of the budget. The placement search's fits reach the radii along a few
//!    aims only, and one swarm settles in the first good basin it finds, which depends on its
//!    seed; independent restarts are the classical remedy for both (the multi-start of
//!    global optimisation; Marti, "Multi-start methods", Handbook of Metaheuristics, 2003).
//!    **Adaptive**: when step 1 has proven its plan within [`PROVEN_ENOUGH`] of the optimum
//!    (its bound is proven and that close), step 2 is skipped and its budget not spent.
//!
//!    2b. One swarm over the fitted parametrisation ([`crate::fitted_swarm`]) with
//!    [`FITTED_SHARE`] of the budget: its particles are a placement, a forming time up to
//!    the best plan's so far ([`fitted_max_delay`]) and one window fraction per vehicle, the
//!    radii fitted exactly. It reaches the optima that both searches above miss, plans that
//!    form far later than `T(p)` with every vehicle at an end of its window and the separation
//!    at `d_min`.
//!    Its initial swarm holds the [`FITTED_SEARCH_SEEDS`] best candidate of step 1 and the
//!    [`FITTED_FREE_SEEDS`] best distinct personal bests of step 2, converted to the fitted
//!    parametrisation, so that it also searches the basins found so far along the windows.
//!    The vertex ladder ([`crate::fitted_ladder`]) runs first, out of the fitted swarm's
//!    share: every vehicle at an end of its window, on a ladder of forming times, at the
//!    corners of the placement box, at points along its edges ([`LADDER_FACE_POINTS`], for a
//!    box of two variables) and at step 1's best candidate, for feasible plans (with up to
//!    [`LADDER_SHARE`] of the budget when no step before found one) or plans better than the
//!    best (with up to [`IMPROVING_LADDER_SHARE`]), each one it finds the bound of the next;
//!    its best plan joins the fitted swarm's start points. Where its least-violation
//!    candidate forms earlier than every plan so far (a near miss), a line search along that
//!    candidate's delay and a compass search from the plan it finds take up to
//!    [`NEAR_MISS_SHARE`] of the budget next; where still no plan is feasible, the ladder's
//!    placements at delay 0 take up to [`ZERO_DELAY_RUNG_SHARE`].
//!    Skipped with step 2, and where step 1's bound is proven (a circle target under constant
//!    speeds with every word and the fixed assignment): there the fits are exact and the
//!    branch and bound covers the placement, the fitted swarm was neutral to slightly worse on
//!    the bench's circles, and its share is left to step 3. There, when step 1 found no
//!    feasible plan, a compass search ([`crate::fitted_polish`]) from step 1's least-violation
//!    candidate takes [`INFEASIBLE_POLISH_SHARE`] of the budget first (the rest of the share
//!    is step 3's).
//! 3. [`Pso`] with the rest of the budget, its initial swarm holding the [`SEEDS`] best
//!    candidates of step 1 whose placements lie in distinct screening cells and the
//!    [`FREE_SEEDS`] best distinct ones of step 2's personal bests and step 2b's best plan
//!    (radii included), the other particles started as the paper's from streams of their own.
//!    It refines the radii freely in every basin that steps 1 to 2b found good.
//! 4. A compass search from the run's best plan over the fitted parametrisation
//!    ([`crate::fitted_polish`]) with [`POLISH_SHARE`] of the budget (taken from steps 2 and 3), to
//!    the cap or until its step is below its tolerance: it moves the placement, the forming
//!    time and one vehicle's speed at a time, then along turned directions (OrthoMADS), each
//!    vehicle kept in its window by fits near the plan it moves from, where a swarm's last
//!    iterations stop short of the basin's optimum.
//!
//! **Swarms.** From [`SWARM_MIN_VEHICLES`] vehicles on, the hybrid runs the swarm search
//! ([`crate::swarm_search`], over the placement only, its work per placement linear in the
//! vehicles) with the whole budget instead of the steps above, and a PSO only when that found
//! no feasible plan (with what is left, seeded with the search's best candidate); no bound is
//! reported then.
//!
//! The result is the best candidate of any step (the executor keeps it), and the lower bound
//! of T is step 1's (proven for a circle target under constant speeds with every word and the
//! fixed assignment, heuristic otherwise: [`reform_core::optimizer::BoundKind`]).
//!
//! **Where it can still fail.** It is a seeded stochastic search, not an exhaustive one: a
//! basin that the placement search's fits do not reach (its feasible radii are not on the fit
//! aims) and that none of the swarms enters is missed. On problems whose feasible set is a
//! narrow region of placement and radii (a free formation whose optimum needs one vehicle
//! stretched by a loop while the others keep their separation, docs/bench.md "Measured: the
//! wide population"), one of the bench reference's eight searches may be the only one to find
//! it, and runs with different seeds can differ by tens of percent. A formation with two or
//! three free placement variables gets a coarse grid (8 to 22 cells per variable) and only a
//! heuristic bound.
//!
//! Budget: `Budget::Evaluations(e)` caps the whole run at `e` counted evaluations (the
//! placement search's Dubins queries charged as [`reform_core::counted`] says);
//! `Budget::Iterations(q)` gives [`CAP_FACTOR`] times what the paper's PSO gets for `q`
//! iterations, `CAP_FACTOR * 30 (q + 1)` evaluations. The planner's default budget (100
//! iterations) is thus 9,090 evaluations.

use crate::fitted_ladder::{near_miss_line, vertex_ladder_search, vertex_rungs};
use crate::fitted_swarm::run_fitted_swarm;
use crate::placement_search::{PlacementSearch, Search};
use crate::pso::{Pso, Swarm};
use crate::swarm_search::{SwarmSearch, SwarmState, SWARM_MIN_VEHICLES};
use reform_core::executor::{Run, Solver, Step};
use reform_core::optimizer::{BoundKind, Budget, Fitness, Objective, Optimizer};
use reform_core::CoreError;
use serde::{Deserialize, Serialize};

/// Whether the placement search's bound is proven on `run`'s objective: its placement view
/// declares a drift of the slots ([`reform_core::placement_fit::PlacementFit::drift`]).
fn bound_is_proven(run: &Run<'_>) -> bool {
    run.objective()
        .placement_fit()
        .is_some_and(|p| p.drift().is_some())
}

/// The optimiser's typetag name.
pub const NAME: &str = "hybrid";

/// The run's budget under `Budget::Iterations(q)`, in units of the paper's PSO run of `q`
/// iterations (`30 (q + 1)` evaluations): three, for the placement search and the swarms.
pub const CAP_FACTOR: usize = 3;

/// Share of the budget the placement search may take (step 1).
pub const PLACEMENT_SHARE: f64 = 0.1;

/// Share of the budget the placement search may take where its bound is proven (a formation
/// whose slots drift, a circle, under constant speeds with every word and the fixed
/// assignment): its branch and bound then covers the placement and can prove its plan, which
/// skips steps 2 and 2b. The extra tenth comes from the free swarms. On the bench's circle
/// population (four draws of the swarms' seeds) the runs more than 2 % above the reference went
/// from 27 of 772 to 18, the p95 from 0.61 % to 0.05 %, and the median wall time halved (the
/// proof skips the swarms more often); the wide population's figures stayed the same
/// (docs/bench.md).
pub const PROVEN_PLACEMENT_SHARE: f64 = 0.2;

/// The placement search's repair evaluations per vehicle ([`PlacementSearch::repair_evaluations`])
/// where its bound is proven: none. There its fits are exact and its branch and bound covers
/// the placement, and a repair's evaluations are taken from the cells it would have split. On
/// the bench's circle population (eight draws of the swarms' seeds, 1,544 runs) the runs more
/// than 0.5 % above the reference went from 33 to 17 and more than 2 % from 16 to 8; on the
/// wide population, whose circles under constant speeds are proven too, the eight draws moved
/// by one run (more than 2 %: 2 to 3) and the held-out problems' four draws by three (more
/// than 0.5 %: 13 to 16), the p95 the same (docs/bench.md).
pub const PROVEN_REPAIR_EVALUATIONS: usize = 0;

/// Share of the budget of the independent swarms (step 2), split equally among them.
pub const FREE_SHARE: f64 = 0.55;

/// Independent swarms of step 2.
pub const FREE_SWARMS: usize = 3;

/// Share of the budget of the fitted swarm (step 2b). With [`PLACEMENT_SHARE`], [`FREE_SHARE`]
/// and [`POLISH_SHARE`] it leaves 7 % to the final swarm, which only refines the basins
/// found. On the wide bench population, over three draws of every swarm's seed, it lowered the
/// runs more than 2 % above the reference from 42 of 552 to 32; other splits (0.2 to 0.6 of
/// the budget, taken from the free or the final swarms) gave 29 to 37, within the seeds'
/// noise, and on the circle population every split was neutral to slightly worse
/// (docs/bench.md).
pub const FITTED_SHARE: f64 = 0.2;

/// Share of the budget of the polish (step 4): 5 % taken from the independent swarms, 3 % more
/// from the final swarm. At 5 % against no polish, on the wide bench population over eight
/// draws of every swarm's seed (1,472 runs), it lowered the runs more than 0.5 % above the
/// reference from 150 to 126, more than 2 % from 96 to 84, more than 10 % from 30 to 23, and
/// the p95 gap from 3.5 % to 2.7 %. Since its fits near jumps of the lengths are cheap
/// (`reform_core::dubins_existence`), 8 % keeps the wide population's eight draws (more than
/// 0.5 % above the reference 34 -> 33 runs) and the circles' (17 -> 18), lowers the held-out
/// problems' (16 -> 13, more than 2 % 6 -> 5, four draws), and brings the paper's circle to
/// triangle within 0.03 % of its optimum in every one of eight draws (with 5 %: 0.06 % at the
/// bench's seed, 0.4 % in one draw; with 10 %: 0.4 % in one draw; docs/bench.md).
pub const POLISH_SHARE: f64 = 0.08;

/// Share of the budget of the compass search ([`crate::fitted_polish`]) from the placement
/// search's least-violation candidate, run in step 2b's place where step 1's bound is proven
/// and it found no feasible plan (taken from step 3). Where every common aim and the repair
/// fail, the separation can still be met by window fractions of their own for each vehicle
/// (on a five-vehicle bench circle, 0, 0.95, 1, 0.84 and 0.7), which the compass search
/// can reach from the candidate, moving them one at a time. On the circle population, over
/// eight draws of every swarm's seed (1,544 runs), it lowered the runs more than 2 % above the
/// reference from 25 to 20 and more than 10 % from 5 to 0; the wide population's runs were
/// the same.
pub const INFEASIBLE_POLISH_SHARE: f64 = 0.1;

/// Candidates of the placement search seeded into the fitted swarm (step 2b): its best one.
/// Alone (no personal bests seeded) it was neutral on the wide bench population.
pub const FITTED_SEARCH_SEEDS: usize = 1;

/// Personal bests of the independent swarms seeded into the fitted swarm (step 2b), the best
/// distinct ones. On the wide bench population, over eight draws of every swarm's seed (1,472
/// runs), seeding these two and [`FITTED_SEARCH_SEEDS`] lowered the runs more than 0.5 %
/// above the reference from 117 to 104, more than 2 % from 78 to 65 and the p95 gap from
/// 2.3 % to 1.45 % (more than 10 %: 22 and 25, within the draws' noise); 3 + 3, 1 + 5 and
/// 2 + 8 seeds did the same within that noise (63 to 67 runs above 2 %). On the circle
/// population the fitted swarm does not run where the bound is proven, and the runs were the
/// same.
pub const FITTED_FREE_SEEDS: usize = 2;

/// The fitted swarm's largest delay when no feasible plan is known yet ([`fitted_max_delay`]):
/// forming times up to 2.5 times the placement's earliest. On the wide bench population, over
/// eight draws of every swarm's seed, it found a plan in one run more than a box up to twice
/// `T(p)` (10 of 1,472 runs missed instead of 11), and 3.5 times did no better.
pub const UNPLANNED_MAX_DELAY: f64 = 1.5;

/// The least delay box of the fitted swarm ([`fitted_max_delay`]), where the best plan forms
/// almost at the lowest `T(p)`: 2 % of the forming time, the placement search's own latest
/// aim but one. Floors of 0.5 % and 10 % gave the same runs within the draws' noise.
pub const MIN_FITTED_MAX_DELAY: f64 = 0.02;

/// Share of the budget the vertex ladder ([`crate::fitted_ladder`]) may take at the start of
/// step 2b when no step before found a feasible plan, out of the fitted swarm's share (which
/// keeps what it leaves): up to all of it. On the wide bench population, over eight draws of
/// every swarm's seed, the ladder lowered the runs that found no plan where the reference did
/// from 10 of 1,472 to 4, with this share or a tenth of the budget (then 5).
pub const LADDER_SHARE: f64 = 0.2;

/// Share of the budget the vertex ladder may take at the start of step 2b when a feasible plan
/// is known, for better ones (its delays up to [`fitted_max_delay`]), out of the fitted swarm's
/// share (which keeps what the ladder leaves): up to all of it, as [`LADDER_SHARE`]. On the
/// wide bench population, over eight draws of every swarm's seed (1,472 runs), with this share
/// 63 runs are more than 0.5 % above the reference, 19 more than 2 % and the p95 gap is 0.35 %;
/// with 15 % of the budget 66, 24 and 0.38 %, with 30 % (the rest from the final swarm) 68, 28
/// and 0.45 %. With a ladder that stopped at its first better plan
/// ([`crate::fitted_ladder`]), a tenth of the budget left a four-vehicle problem whose
/// optimum lies on an edge of the placement box (problem 0 of base seed 9000) 8.6 % above the
/// reference in every draw, 15 % or more within 0.1 %. The circles were the same with all of
/// them. Without the improving ladder (an earlier comparison, the ladder at the corners only) a
/// three-vehicle problem whose optimum lies in a corner of the box was 6-9 % above the
/// reference in every draw, 1.7-2.7 % with it.
pub const IMPROVING_LADDER_SHARE: f64 = 0.2;

/// Share of the budget of the compass search ([`crate::fitted_polish`]) from the placement
/// search's least-violation candidate, run between steps 1 and 2 (step 1b) where step 1's
/// bound is not proven and it found no feasible plan, taken from the independent swarms of
/// step 2. The candidate is often a plan the fits left a little short of the separation (on
/// a five-vehicle problem of the wide bench population, problem 12 of base seed 10000, after
/// a placement search of 200 evaluations by 0.038 m at 74.53 s, where the swarms planned
/// 73.5-75.0 s), and the compass search moves every vehicle along its window to a plan from
/// there (71.09 s; `tests/tests/wide_traps.rs`). Against no such search, on the wide
/// population over eight seed draws (1,472 runs), it lowered the runs more than 0.5 % above the reference from
/// 53 to 44, more than 2 % from 11 to 5, more than 10 % from 1 to 0 and the p95 gap from
/// 0.24 % to 0.16 % (five vehicles 0.68 % to 0.10 %); shares of 1 %, 2 %
/// and 3 % gave 9, 9 and 14 runs more than 2 % above it (p95 0.13-0.19 %), and the same
/// search run after step 2, out of the final swarm's budget, 12 (a four-vehicle problem that
/// the final swarm refines lost in seven draws of eight). The circles, whose bound is proven,
/// are the same.
pub const SEARCH_NEAR_MISS_SHARE: f64 = 0.015;

/// Share of the budget of the search from the vertex ladder's near miss
/// ([`crate::fitted_ladder::LadderOutcome::near_miss`]), run after the ladder where the near
/// miss forms earlier than every plan so far, out of the fitted swarm's share (which keeps what
/// is left): a line search along its delay ([`crate::fitted_ladder::near_miss_line`]) and, when
/// that finds a plan better than every plan so far, a compass search from it
/// ([`crate::fitted_polish`]). On the wide bench population, over eight seed draws (1,472
/// runs), it lowered the runs more than 2 % above the reference from 16 to 11, more than 10 %
/// from 5 to 1 and the p95 gap from 0.26 % to 0.24 %; a three-vehicle problem (problem 6 of
/// base seed 8000) went from 15 % above the reference in four draws to within 0.25 % in all
/// eight. A polish from every near miss, whether the line found a plan or not, took the fitted
/// swarm's budget where it found the optimum (a five-vehicle problem 2 % worse in every draw).
/// The circles were the same.
pub const NEAR_MISS_SHARE: f64 = 0.03;

/// Share of the budget of the vertex ladder's rung at delay 0
/// ([`crate::fitted_ladder::vertex_rungs`]), run after the ladder and its near miss where no
/// step has found a feasible plan yet, out of the fitted swarm's share: the ladder's
/// placements with every vehicle at an end of its window at the placement's earliest `T(p)`,
/// a rung the ladder leaves to the placement search's aims. On a four-vehicle problem of the
/// wide population's kind (problem 18 of base seed 21000, held out from the tuning) the only
/// plans known lie on the face of the box of upper y at delay 0, in a band 44 m wide of the
/// box's 200 m that the placement search reaches only with four times its share; with one
/// seed of two the default found no plan, with this rung it plans the band's 64.669 s, the
/// bench reference's. Tried first in the ladder instead (before its other rungs, with the
/// ladder's share): it found the same, but on another held-out five-vehicle problem (problem
/// 0 of base seed 22000) it found a 32 s plan at a corner first, which then ranked above the
/// 20.4 s near miss that the final swarm turns into a 20.44 s plan (57 % worse in both seed
/// draws); run here, it leaves that problem at 20.44 s. Over eight seed draws of the tuned
/// wide population and two of the circles every run is the same with it.
pub const ZERO_DELAY_RUNG_SHARE: f64 = 0.05;

/// Where the vertex ladder tries each edge of a two-variable placement box, as fractions along
/// it (its ends are the corners, tried before): a placement whose optimum lies on an edge, at
/// the lowest `T(p)`, is otherwise left to the fitted swarm. On a three-vehicle line target of
/// the wide bench population (problem 51 of base seed 8000) the optimum, 19.84 s, lies on the
/// edge x = upper about half way along y, with the fractions near `(0.9, 1, 1)`; every seed
/// draw of the default without these points stops at 20.65 s (y at its lower end), 3.5 % above
/// the reference; with them and the improving ladder's finer delays
/// ([`crate::fitted_ladder::improving_ladder_delays`], either alone does not reach it) every
/// draw comes within 0.6 % below it. Over eight seed draws of the wide population, with both
/// 43 runs of 1,472 are more than 2 % above the reference and the p95 is 0.61 % (three
/// vehicles: 17 and 0.20 %), without them 50 and 0.76 % (24 and 0.58 %); the circles' figures
/// are the same either way (docs/bench.md).
pub const LADDER_FACE_POINTS: [f64; 3] = [0.25, 0.5, 0.75];

/// Offset of the fitted swarm's random streams from the run's seed.
pub const FITTED_STREAM: u64 = 0x7f4a_7c15;

/// Candidates of the placement search seeded into the final swarm.
pub const SEEDS: usize = 5;

/// Personal bests of the independent swarms seeded into the final swarm (the best ones,
/// distinct points).
pub const FREE_SEEDS: usize = 6;

/// Step 2 is skipped when step 1's plan is within this fraction of its proven bound (so of
/// the optimum): a tenth of a percent, a fifth of the bench's goal.
pub const PROVEN_ENOUGH: f64 = 1e-3;

/// Offset between the random streams of the independent swarms (swarm `k` of a run seeded
/// with `s` uses `s + k * STREAM_STRIDE`; the first is the paper's PSO with the run's seed).
pub const STREAM_STRIDE: u64 = 1000;

/// Offset of the final swarm's random streams from the run's seed, so that its unseeded
/// particles start elsewhere than the first independent swarm's.
pub const FINAL_STREAM: u64 = 0x9e37_79b9;

/// The hybrid's settings: those of its parts.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Hybrid {
    /// The placement search of step 1.
    pub placement: PlacementSearch,
    /// The swarms of steps 2 and 3.
    pub pso: Pso,
}

/// Where the hybrid is.
#[derive(Debug)]
pub enum HybridState {
    /// Step 1, with the evaluations it may use.
    Placement {
        /// The placement search's state.
        search: Box<Search>,
        /// Its share of the run's evaluations.
        share: usize,
    },
    /// Step 2: one of the independent swarms.
    Free {
        /// Step 1's state (for the seeds and the bound).
        search: Box<Search>,
        /// The running swarm.
        swarm: Swarm,
        /// Swarms finished before this one.
        done: usize,
        /// Personal bests of the finished swarms.
        bests: Vec<(Vec<f64>, Fitness)>,
        /// Evaluations spent between step 1 and step 2, charged to step 2.
        early: usize,
    },
    /// Step 3, with step 1's lower bound.
    Swarm {
        /// The swarm.
        swarm: Swarm,
        /// Step 1's lower bound of T.
        bound: Option<(f64, BoundKind)>,
        /// Whether step 4 follows (not after the swarm search).
        polish: bool,
    },
    /// Finished (the budget left no room for a swarm), with step 1's bound.
    Finished(Option<(f64, BoundKind)>),
    /// A swarm of [`SWARM_MIN_VEHICLES`] or more: the swarm search instead of step 1, with the
    /// whole budget; the PSO follows only when it found no feasible plan.
    SwarmSearch(Box<SwarmState>),
}

impl Hybrid {
    /// The run's evaluation cap (module docs).
    fn cap(&self, budget: Budget) -> usize {
        match budget {
            Budget::Evaluations(e) => e,
            Budget::Iterations(q) => {
                CAP_FACTOR.saturating_mul(self.pso.particles.saturating_mul(q.saturating_add(1)))
            }
        }
    }

    /// Evaluations of each independent swarm of `run` (step 2's share less what step 1 takes
    /// beyond [`PLACEMENT_SHARE`]).
    fn free_evaluations(&self, run: &Run<'_>) -> usize {
        let share = FREE_SHARE - (self.placement_share(run) - PLACEMENT_SHARE);
        (self.cap(run.budget()) as f64 * share) as usize / FREE_SWARMS.max(1)
    }

    /// The placement search of `run`: [`Hybrid::placement`], with
    /// [`PROVEN_REPAIR_EVALUATIONS`] where its bound is proven.
    fn placement_search(&self, run: &Run<'_>) -> PlacementSearch {
        if bound_is_proven(run) {
            PlacementSearch {
                repair_evaluations: PROVEN_REPAIR_EVALUATIONS,
                ..self.placement.clone()
            }
        } else {
            self.placement.clone()
        }
    }

    /// The placement search's share of the run: [`PROVEN_PLACEMENT_SHARE`] where its bound is
    /// proven (the objective's placement view declares a drift), [`PLACEMENT_SHARE`] elsewhere.
    fn placement_share(&self, run: &Run<'_>) -> f64 {
        if bound_is_proven(run) {
            PROVEN_PLACEMENT_SHARE
        } else {
            PLACEMENT_SHARE
        }
    }

    /// Evaluations of the polish (step 4) of a run with `budget`.
    fn polish_evaluations(&self, budget: Budget) -> usize {
        (self.cap(budget) as f64 * POLISH_SHARE) as usize
    }

    /// Step 4: the compass search from the run's best plan, to the cap.
    fn polish(&self, run: &Run<'_>) {
        if let Some((x, _)) = run.best() {
            crate::fitted_polish::polish(run, &x, self.cap(run.budget()));
        }
    }

    /// Evaluations of the fitted swarm (step 2b) of a run with `budget`.
    fn fitted_evaluations(&self, budget: Budget) -> usize {
        (self.cap(budget) as f64 * FITTED_SHARE) as usize
    }

    /// Whether step 1's bound is proven (step 2b is then skipped, module docs).
    fn bound_proven(&self, search: &Search) -> bool {
        matches!(self.placement.lower_bound(search), Some((_, BoundKind::Proven)))
    }

    /// Step 1b (module docs): where step 1's bound is not proven and it found no feasible
    /// plan, the compass search from its least-violation candidate with
    /// [`SEARCH_NEAR_MISS_SHARE`] of the budget; the plan it finds, if feasible.
    fn polish_search_near_miss(&self, run: &Run<'_>, search: &Search) -> Option<(Vec<f64>, Fitness)> {
        if self.bound_proven(search) {
            return None;
        }
        let (x, f) = search.best()?;
        if f.is_feasible() {
            return None;
        }
        let share = (self.cap(run.budget()) as f64 * SEARCH_NEAR_MISS_SHARE) as usize;
        crate::fitted_polish::polish(run, x, run.evaluations() + share).filter(|(_, f)| f.is_feasible())
    }

    /// In step 2b's place where step 1's bound is proven and it found no feasible plan: the
    /// compass search from its least-violation candidate with [`INFEASIBLE_POLISH_SHARE`] of
    /// the budget.
    fn polish_infeasible(&self, run: &Run<'_>, search: &Search) {
        if !self.bound_proven(search) || search.best_feasible_s().is_some() {
            return;
        }
        if let Some((x, _)) = search.best() {
            let share = (self.cap(run.budget()) as f64 * INFEASIBLE_POLISH_SHARE) as usize;
            crate::fitted_polish::polish(run, x, run.evaluations() + share);
        }
    }

    /// Step 2b: the vertex ladder, then the fitted swarm with what the ladder left of its
    /// share; the ladder's plan and the swarm's best join `bests`, step 2's personal bests.
    /// Skipped where step 1's bound is proven (module docs), its share left to step 3.
    fn fitted_swarm(
        &self,
        run: &Run<'_>,
        search: &Search,
        bests: &mut Vec<(Vec<f64>, Fitness)>,
    ) -> Result<(), CoreError> {
        if self.bound_proven(search) {
            return Ok(());
        }
        let mut evaluations = self.fitted_evaluations(run.budget());
        // The vertex ladder first, within the fitted swarm's share: for feasible plans, or for
        // plans better than the best.
        let best = best_feasible(run);
        let share = if best.is_some() {
            IMPROVING_LADDER_SHARE
        } else {
            LADDER_SHARE
        };
        let max_delay = fitted_max_delay(best.map(|f| f.value), search.lowest_screened_s());
        let start = run.evaluations();
        let cap = (self.cap(run.budget()) as f64 * share) as usize;
        let placements = ladder_placements(run, search);
        let ladder = vertex_ladder_search(run, &placements, max_delay, start + cap, best.as_ref());
        if let Some(found) = ladder.best {
            bests.push(found);
        }
        // The ladder's near miss, where it forms earlier than every plan so far: a line
        // search along its delay, and a polish from the plan it finds if that is the best.
        if let Some(near) = ladder.near_miss {
            let before = best_feasible(run);
            if before.is_none_or(|b| near.fitness.value < b.value) {
                let share = (self.cap(run.budget()) as f64 * NEAR_MISS_SHARE) as usize;
                let stop_at = run.evaluations() + share;
                let line = near_miss_line(run, &near, stop_at)
                    .filter(|(_, f)| f.is_feasible() && before.is_none_or(|b| f.better_than(&b)));
                if let Some((x, f)) = line {
                    let polished = crate::fitted_polish::polish(run, &x, stop_at);
                    bests.push(polished.unwrap_or((x, f)));
                }
            }
        }
        // Where nothing is feasible yet: the ladder's placements at delay 0, every vehicle at
        // an end of its window at the placement's earliest T(p).
        if best_feasible(run).is_none() {
            let stop_at =
                run.evaluations() + (self.cap(run.budget()) as f64 * ZERO_DELAY_RUNG_SHARE) as usize;
            if let Some(found) = vertex_rungs(run, &placements, &[0.0], max_delay, stop_at, None).best {
                bests.push(found);
            }
        }
        evaluations = evaluations.saturating_sub(run.evaluations() - start);
        if evaluations < 2 * self.pso.particles.max(1) {
            return Ok(());
        }
        let seed = run.seed().wrapping_add(FITTED_STREAM);
        let starts = self.seed_points(run, search, bests, FITTED_SEARCH_SEEDS, FITTED_FREE_SEEDS);
        let best_s = best_feasible(run).map(|f| f.value);
        let max_delay = fitted_max_delay(best_s, search.lowest_screened_s());
        if let Some(best) = run_fitted_swarm(&self.pso, run, evaluations, seed, &starts, max_delay)? {
            bests.push(best);
        }
        Ok(())
    }

    /// Start points for a swarm of `run`: the `from_search` best candidates of step 1 whose
    /// placements lie in distinct screening cells, then the `from_bests` best distinct ones of
    /// `free_bests`, at most one per particle. Feasible candidates only: an infeasible seed
    /// would be the swarm's first global best and pull it into an infeasible basin that the
    /// swarm's own start avoids.
    fn seed_points(
        &self,
        run: &Run<'_>,
        search: &Search,
        free_bests: &[(Vec<f64>, Fitness)],
        from_search: usize,
        from_bests: usize,
    ) -> Vec<Vec<f64>> {
        let particles = self.pso.particles.max(1);
        let mut seeds = search.seeds(from_search.min(particles), run.space());
        let mut bests: Vec<&(Vec<f64>, Fitness)> =
            free_bests.iter().filter(|(_, f)| f.is_feasible()).collect();
        bests.sort_by(|a, b| a.1.compare(&b.1));
        let mut taken = 0;
        for (x, _) in bests {
            if taken >= from_bests || seeds.len() >= particles {
                break;
            }
            if seeds.iter().all(|s| s != x) {
                seeds.push(x.clone());
                taken += 1;
            }
        }
        seeds
    }

    /// Whether step 1 has proven its plan close enough to the optimum to skip step 2.
    fn proven_enough(&self, search: &Search) -> bool {
        match (self.placement.lower_bound(search), search.best_feasible_s()) {
            (Some((bound, BoundKind::Proven)), Some(t)) => t <= bound * (1.0 + PROVEN_ENOUGH),
            _ => false,
        }
    }

    /// Independent swarm `k` of step 2 (`None`: its budget is too small for two iterations),
    /// its share less its part of the `early` evaluations that step 1b spent.
    fn free_swarm(&self, run: &Run<'_>, k: usize, early: usize) -> Result<Option<Swarm>, CoreError> {
        let particles = self.pso.particles.max(1);
        let evaluations = self
            .free_evaluations(run)
            .saturating_sub(early / FREE_SWARMS.max(1));
        if evaluations < 2 * particles {
            return Ok(None);
        }
        let seed = run.seed().wrapping_add(STREAM_STRIDE.wrapping_mul(k as u64));
        self.pso
            .init_seeded_with(run, &[], evaluations / particles - 1, seed)
            .map(Some)
    }

    /// After step 1: step 2, or step 3 when step 2 is skipped or has no budget.
    fn after_placement(&self, run: &Run<'_>, search: Box<Search>) -> Result<HybridState, CoreError> {
        if self.proven_enough(&search) {
            // The free and fitted swarms' budget is not spent.
            let skipped = self.free_evaluations(run) * FREE_SWARMS + self.fitted_evaluations(run.budget());
            return self.start_swarm(run, &search, &[], skipped);
        }
        // Step 1b, charged to step 2.
        let early_start = run.evaluations();
        let bests: Vec<(Vec<f64>, Fitness)> =
            self.polish_search_near_miss(run, &search).into_iter().collect();
        let early = run.evaluations() - early_start;
        match self.free_swarm(run, 0, early)? {
            Some(swarm) => Ok(HybridState::Free {
                search,
                swarm,
                done: 0,
                bests,
                early,
            }),
            None => self.start_swarm(run, &search, &bests, 0),
        }
    }

    /// Step 3 from step 1's `search` and step 2's personal bests `free_bests`: the swarm
    /// seeded with their best distinct candidates, with the iterations the rest of the budget
    /// (less `unspent` evaluations) allows.
    fn start_swarm(
        &self,
        run: &Run<'_>,
        search: &Search,
        free_bests: &[(Vec<f64>, Fitness)],
        unspent: usize,
    ) -> Result<HybridState, CoreError> {
        let bound = self.placement.lower_bound(search);
        let left = self
            .cap(run.budget())
            .saturating_sub(run.evaluations())
            .saturating_sub(unspent)
            .saturating_sub(self.polish_evaluations(run.budget()));
        let particles = self.pso.particles.max(1);
        if left < 2 * particles {
            return Ok(HybridState::Finished(bound));
        }
        let seeds = self.seed_points(run, search, free_bests, SEEDS, FREE_SEEDS);
        let seed = run.seed().wrapping_add(FINAL_STREAM);
        let swarm = self
            .pso
            .init_seeded_with(run, &seeds, left / particles - 1, seed)?;
        Ok(HybridState::Swarm {
            swarm,
            bound,
            polish: true,
        })
    }
}

/// The fitted swarm's delay box (step 2b), `[0, s_max]`: up to the best plan found so far,
/// `s_max = T_best / T_lo - 1` with `T_lo` the lowest earliest forming time `T(p)` of step 1's
/// screening grid (a candidate of delay `s` forms at `T(p) (1 + s) >= T_lo (1 + s)`, so none
/// beyond `s_max` beats `T_best` wherever its placement), at least [`MIN_FITTED_MAX_DELAY`];
/// [`UNPLANNED_MAX_DELAY`] when no feasible plan is known (`best_feasible_s` `None`) or step 1
/// screened no finite `T(p)`.
pub fn fitted_max_delay(best_feasible_s: Option<f64>, lowest_earliest_s: Option<f64>) -> f64 {
    match (best_feasible_s, lowest_earliest_s) {
        (Some(t), Some(lo)) if t.is_finite() && lo.is_finite() && lo > 0.0 => {
            (t / lo - 1.0).max(MIN_FITTED_MAX_DELAY)
        }
        _ => UNPLANNED_MAX_DELAY,
    }
}

/// The fitness of the run's best plan when it is feasible.
fn best_feasible(run: &Run<'_>) -> Option<Fitness> {
    run.best().map(|(_, f)| f).filter(Fitness::is_feasible)
}

/// The placements of the vertex ladder: the corners of the placement box over its bounded,
/// non-periodic variables (periodic ones at the placement search's best candidate's value) in
/// increasing `T(p)`; with two such variables, the [`LADDER_FACE_POINTS`] of each of the
/// box's four edges, in increasing `T(p)`; then that candidate's own placement.
fn ladder_placements(run: &Run<'_>, search: &Search) -> Vec<Vec<f64>> {
    let Some(fit) = run.objective().placement_fit() else {
        return vec![];
    };
    let k = fit.placement_dimension();
    let space = run.space();
    let base: Vec<f64> = search
        .best()
        .map(|(x, _)| x[..k].to_vec())
        .unwrap_or_else(|| space.lower[..k].to_vec());
    let free: Vec<usize> = (0..k)
        .filter(|&j| !space.periodic[j] && space.upper[j] > space.lower[j])
        .collect();
    let earliest_s = |p: &[f64]| fit.earliest(p).map_or(f64::INFINITY, |e| e.latest_s);
    let mut corners: Vec<(f64, Vec<f64>)> = vec![];
    if !free.is_empty() {
        for c in 0..(1usize << free.len()) {
            let mut p = base.clone();
            for (bit, &j) in free.iter().enumerate() {
                p[j] = if (c >> bit) & 1 == 1 {
                    space.upper[j]
                } else {
                    space.lower[j]
                };
            }
            corners.push((earliest_s(&p), p));
        }
    }
    let by_earliest = |mut points: Vec<(f64, Vec<f64>)>| {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        points.into_iter().map(|(_, p)| p)
    };
    let mut out: Vec<Vec<f64>> = by_earliest(corners).collect();
    if let [a, b] = free[..] {
        let mut edges: Vec<(f64, Vec<f64>)> = vec![];
        for (j, along) in [(a, b), (b, a)] {
            for side in [space.lower[j], space.upper[j]] {
                for q in LADDER_FACE_POINTS {
                    let mut p = base.clone();
                    p[j] = side;
                    p[along] = space.lower[along] + (space.upper[along] - space.lower[along]) * q;
                    edges.push((earliest_s(&p), p));
                }
            }
        }
        out.extend(by_earliest(edges));
    }
    out.push(base);
    out
}

#[typetag::serde(name = "hybrid")]
impl Optimizer for Hybrid {}

impl Solver for Hybrid {
    type State = HybridState;

    fn name(&self) -> String {
        NAME.into()
    }

    /// `Budget::Iterations(q)` is `CAP_FACTOR * 30 (q + 1)` evaluations (module docs).
    fn evaluation_cap(&self, budget: Budget) -> Option<usize> {
        Some(self.cap(budget))
    }

    /// The hybrid ends itself (the swarms' iterations follow from the budget).
    fn iteration_limit(&self, _budget: Budget) -> Option<usize> {
        None
    }

    fn validate(&self, budget: Budget) -> Result<(), CoreError> {
        Solver::validate(&self.placement, budget)?;
        Solver::validate(&self.pso, Budget::Iterations(1))?;
        let cap = self.cap(budget);
        if cap < self.pso.particles {
            return Err(CoreError::invalid(
                "budget.evaluations",
                cap,
                format!("is below one evaluation per particle ({})", self.pso.particles),
            ));
        }
        Ok(())
    }

    fn init(&self, run: &Run<'_>) -> Result<HybridState, CoreError> {
        Solver::validate(self, run.budget())?;
        let vehicles = run.objective().placement_fit().map_or(0, |p| p.vehicle_count());
        if vehicles >= SWARM_MIN_VEHICLES {
            let search = SwarmSearch::default().init_with_cap(run, self.cap(run.budget()))?;
            return Ok(HybridState::SwarmSearch(Box::new(search)));
        }
        let share = (self.cap(run.budget()) as f64 * self.placement_share(run)) as usize;
        Ok(HybridState::Placement {
            search: Box::new(self.placement_search(run).init_with_cap(run, share.max(1))?),
            share,
        })
    }

    fn next_iter(&self, run: &Run<'_>, state: &mut HybridState) -> Result<Step, CoreError> {
        // The state is taken, stepped and put back (a step may move to the next one).
        let current = std::mem::replace(state, HybridState::Finished(None));
        let (next, step) = match current {
            HybridState::Placement { mut search, share } => {
                let step = self.placement.next_iter(run, &mut search)?;
                if step == Step::Done || run.evaluations() >= share {
                    (self.after_placement(run, search)?, Step::Continue)
                } else {
                    (HybridState::Placement { search, share }, Step::Continue)
                }
            }
            HybridState::Free {
                search,
                mut swarm,
                done,
                mut bests,
                early,
            } => {
                if self.pso.next_iter(run, &mut swarm)? == Step::Done {
                    bests.extend(swarm.personal_bests());
                    let done = done + 1;
                    let next = if done < FREE_SWARMS {
                        self.free_swarm(run, done, early)?
                    } else {
                        None
                    };
                    match next {
                        Some(swarm) => (
                            HybridState::Free {
                                search,
                                swarm,
                                done,
                                bests,
                                early,
                            },
                            Step::Continue,
                        ),
                        None => {
                            self.polish_infeasible(run, &search);
                            self.fitted_swarm(run, &search, &mut bests)?;
                            (self.start_swarm(run, &search, &bests, 0)?, Step::Continue)
                        }
                    }
                } else {
                    (
                        HybridState::Free {
                            search,
                            swarm,
                            done,
                            bests,
                            early,
                        },
                        Step::Continue,
                    )
                }
            }
            HybridState::Swarm {
                mut swarm,
                bound,
                polish,
            } => {
                let step = self.pso.next_iter(run, &mut swarm)?;
                if step == Step::Done && polish {
                    self.polish(run);
                }
                (HybridState::Swarm { swarm, bound, polish }, step)
            }
            HybridState::Finished(bound) => (HybridState::Finished(bound), Step::Done),
            HybridState::SwarmSearch(mut search) => {
                if SwarmSearch::default().next_iter(run, &mut search)? == Step::Continue {
                    (HybridState::SwarmSearch(search), Step::Continue)
                } else if search.found_feasible() {
                    (HybridState::Finished(None), Step::Done)
                } else {
                    // No feasible plan: the PSO with what is left, seeded with the search's best.
                    let left = self.cap(run.budget()).saturating_sub(run.evaluations());
                    let particles = self.pso.particles.max(1);
                    if left < 2 * particles {
                        (HybridState::Finished(None), Step::Done)
                    } else {
                        let seeds: Vec<Vec<f64>> = search.best_x().into_iter().collect();
                        let swarm = self.pso.init_seeded(run, &seeds, left / particles - 1)?;
                        (
                            HybridState::Swarm {
                                swarm,
                                bound: None,
                                polish: false,
                            },
                            Step::Continue,
                        )
                    }
                }
            }
        };
        *state = next;
        Ok(step)
    }

    fn lower_bound(&self, state: &HybridState) -> Option<(f64, BoundKind)> {
        match state {
            HybridState::Placement { search, .. } | HybridState::Free { search, .. } => {
                self.placement.lower_bound(search)
            }
            HybridState::Swarm { bound, .. } | HybridState::Finished(bound) => *bound,
            HybridState::SwarmSearch(_) => None,
        }
    }

    /// The whole run on a worker of the current rayon pool, as the swarm's own runs
    /// ([`Pso`]'s `within`).
    fn within<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        rayon::scope(|_| f())
    }
}
