//! The default optimiser: a deterministic global search over the formation's placement only,
//! with the turning radii fitted exactly inside (typetag name `placement`). Its dimension is
//! that of the placement (1 for the paper's circle, 2-3 for a free rigid formation), whatever
//! the number of vehicles.
//!
//! **Inside, per placement** ([`reform_core::placement_fit`]): the slots give each vehicle's
//! earliest arrival (its shortest path at `R_min` at `v_max`); the forming time is the latest
//! of them, `T(p)`; every other vehicle's radius is fitted by bisection so that its length
//! lies in `[T v_min, T v_max]` (exact where the length is monotone in the radius, which it
//! is for the true Dubins distance); where a length jumps over its band (a loop gained), T
//! moves to the earliest time past the jump, or, under the default elongation fallback
//! (docs/model.md (13b)), the vehicle keeps the radius just short of it and the evaluation
//! elongates its path. The separation (docs/model.md (5)) is then checked by the planner's
//! objective. When it fails, the fit is repeated with the stretched vehicles elsewhere in
//! their windows ([`ATTEMPTS`]); when every aim at the earliest T fails, the **repair**
//! (`Search::repair`) searches one window fraction per vehicle at that T (a coordinate search
//! on the separation shortfall: the optima of the wide bench population put one stretched
//! vehicle at full speed and another at its least stretch, which no common fraction reaches);
//! then T past the jumps of the lengths, then T a little later.
//!
//! **Outside, over the placement**, a Lipschitz branch and bound in the manner of Piyavskii
//! (1972) and Shubert (1972), with the box trisection of DIRECT (Jones, Perttunen and Stuckman,
//! "Lipschitzian optimization without the Lipschitz constant", J. Optim. Theory Appl. 79(1),
//! 1993):
//! 1. screening: a grid of cells over the placement box ([`PlacementSearch::screen_points`]
//!    in total); each cell's centre gets its earliest forming time `T(p)` (`n` Dubins
//!    queries, no fit);
//! 2. the uniform pass: every `m^k / UNIFORM_FITS`-th centre fitted whatever its `T(p)` (in
//!    van der Corput order for one variable, so that a pass cut short at [`UNIFORM_SHARE`] of
//!    the budget is still spread over the box), then best first: the grid's local minima of
//!    `T(p)`, then the other centres, each in increasing `T(p)`, fitted and checked until
//!    `T(p)` exceeds the best plan found (no later centre can beat it: a plan's T is at least
//!    `T(p)`). The lowest basin of `T(p)` can be all infeasible: the minima first enter every
//!    basin before the budget is spent in one;
//!    then the face pass: the outermost cells' centres moved onto the box's faces, fitted in
//!    increasing `T(p)` while they could beat the best plan (an optimum beyond the user's box
//!    lies on a face, which no cell centre reaches);
//! 3. branch and bound: each cell has a lower bound of `T` over it; the cell of lowest bound
//!    is trisected along its longest side while its bound is below the best plan, and the
//!    new centres are fitted when their `T(p)` could beat it;
//! 4. polish: a compass search (Torczon 1997) of the fitted T from the best distinct cells.
//!
//! Each phase is one iteration of the [`reform_core::executor::Executor`] (the screening, the
//! uniform pass, best first), then one per trisection and one per compass sweep; the executor
//! counts every evaluation and every charged query, and the bound goes into the result
//! through [`Solver::lower_bound`].
//!
//! **The bound.** Where the formation declares how its slots move
//! ([`SlotDrift`](reform_core::placement_fit::SlotDrift): a circle's slots slide forward
//! along the circle, `R_o` metres per radian, and the circle is no tighter than any vehicle's
//! `R_min`), the triangle inequality of the Dubins distance gives
//! `T(p) >= T(p') - R_o |p' - p| / v_max` for a centre `p'` ahead of `p`: a **proven** bound
//! over each cell from its own centre (the half behind it) and the next centre ahead (the
//! half in front). The bound is of `T(p)`, the relaxation without separation and without the
//! latest-arrival windows, so it also bounds every plan. Elsewhere the slack of a cell is
//! an estimated slope times its half-width ([`SLOPE_SAFETY`] times the 95th percentile of
//! the grid's neighbour slopes): a **heuristic** bound, reported as such
//! ([`reform_core::optimizer::BoundKind`]).
//!
//! **Where it can still fail.** The fit searches the radii only along one-dimensional aims
//! (a position in each stretched vehicle's window, a later T): when the separation is met
//! only by radii that none of the [`ATTEMPTS`] reaches, the placement counts as infeasible,
//! and a feasible optimum carried by such radii is missed (the paper's PSO searches the radii
//! freely). A feasible region thinner than the cells the budget allows can be missed where it
//! lies in a cell whose bound is above the best plan found elsewhere. With the optimal
//! assignment, the profile speed model or a restricted word set, `T(p)` is not a proven bound
//! and the fit a heuristic. Runs are deterministic: the seed is not used.
//!
//! Budget: each full evaluation of the objective counts one, each Dubins query of the
//! placement-level work `1 / (4 n)` (the counter of [`reform_core::counted`], which says why); `Budget::Iterations(q)`
//! allows what the PSO's default swarm spends in `q` iterations, `30 (q + 1)` evaluations.

use crate::pso::DEFAULT_PARTICLES;
use reform_core::executor::{Run, Solver, Step};
use reform_core::limits::{self, MAX_EVALUATIONS};
use reform_core::objective::T_TIE_RESOLUTION_S;
use reform_core::optimizer::{BoundKind, Budget, Fitness, Objective, Optimizer, SearchSpace};
use reform_core::placement_fit::{EarliestArrivals, EarliestDrift, FitAim, PlacementFit};
use reform_core::CoreError;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::collections::{BTreeMap, BinaryHeap, VecDeque};

/// The optimiser's typetag name.
pub const NAME: &str = "placement";

/// One aim of the fits tried for a placement ([`ATTEMPTS`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attempt {
    /// The forming time aimed at is `T(p) (1 + delay)`.
    pub delay: f64,
    /// Where each stretched vehicle is put in its window ([`FitAim::window_fraction`]).
    pub fraction: f64,
    /// Whether a vehicle whose radius cannot reach T keeps a radius short of it, for the
    /// evaluation to elongate ([`FitAim::elongate`]); otherwise T moves past the jump.
    pub elongate: bool,
}

impl Attempt {
    const fn new(delay: f64, fraction: f64, elongate: bool) -> Attempt {
        Attempt {
            delay,
            fraction,
            elongate,
        }
    }

