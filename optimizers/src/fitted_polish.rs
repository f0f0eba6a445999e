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
//! it improves; after a poll of every coordinate without a move it halves the step, and it
//! stops below [`MIN_STEP`] or when its evaluations are spent. Every evaluation goes through
//! the run's counted objective, so it is counted and the run keeps the best plan.
//!
//! **Where it can fail.** It is a local method: it converges to a point where no coordinate
//! move of the final step improves (with the separation active a better point may need a
//! diagonal move), and it never leaves the basin of its start.

use crate::fitted_swarm::{FittedObjective, MAX_DELAY, UNFIT};
use reform_core::executor::Run;
use reform_core::optimizer::{Fitness, Objective};

/// The first step of each coordinate, as a fraction of its range: a sixty-fourth (for a
/// delay range of `T(p)` about 1.6 % of the forming time, several times the gaps that the
/// swarms leave in the basin they found).
pub const INITIAL_STEP: f64 = 1.0 / 64.0;

/// The search stops when the step falls below this fraction of each range (six halvings: for
/// the delay about 2.4e-4 `T(p)`, near the fit's own tolerance, [`crate::fitted_swarm::FIT_TOLERANCE`]
/// of a window).
pub const MIN_STEP: f64 = INITIAL_STEP / 64.0;

/// Polishes `x` by compass search over the fitted view of `run`'s objective until the run has
/// counted `stop_at` evaluations or the step is below [`MIN_STEP`] (module docs). Returns the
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
    let mut z = fitted.coordinates(x)?;
    let start = fitted.evaluate(&z);
    if start == UNFIT {
        // No fit reaches the start (it sits on a jump of a length, say): nothing to polish.
        return None;
    }
    let mut best = start;
    let ranges: Vec<f64> = space.lower.iter().zip(&space.upper).map(|(l, u)| u - l).collect();
    let mut step = INITIAL_STEP;
    while step >= MIN_STEP && !spent(run) {
        let mut moved = false;
        for j in 0..z.len() {
            for sign in [1.0, -1.0] {
                // The line move: keep stepping along (j, sign) while it improves.
                loop {
                    if spent(run) {
                        break;
                    }
                    let mut trial = z.clone();
                    trial[j] += sign * step * ranges[j];
                    space.project(&mut trial);
                    if trial[j] == z[j] {
                        break;
                    }
                    match fitted.evaluate_against(&trial, Some(&best)) {
                        Some(f) if f.better_than(&best) => {
                            z = trial;
                            best = f;
                            moved = true;
                        }
                        _ => break,
                    }
                }
            }
        }
        if !moved {
            step *= 0.5;
        }
    }
    if best.better_than(&start) {
        fitted.decision(&z).map(|x| (x, best))
    } else {
        None
    }
}
