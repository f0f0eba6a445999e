//! The paper's particle swarm (Chen et al. 2018, docs/model.md (14), (15)) over the fitted
//! parametrisation: each particle is a placement, a delay and one window fraction per vehicle,
//! and the turning radii follow from an exact fit ([`reform_core::placement_fit`]) instead of
//! being searched.
//!
//! A candidate `z = (p, s, f_1 .. f_n)` aims at the forming time `T(p) (1 + s)`, `T(p)` the
//! placement's earliest (docs/model.md (13a)), with vehicle `i` at fraction `f_i` of its arrival
//! window ([`FitAim::vehicle_fractions`]: 0 flies the least stretch, at `v_min`, 1 arrives at T
//! at full speed); the fit gives the radii, and the candidate is the planner's objective at
//! `(p, radii)`. Every candidate thus meets every vehicle's arrival window by construction
//! (where a fit exists), and the swarm searches only what the windows leave open: the
//! separation, through the placement, the forming time and who flies fast or slow.
//!
//! Why: on the wide bench population the optima that the placement search and the swarms over
//! the radii miss form far later than `T(p)` (1.4 to 2.2 times) with every vehicle at an end
//! of its window (at `v_min` or arriving at T at `v_max`) and the separation at `d_min`: a
//! thin set of radii, but a box of `(s, f)` whose corners hold it. In the radii a swarm finds
//! such a set by chance; here it is a face of the search box.
//!
//! Used by the hybrid ([`crate::hybrid`], its step 2b) through [`run_fitted_swarm`]: a swarm
//! of its own over a [`FittedObjective`] that wraps the run's counted objective, so that every
//! evaluation and every Dubins query of the fits is counted in the run, and the run keeps the
//! best plan.

use crate::pso::{Pso, Swarm};
use reform_core::counted::EXHAUSTED;
use reform_core::executor::{Run, Solver, Step};
use reform_core::observer::{Observer, Progress};
use reform_core::optimizer::{Budget, Fitness, Minimizer, Objective, SearchSpace};
use reform_core::placement_fit::{EarliestArrivals, FitAim, PlacementFit, WindowFractions};
use reform_core::CoreError;
use std::ops::ControlFlow;

/// Largest delay `s` of the view's default box ([`FittedObjective::new`]): the forming time
/// aimed at is at most twice the placement's earliest. The optima of the wide population that
/// need a later T than the placement search's aims lie at 1.4 to 2.2 times `T(p)`. The hybrid
/// sets a box of its own ([`FittedObjective::with_max_delay`], [`crate::hybrid::fitted_max_delay`]):
/// up to the best plan found so far, where a fixed box up to 2.5 times did worse (the swarm
/// spread over later times that never win).
pub const MAX_DELAY: f64 = 1.0;

/// How close each vehicle's fit comes to its fraction, as a fraction of its window: 0.3 %, so
/// that the swarm's moves of a fraction by less than a percent are distinct candidates.
pub const FIT_TOLERANCE: f64 = 0.003;

/// Counted evaluations one fitted candidate costs, for the swarm's iteration count: one
/// evaluation and the fit's Dubins queries (1.8 to 2.5 on the wide bench population; the
/// upper end, so that the swarm's schedule of inertia runs its course within its share).
pub const FIT_COST: f64 = 2.5;

/// The fitness of a candidate whose placement has no fit (a slot that cannot be reached, or a
/// vehicle that cannot arrive as late as T on any radius): infeasible, worse than any
/// candidate the planner's objective returns.
pub(crate) const UNFIT: Fitness = Fitness {
    value: f64::MAX,
    violation: f64::MAX,
    tie_break: 0.0,
};

/// The planner's objective seen through the fitted parametrisation (module docs).
pub struct FittedObjective<'a> {
    /// The objective of the decision vectors `(placement, radii)`.
    inner: &'a dyn Objective,
    /// Its placement-level view.
    fit: &'a dyn PlacementFit,
    /// Free placement variables.
    k: usize,
    /// Vehicles.
    n: usize,
    /// Largest delay `s` of the box ([`FittedObjective::with_max_delay`]).
    max_delay: f64,
    /// Whether its fits move T no later than a loiter needs ([`FitAim::loiter`],
    /// [`FittedObjective::with_loiter`]).
    loiter: bool,
}

