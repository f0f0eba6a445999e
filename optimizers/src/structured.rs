//! The structure-exploiting solver of the reconfiguration problem (docs/model.md (13)): an outer
//! search over the formation's placement variables only, and for each placement an inner,
//! per-vehicle fitting of the turning radii.
//!
//! For a fixed placement the slots are fixed, and with them each vehicle's path length
//! `l_i(rho_i)`. The forming time cannot be below `T = max_i min_rho l_i(rho) / v_max_i` (the
//! latest vehicle flying its shortest path at full speed; the minimum over `rho` is found by a
//! scan and golden-section refinement, as a larger radius is sometimes shorter), and every
//! other vehicle only has to fit its length into `[T v_min_i, T v_max_i]` (docs/model.md (4)) by
//! its radius: a one-dimensional search per vehicle (the scan, then bisection). Separation (5) is the
//! only coupling; it is checked by the full objective on the fitted candidate, and when it
//! fails the fitting is retried with the stretched vehicles aimed at other points of their
//! windows, then with a slightly later T ([`ATTEMPTS`]). The cost per placement grows linearly in `n`.
//!
//! The outer search is a seeded grid over the placement box (offset by a random fraction of a
//! cell) followed by a compass search (Torczon's pattern search) from the best grid points.
//!
//! Evaluation accounting, so that the bench compares equal budgets: each call of the full
//! objective counts one evaluation; each single-vehicle Dubins computation counts `1 / n`
//! evaluation (an evaluation computes `n` of them, plus the separation test, so this charges
//! the inner work at least its share). The run stops when the total reaches the budget.
//!
//! The decision vector is the planner's (free placement variables, then `rho_1..rho_n`), with
//! vehicle `i` in slot `i` (the fixed assignment; with the optimal assignment the objective
//! reassigns, and the fitting, done for the identity, is a heuristic).

use crate::run::{check_at_least, rng_of};
use rand::Rng;
use reform_core::executor::{Executor, Run, Solver, Step, EXHAUSTED};
use reform_core::optimizer::{Budget, Fitness, Objective, OptimizationResult, SearchSpace};
use reform_core::problem::Problem;
use reform_core::{CoreError, Pose};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// The name under which the bench lists this solver.
pub const NAME: &str = "structured";

/// Default number of radius samples of the inner scan: the length is smooth in `rho` except
/// where the shortest word changes, and 16 samples over `[R_min, rho_max]` (a factor 4) find
/// the first radius long enough without missing a word change of practical width.
pub const DEFAULT_RHO_SAMPLES: usize = 16;

/// Bisection stops when the fitted length is within this of its target, metres: a
/// millimetre is a microsecond of arrival at formation speeds, far below the T resolution.
pub const LENGTH_TOLERANCE_M: f64 = 1e-3;

/// Golden-section steps refining a vehicle's shortest length: the bracket (two sample
/// spacings) shrinks by 0.618^30 = 5e-7, a few hundredths of a millimetre of radius.
pub const GOLDEN_STEPS: usize = 30;

/// Most bisection steps of one fit: the radius interval shrinks by 2^40, below any metre.
pub const MAX_BISECTIONS: usize = 40;

/// The fittings tried for one placement, in order, until one passes the separation test:
/// `(inflation, fraction)` aims at `T (1 + inflation)` and puts each stretched vehicle at
/// `fraction` of its window from `v_min` to `v_max`. First the earliest T with the stretched
/// vehicles just inside their slowest speed (least stretch), then the middle and near full
/// speed of their windows, then T later by 1 %, 3 % and 10 % (the latest vehicle stretched
/// too), which changes every path's timing and so who is where when.
pub const ATTEMPTS: [(f64, f64); 6] = [
    (0.0, 0.02),
    (0.0, 0.5),
    (0.0, 0.9),
    (0.01, 0.5),
    (0.03, 0.5),
    (0.1, 0.5),
];

/// Default grid points per placement variable (the grid has `points^k` points for `k`
/// variables, capped by a third of the budget).
pub const DEFAULT_GRID_POINTS: usize = 24;

/// The compass search stops when its step falls below this fraction of a variable's range:
/// 1e-6 of a full turn moves a slot on a 200 m circle by about a millimetre.
pub const STEP_TOLERANCE: f64 = 1e-6;

/// Settings of the structured solver.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StructuredSearch {
    /// Grid points per placement variable of the outer search.
    pub grid_points: usize,
    /// Number of best grid points the compass search starts from.
    pub refine_starts: usize,
    /// Radius samples of the inner scan.
    pub rho_samples: usize,
}

impl Default for StructuredSearch {
    fn default() -> Self {
        StructuredSearch {
            grid_points: DEFAULT_GRID_POINTS,
            refine_starts: 3,
            rho_samples: DEFAULT_RHO_SAMPLES,
        }
    }
}