    /// The fit's aim for a placement of earliest arrivals `e`.
    pub fn aim(&self, e: &EarliestArrivals) -> FitAim<'static> {
        let aim = FitAim::common(e.latest_s * (1.0 + self.delay), self.fraction);
        if self.elongate {
            aim
        } else {
            aim.without_elongation()
        }
    }

    /// Whether this attempt only repeats an earlier fit of the placement: an aim at the
    /// earliest T without elongation differs from the one with it only where that one
    /// elongated (`elongated`).
    pub fn repeats(&self, elongated: bool) -> bool {
        !self.elongate && self.delay == 0.0 && !elongated
    }
}

/// The fits tried for one placement, in order, until one passes the separation test: each
/// aims at `T(p) (1 + delay)` and puts each stretched vehicle at `fraction` of its window
/// ([`FitAim`]). First the earliest T with the least stretch, the middle and near full speed
/// of the windows (each moves the stretched vehicles, and so who is where when), a vehicle
/// that no radius brings to T elongated ([`reform_core::problem::Elongation::Fallback`]);
/// then the earliest T past the jumps of the lengths (the radii that gain a loop instead of an
/// elongation), then T later by 0.5 %, 2 %, 5 % and 10 % (the latest vehicle stretched too),
/// by the radii alone.
pub const ATTEMPTS: [Attempt; 8] = [
    Attempt::new(0.0, 0.02, true),
    Attempt::new(0.0, 0.5, true),
    Attempt::new(0.0, 0.9, true),
    Attempt::new(0.0, 0.02, false),
    Attempt::new(0.005, 0.5, false),
    Attempt::new(0.02, 0.5, false),
    Attempt::new(0.05, 0.5, false),
    Attempt::new(0.1, 0.5, false),
];

/// The levels of the repair's coordinate search (`Search::repair`): first each vehicle's
/// window fraction at 0, 1/2 and 1 (the least stretch, the middle, arriving at T at full
/// speed: where the optima of the wide bench population put their stretched vehicles), then
/// steps of 1/4, 1/8, ... down to 1/64 of the window, each level repeated while it lowers the
/// violation.
pub const REPAIR_LEVELS: [Option<f64>; 6] = [
    None,
    Some(0.25),
    Some(0.125),
    Some(0.0625),
    Some(0.03125),
    Some(0.015625),
];

/// How close each vehicle's fit comes to its fraction in the repair (of its window): a
/// fifth of the finest step of [`REPAIR_LEVELS`], so that the steps are distinct aims.
pub const REPAIR_TOLERANCE: f64 = 0.003;

/// Default evaluations of the repair per vehicle and placement.
pub const DEFAULT_REPAIR_EVALUATIONS: usize = 6;

/// The attempts of the uniform pass: the first two of [`ATTEMPTS`], the earliest T past the
/// jumps, and one later T (the pass only has to find where feasible plans are; best first,
/// the branch and bound and the polish try all of [`ATTEMPTS`]).
pub const SCREEN_ATTEMPTS: [Attempt; 4] = [
    Attempt::new(0.0, 0.02, true),
    Attempt::new(0.0, 0.5, true),
    Attempt::new(0.0, 0.02, false),
    Attempt::new(0.02, 0.5, false),
];

/// Default number of placements screened (grid cells, `m^k <= screen_points` for `k` free
/// variables): 512 cells put a circle's slot angle on a grid of 0.7 degrees (2.5 m of a
/// 200 m circle), and a two- or three-variable box on 22 x 22 or 8 x 8 x 8; a sixth of the
/// default budget.
pub const DEFAULT_SCREEN_POINTS: usize = 512;

/// Cells of the uniform pass (every `total / UNIFORM_FITS`-th cell fitted whatever its
/// `T(p)`): 128 spaced cells enter every feasible region wider than 2.8 degrees of a circle's
/// slot angle (the paper's optimum lies in a band of about 11 degrees), at most three
/// evaluations each.
pub const UNIFORM_FITS: usize = 128;

/// Share of the budget after which the uniform pass stops (with five vehicles whose lengths
/// jump over their windows its 128 fits can cost more than a fifth of the hybrid's default
/// budget, which is all the hybrid gives the placement search).
pub const UNIFORM_SHARE: f64 = 0.3;

/// Share of the budget after which best first stops, leaving the rest to the branch and
/// bound and the polish.
pub const BEST_FIRST_SHARE: f64 = 0.6;

/// Share of the budget after which the face pass (after best first) stops. On the paper's
/// circle -> triangle case the optimum lies on the upper edge of the leader's box (y = 800 m),
/// at the end of a feasible band too thin for the grid's cells: with the face pass's
/// candidates among its seeds the hybrid reached it (42.19-42.36 s) with every one of eight
/// seed draws, where it had stopped 5.2 % above in six.
pub const FACE_SHARE: f64 = 0.7;

/// Default number of distinct starts of the final compass search.
pub const DEFAULT_POLISH_STARTS: usize = 3;

/// The branch and bound stops once every cell's bound is within this fraction of the best
/// plan: 1e-4 of a 60 s forming time is 6 ms, a few of the objective's 1 ms steps.
pub const BOUND_TOLERANCE: f64 = 1e-4;

/// Share of the budget after which the branch and bound stops, so that the polish keeps the
/// rest: the polish of three starts takes a few hundred evaluations.
pub const BRANCH_SHARE: f64 = 0.85;

/// The compass search stops when its step falls below this fraction of a variable's range:
/// 1e-6 of a full turn moves a slot on a 200 m circle by about a millimetre.
pub const STEP_TOLERANCE: f64 = 1e-6;

/// Factor on the estimated slope of `T(p)` in the heuristic bound: the 95th percentile of
/// the slopes between grid neighbours, doubled, covers the steeper pieces between them that
/// the grid sees only in part; where `T(p)` jumps (a Dubins path gaining a loop) no slope
/// covers it, which is why that bound is only called heuristic.
pub const SLOPE_SAFETY: f64 = 2.0;

/// Settings of the placement search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlacementSearch {
    /// Placements screened by their earliest forming time (grid cells in total).
    pub screen_points: usize,
    /// Distinct starts of the final compass search.
    pub polish_starts: usize,
    /// Evaluations of the per-vehicle repair per vehicle, for each placement whose common
    /// aims all fail (0: no repair).
    pub repair_evaluations: usize,
}

impl Default for PlacementSearch {
    fn default() -> Self {
        PlacementSearch {
            screen_points: DEFAULT_SCREEN_POINTS,
            polish_starts: DEFAULT_POLISH_STARTS,
            repair_evaluations: DEFAULT_REPAIR_EVALUATIONS,
        }
    }
}

/// One cell of the placement box, in unit coordinates (`[0, 1]` per free variable).
#[derive(Debug, Clone)]
struct Cell {
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// `T(p)` at the centre.
    earliest_s: f64,
    /// Whether the centre's fit was feasible (`None`: not fitted, its `T(p)` could not beat
    /// the best plan).
    feasible: Option<bool>,
}

