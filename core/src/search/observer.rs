//! What watches an optimiser run: the [`Executor`](crate::executor::Executor) tells its
//! [`Observer`] after the initialisation and after every iteration, and the observer may stop
//! the run (the result is then the best so far, marked `interrupted`).
//!
//! Core ships the observers that need no device: [`NoObserver`], [`StopFlag`] (stop when a flag
//! is set, e.g. by a Ctrl-C handler) and [`Observers`] (several at once). A CSV log is
//! `reform_optimizers::observers::CsvLog`; the command line draws a progress bar.

use crate::optimizer::{Budget, Fitness};
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// The state of a run as an observer sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Progress<'a> {
    /// Name of the optimiser.
    pub optimizer: &'a str,
    /// Iterations done (0 after the initialisation).
    pub iteration: usize,
    /// Evaluations counted so far.
    pub evaluations: usize,
    /// The run's budget.
    pub budget: Budget,
    /// Best fitness so far (`None` before the first evaluation).
    pub best: Option<Fitness>,
    /// Wall time since the run started, seconds.
    pub elapsed_s: f64,
}

impl Progress<'_> {
    /// The fraction of the budget spent, in `[0, 1]` (iterations against an iteration budget,
    /// evaluations against an evaluation budget; 0 for a budget of 0).
    pub fn fraction_done(&self) -> f64 {
        let (done, of) = match self.budget {
            Budget::Iterations(k) => (self.iteration, k),
            Budget::Evaluations(n) => (self.evaluations, n),
        };
        if of == 0 {
            0.0
        } else {
            (done as f64 / of as f64).min(1.0)
        }
    }
}

/// Watches a run. `Send`, so that the run may execute on a worker thread.
pub trait Observer: Send {
    /// Called after the initialisation (`progress.iteration == 0`) and after each iteration;
    /// `ControlFlow::Break(())` stops the run.
    fn observe(&mut self, progress: &Progress<'_>) -> ControlFlow<()>;
}

/// Observes nothing and never stops a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoObserver;

impl Observer for NoObserver {
    fn observe(&mut self, _progress: &Progress<'_>) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// Stops a run once its flag is set: give a clone of the flag to a Ctrl-C handler (or any other
/// thread) and the run ends after the iteration in progress, with the best found so far.
#[derive(Debug, Clone, Default)]
pub struct StopFlag(Arc<AtomicBool>);

impl StopFlag {
    /// A flag not yet set.
    pub fn new() -> Self {
        StopFlag::default()
    }

    /// Sets the flag: runs observed by it stop.
    pub fn stop(&self) {
        self.0.store(true, Ordering::SeqCst);
    }

    /// Whether the flag is set.
    pub fn is_stopped(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}

impl Observer for StopFlag {
    fn observe(&mut self, _progress: &Progress<'_>) -> ControlFlow<()> {
        if self.is_stopped() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

/// Several observers: each is told in turn, and the run stops if any asks to.
#[derive(Default)]
pub struct Observers(pub Vec<Box<dyn Observer + 'static>>);

impl std::fmt::Debug for Observers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Observers({})", self.0.len())
    }
}

impl Observers {
    /// No observers yet.
    pub fn new() -> Self {
        Observers::default()
    }

    /// The same list with `observer` added.
    pub fn with(mut self, observer: impl Observer + 'static) -> Self {
        self.0.push(Box::new(observer));
        self
    }
}

impl Observer for Observers {
    fn observe(&mut self, progress: &Progress<'_>) -> ControlFlow<()> {
        let mut flow = ControlFlow::Continue(());
        for o in &mut self.0 {
            if o.observe(progress).is_break() {
                flow = ControlFlow::Break(());
            }
        }
        flow
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn progress(iteration: usize) -> Progress<'static> {
        Progress {
            optimizer: "t",
            iteration,
            evaluations: 3 * iteration,
            budget: Budget::Iterations(4),
            best: None,
            elapsed_s: 0.0,
        }
    }

    #[test]
    fn a_stop_flag_stops_once_set_and_every_observer_is_told() {
        let flag = StopFlag::new();
        let mut all = Observers::new().with(flag.clone()).with(NoObserver);
        assert!(all.observe(&progress(1)).is_continue());
        flag.stop();
        assert!(all.observe(&progress(2)).is_break());
        assert_eq!(progress(2).fraction_done(), 0.5);
    }
}
