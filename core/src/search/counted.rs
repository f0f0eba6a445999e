//! The evaluation-counting objective: the [`Executor`](crate::executor::Executor) runs every
//! solver through it, so evaluations are counted rather than trusted from settings, the
//! evaluation budget is enforced, and the best point is recorded in the same form for every
//! method. The bench wraps objectives in one too, to credit any [`Minimizer`] only with what it
//! really spent.
//!
//! The placement-level work of [`PlacementFit`] (Dubins queries of the earliest arrivals and
//! of the radius fits) is charged too, each query at `1 / (QUERIES_PER_VEHICLE n)` evaluation
//! for `n` vehicles ([`QUERIES_PER_VEHICLE`]). Charged queries count against the same cap.
//!
//! [`Minimizer`]: crate::optimizer::Minimizer

use crate::optimizer::{Budget, Fitness, HistoryPoint, Objective, OptimizationResult};
use crate::placement_fit::{
    EarliestArrivals, EarliestDrift, FitAim, FittedPlacement, PlacementFit, VertexFits, WindowFractions,
};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// The fitness given to an evaluation asked for after the budget is spent: NaN sorts last in
/// [`Fitness::compare`], so such a candidate can never become the best.
pub const EXHAUSTED: Fitness = Fitness {
    value: f64::NAN,
    violation: f64::NAN,
    tie_break: 0.0,
};

/// Dubins queries charged as one evaluation, per vehicle: a full evaluation computes `n`
/// paths and scans the separation of `n (n - 1) / 2` pairs; for three vehicles it costs
/// 3.9 us against 85 ns per query (README figures), 45 queries. Charging `4 n` queries (12 for
/// three vehicles) keeps the charge above the true cost by about four times for three
/// vehicles, and more for larger groups, whose evaluations grow with the pairs.
pub const QUERIES_PER_VEHICLE: usize = 4;

/// What the counter has seen so far.
#[derive(Debug, Default)]
struct Record {
    best: Option<(Vec<f64>, Fitness)>,
    history: Vec<HistoryPoint>,
}

/// An [`Objective`] wrapper that counts evaluations, refuses those beyond its cap, and keeps
/// the best point seen and the history of improvements (one [`HistoryPoint`] per improvement,
/// `iteration` being the evaluation index).
#[derive(Debug)]
pub struct CountedObjective<'a, O: Objective + ?Sized> {
    inner: &'a O,
    cap: Option<usize>,
    requested: AtomicUsize,
    /// Dubins queries of placement-level work, charged at `1 / n` evaluation each.
    queries: AtomicUsize,
    record: Mutex<Record>,
}

impl<'a, O: Objective + ?Sized> CountedObjective<'a, O> {
    /// Wraps `inner`; with `cap = Some(n)` at most `n` evaluations reach it.
    pub fn new(inner: &'a O, cap: Option<usize>) -> Self {
        CountedObjective {
            inner,
            cap,
            requested: AtomicUsize::new(0),
            queries: AtomicUsize::new(0),
            record: Mutex::new(Record::default()),
        }
    }

    /// The cap a [`Budget`] sets: `Evaluations(n)` caps at `n`; `Iterations` leaves the count
    /// to the method (each method documents how many evaluations an iteration costs).
    pub fn cap_of(budget: Budget) -> Option<usize> {
        match budget {
            Budget::Evaluations(n) => Some(n),
            Budget::Iterations(_) => None,
        }
    }

    /// Evaluations that reached the inner objective, plus the charged placement-level work
    /// (module docs).
    pub fn evaluations(&self) -> usize {
        let r = self.requested.load(Ordering::SeqCst) + self.charged();
        self.cap.map_or(r, |c| r.min(c))
    }

    /// Evaluations charged for placement-level Dubins queries.
    fn charged(&self) -> usize {
        let n = self.inner.placement_fit().map_or(1, |p| p.vehicle_count().max(1));
        self.queries
            .load(Ordering::SeqCst)
            .div_ceil(QUERIES_PER_VEHICLE * n)
    }

    /// Evaluations asked for, including refused ones beyond the cap.
    pub fn requested(&self) -> usize {
        self.requested.load(Ordering::SeqCst)
    }

