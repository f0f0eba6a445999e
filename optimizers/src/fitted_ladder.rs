//! A deterministic search for feasible plans, or for plans better than a given one, over the
//! vertices of the fitted parametrisation ([`crate::fitted_swarm`]): at a few placements,
//! every vehicle at an end of its window (window fraction 0 or 1, `2^n` combinations) on a
//! ladder of forming times ([`vertex_ladder`], [`vertex_ladder_against`]).
//!
//! Why: on the wide bench population the plans that the swarms rarely find put every vehicle
//! at an end of its window (flying at `v_min`, or arriving at T at `v_max`) and form far later
//! than the placement's earliest `T(p)`; the optimum of a problem that lies beyond the
//! placement's box lies on its faces, often in a corner. On a five-vehicle problem whose only
//! plans form at 1.7-2.2 times `T(p)` at a corner of the box, with the fractions
//! `(0, 1, 0, 0, 1)` or `(1, 1, 0, 0, 1)`, a swarm over `z` reached them with one seed of
//! eight: 2 of the 32 vertices of the fractions, a band of a third of the delays and a
//! corner of the placement are too small a target for 30 particles, while a ladder of the
//! vertices at the corners holds a few thousand fits at most.
//!
//! The ladder: for each delay of [`ladder_delays`] (coarse to fine over `(0, max_delay]`, so
//! that a wide band of feasible delays is met early wherever it lies; delay 0 is left to the
//! placement search's aims; [`improving_ladder_delays`], down to eighths of the box, where a
//! plan is to be beaten), at each placement in the order given, every vertex of the
//! fractions in binary order. The vertices of one placement and delay are fitted at once
//! ([`FittedObjective::vertex_decisions`]): each vehicle's fit at an end of its window does
//! not depend on the others' fractions, so `2 n` vehicle fits serve all `2^n` vertices (on
//! six wide bench problems 7.2 times fewer Dubins queries than a fit per vertex), and a rung
//! costs little more than its `2^n` evaluations. While each vertex was fitted on its own, the
//! ladder's share ran out after two or three rungs at the 17 placements of a two-variable box;
//! on a three-vehicle problem whose plans lie at the seventh rung (problem 6 of base seed
//! 8000) the default then found no plan in four seed draws of eight.
//!
//! Each feasible candidate better than the best so far (than the plan given, at first, if one
//! is) has its delay bisected towards 0 at the same placement and vertex
//! ([`earliest_feasible_delay`]) and becomes the best; the ladder then goes on, every
//! candidate evaluated against the best and every placement and delay whose aimed T is not
//! below it skipped, until its delays are done or the run has counted `stop_at` evaluations.
//! The run keeps every plan, and the hybrid's fitted swarm and polish refine the best. Why
//! on: the first better vertex is often not the best one. On a three-vehicle problem of the
//! wide bench population (problem 32 of base seed 8000) the ladder's first better plan puts
//! the fractions at `(0, 1, 0)` in a corner of the box, 85.8 s, while the bench reference's
//! plan, 83.6 s, is `(0, 0, 1)` at the same corner; over eight seed draws of the wide
//! population, 29 runs of 1,472 are more than 2 % above the reference with a ladder that
//! stops at its first better plan, 19 with one that goes on (with the hybrid's share for it,
//! [`crate::hybrid::IMPROVING_LADDER_SHARE`]). Every fit and evaluation goes through the
//! run's counted objective. On the five-vehicle problem above the first delay, 0.75, finds a
//! plan at the corner after 65 counted evaluations.
//!
//! **Where it can fail.** It finds only plans whose vehicles sit at the ends of their windows
//! at one of the placements tried, at one of the ladder's delays; with more than
//! [`MAX_LADDER_VEHICLES`] vehicles it does nothing (the vertices are too many).

use crate::fitted_swarm::FittedObjective;
use reform_core::executor::Run;
use reform_core::optimizer::{Fitness, Objective};

/// The finest spacing of the ladder's delays, at most: a tenth of the placement's `T(p)` (the
/// band of delays of the five-vehicle corner plans above is 0.48 wide).
pub const LADDER_STEP: f64 = 0.1;