/// The inner problem of one run: the run (which counts), the problem's structure, the
/// placement layout.
struct Inner<'r, 'a> {
    problem: &'r Problem,
    run: &'r Run<'a>,
    template: &'r [f64],
    free: &'r [usize],
    k: usize,
    rho_samples: usize,
}

impl Inner<'_, '_> {
    /// Evaluations spent: full ones plus Dubins calls at `1 / n` each (the run's count).
    fn spent_all(&self) -> bool {
        self.run.exhausted()
    }

    /// Length of vehicle `i`'s path of the problem's family to `slot` with radius `rho`; NaN once the budget is spent
    /// (NaN compares false, so a fit stops at once and the placement is dropped).
    fn length(&self, i: usize, slot: Pose, rho: f64) -> f64 {
        if self.spent_all() {
            return f64::NAN;
        }
        self.run.charge_partial(self.problem.vehicles.len().max(1));
        let v = &self.problem.vehicles[i];
        let o = &self.problem.options;
        o.path_family
            .shortest_in(v, v.start, slot, rho, o.words)
            .map_or(f64::INFINITY, |p| p.length())
    }

    /// Samples `l_i(rho)` at `rho_samples + 1` radii from `lo` to `hi`; then, if `refine`,
    /// narrows the smallest sample by golden-section search between its neighbours.
    fn scan(&self, i: usize, slot: Pose, lo: f64, hi: f64) -> Scan {
        let m = self.rho_samples;
        let rhos: Vec<f64> = (0..=m).map(|s| lo + (hi - lo) * s as f64 / m as f64).collect();
        let lengths: Vec<f64> = rhos.iter().map(|&r| self.length(i, slot, r)).collect();
        let j = (0..=m)
            .filter(|&j| !lengths[j].is_nan())
            .min_by(|&a, &b| lengths[a].total_cmp(&lengths[b]))
            .unwrap_or(0);
        Scan {
            min_rho: rhos[j],
            min_length: lengths[j],
            rhos,
            lengths,
            min_index: j,
        }
    }

    /// Golden-section search of the smallest length between the neighbours of the best
    /// sample (the length is continuous in `rho` within one word).
    fn refine_min(&self, i: usize, slot: Pose, scan: &mut Scan) {
        let j = scan.min_index;
        let m = scan.rhos.len() - 1;
        let (mut a, mut b) = (scan.rhos[j.saturating_sub(1)], scan.rhos[(j + 1).min(m)]);
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
        let (mut fc, mut fd) = (self.length(i, slot, c), self.length(i, slot, d));
        for _ in 0..GOLDEN_STEPS {
            if fc.is_nan() || fd.is_nan() {
                return;
            }
            if fc < fd {
                (b, d, fd) = (d, c, fc);
                c = b - g * (b - a);
                fc = self.length(i, slot, c);
            } else {
                (a, c, fc) = (c, d, fd);
                d = a + g * (b - a);
                fd = self.length(i, slot, d);
            }
        }
        for (r, l) in [(c, fc), (d, fd)] {
            if l < scan.min_length {
                (scan.min_rho, scan.min_length) = (r, l);
            }
        }
    }

    /// A radius whose length reaches `target_m`: the first sample at or above the shortest
    /// one's radius that is long enough, then bisection towards the target from the sample
    /// before it; the largest radius when none is long enough.
    fn fit(&self, i: usize, slot: Pose, target_m: f64, scan: &Scan) -> f64 {
        let m = scan.rhos.len() - 1;
        let mut prev = scan.min_rho;
        for s in scan.min_index + 1..=m {
            let (rho, l) = (scan.rhos[s], scan.lengths[s]);
            if l.is_nan() {
                break;
            }
            if l >= target_m {
                let (mut a, mut b) = (prev, rho);
                for _ in 0..MAX_BISECTIONS {
                    let mid = 0.5 * (a + b);
                    let lm = self.length(i, slot, mid);
                    if lm.is_nan() {
                        break;
                    }
                    if (lm - target_m).abs() < LENGTH_TOLERANCE_M {
                        return mid;
                    }
                    if lm >= target_m {
                        b = mid;
                    } else {
                        a = mid;
                    }
                }
                return b;
            }
            prev = rho;
        }
        scan.rhos[m]
    }