impl Cell {
    fn centre(&self) -> Vec<f64> {
        self.lo.iter().zip(&self.hi).map(|(a, b)| 0.5 * (a + b)).collect()
    }
}

/// A cell in the queue of the branch and bound, lowest bound first.
#[derive(Debug, PartialEq)]
struct Queued {
    /// 0 for a cell whose centre is feasible or not fitted, 1 for an infeasible centre: those
    /// are refined after all others.
    rank: u8,
    bound_s: f64,
    cell: usize,
}

impl Eq for Queued {}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        // BinaryHeap pops the largest: reverse, and the lower index first among equals.
        other
            .rank
            .cmp(&self.rank)
            .then(other.bound_s.total_cmp(&self.bound_s))
            .then(other.cell.cmp(&self.cell))
    }
}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// An order-preserving integer key of a float (for the ordered map of 1-D cells).
fn ordered_key(x: f64) -> i64 {
    let b = x.to_bits() as i64;
    if b < 0 {
        b ^ i64::MAX
    } else {
        b
    }
}

/// How each cell's lower bound is formed.
enum Slack {
    /// One variable with a proven drift ([`EarliestDrift`]): `speed` in seconds per unit
    /// coordinate, `forward` the sign of the forward direction.
    Drift {
        speed: f64,
        forward: f64,
        periodic: bool,
    },
    /// Estimated slopes per unit coordinate, seconds.
    Slopes(Vec<f64>),
}

/// Where the search is.
#[derive(Debug)]
enum Phase {
    /// The screening grid is next.
    Screen,
    /// The uniform pass is next (the screened arrivals of each grid cell, by index).
    Uniform(Vec<Option<EarliestArrivals>>),
    /// Best first is next.
    BestFirst(Vec<Option<EarliestArrivals>>),
    /// The branch and bound: its queue of cells.
    Branch(BinaryHeap<Queued>),
    /// The polish: the starts left (unit point, fitness, cell width) and the current one
    /// (unit point, fitness, steps).
    Polish {
        starts: VecDeque<(Vec<f64>, Fitness, Vec<f64>)>,
        current: Option<(Vec<f64>, Fitness, Vec<f64>)>,
    },
    /// Nothing left to do.
    Finished,
}

/// The state of one run of the placement search (the executor's [`Solver::State`]).
#[derive(Debug)]
pub struct Search {
    /// Free placement variables.
    k: usize,
    /// Grid cells per variable of the screening.
    m: usize,
    /// The evaluation cap of the run.
    cap: usize,
    /// The best candidate found (decision vector, fitness).
    best: Option<(Vec<f64>, Fitness)>,
    cells: Vec<Cell>,
    /// 1-D only: cell index by the key of its lower end.
    by_lo: BTreeMap<i64, usize>,
    /// `T(p)` of each grid cell's centre, by grid index.
    grid_earliest: Vec<f64>,
    /// The fitted grid cells and their best fitness (polish candidates).
    fitted: Vec<(usize, Fitness)>,
    /// Every candidate fitted and evaluated (decision vector, fitness): the seeds of the
    /// hybrid ([`Search::seeds`]).
    evaluated: Vec<(Vec<f64>, Fitness)>,
    /// How cell bounds are formed, once the screening is done.
    slack: Option<Slack>,
    /// Whether the bound is proven.
    kind: BoundKind,
    /// The budget is spent (a query or an evaluation was refused).
    exhausted: bool,
    /// Evaluations of the repair per placement.
    repair_cap: usize,
    phase: Phase,
}

impl std::fmt::Debug for Slack {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Slack::Drift { speed, .. } => write!(f, "Drift({speed})"),
            Slack::Slopes(s) => write!(f, "Slopes({s:?})"),
        }
    }
}

/// What one iteration works with: the counted placement view and objective of the run.
struct Ctx<'r> {
    fit: &'r dyn PlacementFit,
    run: &'r Run<'r>,
    space: &'r SearchSpace,
}

impl Search {
    /// The placement (free variables) at unit coordinates `u`.
    fn placement(&self, cx: &Ctx<'_>, u: &[f64]) -> Vec<f64> {
        let mut p: Vec<f64> = (0..self.k)
            .map(|j| {
                let (lo, hi) = (cx.space.lower[j], cx.space.upper[j]);
                lo + (hi - lo) * u[j]
            })
            .collect();
        // Only the placement's own variables: project through a full-length copy.
        let mut full = cx.space.lower.clone();
        full[..self.k].copy_from_slice(&p);
        cx.space.project(&mut full);
        p.copy_from_slice(&full[..self.k]);
        p
    }

    /// The best candidate found so far, feasible or not (by the planner's feasibility rules:
    /// the least violation first), with its fitness.
    pub fn best(&self) -> Option<&(Vec<f64>, Fitness)> {
        self.best.as_ref()
    }

    /// The forming time of the best feasible plan found so far, seconds.
    pub fn best_feasible_s(&self) -> Option<f64> {
        self.best
            .as_ref()
            .filter(|(_, f)| f.is_feasible())
            .map(|(_, f)| f.value)
    }

    /// The lowest earliest forming time `T(p)` of the screening grid's centres, seconds
    /// (`None` before the screening, or when no centre has a finite one): close to the
    /// lowest over the box, not a bound of it.
    pub fn lowest_screened_s(&self) -> Option<f64> {
        let t = self
            .grid_earliest
            .iter()
            .copied()
            .filter(|t| t.is_finite())
            .fold(f64::INFINITY, f64::min);
        t.is_finite().then_some(t)
    }

    /// Whether a placement of earliest forming time `t` could still beat the best plan
    /// (rounded to the objective's resolution it is no later).
    fn could_beat(&self, t: f64) -> bool {
        t.is_finite()
            && self
                .best_feasible_s()
                .is_none_or(|b| t <= b + 0.5 * T_TIE_RESOLUTION_S)
    }

    /// Whether the search's own cap is reached (it may be a share of a larger run, as in the
    /// hybrid, whose run would refuse only at its own cap): the search is then exhausted.
    fn over_cap(&mut self, cx: &Ctx<'_>) -> bool {
        if cx.run.evaluations() >= self.cap {
            self.exhausted = true;
        }
        self.exhausted
    }

    fn earliest(&mut self, cx: &Ctx<'_>, u: &[f64]) -> Option<EarliestArrivals> {
        if self.over_cap(cx) {
            return None;
        }
        let p = self.placement(cx, u);
        let e = cx.fit.earliest(&p);
        if e.is_none() {
            self.exhausted = true;
        }
        e
    }

