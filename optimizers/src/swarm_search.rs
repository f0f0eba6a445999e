//! The swarm search (typetag name `swarm`): a search over the formation's placement only,
//! whose work per placement grows linearly in the number of vehicles and whose dimension does
//! not grow at all; the default optimiser ([`crate::hybrid`]) uses it for swarms of
//! [`SWARM_MIN_VEHICLES`] vehicles or more.
//!
//! **Per placement** ([`reform_core::placement_fit`]): the slots and their assignment (under
//! `optimal`, CAPT refined by bottleneck swaps on the earliest arrivals, computed once per
//! placement: the assignment depends on the placement alone), each vehicle's earliest arrival
//! (its shortest Dubins path at `R_min` flown at `v_max`), and their latest, `T(p)`: no
//! candidate of the placement with that assignment forms earlier. A fit then gives every other
//! vehicle an exact one-dimensional radius (its length in `[T v_min, T v_max]`; fixed-speed
//! vehicles are elongated to `T v` by the objective), and the planner's objective checks the
//! separation with its pruned exact scan.
//!
//! **Over the placement**, four phases, each one or more iterations of the executor:
//! 1. screening: `T(p)` at the centres of a grid of [`SwarmSearch::screen_points`] cells
//!    (`m^k` for `k` free variables), in parallel;
//! 2. descent: a compass search (Torczon 1997) of `T(p)` alone, no fit and no separation, from
//!    the [`SwarmSearch::descents`] best cells more than one cell apart, each step's `2 k`
//!    neighbours in parallel, down to [`STEP_TOLERANCE`] of the range;
//! 3. check: the descended placements and then the grid cells in increasing `T(p)`, each
//!    fitted with the aims of [`ATTEMPTS`] (the earliest T with the stretched vehicles at
//!    different points of their windows, then T later by 0.5 % to 10 %) until one passes the
//!    separation test; a placement, or an aim, whose `T` cannot form earlier than the best
//!    plan found (by more than the objective's tie resolution: a tie could win only on
//!    separation) is skipped before any fit or scan, and the objective stops its scan (and
//!    skips its conflict repair) once a candidate cannot beat the best; the check ends when no
//!    placement left can form earlier than the best plan.
//!
//! Runs are deterministic (the seed is not used) and identical for any thread count: the
//! parallel work is placement-level and pure, gathered in index order, and it runs in
//! parallel only while the budget cannot run out inside it.
//!
//! **Where it can fail.** The radii are searched only along the fit's aims; a placement whose
//! separation holds only for other radii counts as infeasible, where the PSO could find it.
//! `T(p)` is a max of per-vehicle lengths: its descent stops at a local minimum, and a basin
//! narrower than a cell that holds none of the descents' starts is found only through its grid
//! cell. It reports no lower bound.
//!
//! Budget: as the placement search's (`Budget::Iterations(q)` is `30 (q + 1)` evaluations,
//! each Dubins query of the placement-level work charged `1 / (4 n)` evaluation).

use crate::placement_search::{evaluation_cap, placement_view, ATTEMPTS};
use rayon::prelude::*;
use reform_core::executor::{Run, Solver, Step};
use reform_core::limits::{self, MAX_EVALUATIONS};
use reform_core::objective::T_TIE_RESOLUTION_S;
use reform_core::optimizer::{Budget, Fitness, Objective, Optimizer, SearchSpace};
use reform_core::placement_fit::EarliestArrivals;
use reform_core::CoreError;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// The optimiser's typetag name.
pub const NAME: &str = "swarm";

/// Vehicles from which the default optimiser ([`crate::hybrid`]) runs the swarm search instead
/// of the placement search and the PSO: the PSO's work per evaluation and its dimension grow
/// with the vehicles, and from ten vehicles on the swarm search reached the same forming time
/// on the shipped swarm cases in a small part of its time (docs/planner.md); below, the hybrid
/// of the paper-sized cases is kept as it was tuned.
pub const SWARM_MIN_VEHICLES: usize = 10;

/// Default cells of the screening grid: 64 cells put a circle's slot angle on a grid of 5.6
/// degrees, and the descents refine from there; two or three free variables get 8 x 8 or
/// 4 x 4 x 4.
pub const DEFAULT_SCREEN_POINTS: usize = 64;

/// Default number of descents: four basins of `T(p)` refined, so that a separation failure in
/// one still leaves others close to the best forming time.
pub const DEFAULT_DESCENTS: usize = 4;

