//! A compass search over the fitted parametrisation ([`crate::fitted_swarm`]): a deterministic
//! local polish of the best plan found (Kolda, Lewis and Torczon, "Optimization by direct
//! search: new perspectives on some classical and modern methods", SIAM Review 45(3), 2003,
//! section 3, compass search; with the line move of Hooke and Jeeves 1961).
//!
//! Why the fitted parametrisation: at an optimum the forming time is set by some vehicles at
//! the ends of their windows and the separation is often at `d_min`. In the radii, moving the
//! placement or the forming time moves every vehicle out of its window unless all radii move
//! together, so a step along one radius rarely improves and a swarm's last iterations stop
//! short of the optimum (0.3 to 0.6 % on the paper's circle-to-triangle case). In `z =
//! (placement, delay, window fractions)` every vehicle keeps its window by construction, so a
//! step along one coordinate (the placement, the forming time, one vehicle's speed) is a move
//! the plan can make, and the search only has to keep the separation.
//!
//! The search starts from the decision vector given, converted to `z`
//! ([`FittedObjective::coordinates`]); it polls `z +- step e_j` for each coordinate in turn
//! (each step a fraction of the coordinate's range, [`INITIAL_STEP`]), moves to the first
//! point that is better by the planner's feasibility rules and keeps stepping that way while
//! it improves; after a poll of every coordinate without a move it polls the `2 d` orthogonal
//! directions of OrthoMADS ([`householder_directions`]; Abramson, Audet, Dennis and Le
//! Digabel 2009), turned at every step size, the same way, and only when none of them moves
//! either it halves the step. It stops below [`MIN_STEP`] or when its evaluations are spent.
//! Every evaluation goes through the run's counted objective, so it is counted and the run
//! keeps the best plan.
//!
//! **Each fit stays near the plan it moves from** ([`FittedObjective::decision_near`]): one
//! point `z` can be met by more than one plan (a vehicle on a radius whose path has the aimed
//! length, or on a shorter radius with its path elongated, docs/model.md (13b)), and a fit over
//! the whole radius interval can give another plan than the start: for 143 of 240 random plans
//! of six wide bench problems it does (`tests/tests/fitted_near_radii.rs`), and a polish from
//! that other plan cannot improve the run's. From the default's 37.400 s plan of a
//! four-vehicle problem of the wide bench population (problem 28 of base seed 9000), which
//! elongates one vehicle at `R_min`, the polish reaches 37.18 s within 1,500 evaluations (the
//! bench reference's plan: 37.133 s).
//!
//! Why the turned directions: with the separation active along a diagonal of `z` (a placement
//! move that needs a vehicle's speed to move with it), no coordinate step improves, and the
//! compass search stops at a point of the separation's boundary that is not a local optimum
//! along it: the reason MADS polls directions that grow dense (Audet and Dennis, "Mesh
//! adaptive direct search algorithms for constrained optimization", SIAM J. Optim. 17(1),
//! 2006).
//!
//! **Where it can fail.** It is a local method: it converges to a point where no poll
//! direction of the final step improves, and it never leaves the basin of its start.

use crate::fitted_swarm::{FittedObjective, MAX_DELAY, UNFIT};
use reform_core::executor::Run;
use reform_core::optimizer::{Fitness, Objective, SearchSpace};

/// The first step of each coordinate, as a fraction of its range: a sixty-fourth (for a
/// delay range of `T(p)` about 1.6 % of the forming time, several times the gaps that the
/// swarms leave in the basin they found).
pub const INITIAL_STEP: f64 = 1.0 / 64.0;

/// The search stops when the step falls below this fraction of each range (six halvings: for
/// the delay about 2.4e-4 `T(p)`, near the fit's own tolerance, [`crate::fitted_swarm::FIT_TOLERANCE`]
/// of a window).
pub const MIN_STEP: f64 = INITIAL_STEP / 64.0;

/// Polishes `x` by a compass search with turned polls over the fitted view of `run`'s
/// objective until the run has counted `stop_at` evaluations or the step is below
/// [`MIN_STEP`] (module docs). Returns the
/// best decision vector it reached and its fitness when that is better than the fitted start
/// (`None` also when the objective has no placement-level view or `x` no fitted point).
pub fn polish(run: &Run<'_>, x: &[f64], stop_at: usize) -> Option<(Vec<f64>, Fitness)> {
    let inner: &dyn Objective = run.objective();
    let fitted = FittedObjective::new(inner)?;
    // The delay box reaches the start's own delay (a plan found by a swarm over the radii can
    // form later than the fitted swarm's box allows).
    let start_delay = fitted.delay(x)?;
    let fitted = fitted.with_max_delay(start_delay.max(MAX_DELAY)).ok()?;
    let space = fitted.search_space(run.space()).ok()?;
    let spent = |run: &Run<'_>| run.evaluations() >= stop_at || run.exhausted();
    let z = fitted.coordinates(x)?;
    // Each fit stays near the plan it moves from (FittedObjective::decision_near): the start's
    // own radii reproduce it, where a fit of the whole radius interval can give another plan.
    let (start, at) = fitted.evaluate_near(&z, Some(x), None)?;
    if start == UNFIT {
        // No fit reaches the start (it sits on a jump of a length, say): nothing to polish.
        return None;
    }
    let mut poll = Poll { z, best: start, at };
    let ranges: Vec<f64> = space.lower.iter().zip(&space.upper).map(|(l, u)| u - l).collect();
    let d = poll.z.len();
    let mut step = INITIAL_STEP;
    let mut level = 0;
    while step >= MIN_STEP && !spent(run) {
        let mut moved = false;
        for j in 0..d {
            for sign in [1.0, -1.0] {
                let mut dir = vec![0.0; d];
                dir[j] = sign;
                moved |= poll.line(&fitted, &space, &dir, step, &ranges, || spent(run));
            }
        }
        if !moved {
            // The coordinates' poll failed: the turned directions before the step halves.
            for dir in householder_directions(d, level) {
                moved |= poll.line(&fitted, &space, &dir, step, &ranges, || spent(run));
                if moved {
                    break;
                }
            }
        }
        if !moved {
            step *= 0.5;
            level += 1;
        }
    }
    let Poll { best, at, .. } = poll;
    if best.better_than(&start) {
        at.map(|x| (x, best))
    } else {
        None
    }
}