impl<'a> FittedObjective<'a> {
    /// The fitted view of `inner` (`None` when it has no placement-level view).
    pub fn new(inner: &'a dyn Objective) -> Option<Self> {
        let fit = inner.placement_fit()?;
        Some(FittedObjective {
            inner,
            fit,
            k: fit.placement_dimension(),
            n: fit.vehicle_count(),
            max_delay: MAX_DELAY,
            loiter: false,
        })
    }

    /// The same view with every fit's [`FitAim::loiter`] set to `loiter` (off by default): a
    /// vehicle whose length jumps over its window and that no elongation reaches moves T no
    /// later than its path at `R_min` with one loiter needs, not past the jump.
    pub fn with_loiter(self, loiter: bool) -> Self {
        FittedObjective { loiter, ..self }
    }

    /// The same view with the delay box `[0, max_delay]` instead of `[0, MAX_DELAY]`.
    ///
    /// # Errors
    /// [`CoreError`] naming `max_delay` when it is not finite and positive.
    pub fn with_max_delay(self, max_delay: f64) -> Result<Self, CoreError> {
        if !(max_delay.is_finite() && max_delay > 0.0) {
            return Err(CoreError::invalid(
                "max_delay",
                max_delay,
                "must be finite and positive",
            ));
        }
        Ok(FittedObjective { max_delay, ..self })
    }

    /// Free placement variables (the first entries of `z` and of a decision vector).
    pub fn placement_dimension(&self) -> usize {
        self.k
    }

    /// Vehicles (one window fraction each in `z`).
    pub fn vehicle_count(&self) -> usize {
        self.n
    }

    /// The largest delay `s` of the box.
    pub fn max_delay(&self) -> f64 {
        self.max_delay
    }

    /// The box of `z`: the placement's part of `outer` (the objective's own space), the delay in
    /// `[0, max_delay]` ([`FittedObjective::max_delay`]), each fraction in `[0, 1]`.
    ///
    /// # Errors
    /// [`CoreError`] when `outer` is shorter than the placement.
    pub fn search_space(&self, outer: &SearchSpace) -> Result<SearchSpace, CoreError> {
        let k = self.k;
        if outer.dimension() < k {
            return Err(CoreError::invalid(
                "space.dimension",
                outer.dimension(),
                format!("is below the placement's {k} variables"),
            ));
        }
        let mut lower = outer.lower[..k].to_vec();
        let mut upper = outer.upper[..k].to_vec();
        let mut periodic = outer.periodic[..k].to_vec();
        lower.extend(std::iter::repeat_n(0.0, 1 + self.n));
        upper.push(self.max_delay);
        upper.extend(std::iter::repeat_n(1.0, self.n));
        periodic.extend(std::iter::repeat_n(false, 1 + self.n));
        SearchSpace::new(lower, upper, periodic)
    }

    /// The decision vector `(placement, radii)` of `z`, fitted (`None`: no fit, a slot that
    /// cannot be reached or a vehicle that cannot arrive as late as T on any radius).
    pub fn decision(&self, z: &[f64]) -> Option<Vec<f64>> {
        self.decision_near(z, None)
    }

    /// [`FittedObjective::decision`] with each vehicle's radius fitted near the radius of the
    /// decision vector `near` where its aim can be met there ([`FitAim::near_radii_m`]; `None`,
    /// or `near` of another dimension: as `decision`). `decision_near(coordinates(x), x)` is
    /// `x` itself up to the fit's tolerance, where `decision(coordinates(x))` can be another
    /// plan: a vehicle that `x` elongates at its radius (often `R_min`) is fitted to another
    /// radius, or its fit meets a jump of the length with no elongation and moves T later.
    pub fn decision_near(&self, z: &[f64], near: Option<&[f64]>) -> Option<Vec<f64>> {
        let k = self.k;
        let near_radii_m = near.filter(|x| x.len() == k + self.n).map(|x| &x[k..]);
        let placement = &z[..k];
        let (earliest, aim) = self.delay_aim(placement, z[k])?;
        let aim = FitAim {
            vehicle_fractions: Some(&z[k + 1..]),
            near_radii_m,
            ..aim
        };
        self.fit.fit(placement, &earliest, aim)?.x
    }