/// The descent stops when its step falls below this fraction of a variable's range: 1e-7 of
/// a full turn moves a slot on a 30 km circle (a 1,000-vehicle ring) by 2 cm.
pub const STEP_TOLERANCE: f64 = 1e-7;

/// A descent step must lower `T(p)` by more than this to move, seconds: below the objective's
/// millisecond tie resolution, so moves that the objective cannot tell apart are not made.
pub const DESCENT_GAIN_S: f64 = 1e-4;

/// Evaluations a placement-level call may cost at most, for the choice between parallel and
/// serial work: an earliest-arrival call makes `n` Dubins queries and, under the optimal
/// assignment, up to 16 bottleneck swaps of `2 (n - 1)` queries each, charged `1 / (4 n)`
/// evaluation each, about 8.3 evaluations; 10 covers it.
const EVALUATIONS_PER_PLACEMENT: usize = 10;

/// Settings of the swarm search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SwarmSearch {
    /// Cells of the screening grid in total.
    pub screen_points: usize,
    /// Distinct grid cells from which `T(p)` is descended.
    pub descents: usize,
}

impl Default for SwarmSearch {
    fn default() -> Self {
        SwarmSearch {
            screen_points: DEFAULT_SCREEN_POINTS,
            descents: DEFAULT_DESCENTS,
        }
    }
}

/// A placement (unit coordinates) with its earliest arrivals.
#[derive(Debug)]
struct Point {
    u: Vec<f64>,
    earliest: EarliestArrivals,
}

impl Point {
    fn t(&self) -> f64 {
        self.earliest.latest_s
    }
}

/// A descent in progress: the point and its steps per variable.
#[derive(Debug)]
struct Descent {
    point: Point,
    step: Vec<f64>,
}

/// Where the search is.
#[derive(Debug)]
enum Phase {
    Screen,
    Descend {
        current: Option<Descent>,
        starts: Vec<Point>,
    },
    Check,
    Finished,
}

/// The state of one run of the swarm search.
#[derive(Debug)]
pub struct SwarmState {
    k: usize,
    /// Grid cells per variable.
    m: usize,
    /// The evaluation cap of the run.
    cap: usize,
    phase: Phase,
    /// Placements to check, in the order they will be checked (the descended ones first,
    /// then the grid, each in increasing `T(p)`).
    queue: VecDeque<Point>,
    /// The descents' end points.
    descended: Vec<Point>,
    /// The best candidate found.
    best: Option<(Vec<f64>, Fitness)>,
    /// The budget is spent.
    exhausted: bool,
}

impl SwarmState {
    /// The best feasible forming time found (rounded as the objective rounds).
    fn best_feasible_s(&self) -> Option<f64> {
        self.best
            .as_ref()
            .filter(|(_, f)| f.is_feasible())
            .map(|(_, f)| f.value)
    }

    /// Whether a candidate of forming time at least `t` could still form earlier than the best
    /// plan (by more than the objective's tie resolution). A candidate that could at best tie
    /// the best T is not checked: only its separation could win the tie-break, and on a swarm
    /// each such check is a whole exact scan (a circle's `T(p)` under the optimal assignment
    /// has the same minimum in every slot spacing, so every descent ties).
    fn could_beat(&self, t: f64) -> bool {
        t.is_finite()
            && self
                .best_feasible_s()
                .is_none_or(|b| t < b - 0.5 * T_TIE_RESOLUTION_S)
    }
}

impl SwarmState {
    /// Whether a feasible candidate was found.
    pub fn found_feasible(&self) -> bool {
        self.best_feasible_s().is_some()
    }

    /// The best candidate's decision vector, if any was evaluated.
    pub fn best_x(&self) -> Option<Vec<f64>> {
        self.best.as_ref().map(|(x, _)| x.clone())
    }
}

impl SwarmSearch {
    fn check(&self) -> Result<(), CoreError> {
        limits::check_count("optimizer.screen_points", self.screen_points, 1, MAX_EVALUATIONS)?;
        limits::check_count("optimizer.descents", self.descents, 0, MAX_EVALUATIONS)?;
        Ok(())
    }

    fn cap(budget: Budget) -> usize {
        evaluation_cap(budget)
    }

