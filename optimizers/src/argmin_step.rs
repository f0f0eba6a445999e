//! One argmin solver driven one iteration at a time by our executor, exactly as argmin's own
//! `Executor::run` drives it: `init`, the state's `update`, then per iteration the termination
//! check (the solver's own criterion, `max_iters`), `next_iter`, `update` and
//! `increment_iter`. The cost function is built afresh for each call (it only borrows the run),
//! while the solver and its state persist between iterations.
//!
//! The end of the budget is a normal stop: the cost function returns
//! [`BudgetExhausted`](crate::argmin_cost::BudgetExhausted), and the run's counter already holds
//! the best point seen.

use crate::argmin_cost::is_budget_stop;
use argmin::core::{Problem, Solver as ArgminSolver, State, TerminationStatus};
use reform_core::executor::Step;
use reform_core::CoreError;

/// An argmin solver and its state between iterations.
pub struct ArgminStep<S, I> {
    solver: S,
    /// `None` once the solver terminated or the budget ended it.
    state: Option<I>,
}

impl<S, I: State> std::fmt::Debug for ArgminStep<S, I> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ArgminStep")
            .field("iterations", &self.iterations())
            .field("finished", &self.finished())
            .finish_non_exhaustive()
    }
}

impl<S, I: State> ArgminStep<S, I> {
    /// Initialises `solver` from `state` on `cost` (argmin's `init`, then `update`).
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] naming the optimiser `name` when argmin fails for another
    /// reason than the budget (a setting argmin rejects).
    pub fn init<O>(name: &str, mut solver: S, state: I, cost: O) -> Result<Self, CoreError>
    where
        S: ArgminSolver<O, I>,
    {
        let mut problem = Problem::new(cost);
        let state = match solver.init(&mut problem, state) {
            Ok((mut s, _)) => {
                s.update();
                Some(s)
            }
            Err(e) => {
                failure(name, e)?;
                None
            }
        };
        Ok(ArgminStep { solver, state })
    }

    /// One iteration on `cost`: [`Step::Done`] when the solver has terminated or the budget
    /// ended the iteration.
    ///
    /// # Errors
    /// As [`ArgminStep::init`].
    pub fn step<O>(&mut self, name: &str, cost: O) -> Result<Step, CoreError>
    where
        S: ArgminSolver<O, I>,
    {
        let Some(mut state) = self.state.take() else {
            return Ok(Step::Done);
        };
        if !state.terminated() {
            if let TerminationStatus::Terminated(reason) = self.solver.terminate_internal(&state) {
                state = state.terminate_with(reason);
            }
        }
        if state.terminated() {
            return Ok(Step::Done);
        }
        let mut problem = Problem::new(cost);
        match self.solver.next_iter(&mut problem, state) {
            Ok((mut s, _)) => {
                s.update();
                s.increment_iter();
                self.state = Some(s);
                Ok(Step::Continue)
            }
            Err(e) => {
                failure(name, e)?;
                Ok(Step::Done)
            }
        }
    }

    /// Whether the solver can do no more iterations.
    pub fn finished(&self) -> bool {
        self.state.as_ref().is_none_or(State::terminated)
    }

    /// argmin's iteration count (`None` once finished by the budget).
    pub fn iterations(&self) -> Option<u64> {
        self.state.as_ref().map(State::get_iter)
    }
}

/// `Ok` for the end of the budget, the error naming the optimiser otherwise.
fn failure(name: &str, e: argmin::core::Error) -> Result<(), CoreError> {
    if is_budget_stop(&e) {
        Ok(())
    } else {
        Err(CoreError::invalid(
            format!("optimizer.{name}"),
            name,
            e.to_string(),
        ))
    }
}