/// Where the search is: the point, its fitness and its decision vector.
struct Poll {
    z: Vec<f64>,
    best: Fitness,
    at: Option<Vec<f64>>,
}

impl Poll {
    /// The line move along `dir` (scaled by `step` of each range): keep stepping while it
    /// improves; whether it moved.
    fn line(
        &mut self,
        fitted: &FittedObjective<'_>,
        space: &SearchSpace,
        dir: &[f64],
        step: f64,
        ranges: &[f64],
        spent: impl Fn() -> bool,
    ) -> bool {
        let mut moved = false;
        loop {
            if spent() {
                return moved;
            }
            let mut trial = self.z.clone();
            for ((t, d), r) in trial.iter_mut().zip(dir).zip(ranges) {
                *t += d * step * r;
            }
            space.project(&mut trial);
            if trial == self.z {
                return moved;
            }
            match fitted.evaluate_near(&trial, self.at.as_deref(), Some(&self.best)) {
                Some((f, Some(moved_to))) if f.better_than(&self.best) => {
                    let lowered = lowers(&f, &self.best);
                    self.z = trial;
                    self.best = f;
                    self.at = Some(moved_to);
                    if !lowered {
                        // A tie-break step: taken, not followed, not a move (`lowers`).
                        return moved;
                    }
                    moved = true;
                }
                _ => return moved,
            }
        }
    }
}

/// Whether a point of fitness `f` lowers the forming time below `best`'s, or from an
/// infeasible `best` the violation (the feasibility rules): a move of the polish. A point that
/// only wins the tie-break (a larger separation margin at the same rounded T) is taken, one
/// step, but is not a move: the line does not go on along it, and it does not keep the turned
/// directions from being polled. Along a kink of T (two vehicles' arrivals that set it, on
/// either side of a placement), T falls only along turned directions; there the coordinate
/// polls' tie-break steps were most of the moves, each one followed to its end and each one
/// keeping the turned polls from running. On the wide bench population (eight draws of the
/// swarms' seeds) the four-vehicle p95 gap fell from 0.46 % to 0.29 % with tie-break steps not
/// taken at all, and on the held-out problems (four draws) the runs more than 0.5 % above the
/// reference from 25 to 20; taking them as single steps keeps those figures (docs/bench.md)
/// and the polish's gain from a plan whose separation margin opens room for a later move
/// (`tests/tests/fitted_near_radii.rs`: 37.23 s, against 37.36 s without them).
fn lowers(f: &Fitness, best: &Fitness) -> bool {
    f.better_than(best) && (!best.is_feasible() || f.value < best.value)
}

/// The `2 d` poll directions of OrthoMADS (Abramson, Audet, Dennis and Le Digabel,
/// "OrthoMADS: a deterministic MADS instance with orthogonal directions", SIAM J. Optim.
/// 20(2), 2009) at poll `level`: the columns of the Householder matrix `H = I - 2 v v^T / |v|^2`
/// and their negatives, `v` a point of the additive recurrence `frac(0.5 + i a_1 + level a_2)`
/// mapped to `[-1, 1]^d`, so that the directions turn from one level to the next.
pub fn householder_directions(d: usize, level: usize) -> Vec<Vec<f64>> {
    // The R2 sequence's constants (the plastic number's powers), a low-discrepancy recurrence.
    const A1: f64 = 0.754_877_666_246_692_7;
    const A2: f64 = 0.569_840_290_998_053_2;
    let v: Vec<f64> = (0..d)
        .map(|i| 2.0 * (0.5 + (i + 1) as f64 * A1 + level as f64 * A2).fract() - 1.0)
        .collect();
    let norm2: f64 = v.iter().map(|x| x * x).sum();
    if norm2 <= 0.0 {
        return vec![];
    }
    let mut out = Vec::with_capacity(2 * d);
    for j in 0..d {
        let col: Vec<f64> = (0..d)
            .map(|i| f64::from(u8::from(i == j)) - 2.0 * v[i] * v[j] / norm2)
            .collect();
        out.push(col.iter().map(|x| -x).collect());
        out.push(col);
    }
    out
}
