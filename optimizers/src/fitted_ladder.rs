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
//! placement and delay whose aimed T is not below it skipped, until its delays are done or the run has counted `stop_at` evaluations.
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
//! **Near misses** ([`vertex_ladder_search`], [`near_miss_line`]). The ladder also keeps its
//! infeasible candidate of least violation that forms earlier than every plan to beat. Where
//! the plans of a placement and vertex lie in a band of delays narrower than the rungs, the
//! rung next to the band misses it by a little, and its violation falls towards the band: a
//! golden-section search of the violation along the delay, within the rungs next to it,
//! reaches the band, and the hybrid polishes the plan it finds
//! ([`crate::hybrid::NEAR_MISS_SHARE`]). On a three-vehicle problem of the wide bench
//! population (problem 6 of base seed 8000) the plans of the vertex `(0, 1, 1)` at the edge
//! point `x = 20.67`, `y` at its lower end, form at delays 1.27-1.31, between the rungs
//! 1.3125 and 1.219 of a box of 1.5 (violations 0.7 and 1.7 m) or 1.165 and 1.359 of a box of
//! 1.55 (2.8 and 3.0 m); the line finds them within 5 points and the polish comes to 44.25 s,
//! 0.25 % above the bench reference's 44.142 s, where half the seed draws of the default
//! without it stopped at a 50.8 s plan a swarm found.
//!
//! **Where it can fail.** It finds only plans whose vehicles sit at the ends of their windows
//! at one of the placements tried, at one of the ladder's delays; with more than
//! [`MAX_LADDER_VEHICLES`] vehicles it does nothing (the vertices are too many).

use crate::fitted_swarm::{FittedObjective, UNFIT};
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
/// (`beat`, then the best plan found) is skipped, and a feasible candidate must beat it.
pub fn vertex_ladder_against(
    run: &Run<'_>,
    placements: &[Vec<f64>],
    max_delay: f64,
    stop_at: usize,
    beat: Option<&Fitness>,
) -> Option<(Vec<f64>, Fitness)> {
    vertex_ladder_search(run, placements, max_delay, stop_at, beat).best
}

/// What the vertex ladder found ([`vertex_ladder_search`]).
#[derive(Debug, Clone, Default)]
pub struct LadderOutcome {
    /// The best feasible decision vector found and its fitness, better than the plan to beat.
    pub best: Option<(Vec<f64>, Fitness)>,
    /// The infeasible candidate of least violation whose forming time is below that of every
    /// plan to beat (the one given and the ladder's own), with its fitness: where the feasible
    /// plans of a placement and vertex lie in a band of delays narrower than the rungs, the
    /// rung next to the band misses it by a little, and a local search from there reaches it
    /// (module docs, "Near misses").
    pub near_miss: Option<NearMiss>,
}

/// The vertex ladder's infeasible candidate of least violation whose forming time is below
/// that of every plan to beat ([`LadderOutcome::near_miss`]).
#[derive(Debug, Clone, PartialEq)]
pub struct NearMiss {
    /// Its decision vector.
    pub x: Vec<f64>,
    /// Its point of the fitted parametrisation: placement, delay, every fraction 0 or 1.
    pub z: Vec<f64>,
    /// Its fitness (infeasible).
    pub fitness: Fitness,
    /// The spacing of the ladder's delays where it stopped: the delays next to the near miss's
    /// that the ladder tried at its placement and vertex are at most this far from it.
    pub spacing: f64,
    /// The ladder's delay box.
    pub max_delay: f64,
}

/// [`vertex_ladder_against`], also returning the ladder's near miss ([`LadderOutcome`]).
/// Each candidate is evaluated against the near miss so far (as an infeasible bound, so the
/// violation of a candidate that beats it is exact), not against the plan to beat.
pub fn vertex_ladder_search(
    run: &Run<'_>,
    placements: &[Vec<f64>],
    max_delay: f64,
    stop_at: usize,
    beat: Option<&Fitness>,
) -> LadderOutcome {
    let delays = match beat {
        None => ladder_delays(max_delay),
        Some(_) => improving_ladder_delays(max_delay),
    };
    vertex_rungs(run, placements, &delays, max_delay, stop_at, beat)
}