    /// The starting state of a search that may use `cap` evaluations of the run (the whole
    /// budget, or the hybrid's share).
    ///
    /// # Errors
    /// [`CoreError`] naming a bad setting, or an objective without a placement view.
    pub fn init_with_cap(&self, run: &Run<'_>, cap: usize) -> Result<SwarmState, CoreError> {
        self.check()?;
        let fit = placement_view(run, NAME)?;
        let k = fit.placement_dimension();
        let mut m = 1;
        if k > 0 {
            while (m + 1usize)
                .checked_pow(k as u32)
                .is_some_and(|c| c <= self.screen_points)
            {
                m += 1;
            }
        }
        Ok(SwarmState {
            k,
            m,
            cap,
            phase: Phase::Screen,
            queue: VecDeque::new(),
            descended: vec![],
            best: None,
            exhausted: false,
        })
    }

    /// The full placement of unit coordinates `u` (free variables only, projected).
    fn placement(space: &SearchSpace, k: usize, u: &[f64]) -> Vec<f64> {
        let mut full = space.lower.clone();
        for j in 0..k {
            let (lo, hi) = (space.lower[j], space.upper[j]);
            full[j] = lo + (hi - lo) * u[j];
        }
        space.project(&mut full);
        full.truncate(k);
        full
    }

    /// The earliest arrivals of every unit point of `us`, in order; in parallel when the
    /// budget cannot run out inside the batch (so that the result and the counts are those of
    /// the serial run), serially otherwise. `None` when the budget ran out.
    fn earliest_all(run: &Run<'_>, s: &mut SwarmState, us: Vec<Vec<f64>>) -> Option<Vec<Point>> {
        let fit = run.objective().placement_fit()?;
        let space = run.space();
        let k = s.k;
        let room = run.remaining() >= us.len().saturating_mul(EVALUATIONS_PER_PLACEMENT);
        let one = |u: Vec<f64>| {
            let p = Self::placement(space, k, &u);
            fit.earliest(&p).map(|earliest| Point { u, earliest })
        };
        let points: Option<Vec<Point>> = if room && us.len() > 1 {
            us.into_par_iter().map(one).collect()
        } else {
            us.into_iter().map(one).collect()
        };
        if points.is_none() {
            s.exhausted = true;
        }
        points
    }

    /// Phase 1: the grid of `m^k` cell centres, queued in increasing `T(p)`.
    fn screen(run: &Run<'_>, s: &mut SwarmState) -> Vec<Point> {
        let (k, m) = (s.k, s.m);
        let cells = m.pow(k as u32);
        let us: Vec<Vec<f64>> = (0..cells)
            .map(|g| {
                let mut rest = g;
                (0..k)
                    .map(|_| {
                        let idx = rest % m;
                        rest /= m;
                        (idx as f64 + 0.5) / m as f64
                    })
                    .collect()
            })
            .collect();
        let mut points = Self::earliest_all(run, s, us).unwrap_or_default();
        points.sort_by(|a, b| a.t().total_cmp(&b.t()));
        points
    }

    /// The descents' starts: the best grid points more than one cell apart.
    fn starts(&self, run: &Run<'_>, s: &SwarmState, grid: &[Point]) -> Vec<usize> {
        let periodic = &run.space().periodic;
        let mut chosen: Vec<usize> = vec![];
        for (idx, p) in grid.iter().enumerate() {
            if chosen.len() >= self.descents || !p.t().is_finite() {
                break;
            }
            let distinct = chosen.iter().all(|&c| {
                (0..s.k).any(|j| {
                    let mut d = (p.u[j] - grid[c].u[j]).abs();
                    if periodic[j] {
                        d = d.min(1.0 - d);
                    }
                    d > 1.5 / s.m as f64
                })
            });
            if distinct {
                chosen.push(idx);
            }
        }
        chosen
    }

    /// One compass sweep of a descent: `false` when it is done.
    fn descend_step(run: &Run<'_>, s: &mut SwarmState, d: &mut Descent) -> bool {
        let k = s.k;
        if !d.step.iter().any(|&h| h > STEP_TOLERANCE) {
            return false;
        }
        let periodic = &run.space().periodic;
        let mut us = vec![];
        for j in 0..k {
            for sign in [1.0, -1.0] {
                let mut q = d.point.u.clone();
                q[j] += sign * d.step[j];
                q[j] = if periodic[j] {
                    q[j].rem_euclid(1.0)
                } else {
                    q[j].clamp(0.0, 1.0)
                };
                us.push(q);
            }
        }
        let Some(points) = Self::earliest_all(run, s, us) else {
            return false;
        };
        let best = points
            .into_iter()
            .filter(|p| p.t() < d.point.t() - DESCENT_GAIN_S)
            .min_by(|a, b| a.t().total_cmp(&b.t()));
        match best {
            Some(p) => d.point = p,
            None => d.step.iter_mut().for_each(|h| *h *= 0.5),
        }
        true
    }

