//! Observers of optimiser runs that write somewhere (the ones that need no device, such as
//! [`StopFlag`](reform_core::observer::StopFlag) for Ctrl-C, are in
//! [`reform_core::observer`]).

use reform_core::observer::{Observer, Progress};
use std::io::Write;
use std::ops::ControlFlow;

/// Logs a run as CSV, one row after the initialisation and one per iteration:
/// `iteration,evaluations,best_value,best_violation,elapsed_s` (the best columns empty before
/// the first evaluation). A failed write never stops the run; the first failure is returned by
/// [`CsvLog::finish`].
#[derive(Debug)]
pub struct CsvLog<W: Write + Send> {
    writer: csv::Writer<W>,
    error: Option<csv::Error>,
    header: bool,
}

/// The columns of [`CsvLog`].
pub const CSV_COLUMNS: [&str; 5] = [
    "iteration",
    "evaluations",
    "best_value",
    "best_violation",
    "elapsed_s",
];

impl<W: Write + Send> CsvLog<W> {
    /// A log writing to `out` (a file, a buffer).
    pub fn new(out: W) -> Self {
        CsvLog {
            writer: csv::Writer::from_writer(out),
            error: None,
            header: false,
        }
    }

    fn write(&mut self, p: &Progress<'_>) -> Result<(), csv::Error> {
        if !self.header {
            self.writer.write_record(CSV_COLUMNS)?;
            self.header = true;
        }
        let (value, violation) = p.best.map_or((String::new(), String::new()), |f| {
            (f.value.to_string(), f.violation.to_string())
        });
        self.writer.write_record([
            p.iteration.to_string(),
            p.evaluations.to_string(),
            value,
            violation,
            p.elapsed_s.to_string(),
        ])
    }

    /// Flushes the log and returns the writer.
    ///
    /// # Errors
    /// The first write that failed during the run, or the failure to flush.
    pub fn finish(mut self) -> std::io::Result<W> {
        if let Some(e) = self.error.take() {
            return Err(e.into());
        }
        self.writer.into_inner().map_err(|e| e.into_error())
    }
}

impl<W: Write + Send> Observer for CsvLog<W> {
    fn observe(&mut self, progress: &Progress<'_>) -> ControlFlow<()> {
        if self.error.is_none() {
            if let Err(e) = self.write(progress) {
                self.error = Some(e);
            }
        }
        ControlFlow::Continue(())
    }
}