    /// Full decision vector and fitness for a placement (free variables), trying the window
    /// targets in turn until the candidate is feasible.
    fn solve_placement(&self, placement: &[f64]) -> Option<(Vec<f64>, Fitness)> {
        if self.spent_all() {
            return None;
        }
        let n = self.problem.vehicles.len();
        let space = self.run.space();
        let mut full = self.template.to_vec();
        for (j, &idx) in self.free.iter().enumerate() {
            full[idx] = placement[j];
        }
        let slots = self.problem.target.slots(&full, n).ok()?;
        let bounds = |i: usize| (space.lower[self.k + i], space.upper[self.k + i]);
        let mut scans: Vec<Scan> = (0..n)
            .map(|i| {
                let (lo, hi) = bounds(i);
                self.scan(i, slots[i], lo, hi)
            })
            .collect();
        let time = |i: usize, scans: &[Scan]| scans[i].min_length / self.problem.vehicles[i].v_max_mps;
        // Refine the shortest lengths of the vehicles that set T, latest first, until the
        // next one's sampled bound is below the refined T.
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| time(b, &scans).total_cmp(&time(a, &scans)));
        let mut t: f64 = 0.0;
        for &i in &order {
            if time(i, &scans) <= t {
                break;
            }
            let mut sc = std::mem::take(&mut scans[i]);
            self.refine_min(i, slots[i], &mut sc);
            scans[i] = sc;
            t = t.max(time(i, &scans));
        }
        if self.spent_all() || !t.is_finite() {
            return None;
        }
        let critical = order[0];
        let mut best: Option<(Vec<f64>, Fitness)> = None;
        for (inflation, frac) in ATTEMPTS {
            let t_aim = t * (1.0 + inflation);
            let mut x = placement.to_vec();
            for (i, sc) in scans.iter().enumerate() {
                let v = &self.problem.vehicles[i];
                let rho = if inflation > 0.0 && i == critical {
                    // A later T needs the latest vehicle to stretch to it at full speed.
                    self.fit(i, slots[i], t_aim * v.v_max_mps, sc)
                } else if sc.min_length >= t_aim * v.v_min_mps {
                    sc.min_rho
                } else {
                    let target = t_aim * (v.v_min_mps + frac * (v.v_max_mps - v.v_min_mps));
                    self.fit(i, slots[i], target, sc)
                };
                x.push(rho);
            }
            if self.spent_all() {
                break;
            }
            let f = self.run.evaluate(&x).unwrap_or(EXHAUSTED);
            if best.as_ref().is_none_or(|(_, b)| f.better_than(b)) {
                best = Some((x, f));
            }
            if best.as_ref().is_some_and(|(_, b)| b.is_feasible()) {
                break;
            }
        }
        best
    }
}

/// The sampled lengths of one vehicle's path against its radius.
#[derive(Debug, Default)]
struct Scan {
    rhos: Vec<f64>,
    lengths: Vec<f64>,
    min_index: usize,
    min_rho: f64,
    min_length: f64,
}

impl StructuredSearch {
    /// Minimises the planner's `objective` of `problem` over `space` (free placement
    /// variables first, then one radius per vehicle) within `budget` evaluations, run by the
    /// executor ([`StructuredSolver`]).
    ///
    /// # Errors
    /// [`CoreError`] when the space does not match the objective or the problem's layout, or a
    /// setting is invalid.
    pub fn solve(
        &self,
        problem: &Problem,
        objective: &dyn Objective,
        space: &SearchSpace,
        budget: usize,
        seed: u64,
    ) -> Result<OptimizationResult, CoreError> {
        let solver = StructuredSolver {
            search: self.clone(),
            problem,
        };
        Executor::new(&solver, objective, space, Budget::Evaluations(budget), seed).run()
    }
}

/// The structured search of one problem, as a [`Solver`]: one iteration is one placement of
/// the outer grid, then one round of the compass search.
#[derive(Debug, Clone)]
pub struct StructuredSolver<'p> {
    /// The settings.
    pub search: StructuredSearch,
    /// The problem whose planner objective is minimised.
    pub problem: &'p Problem,
}

/// Where the structured search is.
#[derive(Debug)]
pub struct Structured {
    free: Vec<usize>,
    template: Vec<f64>,
    /// Grid points per placement variable, and the grid's random offset.
    m: usize,
    offset: Vec<f64>,
    phase: Phase,
}

/// The phases of the structured search.
#[derive(Debug)]
enum Phase {
    /// The outer grid, at point `next`, with the placements scored so far.
    Grid {
        next: usize,
        scored: Vec<(Vec<f64>, Fitness)>,
    },
    /// The compass search: the starts left, and the current one (point, fitness, steps).
    Refine {
        starts: VecDeque<(Vec<f64>, Fitness)>,
        current: Option<(Vec<f64>, Fitness, Vec<f64>)>,
    },
    /// Nothing left to do.
    Finished,
}