    /// The earliest arrivals at `placement` and the aim of the forming time `T(p) (1 +
    /// delay)` there, with no fractions or radii to stay near yet (`None`: no finite `T(p)`,
    /// or the budget is spent).
    fn delay_aim(&self, placement: &[f64], delay: f64) -> Option<(EarliestArrivals, FitAim<'static>)> {
        let earliest = self.fit.earliest(placement)?;
        if !earliest.latest_s.is_finite() {
            return None;
        }
        let aim = FitAim {
            not_before_s: earliest.latest_s * (1.0 + delay),
            window_fraction: 0.5,
            vehicle_fractions: None,
            tolerance: FIT_TOLERANCE,
            elongate: true,
            near_radii_m: None,
            loiter: self.loiter,
        };
        Some((earliest, aim))
    }

    /// The decision vector of every vertex of the window fractions at `placement` and
    /// `delay`: for vertex `v` in `0..2^n`, [`FittedObjective::decision`] of the point with
    /// vehicle `i` at fraction `(v >> i) & 1` ([`PlacementFit::fit_vertices`]: each vehicle is
    /// fitted at each end of its window once, not once per vertex). `None` when the placement
    /// has no finite earliest forming time, the vehicles are too many, or the budget is spent.
    pub fn vertex_decisions(&self, placement: &[f64], delay: f64) -> Option<Vec<Option<Vec<f64>>>> {
        let (earliest, aim) = self.delay_aim(placement, delay)?;
        let fits = self.fit.fit_vertices(placement, &earliest, aim)?;
        Some(fits.fits.into_iter().map(|f| f.x).collect())
    }

    /// The inner objective's fitness of `decision_near(z, near)` against `bound`
    /// ([`Objective::evaluate_against`]), with that decision vector; a `z` without a fit is
    /// the fitness of no fit (infeasible, worse than any candidate) with no decision vector.
    pub fn evaluate_near(
        &self,
        z: &[f64],
        near: Option<&[f64]>,
        bound: Option<&Fitness>,
    ) -> Option<(Fitness, Option<Vec<f64>>)> {
        match self.decision_near(z, near) {
            Some(x) => self.inner.evaluate_against(&x, bound).map(|f| (f, Some(x))),
            None => Some((UNFIT, None)),
        }
    }

    /// The point `z` of the fitted parametrisation that the decision vector `x` corresponds to
    /// (its placement, delay and window fractions, [`PlacementFit::window_fractions`]; the
    /// delay clamped to `[0, max_delay]`), so that `decision(z)` is `x` up to the fit's
    /// tolerance. `None` when `x` has no finite forming time or its placement no finite
    /// earliest one.
    pub fn coordinates(&self, x: &[f64]) -> Option<Vec<f64>> {
        let (delay, w) = self.delay_and_fractions(x)?;
        let mut z = x[..self.k].to_vec();
        z.push(delay.clamp(0.0, self.max_delay));
        z.extend(w.fractions);
        Some(z)
    }

    /// The delay of the decision vector `x`, its forming time over its placement's earliest
    /// less one, not clamped to the box (`None` as for [`FittedObjective::coordinates`]).
    pub fn delay(&self, x: &[f64]) -> Option<f64> {
        self.delay_and_fractions(x).map(|(d, _)| d)
    }

    fn delay_and_fractions(&self, x: &[f64]) -> Option<(f64, WindowFractions)> {
        let placement = x.get(..self.k)?;
        let w = self.fit.window_fractions(x)?;
        let earliest = self.fit.earliest(placement)?.latest_s;
        if !(earliest.is_finite() && earliest > 0.0) {
            return None;
        }
        Some((w.formation_time_s / earliest - 1.0, w))
    }
}