    /// Whether the cap is reached: the next evaluation would be refused.
    pub fn exhausted(&self) -> bool {
        self.cap
            .is_some_and(|c| self.requested.load(Ordering::SeqCst) + self.charged() >= c)
    }

    /// Evaluations still allowed (`usize::MAX` without a cap).
    pub fn remaining(&self) -> usize {
        self.cap.map_or(usize::MAX, |c| {
            c.saturating_sub(self.requested.load(Ordering::SeqCst) + self.charged())
        })
    }

    /// Evaluates `x` if the budget allows, `None` once it is spent.
    pub fn try_evaluate(&self, x: &[f64]) -> Option<Fitness> {
        self.try_evaluate_against(x, None).map(|f| f.unwrap_or(EXHAUSTED))
    }

    /// Like [`Objective::evaluate_against`] within the budget: `None` once the budget is
    /// spent, `Some(None)` when the inner objective proved `x` no better than `bound`.
    pub fn try_evaluate_against(&self, x: &[f64], bound: Option<&Fitness>) -> Option<Option<Fitness>> {
        let index = self.requested.fetch_add(1, Ordering::SeqCst) + self.charged();
        if self.cap.is_some_and(|c| index >= c) {
            return None;
        }
        let f = self.inner.evaluate_against(x, bound);
        if let Some(f) = f {
            self.note(x, f, index + 1);
        }
        Some(f)
    }

    fn note(&self, x: &[f64], f: Fitness, evaluations: usize) {
        let mut rec = self.record.lock().unwrap_or_else(|e| e.into_inner());
        let better = match &rec.best {
            None => !f.value.is_nan(),
            Some((bx, bf)) => match f.compare(bf) {
                std::cmp::Ordering::Less => true,
                // Equal fitness: the lexicographically smaller point wins, so the result does
                // not depend on the order in which parallel evaluations finish.
                std::cmp::Ordering::Equal => lexicographic_less(x, bx),
                std::cmp::Ordering::Greater => false,
            },
        };
        if better {
            rec.best = Some((x.to_vec(), f));
            rec.history.push(HistoryPoint {
                iteration: evaluations,
                evaluations,
                best: f,
            });
        }
    }

    /// The best point and fitness seen so far.
    pub fn best(&self) -> Option<(Vec<f64>, Fitness)> {
        self.record.lock().unwrap_or_else(|e| e.into_inner()).best.clone()
    }

    /// Assembles the result of a run from what the counter saw: best point, counted
    /// evaluations, history. `fallback_x` is reported when nothing was evaluated.
    pub fn finish(
        &self,
        optimizer: &str,
        iterations: usize,
        seed: u64,
        started: Instant,
        fallback_x: Vec<f64>,
    ) -> OptimizationResult {
        let rec = self.record.lock().unwrap_or_else(|e| e.into_inner());
        let (best_x, best) = rec.best.clone().unwrap_or((fallback_x, EXHAUSTED));
        OptimizationResult::new(optimizer, best_x, best)
            .with_counts(self.evaluations(), iterations)
            .with_history(rec.history.clone())
            .with_seed(seed)
            .with_wall_time_s(started.elapsed().as_secs_f64())
    }
}

fn lexicographic_less(a: &[f64], b: &[f64]) -> bool {
    for (x, y) in a.iter().zip(b) {
        match x.total_cmp(y) {
            std::cmp::Ordering::Less => return true,
            std::cmp::Ordering::Greater => return false,
            std::cmp::Ordering::Equal => {}
        }
    }
    false
}

impl<O: Objective + ?Sized> Objective for CountedObjective<'_, O> {
    fn dimension(&self) -> usize {
        self.inner.dimension()
    }

    /// Counted; beyond the cap returns [`EXHAUSTED`] without calling the inner objective.
    fn evaluate(&self, x: &[f64]) -> Fitness {
        self.try_evaluate(x).unwrap_or(EXHAUSTED)
    }

    fn evaluate_against(&self, x: &[f64], bound: Option<&Fitness>) -> Option<Fitness> {
        match self.try_evaluate_against(x, bound) {
            Some(f) => f,
            None => Some(EXHAUSTED),
        }
    }

    fn infeasible_offset(&self) -> f64 {
        self.inner.infeasible_offset()
    }

    /// The inner objective's placement-level view, counted (module docs).
    fn placement_fit(&self) -> Option<&dyn PlacementFit> {
        self.inner.placement_fit().map(|_| self as &dyn PlacementFit)
    }
}