/// [`vertex_ladder_search`] on the rungs `delays` (in that order, each in `[0, max_delay]`)
/// instead of the ladder's own: the hybrid's rung at delay 0
/// ([`crate::hybrid::ZERO_DELAY_RUNG_SHARE`]).
pub fn vertex_rungs(
    run: &Run<'_>,
    placements: &[Vec<f64>],
    delays: &[f64],
    max_delay: f64,
    stop_at: usize,
    beat: Option<&Fitness>,
) -> LadderOutcome {
    let mut out = LadderOutcome::default();
    let inner: &dyn Objective = run.objective();
    let (Some(fit), Some(fitted)) = (inner.placement_fit(), ladder_view(inner, max_delay)) else {
        return out;
    };
    let (k, n) = (fitted.placement_dimension(), fitted.vehicle_count());
    if n > MAX_LADDER_VEHICLES {
        return out;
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
    let mut bound = beat.copied();
    // The spacing of the delays tried so far (coarse to fine, so that of the level reached).
    let mut spacing = max_delay;
    for (level, &delay) in delays.iter().enumerate() {
        spacing = delays[..level]
            .iter()
            .map(|d| (d - delay).abs())
            .filter(|d| *d > 0.0)
            .fold(spacing, f64::min);
        for (placement, t) in placements.iter().zip(&earliest) {
            if placement.len() != k || bound.is_some_and(|b| t * (1.0 + delay) >= b.value) {
                continue;
            }
            if run.evaluations() >= stop_at || run.exhausted() {
                return out;
            }
            // Every vertex's radii at once: each vehicle fitted at each end of its window.
            let Some(decisions) = fitted.vertex_decisions(placement, delay) else {
                continue;
            };
            for (vertex, x) in decisions.iter().enumerate() {
                if run.evaluations() >= stop_at || run.exhausted() {
                    return out;
                }
                let Some(x) = x else { continue };
                // Against the near miss, an infeasible bound: a feasible candidate beats it
                // (and is exact), an infeasible one only with a lower violation (exact then).
                let against = out.near_miss.as_ref().map(|n| n.fitness);
                let Some(f) = inner.evaluate_against(x, against.as_ref()) else {
                    continue;
                };
                z[..k].copy_from_slice(placement);
                z[k] = delay;
                for (i, f) in z[k + 1..].iter_mut().enumerate() {
                    *f = ((vertex >> i) & 1) as f64;
                }
                if f.is_feasible() {
                    if bound.is_none_or(|b| f.better_than(&b)) {
                        let (x, f) = earliest_feasible_delay(run, &fitted, z.clone(), x.clone(), f, stop_at);
                        out.best = Some((x, f));
                        bound = Some(f);
                        // A near miss no earlier than the new plan is no longer one.
                        if out.near_miss.as_ref().is_some_and(|n| n.fitness.value >= f.value) {
                            out.near_miss = None;
                        }
                    }
                } else if bound.is_none_or(|b| f.value < b.value)
                    && out.near_miss.as_ref().is_none_or(|n| f.better_than(&n.fitness))
                {
                    out.near_miss = Some(NearMiss {
                        x: x.clone(),
                        z: z.clone(),
                        fitness: f,
                        spacing,
                        max_delay,
                    });
                }
            }
        }
    }
    out
}

/// The view the ladder fits through: the fitted parametrisation with delays up to
/// `max_delay`, its fits loitering ([`FittedObjective::with_loiter`]).
fn ladder_view(inner: &dyn Objective, max_delay: f64) -> Option<FittedObjective<'_>> {
    Some(
        FittedObjective::new(inner)?
            .with_max_delay(max_delay)
            .ok()?
            .with_loiter(true),
    )
}

/// Golden-section steps of the line search along the delay from the ladder's near miss
/// ([`near_miss_line`]): 12 shrink its bracket, twice the ladder's spacing, by `0.618^12`, to
/// about a 300th of the spacing (a few thousandths of `T(p)`).
pub const NEAR_MISS_LINE_STEPS: usize = 12;