impl Objective for FittedObjective<'_> {
    fn dimension(&self) -> usize {
        self.k + 1 + self.n
    }

    fn evaluate(&self, z: &[f64]) -> Fitness {
        self.decision(z).map_or(UNFIT, |x| self.inner.evaluate(&x))
    }

    fn evaluate_against(&self, z: &[f64], bound: Option<&Fitness>) -> Option<Fitness> {
        match self.decision(z) {
            Some(x) => self.inner.evaluate_against(&x, bound),
            None => Some(UNFIT),
        }
    }

    fn infeasible_offset(&self) -> f64 {
        self.inner.infeasible_offset()
    }
}

/// Stops the fitted swarm after the first iteration at which the run has counted `at`
/// evaluations (the check is between iterations, so the stop does not depend on the order
/// in which the particles of an iteration are evaluated in parallel).
struct StopAt<'r> {
    run: &'r Run<'r>,
    at: usize,
}

impl Observer for StopAt<'_> {
    fn observe(&mut self, _progress: &Progress<'_>) -> ControlFlow<()> {
        if self.run.evaluations() >= self.at {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

/// The paper's swarm with some initial particles replaced by given points
/// ([`Pso::init_seeded`]): the fitted swarm started from the earlier steps' best plans.
#[derive(Debug)]
struct SeededPso<'a> {
    pso: &'a Pso,
    /// Points of the swarm's own space.
    seeds: &'a [Vec<f64>],
}

impl Solver for SeededPso<'_> {
    type State = Swarm;

    fn name(&self) -> String {
        Solver::name(self.pso)
    }

    fn validate(&self, budget: Budget) -> Result<(), CoreError> {
        Solver::validate(self.pso, budget)
    }

    fn init(&self, run: &Run<'_>) -> Result<Swarm, CoreError> {
        let q_max = self.pso.iterations(run.budget())?;
        self.pso.init_seeded(run, self.seeds, q_max)
    }

    fn next_iter(&self, run: &Run<'_>, state: &mut Swarm) -> Result<Step, CoreError> {
        self.pso.next_iter(run, state)
    }

    fn within<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        Solver::within(self.pso, f)
    }
}

/// Runs `pso` over the fitted view of `run`'s objective with about `evaluations` of the run's
/// budget (it stops after the iteration that reaches them), its random streams from `seed`,
/// with the decision vectors `starts` (converted to the fitted parametrisation,
/// [`FittedObjective::coordinates`]; those without a fitted point left out) in place of some
/// of its initial particles; returns the best decision vector it found and its fitness
/// (`None`: the objective has no placement-level view, or the swarm found nothing a fit
/// reaches). The run's counter sees every evaluation and query, and keeps the best plan like
/// any other step's.
///
/// # Errors
/// [`CoreError`] from the swarm's settings.
pub fn run_fitted_swarm(
    pso: &Pso,
    run: &Run<'_>,
    evaluations: usize,
    seed: u64,
    starts: &[Vec<f64>],
    max_delay: f64,
) -> Result<Option<(Vec<f64>, Fitness)>, CoreError> {
    let inner: &dyn Objective = run.objective();
    let Some(fitted) = FittedObjective::new(inner) else {
        return Ok(None);
    };
    let fitted = fitted.with_max_delay(max_delay)?;
    let space = fitted.search_space(run.space())?;
    let candidates = ((evaluations as f64 / FIT_COST) as usize).max(2 * pso.particles.max(1));
    let mut stop = StopAt {
        run,
        at: run.evaluations().saturating_add(evaluations),
    };
    let seeds: Vec<Vec<f64>> = starts.iter().filter_map(|x| fitted.coordinates(x)).collect();
    let solver = SeededPso { pso, seeds: &seeds };
    let r = solver.minimize_observed(&fitted, &space, Budget::Evaluations(candidates), seed, &mut stop)?;
    let best = fitted.decision(&r.best_x).and_then(|x| {
        let f = run.evaluate(&x)?;
        (f.value < EXHAUSTED.value).then_some((x, f))
    });
    Ok(best)
}