/// The finest division of the delay box (`1024` parts): it bounds the ladder's delays (1,024 at
/// most) for a box wider than 102, T beyond a hundred times `T(p)`, where the spacing alone
/// would not.
pub const MAX_LADDER_PARTS: usize = 1 << 10;

/// The most vehicles the ladder runs for: `2^6 = 64` vertices of the fractions per rung.
pub const MAX_LADDER_VEHICLES: usize = 6;

/// Searches the vertices of the fitted parametrisation of `run`'s objective at each of
/// `placements` (free placement variables) on a ladder of delays up to `max_delay`, until its
/// delays are done or the run has counted `stop_at` evaluations (module docs). Returns the
/// best feasible decision vector it found and its fitness (`None`: none found, the objective
/// has no placement-level view, or there are more than [`MAX_LADDER_VEHICLES`] vehicles).
pub fn vertex_ladder(
    run: &Run<'_>,
    placements: &[Vec<f64>],
    max_delay: f64,
    stop_at: usize,
) -> Option<(Vec<f64>, Fitness)> {
    vertex_ladder_against(run, placements, max_delay, stop_at, None)
}

/// [`vertex_ladder`] for candidates better than `beat` (feasible and earlier; `None`: any
/// feasible one): a placement and delay whose aimed forming time is not below the best so far
/// (`beat`, then the best plan found) is skipped, and each candidate is evaluated against it.
pub fn vertex_ladder_against(
    run: &Run<'_>,
    placements: &[Vec<f64>],
    max_delay: f64,
    stop_at: usize,
    beat: Option<&Fitness>,
) -> Option<(Vec<f64>, Fitness)> {
    let inner: &dyn Objective = run.objective();
    let fit = inner.placement_fit()?;
    let fitted = FittedObjective::new(inner)?
        .with_max_delay(max_delay)
        .ok()?
        .with_loiter(true);
    let (k, n) = (fitted.placement_dimension(), fitted.vehicle_count());
    if n > MAX_LADDER_VEHICLES {
        return None;
    }
    // Each placement's earliest T, for the skip of candidates that aim no earlier than the
    // best plan so far.
    let earliest: Vec<f64> = placements
        .iter()
        .map(|p| {
            if p.len() == k {
                fit.earliest(p).map_or(f64::INFINITY, |e| e.latest_s)
            } else {
                0.0
            }
        })
        .collect();
    let mut z = vec![0.0; k + 1 + n];
    let delays = match beat {
        None => ladder_delays(max_delay),
        Some(_) => improving_ladder_delays(max_delay),
    };
    let mut bound = beat.copied();
    let mut found: Option<(Vec<f64>, Fitness)> = None;
    for delay in delays {
        for (placement, t) in placements.iter().zip(&earliest) {
            if placement.len() != k || bound.is_some_and(|b| t * (1.0 + delay) >= b.value) {
                continue;
            }
            if run.evaluations() >= stop_at || run.exhausted() {
                return found;
            }
            // Every vertex's radii at once: each vehicle fitted at each end of its window.
            let Some(decisions) = fitted.vertex_decisions(placement, delay) else {
                continue;
            };
            for (vertex, x) in decisions.iter().enumerate() {
                if run.evaluations() >= stop_at || run.exhausted() {
                    return found;
                }
                let Some(x) = x else { continue };
                if let Some(f) = inner.evaluate_against(x, bound.as_ref()) {
                    if f.is_feasible() && bound.is_none_or(|b| f.better_than(&b)) {
                        z[..k].copy_from_slice(placement);
                        z[k] = delay;
                        for (i, f) in z[k + 1..].iter_mut().enumerate() {
                            *f = ((vertex >> i) & 1) as f64;
                        }
                        let (x, f) = earliest_feasible_delay(run, &fitted, z.clone(), x.clone(), f, stop_at);
                        found = Some((x, f));
                        bound = Some(f);
                    }
                }
            }
        }
    }
    found
}