    /// Fits and checks the placement at `u` (its earliest arrivals `e`), trying `attempts`
    /// until one is feasible; returns the best fitness found for it when it beats `bound`
    /// (`None`: not better, or the budget is spent). The run's best is updated.
    fn solve(
        &mut self,
        cx: &Ctx<'_>,
        u: &[f64],
        e: &EarliestArrivals,
        bound: Option<Fitness>,
        attempts: &[Attempt],
        repair: bool,
    ) -> Option<Fitness> {
        if !self.could_beat(e.latest_s)
            || bound.is_some_and(|b| b.is_feasible() && e.latest_s > b.value + 0.5 * T_TIE_RESOLUTION_S)
        {
            return None;
        }
        let p = self.placement(cx, u);
        let mut found: Option<Fitness> = None;
        // The attempt of the least violation, where the repair starts.
        let mut start: Option<Attempt> = None;
        let mut repaired = false;
        let mut elongated = false;
        for attempt in attempts {
            if !attempt.elongate && repair && !repaired && self.repair_cap > 0 {
                // Every aim at the earliest T failed: the repair at that T, before any later.
                repaired = true;
                if let (Some(f), Some(a)) = (found, start) {
                    if !f.is_feasible() {
                        let r = self.repair(cx, &p, e, a, f, bound);
                        if r.is_feasible() {
                            return Some(r);
                        }
                        found = Some(r);
                    }
                }
            }
            if attempt.repeats(elongated) {
                continue;
            }
            let aim = attempt.aim(e);
            if !self.could_beat(aim.not_before_s) || self.over_cap(cx) {
                break;
            }
            let Some(fitted) = cx.fit.fit(&p, e, aim) else {
                self.exhausted = true;
                break;
            };
            elongated |= fitted.elongated;
            let Some(x) = fitted.x else {
                // A vehicle cannot arrive as late as this T on any radius: nor any later.
                break;
            };
            let against = match (found, bound) {
                (Some(f), Some(b)) => Some(if f.better_than(&b) { f } else { b }),
                (f, b) => f.or(b),
            };
            let Some(outcome) = cx.run.evaluate_against(&x, against.as_ref()) else {
                self.exhausted = true;
                break;
            };
            let Some(f) = outcome else { continue };
            self.record(x, f);
            if found.is_none_or(|g| f.better_than(&g)) {
                start = Some(*attempt);
            }
            found = Some(f);
            if f.is_feasible() {
                break;
            }
        }
        found
    }

    /// Keeps an evaluated candidate: among the hybrid's seeds, and as the run's best when it is.
    fn record(&mut self, x: Vec<f64>, f: Fitness) {
        self.evaluated.push((x.clone(), f));
        if self.best.as_ref().is_none_or(|(_, b)| f.better_than(b)) {
            self.best = Some((x, f));
        }
    }

    /// The repair of a placement whose common aims at the earliest T all fail (module docs): a
    /// coordinate search over one window fraction per vehicle ([`FitAim::vehicle_fractions`])
    /// at the T of the attempt `from_attempt` of the least violation, from its fraction (the
    /// latest vehicle at 1) and its fitness `from`, lowering the violation until the candidate
    /// is feasible, with at most `repair_cap` evaluations; returns the best fitness it reached
    /// (`from` when nothing lowered it). Each vehicle first tries the ends and the middle of its
    /// window ([`REPAIR_LEVELS`]), then ever finer steps.
    fn repair(
        &mut self,
        cx: &Ctx<'_>,
        p: &[f64],
        e: &EarliestArrivals,
        from_attempt: Attempt,
        from: Fitness,
        bound: Option<Fitness>,
    ) -> Fitness {
        let start_aim = from_attempt.aim(e);
        let (not_before_s, fraction) = (start_aim.not_before_s, start_aim.window_fraction);
        let n = e.windows_s.len();
        let critical = (0..n)
            .max_by(|&a, &b| e.windows_s[a][0].total_cmp(&e.windows_s[b][0]))
            .unwrap_or(0);
        let mut f: Vec<f64> = (0..n)
            .map(|i| if i == critical { 1.0 } else { fraction })
            .collect();
        let mut current = from;
        let mut spent = 0;
        for level in REPAIR_LEVELS {
            loop {
                let mut improved = false;
                for i in 0..n {
                    let tries: Vec<f64> = match level {
                        None => vec![0.0, 0.5, 1.0],
                        Some(step) => vec![f[i] + step, f[i] - step],
                    };
                    for value in tries {
                        let value = value.clamp(0.0, 1.0);
                        if (value - f[i]).abs() < 1e-9 {
                            continue;
                        }
                        if spent >= self.repair_cap || !self.could_beat(not_before_s) || self.over_cap(cx) {
                            return current;
                        }
                        let mut g = f.clone();
                        g[i] = value;
                        let aim = FitAim {
                            not_before_s,
                            window_fraction: fraction,
                            vehicle_fractions: Some(&g),
                            tolerance: REPAIR_TOLERANCE,
                            elongate: start_aim.elongate,
                            near_radii_m: None,
                            loiter: false,
                        };
                        let Some(fitted) = cx.fit.fit(p, e, aim) else {
                            self.exhausted = true;
                            return current;
                        };
                        let Some(x) = fitted.x else { continue };
                        let against = match bound {
                            Some(b) if b.better_than(&current) => b,
                            _ => current,
                        };
                        spent += 1;
                        let Some(outcome) = cx.run.evaluate_against(&x, Some(&against)) else {
                            self.exhausted = true;
                            return current;
                        };
                        let Some(fq) = outcome else { continue };
                        self.record(x, fq);
                        if fq.better_than(&current) {
                            (current, f) = (fq, g);
                            improved = true;
                            if current.is_feasible() {
                                return current;
                            }
                        }
                    }
                }
                if !improved || level.is_none() {
                    break;
                }
            }
        }
        current
    }

    /// The lower bound of `T` over cell `c` ([`Slack`]).
    fn cell_bound(&self, c: usize, slack: &Slack) -> f64 {
        let cell = &self.cells[c];
        match slack {
            Slack::Drift {
                speed,
                forward,
                periodic,
            } => {
                let centre = 0.5 * (cell.lo[0] + cell.hi[0]);
                let half = 0.5 * (cell.hi[0] - cell.lo[0]);
                // The half behind the centre, from the centre.
                let behind = cell.earliest_s - speed * half;
                // The half ahead, from the next centre ahead.
                let ahead =
                    self.neighbour_ahead(c, *forward, *periodic)
                        .map_or(f64::NEG_INFINITY, |(n, shift)| {
                            let other = &self.cells[n];
                            let other_centre = 0.5 * (other.lo[0] + other.hi[0]) + shift;
                            other.earliest_s - speed * (other_centre - centre).abs()
                        });
                behind.min(ahead)
            }
            Slack::Slopes(slopes) => {
                let slack_s: f64 = (0..self.k)
                    .map(|j| slopes[j] * 0.5 * (cell.hi[j] - cell.lo[j]))
                    .sum();
                cell.earliest_s - slack_s
            }
        }
    }

