//! The passive baseline: no control.

use crate::Controller;
use crate::boundary::{Command, Observation};

/// Holds every cylinder and sets no speed limit: the uncontrolled machine.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoControl;

impl Controller for NoControl {
    fn update(&mut self, _obs: &Observation) -> Command {
        Command::hold()
    }

    fn reset(&mut self) {}

    fn name(&self) -> &str {
        "none"
    }
}