/// Bisection steps of the delay of the ladder's plan ([`earliest_feasible_delay`]): 12 halve
/// the bracket `[0, rung]` to a 4,096th of the rung (a hundredth of a second at a rung of
/// 0.75 and `T(p)` of 60 s), for about 30 counted evaluations with three vehicles. On the wide
/// bench population (eight seed draws) 41 runs of 1,472 are more than 2 % above the reference
/// with them, 43 without (a three-vehicle corner problem 1.4-2.6 % above it, against
/// 1.8-3.1 %); 6 steps do the same.
pub const DELAY_BISECTIONS: usize = 12;

/// The earliest feasible delay of the ladder's plan `z` (its decision vector `x`, fitness `f`)
/// at its placement and vertex, by bisection of `[0, rung]` ([`DELAY_BISECTIONS`] steps; the
/// rung is `z`'s delay, feasible): each midpoint that is feasible and earlier becomes the
/// plan. Feasibility need not be monotone in the delay, so this is the lower end of a
/// bracket, not the least feasible delay; the plan returned (decision vector and fitness) is
/// never worse than `x`. Stops early at `stop_at` counted evaluations; a `z` of another
/// dimension than `fitted`'s returns `x` as it is.
pub fn earliest_feasible_delay(
    run: &Run<'_>,
    fitted: &FittedObjective<'_>,
    z: Vec<f64>,
    mut x: Vec<f64>,
    mut f: Fitness,
    stop_at: usize,
) -> (Vec<f64>, Fitness) {
    let k = fitted.placement_dimension();
    if z.len() != fitted.dimension() {
        return (x, f);
    }
    let (mut lo, mut hi) = (0.0, z[k]);
    let mut trial = z;
    for _ in 0..DELAY_BISECTIONS {
        if run.evaluations() >= stop_at || run.exhausted() {
            break;
        }
        trial[k] = 0.5 * (lo + hi);
        match fitted.evaluate_near(&trial, None, Some(&f)) {
            Some((g, Some(at))) if g.is_feasible() => {
                hi = trial[k];
                f = g;
                x = at;
            }
            _ => lo = trial[k],
        }
    }
    (x, f)
}

/// The ladder's delays in `(0, max_delay]`, coarse to fine: `max_delay` times `1/2`, then `1/4,
/// 3/4`, then `1/8, 3/8, ..`, each level halving the spacing while it stays at least half of
/// [`LADDER_STEP`], then `max_delay` itself (16 delays for `max_delay` 1.5).
pub fn ladder_delays(max_delay: f64) -> Vec<f64> {
    delays_down_to(max_delay, LADDER_STEP * 0.5)
}

/// The delays of the ladder for a better plan ([`vertex_ladder_against`] with a plan to
/// beat): as [`ladder_delays`], but always down to a spacing of `max_delay /`
/// [`IMPROVING_DELAY_PARTS`] at least (8 delays for a box below 0.4).
///
/// Why: that ladder's box ends at the best plan's delay ([`crate::hybrid::fitted_max_delay`]),
/// often a few hundredths (0.07 on the three-vehicle problem of
/// [`crate::hybrid::LADDER_FACE_POINTS`]), where [`ladder_delays`] gives the box's end alone,
/// whose candidates aim no earlier than the best and are all skipped.
pub fn improving_ladder_delays(max_delay: f64) -> Vec<f64> {
    delays_down_to(
        max_delay,
        (LADDER_STEP * 0.5).min(max_delay / IMPROVING_DELAY_PARTS as f64),
    )
}

/// The finest division of the improving ladder's box ([`improving_ladder_delays`]).
pub const IMPROVING_DELAY_PARTS: usize = 8;

/// The delays in `(0, max_delay]` coarse to fine, halving the spacing while it stays at least
/// `spacing` (and the parts at most [`MAX_LADDER_PARTS`]), then `max_delay` itself.
fn delays_down_to(max_delay: f64, spacing: f64) -> Vec<f64> {
    let mut delays = vec![];
    let mut parts = 2usize;
    // The spacing ends the loop first for any box below MAX_LADDER_PARTS * 2 * spacing.
    while max_delay / parts as f64 >= spacing && parts <= MAX_LADDER_PARTS {
        delays.extend((1..parts).step_by(2).map(|i| max_delay * i as f64 / parts as f64));
        parts *= 2;
    }
    delays.push(max_delay);
    delays
}