    /// The 1-D cell next to `c` in the forward direction, with the shift of its coordinate
    /// across the wrap.
    fn neighbour_ahead(&self, c: usize, forward: f64, periodic: bool) -> Option<(usize, f64)> {
        let cell = &self.cells[c];
        if forward > 0.0 {
            match self.by_lo.range(ordered_key(cell.hi[0])..).next() {
                Some((_, &n)) if (self.cells[n].lo[0] - cell.hi[0]).abs() < 1e-12 => Some((n, 0.0)),
                _ if periodic => self.by_lo.values().next().map(|&n| (n, 1.0)),
                _ => None,
            }
        } else {
            match self.by_lo.range(..ordered_key(cell.lo[0])).next_back() {
                Some((_, &n)) => Some((n, 0.0)),
                None if periodic => self.by_lo.values().next_back().map(|&n| (n, -1.0)),
                None => None,
            }
        }
    }

    fn push_cell(&mut self, cell: Cell) -> usize {
        let idx = self.cells.len();
        if self.k == 1 {
            self.by_lo.insert(ordered_key(cell.lo[0]), idx);
        }
        self.cells.push(cell);
        idx
    }

    /// The branch-and-bound rank of cell `c` (infeasible centres last).
    fn rank(&self, c: usize) -> u8 {
        u8::from(self.cells[c].feasible == Some(false))
    }

    fn queued(&self, c: usize, slack: &Slack) -> Queued {
        Queued {
            rank: self.rank(c),
            bound_s: self.cell_bound(c, slack),
            cell: c,
        }
    }

    /// Up to `count` of the best feasible candidates evaluated, best first, whose placements
    /// lie more than one screening cell apart (`unit` maps a decision vector's placement to unit
    /// coordinates): distinct basins for the swarm of the hybrid.
    pub fn seeds(&self, count: usize, space: &SearchSpace) -> Vec<Vec<f64>> {
        let k = self.k;
        let unit = |x: &[f64]| -> Vec<f64> {
            (0..k)
                .map(|j| {
                    let (lo, hi) = (space.lower[j], space.upper[j]);
                    if hi > lo {
                        (x[j] - lo) / (hi - lo)
                    } else {
                        0.5
                    }
                })
                .collect()
        };
        let mut order: Vec<&(Vec<f64>, Fitness)> =
            self.evaluated.iter().filter(|(_, f)| f.is_feasible()).collect();
        order.sort_by(|a, b| a.1.compare(&b.1));
        let spacing = 1.0 / self.m.max(1) as f64;
        let mut chosen: Vec<(Vec<f64>, Vec<f64>)> = vec![];
        for (x, _) in order {
            if chosen.len() >= count {
                break;
            }
            let u = unit(x);
            let distinct = chosen.iter().all(|(_, c)| {
                (0..k).any(|j| {
                    let mut d = (u[j] - c[j]).abs();
                    if space.periodic[j] {
                        d = d.min(1.0 - d);
                    }
                    d > spacing
                })
            });
            if distinct || (k == 0 && chosen.is_empty()) {
                chosen.push((x.clone(), u));
            }
        }
        chosen.into_iter().map(|(x, _)| x).collect()
    }

    /// The lower bound over the whole box: the lowest cell bound, refreshed (`None` before
    /// the screening is done).
    fn bound(&self) -> Option<(f64, BoundKind)> {
        let slack = self.slack.as_ref()?;
        let b = (0..self.cells.len())
            .map(|c| self.cell_bound(c, slack))
            .fold(f64::INFINITY, f64::min);
        Some((b, self.kind))
    }
}

/// The evaluation cap of `budget` for the placement-level searches (this one and
/// [`crate::swarm_search`]): `Budget::Iterations(q)` counts as the PSO's `30 (q + 1)`
/// evaluations, so the searches are comparable with it under the planner's default budget.
pub(crate) fn evaluation_cap(budget: Budget) -> usize {
    match budget {
        Budget::Evaluations(e) => e,
        Budget::Iterations(q) => DEFAULT_PARTICLES.saturating_mul(q.saturating_add(1)),
    }
}

/// The run's objective seen as a placement and one radius per vehicle, for the optimiser
/// named `optimizer` (its typetag name, quoted in the error).
///
/// # Errors
/// [`CoreError`] naming `optimizer.type` when the objective has no placement view (not the
/// planner's), or `search_space` when the run's dimension is not the placement's plus one per
/// vehicle.
pub(crate) fn placement_view<'r>(
    run: &'r Run<'_>,
    optimizer: &str,
) -> Result<&'r dyn PlacementFit, CoreError> {
    let Some(fit) = run.objective().placement_fit() else {
        return Err(CoreError::invalid(
            "optimizer.type",
            optimizer,
            "needs an objective over a placement and one radius per vehicle (the planner's)",
        ));
    };
    let (k, n) = (fit.placement_dimension(), fit.vehicle_count());
    if run.dimension() != k + n {
        return Err(CoreError::Dimension {
            field: "search_space".into(),
            expected: k + n,
            got: run.dimension(),
        });
    }
    Ok(fit)
}

impl PlacementSearch {
    fn check(&self) -> Result<(), CoreError> {
        limits::check_count("optimizer.screen_points", self.screen_points, 1, MAX_EVALUATIONS)?;
        limits::check_count("optimizer.polish_starts", self.polish_starts, 0, MAX_EVALUATIONS)?;
        limits::check_count(
            "optimizer.repair_evaluations",
            self.repair_evaluations,
            0,
            MAX_EVALUATIONS,
        )?;
        Ok(())
    }

    /// The evaluation cap of `budget` (module docs).
    fn cap(budget: Budget) -> usize {
        evaluation_cap(budget)
    }

    /// The starting state of a search that takes `cap` evaluations (its phases' shares are
    /// of `cap`): [`Solver::init`] with the budget's cap, or a share of a larger run (the
    /// hybrid of [`crate::hybrid`]).
    ///
    /// # Errors
    /// [`CoreError`] naming a bad setting, an objective without a placement view
    /// (`optimizer.type`), or a space of the wrong dimension.
    pub fn init_with_cap(&self, run: &Run<'_>, cap: usize) -> Result<Search, CoreError> {
        self.check()?;
        let fit = placement_view(run, NAME)?;
        let k = fit.placement_dimension();
        Ok(Search {
            k,
            m: 1,
            cap,
            best: None,
            cells: vec![],
            by_lo: BTreeMap::new(),
            grid_earliest: vec![],
            fitted: vec![],
            evaluated: vec![],
            slack: None,
            kind: BoundKind::Heuristic,
            exhausted: false,
            repair_cap: self.repair_evaluations.saturating_mul(fit.vehicle_count()),
            phase: Phase::Screen,
        })
    }