/// A line search along the delay from the ladder's near miss, at its placement and vertex: a
/// golden-section search of the least violation over the delays within its
/// [`NearMiss::spacing`] (the bracket of the rungs next to it), which stops at the first
/// feasible point and then bisects that point's delay towards 0
/// ([`earliest_feasible_delay`]). Returns the best decision vector it evaluated and its
/// fitness (feasible or not; `None` when it evaluated none), within [`NEAR_MISS_LINE_STEPS`]
/// steps and `stop_at` counted evaluations.
///
/// Why: the violation of a vertex along the delay falls towards a band of feasible delays
/// from either side, and a band narrower than the rungs is met by neither rung: on a
/// three-vehicle problem of the wide bench population (problem 6 of base seed 8000) the
/// plans of a vertex at an edge point of the box form at delays 1.27-1.31, between the rungs
/// 1.165 and 1.359 (violations 2.8 and 3.0 m), and a compass search from the rung at 1.165
/// stops at a violation of 1.2 m.
pub fn near_miss_line(run: &Run<'_>, near: &NearMiss, stop_at: usize) -> Option<(Vec<f64>, Fitness)> {
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    let inner: &dyn Objective = run.objective();
    let fitted = ladder_view(inner, near.max_delay)?;
    let k = fitted.placement_dimension();
    if near.z.len() != fitted.dimension() {
        return None;
    }
    let spent = |run: &Run<'_>| run.evaluations() >= stop_at || run.exhausted();
    let mut best: Option<(Vec<f64>, Fitness, f64)> = None;
    let evaluate = |delay: f64, best: &mut Option<(Vec<f64>, Fitness, f64)>| -> Fitness {
        let mut z = near.z.clone();
        z[k] = delay;
        match fitted.evaluate_near(&z, None, None) {
            Some((f, Some(x))) => {
                if best.as_ref().is_none_or(|(_, b, _)| f.better_than(b)) {
                    *best = Some((x, f, delay));
                }
                f
            }
            _ => UNFIT,
        }
    };
    let (mut a, mut b) = (
        (near.z[k] - near.spacing).max(0.0),
        (near.z[k] + near.spacing).min(near.max_delay),
    );
    let mut c = b - INV_PHI * (b - a);
    let mut e = a + INV_PHI * (b - a);
    if spent(run) {
        return None;
    }
    let mut fc = evaluate(c, &mut best);
    if spent(run) || fc.is_feasible() {
        return finish(run, &fitted, near, best, stop_at);
    }
    let mut fe = evaluate(e, &mut best);
    if fc.value == near.fitness.value && fe.value == near.fitness.value {
        // The delay does not move the plan here (every fit lands on the same forming time,
        // past a jump of a length, say): no band to find along it.
        return finish(run, &fitted, near, best, stop_at);
    }
    for _ in 0..NEAR_MISS_LINE_STEPS {
        if spent(run) || fe.is_feasible() {
            break;
        }
        if fc.better_than(&fe) {
            b = e;
            e = c;
            fe = fc;
            c = b - INV_PHI * (b - a);
            fc = evaluate(c, &mut best);
            if fc.is_feasible() {
                break;
            }
        } else {
            a = c;
            c = e;
            fc = fe;
            e = a + INV_PHI * (b - a);
            fe = evaluate(e, &mut best);
        }
    }
    finish(run, &fitted, near, best, stop_at)
}

/// The end of [`near_miss_line`]: a feasible best has its delay bisected towards 0.
fn finish(
    run: &Run<'_>,
    fitted: &FittedObjective<'_>,
    near: &NearMiss,
    best: Option<(Vec<f64>, Fitness, f64)>,
    stop_at: usize,
) -> Option<(Vec<f64>, Fitness)> {
    let (x, f, delay) = best?;
    if !f.is_feasible() {
        return Some((x, f));
    }
    let mut z = near.z.clone();
    z[fitted.placement_dimension()] = delay;
    Some(earliest_feasible_delay(run, fitted, z, x, f, stop_at))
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