impl Solver for StructuredSolver<'_> {
    type State = Structured;

    fn name(&self) -> String {
        NAME.into()
    }

    fn init(&self, run: &Run<'_>) -> Result<Structured, CoreError> {
        for (field, v) in [
            ("optimizer.grid_points", self.search.grid_points),
            ("optimizer.refine_starts", self.search.refine_starts),
            ("optimizer.rho_samples", self.search.rho_samples),
        ] {
            check_at_least(field, v, 1)?;
        }
        let (problem, space) = (self.problem, run.space());
        let n = problem.vehicles.len();
        let vars = problem.target.variables();
        let free: Vec<usize> = (0..vars.len()).filter(|&j| vars[j].is_free()).collect();
        let template: Vec<f64> = vars.iter().map(|v| v.pinned.unwrap_or(v.lower)).collect();
        let k = free.len();
        if space.dimension() != k + n {
            return Err(CoreError::Dimension {
                field: "search_space".into(),
                expected: k + n,
                got: space.dimension(),
            });
        }
        let budget = match run.budget() {
            Budget::Evaluations(b) | Budget::Iterations(b) => b,
        };
        let mut rng = rng_of(run.seed());
        // Outer grid: points^k, at most a third of the budget's worth of placements (each
        // placement costs several evaluations).
        let mut m = self.search.grid_points;
        while m > 1 && m.checked_pow(k as u32).is_none_or(|p| p > budget / 3) {
            m -= 1;
        }
        let offset: Vec<f64> = (0..k).map(|_| rng.random::<f64>()).collect();
        Ok(Structured {
            free,
            template,
            m,
            offset,
            phase: Phase::Grid {
                next: 0,
                scored: vec![],
            },
        })
    }

    fn next_iter(&self, run: &Run<'_>, st: &mut Structured) -> Result<Step, CoreError> {
        let space = run.space();
        let k = st.free.len();
        let m = st.m;
        let inner = Inner {
            problem: self.problem,
            run,
            template: &st.template,
            free: &st.free,
            k,
            rho_samples: self.search.rho_samples,
        };
        match &mut st.phase {
            Phase::Grid { next, scored } => {
                let total = m.pow(k as u32);
                if *next < total {
                    let mut rest = *next;
                    *next += 1;
                    let p: Vec<f64> = (0..k)
                        .map(|j| {
                            let idx = rest % m;
                            rest /= m;
                            let (lo, hi) = (space.lower[j], space.upper[j]);
                            if space.periodic[j] {
                                lo + (hi - lo) * (idx as f64 + st.offset[j]) / m as f64
                            } else {
                                lo + (hi - lo) * (idx as f64 + 0.5) / m as f64
                            }
                        })
                        .collect();
                    if let Some((_, f)) = inner.solve_placement(&p) {
                        scored.push((p, f));
                        return Ok(Step::Continue);
                    }
                }
                // The grid is done (or the budget ended it): refine from its best points.
                let mut scored = std::mem::take(scored);
                scored.sort_by(|a, b| a.1.compare(&b.1));
                scored.truncate(self.search.refine_starts);
                st.phase = Phase::Refine {
                    starts: scored.into(),
                    current: None,
                };
                Ok(Step::Continue)
            }
            Phase::Refine { starts, current } => {
                // Compass search from the best grid points: one round of steps per iteration.
                loop {
                    if current.is_none() {
                        let Some((p0, f0)) = starts.pop_front() else {
                            st.phase = Phase::Finished;
                            return Ok(Step::Done);
                        };
                        let step: Vec<f64> = (0..k)
                            .map(|j| 0.5 * (space.upper[j] - space.lower[j]) / m as f64)
                            .collect();
                        *current = Some((p0, f0, step));
                    }
                    let Some((p, f, step)) = current.as_mut() else {
                        continue;
                    };
                    if !(0..k).any(|j| step[j] > STEP_TOLERANCE * (space.upper[j] - space.lower[j])) {
                        // This start has converged; the next one if the budget is left.
                        *current = None;
                        if inner.spent_all() {
                            st.phase = Phase::Finished;
                            return Ok(Step::Done);
                        }
                        continue;
                    }
                    let mut improved = false;
                    for j in 0..k {
                        for sign in [1.0, -1.0] {
                            let mut q = p.clone();
                            q[j] += sign * step[j];
                            space.project(&mut q);
                            let Some((_, fq)) = inner.solve_placement(&q) else {
                                // Cut short: this start ends; the next one if the budget is left.
                                *current = None;
                                if inner.spent_all() {
                                    st.phase = Phase::Finished;
                                }
                                return Ok(Step::Continue);
                            };
                            if fq.better_than(f) {
                                (*p, *f) = (q, fq);
                                improved = true;
                            }
                        }
                    }
                    if !improved {
                        step.iter_mut().for_each(|s| *s *= 0.5);
                    }
                    return Ok(Step::Continue);
                }
            }
            Phase::Finished => Ok(Step::Done),
        }
    }
}