    /// The screening grid (phase 1).
    fn screen(&self, cx: &Ctx<'_>, s: &mut Search) -> Vec<Option<EarliestArrivals>> {
        let k = s.k;
        let limit = self.screen_points.min(s.cap.max(1)).max(1);
        let mut m = (limit as f64).powf(1.0 / k as f64).floor().max(1.0) as usize;
        while m > 1 && m.checked_pow(k as u32).is_none_or(|p| p > limit) {
            m -= 1;
        }
        s.m = m;
        let total = m.pow(k as u32);
        let mut earliest_of: Vec<Option<EarliestArrivals>> = Vec::with_capacity(total);
        for g in 0..total {
            let mut rest = g;
            let (mut lo, mut hi) = (vec![0.0; k], vec![0.0; k]);
            for j in 0..k {
                let idx = rest % m;
                rest /= m;
                lo[j] = idx as f64 / m as f64;
                hi[j] = (idx + 1) as f64 / m as f64;
            }
            let mut cell = Cell {
                lo,
                hi,
                earliest_s: f64::INFINITY,
                feasible: None,
            };
            let e = s.earliest(cx, &cell.centre());
            let t = e.as_ref().map_or(f64::INFINITY, |e| e.latest_s);
            s.grid_earliest.push(t);
            cell.earliest_s = t;
            s.push_cell(cell);
            earliest_of.push(e);
            if s.exhausted {
                break;
            }
        }
        earliest_of
    }

    /// The uniform pass (phase 2a): every s-th cell's centre fitted whatever its T(p), so
    /// that each feasible region wider than s cells is entered (the low T(p) of a region can
    /// be all infeasible, and best first alone would spend the budget there). For one
    /// placement variable the centres go in van der Corput order (the bit-reversed index of
    /// each: the range's two halves, then quarters, ...), so that a pass cut short at
    /// [`UNIFORM_SHARE`] of the budget (the fits of many vehicles whose lengths jump over
    /// their windows cost many queries) is still spread over the whole range. For more they
    /// keep the grid's order, which did better on the wide bench population than the
    /// bit-reversed order of the flat index (78 against 87 of 1,472 runs more than 2 % above
    /// the reference over eight seed draws; why is not established).
    fn uniform(&self, cx: &Ctx<'_>, s: &mut Search, earliest_of: &mut [Option<EarliestArrivals>]) {
        let stride = (s.grid_earliest.len() / UNIFORM_FITS).max(1);
        let mut order: Vec<usize> = (0..earliest_of.len()).step_by(stride).collect();
        if s.k == 1 {
            order.sort_by_key(|&g| ((g / stride) as u64).reverse_bits());
        }
        let uniform_cap = (s.cap as f64 * UNIFORM_SHARE) as usize;
        for g in order {
            if s.exhausted || cx.run.evaluations() >= uniform_cap {
                break;
            }
            let Some(e) = earliest_of[g].take() else { continue };
            let u = s.cells[g].centre();
            let f = s.solve(cx, &u, &e, None, &SCREEN_ATTEMPTS, false);
            s.cells[g].feasible = Some(f.is_some_and(|f| f.is_feasible()));
            if let Some(f) = f {
                s.fitted.push((g, f));
            }
        }
    }

    /// Best first (phase 2b): centres in increasing T(p), while they could beat the best plan;
    /// first the grid's local minima of T(p) ([`grid_local_minima`]), then the other centres.
    /// Centres next to a low minimum have nearly its T(p) and often its separation failures:
    /// taken in plain T(p) order they can spend the whole share in the basin of one
    /// infeasible minimum before the next basin is entered.
    fn best_first(&self, cx: &Ctx<'_>, s: &mut Search, earliest_of: &mut [Option<EarliestArrivals>]) {
        let by_earliest =
            |a: &usize, b: &usize| s.grid_earliest[*a].total_cmp(&s.grid_earliest[*b]).then(a.cmp(b));
        let minimum = grid_local_minima(&s.grid_earliest, s.m, s.k, &cx.space.periodic);
        let (mut minima, mut rest): (Vec<usize>, Vec<usize>) =
            (0..earliest_of.len()).partition(|&g| minimum[g]);
        minima.sort_by(by_earliest);
        rest.sort_by(by_earliest);
        let best_first_cap = (s.cap as f64 * BEST_FIRST_SHARE) as usize;
        for tier in [minima, rest] {
            for g in tier {
                if s.exhausted || cx.run.evaluations() >= best_first_cap {
                    return;
                }
                let Some(e) = earliest_of[g].take() else { continue };
                if !s.could_beat(e.latest_s) {
                    // Sorted: no later centre of this tier can beat the best plan either.
                    break;
                }
                let u = s.cells[g].centre();
                let f = s.solve(cx, &u, &e, None, &ATTEMPTS, true);
                s.cells[g].feasible = Some(f.is_some_and(|f| f.is_feasible()));
                if let Some(f) = f {
                    s.fitted.push((g, f));
                }
            }
        }
    }

    /// The face pass (phase 2c): the centres of the grid's outermost cells moved onto the
    /// box's faces (each bounded, non-periodic placement variable at its lower and its upper
    /// end), screened by `T(p)` and fitted in increasing `T(p)` while they could beat the best
    /// plan, to [`FACE_SHARE`] of the budget. The box is the user's range of the placement, and
    /// where the unconstrained optimum lies beyond it the optimum is on a face, which no cell
    /// centre reaches and a feasible band thinner than the cells hides from the branch and
    /// bound. The points join the candidates (the hybrid's seeds, the polish's best start),
    /// not the cells.
    fn faces(&self, cx: &Ctx<'_>, s: &mut Search) {
        let (k, m) = (s.k, s.m);
        let face_cap = (s.cap as f64 * FACE_SHARE) as usize;
        let mut points: Vec<(f64, Vec<f64>, EarliestArrivals)> = vec![];
        for j in 0..k {
            if cx.space.periodic[j] || cx.space.upper[j] <= cx.space.lower[j] {
                continue;
            }
            let stride = m.pow(j as u32);
            for (side, index) in [(0.0, 0), (1.0, m - 1)] {
                // The cells whose index along variable j is `index` (the grid's flat index
                // holds variable j's at stride m^j).
                for g in (0..s.grid_earliest.len()).filter(|g| (g / stride) % m == index) {
                    let mut u = s.cells[g].centre();
                    u[j] = side;
                    if let Some(e) = s.earliest(cx, &u) {
                        points.push((e.latest_s, u, e));
                    }
                    if s.exhausted {
                        return;
                    }
                }
            }
        }
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (t, u, e) in points {
            if s.exhausted || cx.run.evaluations() >= face_cap || !s.could_beat(t) {
                return;
            }
            s.solve(cx, &u, &e, None, &ATTEMPTS, true);
        }
    }