    /// Phase 3 for one placement: its fits in the order of [`ATTEMPTS`] until one is
    /// feasible, each evaluated against the best so far.
    fn check_point(run: &Run<'_>, s: &mut SwarmState, point: &Point) {
        let Some(fit) = run.objective().placement_fit() else {
            s.exhausted = true;
            return;
        };
        let p = Self::placement(run.space(), s.k, &point.u);
        let e = &point.earliest;
        let mut elongated = false;
        for attempt in &ATTEMPTS {
            if attempt.repeats(elongated) {
                continue;
            }
            let aim = attempt.aim(e);
            if !s.could_beat(aim.not_before_s) {
                break;
            }
            let Some(fitted) = fit.fit(&p, e, aim) else {
                s.exhausted = true;
                return;
            };
            elongated |= fitted.elongated;
            let Some(x) = fitted.x else {
                // A vehicle cannot arrive as late as this T on any radius: nor any later.
                break;
            };
            if !s.could_beat(fitted.formation_time_s) {
                break;
            }
            let bound = s.best.as_ref().map(|(_, f)| *f);
            let Some(outcome) = run.evaluate_against(&x, bound.as_ref()) else {
                s.exhausted = true;
                return;
            };
            let Some(f) = outcome else { continue };
            if s.best.as_ref().is_none_or(|(_, b)| f.better_than(b)) {
                s.best = Some((x, f));
            }
            if f.is_feasible() {
                break;
            }
        }
    }
}

#[typetag::serde(name = "swarm")]
impl Optimizer for SwarmSearch {}

impl Solver for SwarmSearch {
    type State = SwarmState;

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

    fn init(&self, run: &Run<'_>) -> Result<SwarmState, CoreError> {
        self.init_with_cap(run, Self::cap(run.budget()))
    }

    fn next_iter(&self, run: &Run<'_>, s: &mut SwarmState) -> Result<Step, CoreError> {
        if s.exhausted || run.evaluations() >= s.cap {
            return Ok(Step::Done);
        }
        let phase = std::mem::replace(&mut s.phase, Phase::Finished);
        s.phase = match phase {
            Phase::Screen => {
                let grid = Self::screen(run, s);
                let chosen = self.starts(run, s, &grid);
                let mut starts = vec![];
                let mut rest = vec![];
                for (idx, p) in grid.into_iter().enumerate() {
                    if chosen.contains(&idx) {
                        starts.push(p);
                    } else {
                        rest.push(p);
                    }
                }
                // The grid cells are checked after the descended placements.
                s.queue = rest.into();
                starts.reverse();
                Phase::Descend {
                    current: None,
                    starts,
                }
            }
            Phase::Descend {
                mut current,
                mut starts,
            } => {
                let stepped = match current.as_mut() {
                    Some(d) => Self::descend_step(run, s, d),
                    None => false,
                };
                if !stepped {
                    if let Some(d) = current.take() {
                        if !s.descended.iter().any(|q| q.u == d.point.u) {
                            s.descended.push(d.point);
                        }
                    }
                    current = starts.pop().map(|point| Descent {
                        point,
                        step: vec![0.5 / s.m as f64; s.k],
                    });
                }
                match current {
                    Some(_) if !s.exhausted => Phase::Descend { current, starts },
                    _ => {
                        // The descended placements first, in increasing T(p), then the grid.
                        let mut descended = std::mem::take(&mut s.descended);
                        descended.sort_by(|a, b| a.t().total_cmp(&b.t()));
                        let grid = std::mem::take(&mut s.queue);
                        s.queue = descended.into_iter().chain(grid).collect();
                        Phase::Check
                    }
                }
            }
            Phase::Check => {
                // Placements whose T(p) cannot beat the best plan are skipped without work.
                loop {
                    let Some(point) = s.queue.pop_front() else {
                        return Ok(Step::Done);
                    };
                    if s.could_beat(point.t()) {
                        Self::check_point(run, s, &point);
                        break;
                    }
                }
                Phase::Check
            }
            Phase::Finished => return Ok(Step::Done),
        };
        Ok(Step::Continue)
    }

    /// The whole run on a worker of the current rayon pool, as the swarm's own runs.
    fn within<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        rayon::scope(|_| f())
    }
}
