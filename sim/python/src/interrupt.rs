//! Ctrl-C while a run steps with the interpreter released: an observer of the step loop takes
//! the interpreter back at each logged step to run Python's signal handlers, and stops the run
//! with the `KeyboardInterrupt` they raise (the run's folder is left as it was, as when the
//! command line's run is killed).

use pyo3::prelude::*;
use sim::metrics::Summary;
use sim::run::{LogTick, ObserverError, RunObserver, RunStart};

/// Looks for a pending signal at every logged step; keeps the exception it raised.
#[derive(Debug, Default)]
pub struct Interrupt {
    pub raised: Option<PyErr>,
}

/// The error that stops the run; the exception itself is in [`Interrupt::raised`].
#[derive(Debug, thiserror::Error)]
#[error("interrupted")]
pub struct Interrupted;

impl Interrupt {
    fn check(&mut self) -> Result<(), ObserverError> {
        if self.raised.is_some() {
            return Err(Box::new(Interrupted));
        }
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => Ok(()),
            Err(e) => {
                self.raised = Some(e);
                Err(Box::new(Interrupted))
            }
        }
    }
}

impl RunObserver for Interrupt {
    fn on_start(&mut self, _: &RunStart<'_>) -> Result<(), ObserverError> {
        self.check()
    }
    fn on_log_tick(&mut self, _: &LogTick<'_>) -> Result<(), ObserverError> {
        self.check()
    }
    fn on_finish(&mut self, _: &Summary) -> Result<(), ObserverError> {
        Ok(())
    }
}