    /// The slack of the cell bounds once the screening grid covers the box: proven with a
    /// drift, else estimated slopes.
    fn set_slack(&self, cx: &Ctx<'_>, s: &mut Search) {
        let k = s.k;
        if s.cells.len() < s.m.pow(k as u32) {
            // The budget ended the screening: no bound over the unscreened part.
            return;
        }
        let drift: Option<EarliestDrift> = cx.fit.drift().filter(|d| k == 1 && d.variable == 0);
        let slack = match drift {
            Some(d) => Slack::Drift {
                speed: d.seconds_per_unit * (cx.space.upper[0] - cx.space.lower[0]),
                forward: d.forward_sign,
                periodic: cx.space.periodic[0],
            },
            None => Slack::Slopes(grid_slopes(&s.grid_earliest, s.m, k)),
        };
        s.kind = if drift.is_some() {
            BoundKind::Proven
        } else {
            BoundKind::Heuristic
        };
        s.slack = Some(slack);
    }

    /// The queue of the branch and bound (empty without a slack).
    fn start_branch(&self, s: &Search) -> BinaryHeap<Queued> {
        match &s.slack {
            Some(slack) => (0..s.cells.len()).map(|c| s.queued(c, slack)).collect(),
            None => BinaryHeap::new(),
        }
    }

    /// One trisection of the branch and bound (phase 3); `false` when the phase is over.
    fn branch_step(&self, cx: &Ctx<'_>, s: &mut Search, queue: &mut BinaryHeap<Queued>) -> bool {
        let k = s.k;
        let Some(slack) = s.slack.take() else {
            return false;
        };
        let branch_cap = (s.cap as f64 * BRANCH_SHARE) as usize;
        let mut progressed = false;
        while let Some(top) = queue.pop() {
            if s.exhausted || cx.run.evaluations() >= branch_cap {
                queue.push(top);
                break;
            }
            // Bounds only tighten as neighbours split: a stale one is refreshed first.
            let fresh = s.cell_bound(top.cell, &slack);
            if fresh > top.bound_s + 1e-12 {
                queue.push(Queued {
                    bound_s: fresh,
                    ..top
                });
                continue;
            }
            let target = s.best_feasible_s();
            if target.is_some_and(|b| fresh >= b * (1.0 - BOUND_TOLERANCE)) || !fresh.is_finite() {
                queue.push(top);
                break;
            }
            // Trisect along the longest side (DIRECT): the centre stays, two new centres.
            let c = top.cell;
            let j = (0..k)
                .max_by(|&a, &b| {
                    let cell = &s.cells[c];
                    (cell.hi[a] - cell.lo[a])
                        .total_cmp(&(cell.hi[b] - cell.lo[b]))
                        .then(b.cmp(&a))
                })
                .unwrap_or(0);
            let (lo_j, hi_j) = (s.cells[c].lo[j], s.cells[c].hi[j]);
            let third = (hi_j - lo_j) / 3.0;
            if third <= f64::EPSILON {
                continue;
            }
            let mut new_cells = vec![];
            for (a, b) in [(lo_j, lo_j + third), (hi_j - third, hi_j)] {
                let mut cell = s.cells[c].clone();
                cell.lo[j] = a;
                cell.hi[j] = b;
                let u = cell.centre();
                let Some(e) = s.earliest(cx, &u) else {
                    break;
                };
                cell.earliest_s = e.latest_s;
                if s.could_beat(e.latest_s) {
                    let f = s.solve(cx, &u, &e, None, &ATTEMPTS, true);
                    cell.feasible = Some(f.is_some_and(|f| f.is_feasible()));
                }
                new_cells.push(cell);
            }
            if new_cells.len() < 2 {
                queue.push(top);
                break;
            }
            if k == 1 {
                s.by_lo.remove(&ordered_key(lo_j));
            }
            s.cells[c].lo[j] = lo_j + third;
            s.cells[c].hi[j] = hi_j - third;
            if k == 1 {
                s.by_lo.insert(ordered_key(lo_j + third), c);
            }
            let mut touched = vec![c];
            for cell in new_cells {
                touched.push(s.push_cell(cell));
            }
            for t in touched {
                queue.push(s.queued(t, &slack));
            }
            progressed = true;
            break;
        }
        s.slack = Some(slack);
        progressed
    }

    /// The starts of the polish: the best point, then the best distinct fitted cells.
    fn polish_starts(&self, cx: &Ctx<'_>, s: &mut Search) -> VecDeque<(Vec<f64>, Fitness, Vec<f64>)> {
        let (k, m) = (s.k, s.m);
        let mut starts: VecDeque<(Vec<f64>, Fitness, Vec<f64>)> = VecDeque::new();
        if let Some((x, f)) = &s.best {
            // The best point itself, whichever phase found it.
            let u: Vec<f64> = (0..k)
                .map(|j| {
                    let (lo, hi) = (cx.space.lower[j], cx.space.upper[j]);
                    if hi > lo {
                        ((x[j] - lo) / (hi - lo)).clamp(0.0, 1.0)
                    } else {
                        0.5
                    }
                })
                .collect();
            starts.push_back((u, *f, vec![1.0 / m as f64; k]));
        }
        let mut candidates = std::mem::take(&mut s.fitted);
        candidates.sort_by(|a, b| a.1.compare(&b.1).then(a.0.cmp(&b.0)));
        for (g, f) in candidates {
            if starts.len() >= self.polish_starts {
                break;
            }
            let cell = &s.cells[g];
            let u = cell.centre();
            let distinct = starts.iter().all(|(st, _, _)| {
                (0..k).any(|j| {
                    let mut d = (u[j] - st[j]).abs();
                    if cx.space.periodic[j] {
                        d = d.min(1.0 - d);
                    }
                    d > 2.0 / m as f64
                })
            });
            if distinct {
                let width: Vec<f64> = (0..k).map(|j| cell.hi[j] - cell.lo[j]).collect();
                starts.push_back((u, f, width));
            }
        }
        starts.truncate(self.polish_starts);
        starts
    }