impl<O: Objective + ?Sized> CountedObjective<'_, O> {
    fn inner_fit(&self) -> Option<&dyn PlacementFit> {
        if self.exhausted() {
            return None;
        }
        self.inner.placement_fit()
    }

    fn charge(&self, queries: usize) {
        self.queries.fetch_add(queries, Ordering::SeqCst);
    }
}

/// Refuses the work once the budget is spent; charges what the inner objective spent.
impl<O: Objective + ?Sized> PlacementFit for CountedObjective<'_, O> {
    fn placement_dimension(&self) -> usize {
        self.inner.placement_fit().map_or(0, |p| p.placement_dimension())
    }

    fn vehicle_count(&self) -> usize {
        self.inner.placement_fit().map_or(0, |p| p.vehicle_count())
    }

    fn earliest(&self, placement: &[f64]) -> Option<EarliestArrivals> {
        let e = self.inner_fit()?.earliest(placement)?;
        self.charge(e.dubins_queries);
        Some(e)
    }

    fn fit(
        &self,
        placement: &[f64],
        earliest: &EarliestArrivals,
        aim: FitAim<'_>,
    ) -> Option<FittedPlacement> {
        let f = self.inner_fit()?.fit(placement, earliest, aim)?;
        self.charge(f.dubins_queries);
        Some(f)
    }

    fn fit_vertices(
        &self,
        placement: &[f64],
        earliest: &EarliestArrivals,
        aim: FitAim<'_>,
    ) -> Option<VertexFits> {
        let f = self.inner_fit()?.fit_vertices(placement, earliest, aim)?;
        self.charge(f.dubins_queries);
        Some(f)
    }

    /// Charged as one evaluation (the inner view times the candidate in full).
    fn window_fractions(&self, x: &[f64]) -> Option<WindowFractions> {
        let w = self.inner_fit()?.window_fractions(x)?;
        self.charge(QUERIES_PER_VEHICLE * self.vehicle_count().max(1));
        Some(w)
    }

    fn earliest_is_bound(&self) -> bool {
        self.inner.placement_fit().is_some_and(|p| p.earliest_is_bound())
    }

    fn drift(&self) -> Option<EarliestDrift> {
        self.inner.placement_fit().and_then(|p| p.drift())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Sum;
    impl Objective for Sum {
        fn dimension(&self) -> usize {
            2
        }
        fn evaluate(&self, x: &[f64]) -> Fitness {
            Fitness::feasible(x[0] + x[1])
        }
    }

    #[test]
    fn refuses_evaluations_beyond_the_cap_and_keeps_the_best_within_it() {
        let c = CountedObjective::new(&Sum, Some(3));
        for k in 0..5 {
            let v = 10.0 - k as f64;
            let _ = c.evaluate(&[v, 0.0]);
        }
        assert_eq!(c.requested(), 5);
        assert_eq!(c.evaluations(), 3);
        assert!(c.exhausted());
        // The 4th and 5th (values 6 and 7... i.e. 7, 6) were refused: best is the 3rd, 8.
        let (x, f) = c.best().unwrap();
        assert_eq!(x, vec![8.0, 0.0]);
        assert_eq!(f.value, 8.0);
        let r = c.finish("t", 0, 1, Instant::now(), vec![]);
        assert_eq!(r.history.len(), 3);
        assert_eq!(r.history[2].evaluations, 3);
    }

    #[test]
    fn ties_resolve_to_the_smaller_point_in_any_order() {
        let a = CountedObjective::new(&Sum, None);
        let _ = a.evaluate(&[1.0, 0.0]);
        let _ = a.evaluate(&[0.0, 1.0]);
        let b = CountedObjective::new(&Sum, None);
        let _ = b.evaluate(&[0.0, 1.0]);
        let _ = b.evaluate(&[1.0, 0.0]);
        assert_eq!(a.best().unwrap().0, b.best().unwrap().0);
        assert_eq!(a.best().unwrap().0, vec![0.0, 1.0]);
    }
}