    /// One sweep of the compass search of the fitted T from `(u, f)` with `step` (phase 4);
    /// `false` when this start is done.
    fn polish_step(&self, cx: &Ctx<'_>, s: &mut Search, current: &mut (Vec<f64>, Fitness, Vec<f64>)) -> bool {
        let k = s.k;
        let (u, f, step) = current;
        if !(0..k).any(|j| step[j] > STEP_TOLERANCE) || s.exhausted {
            return false;
        }
        let mut improved = false;
        for j in 0..k {
            for sign in [1.0, -1.0] {
                let mut q = u.clone();
                q[j] += sign * step[j];
                if cx.space.periodic[j] {
                    q[j] = q[j].rem_euclid(1.0);
                } else {
                    q[j] = q[j].clamp(0.0, 1.0);
                }
                let Some(e) = s.earliest(cx, &q) else { return false };
                if let Some(fq) = s.solve(cx, &q, &e, Some(*f), &ATTEMPTS, true) {
                    if fq.better_than(f) {
                        (*u, *f) = (q, fq);
                        improved = true;
                    }
                }
                if s.exhausted {
                    return false;
                }
            }
        }
        if !improved {
            step.iter_mut().for_each(|x| *x *= 0.5);
        }
        true
    }
}

#[typetag::serde(name = "placement")]
impl Optimizer for PlacementSearch {}

impl Solver for PlacementSearch {
    type State = Search;

    fn name(&self) -> String {
        NAME.into()
    }

    /// `Budget::Iterations(q)` is a budget of `30 (q + 1)` evaluations (module docs).
    fn evaluation_cap(&self, budget: Budget) -> Option<usize> {
        Some(Self::cap(budget))
    }

    /// The search ends itself (its phases are its iterations).
    fn iteration_limit(&self, _budget: Budget) -> Option<usize> {
        None
    }

    fn validate(&self, budget: Budget) -> Result<(), CoreError> {
        budget.validate()?;
        self.check()
    }

    fn init(&self, run: &Run<'_>) -> Result<Search, CoreError> {
        self.init_with_cap(run, Self::cap(run.budget()))
    }

    fn next_iter(&self, run: &Run<'_>, s: &mut Search) -> Result<Step, CoreError> {
        let Some(fit) = run.objective().placement_fit() else {
            return Ok(Step::Done);
        };
        let cx = Ctx {
            fit,
            run,
            space: run.space(),
        };
        if s.k == 0 {
            // Nothing to search: the one placement.
            if matches!(s.phase, Phase::Finished) {
                return Ok(Step::Done);
            }
            if let Some(e) = s.earliest(&cx, &[]) {
                s.solve(&cx, &[], &e, None, &ATTEMPTS, true);
                if fit.earliest_is_bound() {
                    s.cells.push(Cell {
                        lo: vec![],
                        hi: vec![],
                        earliest_s: e.latest_s,
                        feasible: None,
                    });
                    s.slack = Some(Slack::Slopes(vec![]));
                    s.kind = BoundKind::Proven;
                }
            }
            s.phase = Phase::Finished;
            return Ok(Step::Continue);
        }
        let phase = std::mem::replace(&mut s.phase, Phase::Finished);
        s.phase = match phase {
            Phase::Screen => {
                let earliest_of = self.screen(&cx, s);
                self.set_slack(&cx, s);
                Phase::Uniform(earliest_of)
            }
            Phase::Uniform(mut earliest_of) => {
                self.uniform(&cx, s, &mut earliest_of);
                Phase::BestFirst(earliest_of)
            }
            Phase::BestFirst(mut earliest_of) => {
                self.best_first(&cx, s, &mut earliest_of);
                drop(earliest_of);
                self.faces(&cx, s);
                Phase::Branch(self.start_branch(s))
            }
            Phase::Branch(mut queue) => {
                if self.branch_step(&cx, s, &mut queue) {
                    Phase::Branch(queue)
                } else {
                    Phase::Polish {
                        starts: self.polish_starts(&cx, s),
                        current: None,
                    }
                }
            }
            Phase::Polish {
                mut starts,
                mut current,
            } => {
                if s.exhausted {
                    return Ok(Step::Done);
                }
                let stepped = current.as_mut().is_some_and(|c| self.polish_step(&cx, s, c));
                if !stepped {
                    current = starts.pop_front().map(|(u, f, width)| {
                        let step = width.iter().map(|w| 0.5 * w).collect();
                        (u, f, step)
                    });
                    if current.is_none() {
                        return Ok(Step::Done);
                    }
                }
                Phase::Polish { starts, current }
            }
            Phase::Finished => return Ok(Step::Done),
        };
        Ok(Step::Continue)
    }

    fn lower_bound(&self, s: &Search) -> Option<(f64, BoundKind)> {
        s.bound()
    }
}

/// Which cells of the `m^k` screening grid hold a local minimum of `T(p)`: a finite value no
/// higher than at any of its neighbours along each variable (across the wrap of a periodic
/// variable; `periodic[j]` for variable `j`, false where missing).
fn grid_local_minima(t: &[f64], m: usize, k: usize, periodic: &[bool]) -> Vec<bool> {
    (0..t.len())
        .map(|g| {
            t[g].is_finite()
                && (0..k).all(|j| {
                    let stride = m.pow(j as u32);
                    let idx = (g / stride) % m;
                    let wraps = periodic.get(j).copied().unwrap_or(false) && m > 2;
                    let below = match idx {
                        0 if wraps => Some(g + (m - 1) * stride),
                        0 => None,
                        _ => Some(g - stride),
                    };
                    let above = match idx + 1 {
                        i if i < m => Some(g + stride),
                        _ if wraps => Some(g - (m - 1) * stride),
                        _ => None,
                    };
                    [below, above]
                        .into_iter()
                        .flatten()
                        .all(|h| t.get(h).is_none_or(|&th| t[g] <= th))
                })
        })
        .collect()
}

/// Estimated slopes of `T(p)` per unit coordinate along each variable of the `m^k` grid
/// (module docs: [`SLOPE_SAFETY`] times the 95th percentile of the neighbour slopes).
fn grid_slopes(t: &[f64], m: usize, k: usize) -> Vec<f64> {
    (0..k)
        .map(|j| {
            let stride = m.pow(j as u32);
            let mut slopes: Vec<f64> = vec![];
            for g in 0..t.len() {
                let idx = (g / stride) % m;
                if idx + 1 < m && g + stride < t.len() {
                    let d = (t[g + stride] - t[g]).abs();
                    if d.is_finite() {
                        slopes.push(d * m as f64);
                    }
                }
            }
            if slopes.is_empty() {
                return f64::INFINITY;
            }
            slopes.sort_by(f64::total_cmp);
            let q = slopes[((slopes.len() - 1) as f64 * 0.95).round() as usize];
            SLOPE_SAFETY * q
        })
        .collect()
}
